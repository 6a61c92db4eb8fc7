// The page's fluidity in headless Chromium (software WebGL, SwiftShader): time to the first
// rendered frame, playback of presets (requestAnimationFrame rate, distinct frame numbers shown,
// main-thread time per frame) and a parameter slider dragged on the default scene (redraws per
// second, each a new result, and the final state drawn). bench/run.mjs calls pageFluid(); run
// alone on an existing build:
//
//   node bench/fluid.mjs [--dist web/dist] [--runs 5] [--only first,playback,drag]
//                        [--width 1400 --height 850] [--presets arm-24fps,viviani]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, startServer } from '../tests/e2e/harness.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const log = (...a) => console.error('bench:', ...a);

export const median = (a) => {
  const s = [...a].filter(Number.isFinite).sort((x, y) => x - y);
  const m = s.length >> 1;
  return s.length === 0 ? NaN : s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
};

/** The share-link hash of a preset scene file (state.js hashFor, without a view). */
export function presetHash(name) {
  const text = JSON.stringify(
    JSON.parse(fs.readFileSync(path.join(ROOT, `tests/fixtures/presets/${name}.json`))),
  );
  return `#scene=${Buffer.from(text).toString('base64url')}`;
}

/** Installed before the page's scripts: every requestAnimationFrame callback's time, the frame
 * shown and the bundle revision drawn at its end, when recording. */
function fluidProbe() {
  const P = (window.__vcFluid = { recording: false, frames: [], firstRaf: null });
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = (cb) =>
    raf((t) => {
      const s = performance.now();
      try {
        cb(t);
      } finally {
        if (P.recording) {
          const frame = Number(document.querySelector('[data-tl="slider"]')?.value ?? -1);
          P.frames.push([t, performance.now() - s, frame, Number(document.body.dataset.revision)]);
        }
      }
    });
}

async function newPage(browser, viewport, init = []) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  await page.addInitScript(fluidProbe);
  for (const s of init) await page.addInitScript(s);
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  return { context, page, errors };
}

async function pixelRatio(page) {
  return page.evaluate(() => {
    const c = document.getElementById('gl');
    return { canvas: [c.width, c.height], css: [c.clientWidth, c.clientHeight], dpr: devicePixelRatio };
  });
}

/** Time to the first rendered frame: the page's 'velocurve:first-frame' mark (end of the first
 * animation frame that drew the scene) and the next animation frame after it (the one Chromium
 * starts once the drawn frame went to the compositor). */
export async function firstFrame(browser, url, viewport) {
  const { context, page, errors } = await newPage(browser, viewport);
  try {
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    await page.waitForFunction(() => performance.getEntriesByName('velocurve:first-frame').length > 0, null, {
      timeout: 30000,
    });
    await page.waitForTimeout(300);
    const r = await page.evaluate(() => {
      const m = (n) => performance.getEntriesByName(n)[0]?.startTime ?? null;
      return {
        first_frame_ms: m('velocurve:first-frame'),
        presented_ms: m('velocurve:first-frame-presented'),
        ready_ms: m('velocurve:ready'),
        marks: performance.getEntriesByType('mark').map((e) => [e.name, Math.round(e.startTime)]),
      };
    });
    return { ...r, errors };
  } finally {
    await context.close();
  }
}

/** Play `preset` for `seconds` and read what the page showed. */
export async function playback(browser, url, viewport, preset, seconds = 4, init = null) {
  const { context, page, errors } = await newPage(browser, viewport, init ? [init] : []);
  try {
    await page.goto(url + presetHash(preset));
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 30000 });
    // The static layer is cached in idle frames after a scene is drawn: how long that takes, then
    // playback as a user who presses Play a moment later sees it.
    const c0 = Date.now();
    const cached = await page
      .waitForFunction(() => window.__velocurveRender?.stats.cacheReady, null, { timeout: 30000 })
      .then(
        () => true,
        () => false,
      );
    const cacheMs = Date.now() - c0;
    await page.waitForTimeout(300);
    const info = await pixelRatio(page);
    await page.click('[data-tl="play"]');
    await page.waitForTimeout(500);
    await page.evaluate(() => {
      window.__vcFluid.frames = [];
      window.__vcFluid.recording = true;
      window.__vcFluid.t0 = performance.now();
      window.__vcFluid.render0 = { ...window.__velocurveRender.stats };
      performance.clearMeasures('velocurve:frame');
    });
    await page.waitForTimeout(seconds * 1000);
    const r = await page.evaluate(() => {
      const P = window.__vcFluid;
      P.recording = false;
      const measures = performance.getEntriesByName('velocurve:frame').map((m) => m.duration);
      return {
        frames: P.frames,
        measures,
        window: performance.now() - P.t0,
        render: { ...window.__velocurveRender.stats },
      };
    });
    const secs = r.window / 1000;
    const rafTimes = new Set(r.frames.map((f) => f[0]));
    const shown = new Set(r.frames.map((f) => f[2]));
    return {
      preset,
      ...info,
      render: r.render,
      cache_ready: cached,
      cache_wait_ms: cacheMs,
      seconds: secs,
      raf_per_s: rafTimes.size / secs,
      distinct_frames_per_s: shown.size / secs,
      main_ms_median: median(r.measures),
      main_ms_p90: r.measures.sort((a, b) => a - b)[Math.floor(0.9 * r.measures.length)],
      raf_ms_median: median(r.frames.map((f) => f[1])),
      errors,
    };
  } finally {
    await context.close();
  }
}

/** Drag the default scene's r slider across its range for `seconds` and count the redraws that
 * showed a new result; then check the final state is drawn. */
