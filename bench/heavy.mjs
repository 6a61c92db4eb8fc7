// The heaviest scene the file format accepts (fps 1000 × 100 s: 100,001 frames per sequence),
// imported into the built page in headless Chromium (SwiftShader) at 1400×850: long tasks while
// it computes and plays, how fast Play answers, whether playback keeps real time, memory.
//   node bench/heavy.mjs [--dist DIR] [--method exact|taylor]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { launch, startServer, DIST, PRESET_DIR } from '../tests/e2e/harness.mjs';

const argv = process.argv.slice(2);
const option = (name, d) => (argv.includes(name) ? argv[argv.indexOf(name) + 1] : d);
const dist = path.resolve(option('--dist', DIST));
const method = option('--method', 'exact');

/** Resident memory (bytes) of the Chromium processes below `pid` (renderer, GPU, utility). */
function chromiumRss(rootPid) {
  const out = execFileSync('ps', ['-e', '-o', 'pid=,ppid=,rss=']).toString();
  const rows = out
    .trim()
    .split('\n')
    .map((l) => l.trim().split(/\s+/).map(Number));
  const kids = new Map();
  for (const [pid, ppid] of rows) kids.set(ppid, [...(kids.get(ppid) ?? []), pid]);
  const rss = new Map(rows.map(([pid, , r]) => [pid, r * 1024]));
  let sum = 0;
  const stack = [rootPid];
  while (stack.length) {
    const p = stack.pop();
    sum += rss.get(p) ?? 0;
    stack.push(...(kids.get(p) ?? []));
  }
  return sum;
}

const server = await startServer({ dir: dist });
const browser = await launch();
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
await page.goto(server.url);
await page.waitForSelector('body[data-ready="true"]', { timeout: 60000 });
await page.waitForTimeout(1500);
const scene = JSON.parse(fs.readFileSync(path.join(PRESET_DIR, 'sphere-plane.json'), 'utf8'));
Object.assign(scene, { fps: 1000, duration: 100, method });
const file = path.join(os.tmpdir(), 'velocurve-heavy.json');
fs.writeFileSync(file, JSON.stringify(scene));
const cdp = argv.includes('--profile') ? await page.context().newCDPSession(page) : null;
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
// Play: the time from the click to its handling and the next paint (Event Timing).
const playMark = await page.evaluate(() => performance.now());
await page.click('[data-tl=play]');
await page.waitForTimeout(300);
const f0 = await page.evaluate(() => ({ f: window.__velocurve.summary.frame, t: performance.now() }));
let rssMax = 0;
for (let i = 0; i < 10; i++) {
  await page.waitForTimeout(500);
  rssMax = Math.max(rssMax, chromiumRss(browser.process?.()?.pid ?? 0));
}
const f1 = await page.evaluate(() => ({ f: window.__velocurve.summary.frame, t: performance.now() }));
const r = await page.evaluate(
  ([m, pm]) => ({
    longDuringCompute: window.__long.filter((e) => e.start >= m && e.start < pm).map((e) => Math.round(e.ms)),
    longDuringPlay: window.__long.filter((e) => e.start >= pm).map((e) => Math.round(e.ms)),
    click: window.__events
      .filter((e) => e.start >= pm && /click|pointer/.test(e.name))
      .map((e) => [e.name, Math.round(e.ms)]),
    heap: performance.memory?.usedJSHeapSize,
  }),
  [mark, playMark],
);
const sceneSeconds = (f1.f - f0.f) / 1000;
const wallSeconds = (f1.t - f0.t) / 1000;
console.log(
  JSON.stringify(
    {
      method,
      count,
      computeMs,
      ...r,
      playback: { sceneSeconds, wallSeconds, ratio: sceneSeconds / wallSeconds },
      rssMaxMiB: Math.round(rssMax / 2 ** 20),
      load: os.loadavg()[0].toFixed(1),
    },
    null,
    1,
  ),
);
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
