// The heaviest scene the file format accepts (fps 1000 × 100 s: 100,001 frames per sequence),
// imported into the built page in headless Chromium (SwiftShader) at 1400×850: long tasks while
// it computes and plays, how fast Play answers, whether playback keeps real time, memory.
//   node bench/heavy.mjs [--dist DIR] [--method exact|taylor] [--gl fallback|forced] [--slowdown R]
// --slowdown: the page's main thread R times slower (DevTools CPU throttling; the GPU process,
// where SwiftShader runs, is not): a slower machine's long tasks, reproducibly.
// --gl: the browser configuration (harness.mjs GL_CONFIGS; bench/fluid.mjs): Chromium's own
// without a GPU by default.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { launch, startServer, DIST, PRESET_DIR, recordShownFrames } from '../tests/e2e/harness.mjs';

/** Resident memory (bytes) of the Chromium processes below `rootPid`, by kind (--type=…:
 * renderer, gpu-process, utility; the browser itself as 'browser'). The page — its DOM, JS heap,
 * worker and wasm memory — lives in the renderer; WebGL's buffers and SwiftShader's in the GPU
 * process. */
function chromiumRss(rootPid) {
  const out = execFileSync('ps', ['-e', '-o', 'pid=,ppid=,rss=,args=']).toString();
  const rows = out
    .trim()
    .split('\n')
    .map((l) => {
      const m = /^\s*(\d+)\s+(\d+)\s+(\d+)\s+(.*)$/.exec(l);
      return { pid: Number(m[1]), ppid: Number(m[2]), rss: Number(m[3]) * 1024, args: m[4] };
    });
  const kids = new Map();
  for (const r of rows) kids.set(r.ppid, [...(kids.get(r.ppid) ?? []), r]);
  const byKind = {};
  const stack = rows.filter((r) => r.pid === rootPid);
  while (stack.length) {
    const r = stack.pop();
    const kind = /--type=([\w-]+)/.exec(r.args)?.[1] ?? 'browser';
    byKind[kind] = (byKind[kind] ?? 0) + r.rss;
    stack.push(...(kids.get(r.pid) ?? []));
  }
  return byKind;
}

