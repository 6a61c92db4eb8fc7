// `npm run bench`: every benchmark in one run, on this machine, printed as a table and written
// to bench/results.json (medians and the ratios wasm/native and JS/wasm, all from this run).
//
//   node bench/run.mjs            the full run (a few minutes)
//   node bench/run.mjs --smoke    tiny sizes, one repetition: checks that every kernel runs and
//                                 gives finite numbers (no timing is asserted); for `npm test`
//   --dist DIR                    measure the page from an existing build instead of building it
//   --out FILE                    write the results there instead of bench/results.json
//   --pkg DIR                     time another build of the wasm package (a folder under the
//                                 repository root, e.g. target/pkg-simd) instead of web/pkg
//   --no-page                     skip the page numbers (steps 4 and 5)
//   --page-only                   only the page numbers (steps 4 and 5: no cargo, no kernels)
//   --no-heavy                    skip the heaviest scene (bench/heavy.mjs: fps 1000 × 100 s)
//   --kernel a,b                  only these kernels (for experiments; implies --no-page)
//
// 1. native: the release bench binary (rust/cli/examples/bench.rs) on the kernels of
//    rust/bench/src/lib.rs (the velocurve-bench crate);
// 2. wasm: the same kernels in headless Chromium (BenchKernels of rust/wasm/src/bench.rs, built
//    into web/pkg by scripts/setup.sh), timed with performance.now() in bench/page.mjs;
// 3. JS: the plain-JavaScript baseline (bench/baseline/) on the same scene, in the same session;
// 4. the page: built with Vite into a temporary folder, served on 127.0.0.1: wasm and transfer
//    sizes, time to the first rendered frame, main-thread time per frame during playback;
// 5. the page's fluidity (bench/fluid.mjs, issue 15) at 1400×850, device pixel ratio 1, in
//    Chromium's own no-GPU configuration (judged) and with SwiftShader forced (beside it): first
//    frame, playback of the arm preset and of Viviani (rAF rate, distinct frames shown, main
//    thread per frame), a slider drag on the default scene (redraws per second, final state),
//    the WebGL renderer (SwiftShader here: no GPU) and the rAF rate of an empty canvas (floor).
// 6. the heaviest scene (bench/heavy.mjs: sphere ∩ plane at 1000 fps × 100 s) in a browser of its
//    own; not in --smoke, skipped by --no-heavy.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import { fileURLToPath } from 'node:url';
import { launch, startServer } from '../tests/e2e/harness.mjs';
import { fluidIn, fluidBudgets, fluidLines, FLUID_BUDGETS } from './fluid.mjs';
import { rafProbe } from './probe.mjs';
import { measureHeavy } from './heavy.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const argv = process.argv.slice(2);
const flag = (name) => argv.includes(name);
const option = (name) => {
  const i = argv.indexOf(name);
  return i >= 0 ? argv[i + 1] : undefined;
};
const SMOKE = flag('--smoke');
const PAGE_ONLY = flag('--page-only');
const ONLY = option('--kernel')?.split(',');
const OUT = path.resolve(option('--out') ?? path.join(ROOT, 'bench/results.json'));
const log = (...a) => console.error('bench:', ...a);

/** Per-kernel time budget (ms) for the wasm and JS timings; native uses its own default. */
const TIMING = SMOKE ? { smoke: true } : { repMs: 20, budgetMs: 1500 };

export const BUDGETS = {
  full_64_ms: 16,
  full_96_ms: 16,
  wasm_over_native: 1.5,
  js_over_wasm: 1.0,
  js_over_wasm_stretch: 2.0,
  exact_over_taylor: 10,
  wasm_gzip_kb: 150,
  page_gzip_kb: 350,
  first_frame_ms: 1000,
  frame_main_ms: FLUID_BUDGETS.frame_main_ms,
  playback_fps: FLUID_BUDGETS.playback_fps,
  drag_redraws_per_s: FLUID_BUDGETS.drag_redraws_per_s,
};

function sh(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20, ...opts });
  if (r.error) throw new Error(`${cmd}: ${r.error.message}`);
  return r;
}

// ------------------------------------------------------------------ 1. native

function native() {
  log(
    'native: cargo run --release -p velocurve-cli --features bench --example bench -- --json' +
      (SMOKE ? ' --smoke' : ''),
  );
  const args = [
    'run',
    '--release',
    '--quiet',
    '-p',
    'velocurve-cli',
    '--features',
    'bench',
    '--example',
    'bench',
    '--',
    '--json',
  ];
  if (SMOKE) args.push('--smoke');
  if (ONLY) args.push('--kernel', ONLY.join(','));
  const r = sh('cargo', args, { stdio: ['ignore', 'pipe', 'inherit'] });
  if (r.status !== 0) throw new Error(`the native bench failed (exit ${r.status})`);
  return JSON.parse(r.stdout);
}

// ------------------------------------------------------------------ 2, 3. wasm and JS in Chromium