export async function drag(browser, url, viewport, seconds = 3) {
  const { context, page, errors } = await newPage(browser, viewport);
  try {
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 30000 });
    await page.waitForTimeout(500);
    const slider = page.locator('#param-r');
    await slider.scrollIntoViewIfNeeded();
    const box = await slider.boundingBox();
    const y = box.y + box.height / 2;
    const x0 = box.x + box.width * 0.5;
    const x1 = box.x + box.width * 0.8;
    const rev0 = Number(await page.evaluate(() => document.body.dataset.revision));
    await page.mouse.move(x0, y);
    await page.mouse.down();
    await page.evaluate(() => {
      window.__vcFluid.frames = [];
      window.__vcFluid.recording = true;
      window.__vcFluid.t0 = performance.now();
    });
    const steps = Math.round(seconds * 60);
    const t0 = Date.now();
    for (let i = 1; i <= steps; i++) {
      // A pointer move every 1/60 s (as a mouse sends them), back and forth.
      const u = i / steps;
      const f = u < 0.5 ? 2 * u : 2 - 2 * u;
      await page.mouse.move(x0 + (x1 - x0) * (0.25 + 0.75 * f), y);
      const wait = t0 + (i * 1000) / 60 - Date.now();
      if (wait > 0) await page.waitForTimeout(wait);
    }
    const tEnd = await page.evaluate(() => performance.now());
    await page.mouse.up();
    const target = await page.evaluate(() => Number(document.getElementById('param-r').value));
    await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 30000 });
    await page.waitForTimeout(400);
    const r = await page.evaluate((tEnd) => {
      const P = window.__vcFluid;
      P.recording = false;
      return {
        frames: P.frames,
        t0: P.t0,
        tEnd,
        finalR: window.__velocurve.state.scene.params.r,
        revision: Number(document.body.dataset.revision),
      };
    }, tEnd);
    // Redraws: animation frames that showed a newer bundle revision than the frame before.
    let last = rev0;
    let redraws = 0;
    const at = [];
    for (const [t, , , rev] of r.frames) {
      if (t > r.tEnd) break;
      if (rev > last) {
        redraws++;
        at.push(t);
        last = rev;
      }
    }
    const lastFrameRev = r.frames.length ? r.frames[r.frames.length - 1][3] : -1;
    const gaps = at.slice(1).map((t, i) => t - at[i]);
    return {
      ...(await pixelRatio(page)),
      seconds: (r.tEnd - r.t0) / 1000,
      redraws,
      redraws_per_s: redraws / ((r.tEnd - r.t0) / 1000),
      gap_ms_median: median(gaps),
      gap_ms_max: Math.max(...gaps),
      bundles: r.revision - rev0,
      final_value: target,
      final_drawn: Math.abs(r.finalR - +target.toPrecision(12)) < 1e-9 && lastFrameRev === r.revision,
      finalR: r.finalR,
      errors,
    };
  } finally {
    await context.close();
  }
}

async function main() {
  const argv = process.argv.slice(2);
  const opt = (n, d) => (argv.includes(n) ? argv[argv.indexOf(n) + 1] : d);
  const dir = path.resolve(opt('--dist', path.join(ROOT, 'web/dist')));
  const runs = Number(opt('--runs', 3));
  const only = opt('--only', 'first,playback,drag').split(',');
  const viewport = { width: Number(opt('--width', 1400)), height: Number(opt('--height', 850)) };
  const presets = opt('--presets', 'arm-24fps,viviani').split(',');
  const inits = opt('--init') ? JSON.parse(opt('--init')) : [null];
  const server = await startServer({ dir });
  const browser = await launch();
  const out = { loadavg_start: os.loadavg(), viewport };
  try {
    for (let i = 0; i < runs; i++) {
      if (only.includes('first')) {
        const f = await firstFrame(browser, server.url, viewport);
        log(
          `first frame ${f.first_frame_ms?.toFixed(0)} ms (presented ${f.presented_ms?.toFixed(0)}, ready ${f.ready_ms?.toFixed(0)}) ${f.errors.join(' ')}`,
        );
        (out.first ??= []).push(f);
      }
      if (only.includes('playback')) {
        for (const p of presets)
          for (const init of inits) {
            const r = await playback(browser, server.url, viewport, p, 4, init);
            log(
              `playback ${p} ${init ?? ''}: raf ${r.raf_per_s.toFixed(1)}/s, frames shown ${r.distinct_frames_per_s.toFixed(1)}/s, main ${r.main_ms_median.toFixed(2)} ms (p90 ${r.main_ms_p90?.toFixed(2)}), canvas ${r.canvas} ${JSON.stringify(r.render)} ${r.errors.join(' ')}`,
            );
            (out[p] ??= []).push(r);
          }
      }
      if (only.includes('drag')) {
        const d = await drag(browser, server.url, viewport);
        log(
          `drag: ${d.redraws_per_s.toFixed(1)} redraws/s (${d.redraws} in ${d.seconds.toFixed(1)} s, gap median ${d.gap_ms_median?.toFixed(0)} max ${d.gap_ms_max?.toFixed(0)} ms), final drawn ${d.final_drawn} ${d.errors.join(' ')}`,
        );
        (out.drag ??= []).push(d);
      }
    }
  } finally {
    await browser.close();
    await server.close();
  }
  out.loadavg_end = os.loadavg();
  log(
    `load average ${out.loadavg_start.map((x) => x.toFixed(2))} → ${out.loadavg_end.map((x) => x.toFixed(2))}`,
  );
  const file = opt('--out');
  if (file) fs.writeFileSync(file, JSON.stringify(out, null, 2));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) main();
