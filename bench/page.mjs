// The benchmark page: times the wasm kernels (BenchKernels from the web/pkg build of
// rust/wasm) and the JavaScript baseline (bench/baseline) with performance.now(), in the same
// browser session. bench/run.mjs drives it through window.velocurveBench; the Run button runs
// the smoke sizes by hand. Served from the repository root, so ../web/pkg is reachable;
// ?pkg=PATH (relative to the repository root) loads another build of the package instead, to
// compare builds (wasm-opt levels, target features).
import { makeKernels } from './baseline/kernels.mjs';

const pkg = new URLSearchParams(location.search).get('pkg') ?? 'web/pkg';
const { default: init, BenchKernels } = await import(`../${pkg}/velocurve_wasm.js`);

/** Time `run(times) → checksum`: a warm-up that calibrates (1, 2, 4, … calls until 10 ms have
 * passed: performance.now() is coarsened to 0.1 ms here), then `inner` calls per repetition so
 * that a repetition lasts ≥ repMs, for as many repetitions as fit in budgetMs (at least
 * minReps, at most maxReps). Returns the median time of one call. */
export function time(run, { smoke = false, repMs = 20, budgetMs = 1500, minReps = 7, maxReps = 41 } = {}) {
  let t0 = performance.now();
  const checksum = run(1);
  let elapsed = performance.now() - t0;
  if (smoke) {
    return {
      inner: 1,
      reps: 1,
      median_ms: elapsed,
      min_ms: elapsed,
      checksum,
      finite: Number.isFinite(checksum),
    };
  }
  let calls = 1;
  while (elapsed < 10) {
    calls *= 2;
    t0 = performance.now();
    run(calls);
    elapsed = performance.now() - t0;
  }
  const once = elapsed / calls;
  const inner = Math.max(1, Math.ceil(repMs / once));
  const reps = Math.min(Math.max(Math.floor(budgetMs / (once * inner)), minReps), maxReps);
  const times = [];
  let sum = 0;
  for (let r = 0; r < reps; r++) {
    const t = performance.now();
    sum += run(inner);
    times.push((performance.now() - t) / inner);
  }
  times.sort((a, b) => a - b);
  const m = times.length >> 1;
  const median = times.length % 2 ? times[m] : 0.5 * (times[m - 1] + times[m]);
  const finite = Number.isFinite(checksum) && Number.isFinite(sum) && Number.isFinite(median);
  return { inner, reps, median_ms: median, min_ms: times[0], checksum, finite };
}

let wasm = null;
let js = null;
let spec = null;

async function setup(smoke) {
  await init();
  wasm?.free();
  wasm = new BenchKernels(smoke);
  spec = JSON.parse(wasm.specJson());
  js = makeKernels(spec);
  return spec;
}

function runWasm(name, opts) {
  const k = spec.kernels.find((x) => x.name === name);
  return { ...k, ...time((n) => wasm.run(name, n), opts) };
}

function runJs(name, opts) {
  const k = js.kernels.find((x) => x.name === name);
  if (!k) return null;
  const r = time((n) => {
    let s = 0;
    for (let i = 0; i < n; i++) s += k.run();
    return s;
  }, opts);
  return { name, unit: k.unit, count: k.count, ...r };
}

/** Agreement of the JS baseline with the wasm results (it must do the same work). */
function checks() {
  const a = wasm.exactPositions();
  const c = js.checks();
  let maxDiff = 0;
  for (let i = 0; i < a.length; i++) maxDiff = Math.max(maxDiff, Math.abs(a[i] - c.exactPositions[i]));
  if (a.length !== c.exactPositions.length) maxDiff = Infinity;
  return { exactMaxDiff: maxDiff, wasmMeshCounts: [...wasm.meshCounts()], jsMeshCounts: c.meshCounts };
}

/** The page's real worker (web/src/compute/worker.js) computing the benchmark scene after a parameter
 * change, timed from postMessage to the answer: what the user waits for. */
async function workerRoundTrip({ smoke = false, reps = 9 } = {}) {
  const worker = new Worker(new URL('../web/src/compute/worker.js', import.meta.url), { type: 'module' });
  let id = 0;
  const ask = (sceneJson) =>
    new Promise((resolve, reject) => {
      const my = ++id;
      worker.onmessage = ({ data }) => {
        if (data.id !== my) return;
        if (data.error !== undefined) reject(new Error(data.error));
        else resolve(data.bundle);
      };
      worker.onerror = (e) => reject(new Error(e.message ?? 'worker error'));
      worker.postMessage({ id: my, type: 'compute', sceneJson, have: {} });
    });
  const scene = spec.scene;
  const variant = (r) => JSON.stringify({ ...scene, params: { ...scene.params, r } });
  try {
    await ask(variant(0.4)); // loads the wasm module in the worker
    const times = [];
    const n = smoke ? 1 : reps;
    for (let i = 0; i < n; i++) {
      const t = performance.now();
      const bundle = await ask(variant(i % 2 ? 0.4 : 0.41));
      times.push(performance.now() - t);
      if (!bundle || !bundle.velocity) throw new Error('the worker answered without a bundle');
    }
    times.sort((a, b) => a - b);
    return { median_ms: times[times.length >> 1], min_ms: times[0], reps: n, finite: true };
  } finally {
    worker.terminate();
  }
}

window.velocurveBench = { setup, runWasm, runJs, checks, workerRoundTrip };
document.body.dataset.benchReady = 'true';

document.getElementById('run').addEventListener('click', async () => {
  const out = document.getElementById('out');
  const s = await setup(true);
  const rows = [];
  for (const k of s.kernels) {
    const w = runWasm(k.name, { smoke: true });
    const j = runJs(k.name, { smoke: true });
    rows.push(
      `${k.name.padEnd(14)} wasm ${w.median_ms.toFixed(3)} ms  js ${j ? j.median_ms.toFixed(3) : '-'} ms`,
    );
  }
  out.textContent = rows.join('\n') + '\n' + JSON.stringify(checks());
});