/** The wasm package with the BenchKernels exports: --pkg, else web/pkg when it has them, else a
 * build with the `bench` feature into target/bench-pkg (for when the exports are kept out of
 * the page's module by a cargo feature). */
function benchPkg() {
  const given = option('--pkg');
  if (given) return given;
  const js = path.join(ROOT, 'web/pkg/velocurve_wasm.js');
  if (!fs.existsSync(js))
    throw new Error('web/pkg is missing: run `bash scripts/setup.sh` first (npm run bench does)');
  if (fs.readFileSync(js, 'utf8').includes('BenchKernels')) return 'web/pkg';
  log('wasm: web/pkg has no BenchKernels; wasm-pack build rust/wasm --features bench into target/bench-pkg');
  const env = { ...process.env, PATH: `${path.join(ROOT, 'node_modules/.bin')}:${process.env.PATH}` };
  const args = ['build', 'rust/wasm', '--target', 'web', '--release', '--out-dir', '../../target/bench-pkg'];
  const r = sh('wasm-pack', [...args, '--no-pack', '--no-typescript', '--', '--features', 'bench'], {
    env,
    stdio: ['ignore', 'inherit', 'inherit'],
  });
  if (r.status !== 0) throw new Error('building the bench wasm package failed');
  return 'target/bench-pkg';
}

async function browserKernels(browser) {
  const pkg = benchPkg();
  const server = await startServer({ dir: ROOT });
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  try {
    await page.goto(`${server.url}bench/index.html?pkg=${encodeURIComponent(pkg)}`);
    await page.waitForSelector('body[data-bench-ready="true"]', { timeout: 30000 });
    const spec = await page.evaluate((s) => window.velocurveBench.setup(s), SMOKE);
    const wasm = [];
    const js = [];
    for (const k of spec.kernels) {
      if (ONLY && !ONLY.includes(k.name)) continue;
      const w = await page.evaluate(([n, o]) => window.velocurveBench.runWasm(n, o), [k.name, TIMING]);
      wasm.push(w);
      const j = await page.evaluate(([n, o]) => window.velocurveBench.runJs(n, o), [k.name, TIMING]);
      if (j) js.push(j);
      log(`browser: ${k.name} wasm ${fmtMs(w.median_ms)}` + (j ? `, JS ${fmtMs(j.median_ms)}` : ''));
    }
    const checks = await page.evaluate(() => window.velocurveBench.checks());
    let worker;
    try {
      worker = await page.evaluate((s) => window.velocurveBench.workerRoundTrip({ smoke: s }), SMOKE);
      log(`browser: worker round trip ${fmtMs(worker.median_ms)}`);
    } catch (e) {
      worker = { error: e.message.split('\n')[0] };
      log(`browser: worker round trip failed: ${worker.error}`);
    }
    return { spec, wasm, js, checks, worker, errors };
  } finally {
    await page.close();
    await server.close();
  }
}

// ------------------------------------------------------------------ 4. the page

const gz = (buf) => zlib.gzipSync(buf, { level: 9 }).length;

function buildPage({ minify = true } = {}) {
  const given = option('--dist');
  if (given && minify) return { dir: path.resolve(given), built: false };
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'velocurve-bench-dist-'));
  log(`page: vite build --outDir ${dir}${minify ? '' : ' --minify false'}`);
  const vite = path.join(ROOT, 'node_modules/.bin/vite');
  const args = ['build', '--outDir', dir, '--emptyOutDir', '--logLevel', 'error'];
  if (!minify) args.push('--minify', 'false');
  const r = sh(vite, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  if (r.status !== 0) throw new Error(`vite build failed: ${(r.stderr || r.stdout).trim().split('\n')[0]}`);
  return { dir, built: true };
}

/** Installed before the page's scripts, after rafProbe: times every requestAnimationFrame callback, notes when
 * body[data-ready] becomes "true" and the end of the next frame, and collects long tasks. */
function probe() {
  const P = (window.__vcProbe = {
    readyAt: null,
    firstFrameAt: null,
    frames: [],
    longTasks: [],
    recording: false,
  });
  // bench/probe.mjs rafProbe, installed before this.
  window.__vcRafHooks.push((t, s, e) => {
    if (P.recording) P.frames.push([t, e - s]);
    if (P.readyAt !== null && P.firstFrameAt === null) {
      P.firstFrameStart = s;
      P.firstFrameAt = e;
    }
  });
  const mo = new MutationObserver(() => {
    if (P.readyAt === null && document.body?.dataset.ready === 'true') {
      P.readyAt = performance.now();
      mo.disconnect();
    }
  });
  mo.observe(document, { subtree: true, childList: true, attributes: true, attributeFilter: ['data-ready'] });
  try {
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) P.longTasks.push([e.startTime, e.duration]);
    }).observe({ type: 'longtask', buffered: true });
  } catch {
    // no long-task API: the rAF timings remain
  }
}