/** Import the heavy scene into the page built in `dist` and measure it (see the top). */
export async function measureHeavy({
  dist = DIST,
  method = 'exact',
  fps = 1000,
  duration = 100,
  profile = false,
  gl = 'fallback',
  slowdown = 1,
} = {}) {
  const server = await startServer({ dir: dist });
  const browser = await launch({ gl });
  // playwright-core does not expose the browser's pid: find the Chromium launched last.
  const browserPid = Number(
    execFileSync('pgrep', ['-n', '-f', 'chromium.*--remote-debugging-pipe']).toString().trim(),
  );
  const page = await browser.newPage({ viewport: { width: 1400, height: 850 } });
  await page.addInitScript(() => {
    window.__long = [];
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) window.__long.push({ start: e.startTime, ms: e.duration });
    }).observe({ type: 'longtask', buffered: true });
    window.__events = [];
    new PerformanceObserver((l) => {
      for (const e of l.getEntries())
        window.__events.push({
          name: e.name,
          start: e.startTime,
          ms: e.duration,
          input: e.processingStart - e.startTime,
        });
    }).observe({ type: 'event', buffered: true, durationThreshold: 16 });
  });
  if (slowdown !== 1) {
    const throttle = await page.context().newCDPSession(page);
    await throttle.send('Emulation.setCPUThrottlingRate', { rate: slowdown });
  }
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 60000 });
  await page.waitForTimeout(1500);
  const scene = JSON.parse(fs.readFileSync(path.join(PRESET_DIR, 'sphere-plane.json'), 'utf8'));
  Object.assign(scene, { fps, duration, method });
  const file = path.join(os.tmpdir(), 'velocurve-heavy.json');
  fs.writeFileSync(file, JSON.stringify(scene));
  const cdp = profile ? await page.context().newCDPSession(page) : null;
  if (cdp) {
    await cdp.send('Profiler.enable');
    await cdp.send('Profiler.setSamplingInterval', { interval: 1000 });
    await cdp.send('Profiler.start');
  }
  const mark = await page.evaluate(() => performance.now());
  const rev = Number(await page.evaluate(() => document.body.dataset.revision));
  const t0 = Date.now();
  await page.setInputFiles('#file-import', file);
  await page.waitForFunction(
    (r) => Number(document.body.dataset.revision) > r && document.body.dataset.busy === 'false',
    rev,
    { timeout: 120000, polling: 50 },
  );
  const computeMs = Date.now() - t0;
  await page.waitForTimeout(500);
  const count = await page.evaluate(() => window.__velocurve.summary.count);
  await recordShownFrames(page);
  // Play: from the click to its handling and the next paint (Event Timing: null when under its
  // 16-ms threshold).
  // What the canvas drew (views.js stats: frames by each path; the readout above counts the
  // frame numbers shown, the canvas may skip some while the GPU is busy).
  const drawn = () =>
    page.evaluate(() => {
      const s = window.__velocurveRender.stats;
      return { n: s.full + s.fast + s.composite, t: performance.now(), waits: s.gpuWaits ?? 0 };
    });
  const playMark = await page.evaluate(() => performance.now());
  const d0 = await drawn();
  await page.click('[data-tl=play]');
  const rssMax = {};
  let dHalf = null;
  for (let i = 0; i < 10; i++) {
    await page.waitForTimeout(500);
    for (const [k, v] of Object.entries(chromiumRss(browserPid))) rssMax[k] = Math.max(rssMax[k] ?? 0, v);
    if (i === 4) dHalf = await drawn();
  }
  const d1 = await drawn();
  const canvasFramesPerSecond = ((d1.n - d0.n) * 1000) / (d1.t - d0.t);
  // The last 2.5 s only: the static layer is cached by then (its build draws no frame).
  const canvasFramesPerSecondLate = ((d1.n - dHalf.n) * 1000) / (d1.t - dHalf.t);
  const r = await page.evaluate(
    ([m, pm, fps]) => {
      const shown = window.__shown;
      const [f0, t0] = shown[0] ?? [0, 0];
      const [f1, t1] = shown[shown.length - 1] ?? [0, 0];
      return {
        longTasksComputeMs: window.__long
          .filter((e) => e.start >= m && e.start < pm)
          .map((e) => Math.round(e.ms)),
        longTasksPlayMs: window.__long.filter((e) => e.start >= pm).map((e) => Math.round(e.ms)),
        playClickMs:
          window.__events
            .filter((e) => e.start >= pm && e.name === 'click')
            .map((e) => Math.round(e.ms))[0] ?? null,
        shownFrames: shown.length,
        shownPerSecond: shown.length > 1 ? ((shown.length - 1) * 1000) / (t1 - t0) : 0,
        sceneSecondsPerSecond: shown.length > 1 ? (f1 - f0) / fps / ((t1 - t0) / 1000) : 0,
        readout: document.querySelector('[data-tl=readout]').textContent,
        jsHeapMiB: Math.round(performance.memory?.usedJSHeapSize / 2 ** 20),
      };
    },
    [mark, playMark, fps],
  );
  const wasm = await page.evaluate(() => window.__velocurve.summary.wasmMemory);
  const result = {
    scene: `sphere-plane, fps ${fps} × ${duration} s, method ${method}`,
    viewport: '1400×850',
    gl,
    slowdown,
    count,
    computeMs,
    ...r,
    canvasFramesPerSecond,
    canvasFramesPerSecondLate,
    wasmMiB: Math.round(wasm / 2 ** 20),
    rssMaxMiB: Object.fromEntries(Object.entries(rssMax).map(([k, v]) => [k, Math.round(v / 2 ** 20)])),
    load: os.loadavg()[0].toFixed(1),
  };
  if (cdp) {
    const { profile } = await cdp.send('Profiler.stop');
    const self = new Map();
    const dt = profile.timeDeltas;
    const byId = new Map(profile.nodes.map((n) => [n.id, n]));
    profile.samples.forEach((id, i) => {
      const n = byId.get(id);
      const f = n.callFrame;
      const key = `${f.functionName || '(anon)'} ${f.url.split('/').pop()}:${f.lineNumber}`;
      self.set(key, (self.get(key) ?? 0) + (dt[i] ?? 0) / 1000);
    });
    const top = [...self].sort((a, b) => b[1] - a[1]).slice(0, 25);
    for (const [k, ms] of top) console.log(`${ms.toFixed(0).padStart(7)} ms  ${k}`);
  }
  await browser.close();
  await server.close();
  return result;
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const argv = process.argv.slice(2);
  const option = (name, d) => (argv.includes(name) ? argv[argv.indexOf(name) + 1] : d);
  const r = await measureHeavy({
    dist: path.resolve(option('--dist', DIST)),
    method: option('--method', 'exact'),
    profile: argv.includes('--profile'),
    gl: option('--gl', 'fallback'),
    slowdown: Number(option('--slowdown', 1)),
  });
  console.log(JSON.stringify(r, null, 1));
}