const median = (a) => {
  const s = [...a].sort((x, y) => x - y);
  const m = s.length >> 1;
  return s.length === 0 ? NaN : s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
};
const quantile = (a, q) => {
  const s = [...a].sort((x, y) => x - y);
  return s.length === 0 ? NaN : s[Math.min(s.length - 1, Math.floor(q * s.length))];
};

/** Main-thread busy time (ms) of the page's renderer in a Chromium trace: the sum of its
 * top-level tasks, and the traced window's length. */
function mainThreadBusy(traceBuf) {
  const events = JSON.parse(traceBuf.toString('utf8')).traceEvents ?? [];
  const names = new Map();
  for (const e of events) {
    if (e.ph === 'M' && e.name === 'thread_name' && e.args?.name === 'CrRendererMain')
      names.set(`${e.pid}:${e.tid}`, 1);
  }
  // The renderer of our page: the CrRendererMain thread with the most task time.
  const busy = new Map();
  for (const e of events) {
    if (e.ph !== 'X' || !(e.name === 'RunTask' || e.name === 'ThreadControllerImpl::RunTask')) continue;
    const key = `${e.pid}:${e.tid}`;
    if (!names.has(key)) continue;
    busy.set(key, (busy.get(key) ?? 0) + (e.dur ?? 0));
  }
  const ts = events.filter((e) => e.ph === 'X' && e.ts).map((e) => e.ts);
  const windowMs = ts.length ? (Math.max(...ts) - Math.min(...ts)) / 1000 : 0;
  return busy.size ? { total: Math.max(...busy.values()) / 1000, window_ms: windowMs } : null;
}

/** A CPU profile during playback, on an unminified build (readable function names). */
async function profilePlayback(browser) {
  const { dir } = buildPage({ minify: false });
  const server = await startServer({ dir });
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  try {
    const page = await context.newPage();
    await page.goto(server.url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    const play = await page.$('[data-tl="play"]');
    if (play) await play.click();
    else await page.keyboard.press('Space');
    await page.waitForTimeout(500);
    return { ...(await cpuProfile(page, 3000)), build: 'vite build --minify false' };
  } finally {
    await context.close();
    await server.close();
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

async function pageNumbers(browser) {
  const { dir, built } = buildPage();
  const server = await startServer({ dir });
  try {
    const assets = fs.readdirSync(path.join(dir, 'assets'));
    const wasmFile = assets.find((f) => f.endsWith('.wasm'));
    const wasmBuf = wasmFile ? fs.readFileSync(path.join(dir, 'assets', wasmFile)) : null;
    const loads = SMOKE ? 1 : 5;
    const runs = [];
    let transfer = null;
    let playback = null;
    for (let i = 0; i < loads; i++) {
      const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
      const page = await context.newPage();
      await page.addInitScript(rafProbe);
      await page.addInitScript(probe);
      const errors = [];
      page.on('pageerror', (e) => errors.push(String(e)));
      const requested = [];
      page.on('requestfinished', (req) => requested.push(new URL(req.url()).pathname));
      await page.goto(server.url);
      await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
      await page.waitForFunction(() => window.__vcProbe.firstFrameAt !== null, null, { timeout: 10000 });
      const t = await page.evaluate(() => {
        const marks = performance.getEntriesByType('mark').map((m) => [m.name, m.startTime]);
        const nav = performance.getEntriesByType('navigation')[0];
        return {
          marks,
          readyAt: window.__vcProbe.readyAt,
          firstFrameAt: window.__vcProbe.firstFrameAt,
          firstFrameStart: window.__vcProbe.firstFrameStart,
          domContentLoaded: nav?.domContentLoadedEventEnd,
          load: nav?.loadEventEnd,
        };
      });
      const mark = t.marks.find(([n]) => n === 'velocurve:first-frame');
      runs.push({
        first_frame_ms: mark ? mark[1] : t.firstFrameAt,
        source: mark
          ? "performance mark 'velocurve:first-frame'"
          : 'body[data-ready="true"], then the end of the next animation frame',
        ready_ms: t.readyAt,
        first_frame_callback_ms: t.firstFrameAt - t.firstFrameStart,
        dom_content_loaded_ms: t.domContentLoaded,
        marks: t.marks.map(([n]) => n),
        errors,
      });
      if (i === 0) {
        // Transfer: every JS and wasm file the page fetched (its worker included), gzipped.
        await page.waitForTimeout(500);
        const files = [...new Set(requested)]
          .map((p) => path.join(dir, decodeURIComponent(p).replace(/^\//, '')))
          .filter((f) => /\.(m?js|wasm)$/.test(f) && fs.existsSync(f));
        const list = files.map((f) => {
          const b = fs.readFileSync(f);
          return { file: path.relative(dir, f), raw: b.length, gzip: gz(b) };
        });
        transfer = {
          files: list,
          raw: list.reduce((s, f) => s + f.raw, 0),
          gzip: list.reduce((s, f) => s + f.gzip, 0),
        };
      }
      if (i === loads - 1) playback = await measurePlayback(browser, page);
      await context.close();
    }
    let fluid = null;
    try {
      // In Chromium's own no-GPU configuration (judged), then with SwiftShader forced into the
      // browser's compositing too (fluid.mjs --gl), each in a browser of its own.
      fluid = await fluidIn('fallback', server.url, { runs: SMOKE ? 1 : 3 });
      if (!SMOKE) fluid.forced = await fluidIn('forced', server.url, { runs: 3 });
    } catch (e) {
      fluid = { error: e.message.split('\n')[0] };
      log(`page: fluid: ${fluid.error}`);
    }
    let profile = null;
    if (!SMOKE) {
      try {
        profile = await profilePlayback(browser);
      } catch (e) {
        profile = { error: e.message.split('\n')[0] };
      }
    }
    return {
      fluid,
      profile,
      dist: built ? 'built for this run (vite build into a temporary folder)' : dir,
      wasm: wasmBuf ? { file: wasmFile, raw: wasmBuf.length, gzip: gz(wasmBuf) } : null,
      transfer,
      first_frame_ms: median(runs.map((r) => r.first_frame_ms)),
      first_frame_source: runs[0].source,
      ready_ms: median(runs.map((r) => r.ready_ms)),
      dom_content_loaded_ms: median(runs.map((r) => r.dom_content_loaded_ms)),
      first_frame_callback_ms: median(runs.map((r) => r.first_frame_callback_ms)),
      loads: runs,
      playback,
    };
  } finally {
    await server.close();
    if (built) fs.rmSync(dir, { recursive: true, force: true });
  }
}

/** A sampling CPU profile of the page's main thread for `ms`: the functions with the most self
 * time (ms), so that a slow frame can be traced to its code. */
async function cpuProfile(page, ms) {
  const client = await page.context().newCDPSession(page);
  try {
    await client.send('Profiler.enable');
    await client.send('Profiler.setSamplingInterval', { interval: 250 });
    await client.send('Profiler.start');
    await page.waitForTimeout(ms);
    const { profile } = await client.send('Profiler.stop');
    const counts = new Map();
    for (const id of profile.samples) counts.set(id, (counts.get(id) ?? 0) + 1);
    const perSample = (profile.endTime - profile.startTime) / 1000 / Math.max(profile.samples.length, 1);
    const self = new Map();
    for (const node of profile.nodes) {
      const c = counts.get(node.id);
      if (!c) continue;
      const f = node.callFrame;
      const where = f.url ? ` ${f.url.split('/').pop()}:${f.lineNumber + 1}` : '';
      const key = `${f.functionName || '(anonymous)'}${where}`;
      self.set(key, (self.get(key) ?? 0) + c * perSample);
    }
    const busy = [...self].filter(([k]) => k !== '(idle)');
    const total = busy.reduce((a, [, v]) => a + v, 0);
    return {
      window_ms: ms,
      busy_ms: total,
      top: busy
        .sort((a, b) => b[1] - a[1])
        .slice(0, 15)
        .map(([name, v]) => ({ name, self_ms: v })),
    };
  } finally {
    await client.detach();
  }
}

/** Start playback and measure the main thread per animation frame. */
async function measurePlayback(browser, page) {
  const seconds = SMOKE ? 0.5 : 4;
  const play = await page.$('[data-tl="play"]');
  if (play) await play.click();
  else await page.keyboard.press('Space');
  await page.waitForTimeout(300);
  let trace = null;
  try {
    await browser.startTracing(page, { categories: ['toplevel', 'disabled-by-default-devtools.timeline'] });
    trace = true;
  } catch {
    trace = null;
  }
  const t0 = await page.evaluate(() => {
    window.__vcProbe.frames = [];
    window.__vcProbe.longTasks = [];
    window.__vcProbe.recording = true;
    window.__vcProbe.windowStart = performance.now();
    return performance.timeOrigin * 1000 + performance.now() * 1000;
  });
  await page.waitForTimeout(seconds * 1000);
  // A slow software renderer may not have drawn a frame yet: wait for one (up to 10 s).
  await page
    .waitForFunction(() => window.__vcProbe.frames.length > 0, null, { timeout: 10000 })
    .catch(() => {});
  const r = await page.evaluate(() => {
    const P = window.__vcProbe;
    P.recording = false;
    const measures = performance
      .getEntriesByType('measure')
      .filter((m) => m.name === 'velocurve:frame' && m.startTime >= P.windowStart);
    return {
      frames: P.frames,
      longTasks: P.longTasks,
      measures: measures.map((m) => m.duration),
      playing: document.querySelector('[data-tl="play"]')?.getAttribute('aria-pressed'),
      end: performance.timeOrigin * 1000 + performance.now() * 1000,
    };
  });
  let busyMs = null;
  if (trace) {
    try {
      busyMs = mainThreadBusy(await browser.stopTracing());
    } catch {
      busyMs = null;
    }
  }
  // Window B: the main thread's CPU time (sampling profiler), per animation frame.
  let cpu = null;
  try {
    await page.evaluate(() => {
      window.__vcProbe.frames = [];
      window.__vcProbe.recording = true;
    });
    const prof = await cpuProfile(page, SMOKE ? 500 : 3000);
    const framesB = await page.evaluate(() => {
      window.__vcProbe.recording = false;
      return new Set(window.__vcProbe.frames.map(([t]) => t)).size;
    });
    cpu = { busy_ms: prof.busy_ms, window_ms: prof.window_ms, frames: framesB };
  } catch {
    cpu = null;
  }
  // Group rAF callbacks by frame timestamp: the main-thread JS time of each frame.
  const perFrame = new Map();
  for (const [t, d] of r.frames) perFrame.set(t, (perFrame.get(t) ?? 0) + d);
  const js = [...perFrame.values()];
  const frames = js.length;
  const windowMs = (r.end - t0) / 1000;
  return {
    seconds,
    started: play ? 'clicked [data-tl="play"]' : 'pressed Space',
    playing: r.playing,
    frames,
    fps: frames / (windowMs / 1000),
    raf_ms_median: median(js),
    raf_ms_p95: quantile(js, 0.95),
    page_measures_ms_median: r.measures.length ? median(r.measures) : null,
    long_tasks: r.longTasks.length,
    long_task_ms: r.longTasks.reduce((s, [, d]) => s + d, 0),
    trace_main_thread_ms_per_frame: busyMs && frames ? busyMs.total / frames : null,
    cpu_ms_per_frame: cpu && cpu.frames ? cpu.busy_ms / cpu.frames : null,
    cpu_window: cpu,
    source: r.measures.length
      ? "performance measures 'velocurve:frame'"
      : 'no page marks: wrapped requestAnimationFrame callbacks, long-task observer, a Chromium trace (task wall time) and a sampling CPU profile (CPU time)',
  };
}

// ------------------------------------------------------------------ report

function fmtMs(ms) {
  if (!Number.isFinite(ms)) return String(ms);
  if (ms >= 100) return `${ms.toFixed(0)} ms`;
  if (ms >= 1) return `${ms.toFixed(2)} ms`;
  if (ms >= 1e-3) return `${(ms * 1e3).toFixed(2)} µs`;
  return `${(ms * 1e6).toFixed(1)} ns`;
}
const fmtRatio = (x) => (Number.isFinite(x) ? x.toFixed(2) : '–');

function combine(nat, br) {
  const byName = (list) => new Map(list.map((k) => [k.name, k]));
  const n = byName(nat.kernels);
  const w = byName(br.wasm);
  const j = byName(br.js);
  return br.spec.kernels
    .filter((k) => !ONLY || ONLY.includes(k.name))
    .map((k) => {
      const per = (r) => (r ? r.median_ms / k.count : NaN);
      const row = {
        name: k.name,
        unit: k.unit,
        count: k.count,
        size: k.size,
        native_ms: n.get(k.name)?.median_ms ?? NaN,
        wasm_ms: w.get(k.name)?.median_ms ?? NaN,
        js_ms: j.get(k.name)?.median_ms ?? null,
        native_min_ms: n.get(k.name)?.min_ms ?? NaN,
        wasm_min_ms: w.get(k.name)?.min_ms ?? NaN,
        js_min_ms: j.get(k.name)?.min_ms ?? null,
        native_per_unit_ms: per(n.get(k.name)),
        wasm_per_unit_ms: per(w.get(k.name)),
        js_per_unit_ms: j.has(k.name) ? per(j.get(k.name)) : null,
        native_reps: n.get(k.name)?.reps,
        wasm_reps: w.get(k.name)?.reps,
        js_reps: j.get(k.name)?.reps ?? null,
        finite: Boolean(
          n.get(k.name)?.finite && w.get(k.name)?.finite && (!j.has(k.name) || j.get(k.name).finite),
        ),
        checksums: {
          native: n.get(k.name)?.checksum,
          wasm: w.get(k.name)?.checksum,
          js: j.get(k.name)?.checksum,
        },
      };
      row.wasm_over_native = row.wasm_ms / row.native_ms;
      row.js_over_wasm = row.js_ms === null ? null : row.js_ms / row.wasm_ms;
      return row;
    });
}

function budgets(rows, page) {
  const r = Object.fromEntries(rows.map((x) => [x.name, x]));
  const out = [];
  if (ONLY || SMOKE) return out;
  const add = (name, measured, budget, ok, note = '') => out.push({ name, measured, budget, met: ok, note });
  if (PAGE_ONLY) return pageBudgets(page, out, add);
  const full = (k, b) =>
    add(`${k} (wasm) ≤ ${b} ms`, r[k].wasm_ms, b, r[k].wasm_ms <= b, `native ${fmtMs(r[k].native_ms)}`);
  full('full_64', BUDGETS.full_64_ms);
  full('full_96', BUDGETS.full_96_ms);
  const worst = rows.reduce((a, b) => (b.wasm_over_native > a.wasm_over_native ? b : a));
  add(
    `wasm/native ≤ ${BUDGETS.wasm_over_native} on every kernel`,
    worst.wasm_over_native,
    BUDGETS.wasm_over_native,
    rows.every((x) => x.wasm_over_native <= BUDGETS.wasm_over_native),
    `worst: ${worst.name}`,
  );
  for (const k of ['sample_exact', 'mesh_64', 'mesh_128']) {
    const x = r[k].js_over_wasm;
    add(
      `JS/wasm ≥ ${BUDGETS.js_over_wasm} on ${k} (stretch ≥ ${BUDGETS.js_over_wasm_stretch})`,
      x,
      BUDGETS.js_over_wasm,
      x >= BUDGETS.js_over_wasm,
      x >= BUDGETS.js_over_wasm_stretch ? 'stretch met' : 'stretch missed',
    );
  }
  const eot = r.sample_exact.wasm_per_unit_ms / r.sample_taylor.wasm_per_unit_ms;
  const eotN = r.sample_exact.native_per_unit_ms / r.sample_taylor.native_per_unit_ms;
  add(
    `exact ≤ ${BUDGETS.exact_over_taylor}× taylor per sample (wasm)`,
    eot,
    10,
    eot <= 10,
    `native ${fmtRatio(eotN)}×`,
  );
  return pageBudgets(page, out, add);
}

function pageBudgets(page, out, add) {
  if (page && !page.error) {
    const kb = (b) => b / 1024;
    if (page.wasm) {
      const g = page.wasm.gzip;
      add(`wasm ≤ ${BUDGETS.wasm_gzip_kb} KiB gzip`, kb(g), 150, kb(g) <= 150, `${g} bytes`);
    }
    if (page.transfer) {
      const g = page.transfer.gzip;
      add(`page JS + wasm ≤ ${BUDGETS.page_gzip_kb} KiB gzip`, kb(g), 350, kb(g) <= 350, `${g} bytes`);
    }
    add(
      `first frame ≤ ${BUDGETS.first_frame_ms} ms`,
      page.first_frame_ms,
      1000,
      page.first_frame_ms <= 1000,
      page.first_frame_source,
    );
    const pb = page.playback;
    const [main, how] =
      pb.page_measures_ms_median !== null
        ? [pb.page_measures_ms_median, "the page's 'velocurve:frame' measures"]
        : pb.cpu_ms_per_frame !== null
          ? [pb.cpu_ms_per_frame, 'main-thread CPU time (sampling profile) / animation frames']
          : [pb.raf_ms_median, 'requestAnimationFrame callback time'];
    add(
      `playback ≤ ${BUDGETS.frame_main_ms} ms main thread per frame (1280×720)`,
      main,
      BUDGETS.frame_main_ms,
      main <= BUDGETS.frame_main_ms,
      how,
    );
  }
  if (page?.fluid?.summary) out.push(...fluidBudgets(page.fluid.summary));
  if (page?.fluid?.forced?.summary) out.push(...fluidBudgets(page.fluid.forced.summary));
  return out;
}

function printTable(rows, br, page, budgetRows) {
  const pad = (s, n) => String(s).padEnd(n);
  const padl = (s, n) => String(s).padStart(n);
  const lines = [];
  if (rows.length) kernelLines(rows, br, lines, pad, padl);
  pageLines(page, lines);
  lines.push('');
  if (SMOKE)
    lines.push(
      'smoke run: tiny sizes and one repetition, so the timings mean nothing and no budget is checked',
    );
  else if (budgetRows.length) lines.push('budgets:');
  for (const b of budgetRows) {
    const v = Number.isFinite(b.measured)
      ? b.measured < 10
        ? b.measured.toFixed(2)
        : b.measured.toFixed(1)
      : b.measured;
    lines.push(`  ${b.met ? 'met   ' : 'MISSED'} ${pad(b.name, 58)} ${padl(v, 8)}  ${b.note}`);
  }
  console.log(lines.join('\n'));
}

function kernelLines(rows, br, lines, pad, padl) {
  lines.push(
    `${pad('kernel', 14)}${pad('per', 10)}${padl('native', 11)}${padl('wasm', 11)}${padl('JS', 11)}${padl('wasm/native', 13)}${padl('JS/wasm', 9)}`,
  );
  for (const r of rows) {
    lines.push(
      pad(r.name, 14) +
        pad(r.unit, 10) +
        padl(fmtMs(r.native_per_unit_ms), 11) +
        padl(fmtMs(r.wasm_per_unit_ms), 11) +
        padl(r.js_per_unit_ms === null ? '–' : fmtMs(r.js_per_unit_ms), 11) +
        padl(fmtRatio(r.wasm_over_native), 13) +
        padl(r.js_over_wasm === null ? '–' : fmtRatio(r.js_over_wasm), 9),
    );
  }
  lines.push('');
  lines.push('the fastest repetition instead of the median (less sensitive to other work on the machine):');
  for (const r of rows) {
    const min = (k) => fmtMs(r[`${k}_min_ms`] / r.count);
    lines.push(
      pad(r.name, 14) +
        pad(r.unit, 10) +
        padl(min('native'), 11) +
        padl(min('wasm'), 11) +
        padl(r.js_min_ms === null ? '–' : min('js'), 11) +
        padl(fmtRatio(r.wasm_min_ms / r.native_min_ms), 13) +
        padl(r.js_min_ms === null ? '–' : fmtRatio(r.js_min_ms / r.wasm_min_ms), 9),
    );
  }
  lines.push('');
  if (br.worker?.median_ms !== undefined)
    lines.push(`worker round trip (page's worker.js, full recompute at 64³): ${fmtMs(br.worker.median_ms)}`);
  else if (br.worker?.error) lines.push(`worker round trip: not measured (${br.worker.error})`);
  const c = br.checks;
  lines.push(
    `JS baseline agrees with wasm: exact samples within ${c.exactMaxDiff.toExponential(1)}, mesh_64 counts ${c.jsMeshCounts.join('/')} vs ${c.wasmMeshCounts.join('/')} (vertices/triangles)`,
  );
}

function pageLines(page, lines) {
  if (page?.error) lines.push(`page: not measured (${page.error})`);
  else if (page) {
    const kb = (b) => `${(b / 1024).toFixed(1)} KiB`;
    if (page.wasm) lines.push(`page: wasm ${kb(page.wasm.raw)} raw, ${kb(page.wasm.gzip)} gzip`);
    if (page.transfer)
      lines.push(
        `page: JS + wasm fetched ${kb(page.transfer.raw)} raw, ${kb(page.transfer.gzip)} gzip (${page.transfer.files.length} files)`,
      );
    lines.push(`page: first frame ${fmtMs(page.first_frame_ms)} (${page.first_frame_source})`);
    lines.push(
      `page:   DOMContentLoaded ${fmtMs(page.dom_content_loaded_ms)}, data-ready ${fmtMs(page.ready_ms)}, ` +
        `the first animation frame after it took ${fmtMs(page.first_frame_callback_ms)}`,
    );
    const pb = page.playback;
    lines.push(
      `page: playback ${pb.frames} frames in ${pb.seconds} s (${pb.fps.toFixed(1)} fps): rAF JS ${fmtMs(pb.raf_ms_median)} median, ${fmtMs(pb.raf_ms_p95)} p95` +
        (pb.trace_main_thread_ms_per_frame !== null
          ? `; main-thread task wall time ${fmtMs(pb.trace_main_thread_ms_per_frame)} per frame (trace)`
          : '') +
        (pb.cpu_ms_per_frame !== null
          ? `; main-thread CPU ${fmtMs(pb.cpu_ms_per_frame)} per frame (profile)`
          : '') +
        (pb.page_measures_ms_median !== null ? `; page measures ${fmtMs(pb.page_measures_ms_median)}` : '') +
        `; ${pb.long_tasks} long tasks`,
    );
    const h = page.heavy;
    if (h && !h.error)
      lines.push(
        `page: ${h.scene} at ${h.viewport}: ${h.count} frames computed and drawn in ${fmtMs(h.computeMs)}, ` +
          `long tasks ${h.longTasksComputeMs.join(', ') || 'none'} ms while computing, ` +
          `${h.longTasksPlayMs.join(', ') || 'none'} ms while playing; Play answers in ${h.playClickMs == null ? 'under 16 ms (Event Timing reports a click from 16 ms on)' : fmtMs(h.playClickMs)}; ` +
          `${h.shownPerSecond.toFixed(1)} frame numbers shown per s (the canvas drew ${h.canvasFramesPerSecond?.toFixed(1)} frames per s, ${h.canvasFramesPerSecondLate?.toFixed(1)} once the static layer was cached), ${h.sceneSecondsPerSecond.toFixed(3)} scene s per s; ` +
          `renderer process ${h.rssMaxMiB.renderer} MiB (JS heap ${h.jsHeapMiB}, wasm ${h.wasmMiB}), GPU process ${h.rssMaxMiB['gpu-process']} MiB`,
      );
    else if (h) lines.push(`page: heavy scene: ${h.error}`);
    if (page.profile?.top) {
      lines.push(
        `page: main-thread CPU profile during playback (${page.profile.build}): ${fmtMs(page.profile.busy_ms)} busy in ${fmtMs(page.profile.window_ms)}; most self time:`,
      );
      for (const f of page.profile.top.slice(0, 8))
        lines.push(`        ${fmtMs(f.self_ms).padStart(9)}  ${f.name}`);
    }
  }
  if (page?.fluid?.summary) lines.push(...fluidLines(page.fluid.summary));
  else if (page?.fluid?.error) lines.push(`fluid: not measured (${page.fluid.error})`);
  if (page?.fluid?.forced?.summary) lines.push(...fluidLines(page.fluid.forced.summary));
}

function environment() {
  const git = (args) => sh('git', args).stdout?.trim();
  return {
    date: new Date().toISOString(),
    commit: git(['rev-parse', '--short', 'HEAD']),
    dirty: Boolean(git(['status', '--porcelain', '--', 'rust', 'web', 'bench'])),
    cpus: os.cpus().length,
    cpu: os.cpus()[0]?.model,
    loadavg_start: os.loadavg(),
    node: process.version,
    rustc: sh('rustc', ['-V']).stdout?.trim(),
  };
}

async function main() {
  const t0 = Date.now();
  const env = environment();
  if (env.loadavg_start[0] > env.cpus * 0.75 && !SMOKE) {
    log(
      `the load average is ${env.loadavg_start[0].toFixed(2)} on ${env.cpus} cores: other work competes, timings will be noisy`,
    );
  }
  const nat = PAGE_ONLY ? { kernels: [] } : native();
  const browser = await launch();
  let br;
  let page;
  try {
    env.chromium = browser.version();
    br = PAGE_ONLY
      ? {
          spec: { kernels: [] },
          wasm: [],
          js: [],
          checks: { exactMaxDiff: 0, jsMeshCounts: [], wasmMeshCounts: [] },
          worker: null,
          errors: [],
        }
      : await browserKernels(browser);
    try {
      page = flag('--no-page') || ONLY ? null : await pageNumbers(browser);
    } catch (e) {
      page = { error: e.message.split('\n')[0] };
      log(`page: ${page.error}`);
    }
    // The heaviest scene the file format accepts (issue 15), in a browser of its own.
    if (page && !page.error && !SMOKE && !flag('--no-heavy')) {
      try {
        page.heavy = await measureHeavy({ dist: buildPage().dir });
      } catch (e) {
        page.heavy = { error: e.message.split('\n')[0] };
        log(`heavy scene: ${page.heavy.error}`);
      }
    }
  } finally {
    await browser.close();
  }
  env.loadavg_end = os.loadavg();
  env.seconds = (Date.now() - t0) / 1000;
  const rows = combine(nat, br);
  const budgetRows = budgets(rows, page);
  const results = {
    smoke: SMOKE,
    env,
    budgets: BUDGETS,
    kernels: rows,
    worker: br.worker,
    checks: br.checks,
    page,
    budget_results: budgetRows,
  };
  fs.writeFileSync(OUT, JSON.stringify(results, null, 2) + '\n');
  printTable(rows, br, page, budgetRows);
  log(`wrote ${path.relative(ROOT, OUT)} in ${env.seconds.toFixed(0)} s`);

  // What a run must produce, whatever the timings: every kernel ran everywhere and gave finite
  // numbers, the baseline did the same work, the page was measured.
  const problems = [];
  if (PAGE_ONLY) {
    checkPage(page, problems);
    finish(problems);
    return;
  }
  for (const r of rows) {
    if (!r.finite || !Number.isFinite(r.native_ms) || !Number.isFinite(r.wasm_ms))
      problems.push(`${r.name}: not finite`);
  }
  for (const k of [
    'expr_value',
    'expr_jet2',
    'sample_exact',
    'sample_linear',
    'sample_taylor',
    'mesh_64',
    'mesh_128',
  ]) {
    if (!br.js.some((j) => j.name === k) && (!ONLY || ONLY.includes(k))) problems.push(`${k}: no JS timing`);
  }
  if (!(br.checks.exactMaxDiff < 1e-8))
    problems.push(`the JS exact samples differ from wasm by ${br.checks.exactMaxDiff}`);
  if (br.checks.jsMeshCounts.join() !== br.checks.wasmMeshCounts.join())
    problems.push('the JS mesh differs from wasm');
  if (br.errors.length) problems.push(`bench page errors: ${br.errors[0]}`);
  if (br.worker?.error) problems.push(`worker round trip: ${br.worker.error}`);
  checkPage(page, problems);
  finish(problems);
}

function finish(problems) {
  if (problems.length) {
    for (const p of problems) log(`FAIL ${p}`);
    process.exit(1);
  }
}

function checkPage(page, problems) {
  if (page?.error) problems.push(`page: ${page.error}`);
  else if (page) {
    const nums = [page.wasm?.gzip, page.transfer?.gzip, page.first_frame_ms, page.playback?.raf_ms_median];
    if (!nums.every(Number.isFinite)) problems.push('page: a number is missing or not finite');
    if (!(page.playback?.frames > 0)) problems.push('page: no animation frame during playback');
    if (page.fluid?.error) problems.push(`page: fluid: ${page.fluid.error}`);
    const errs = page.fluid?.first?.flatMap((f) => f.errors) ?? [];
    if (errs.length) problems.push(`page: fluid: page errors: ${errs[0]}`);
  }
}

main().catch((e) => {
  log(`FAIL ${e.stack ?? e}`);
  process.exit(1);
});
