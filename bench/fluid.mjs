// The page's fluidity in headless Chromium (software WebGL, SwiftShader): time to the first
// rendered frame, playback of presets (requestAnimationFrame rate, frame numbers shown (changes),
// main-thread time per frame) and a parameter slider dragged on the default scene (redraws per
// second, each a new result, and the final state drawn). bench/run.mjs calls pageFluid(); run
// alone on an existing build:
//
//   node bench/fluid.mjs [--dist web/dist] [--runs 3] [--width 1400 --height 850]
//                        [--presets arm-24fps,viviani] [--gl fallback,forced] [--out FILE]
//
// --gl: the browser configurations measured, each in a browser of its own (harness.mjs
// GL_CONFIGS): `fallback`, what Chromium does by itself without a GPU (SwiftShader WebGL, the
// page composited in software) — the one the budgets judge; `forced`, SwiftShader standing in
// for a GPU in the browser's compositing too (a test rig's set-up; every frame of the window is
// then drawn by SwiftShader), measured beside it.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, startServer, GL_CONFIGS } from '../tests/e2e/harness.mjs';
import { rafProbe } from './probe.mjs';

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
  // main.js records its per-frame measures ('velocurve:frame') only under a benchmark's probe.
  window.__vcProbe ??= {};
  // bench/probe.mjs rafProbe, installed before this.
  window.__vcRafHooks.push((t, s, e) => {
    // The first frame is on screen once the browser starts the next one: the animation frame
    // after it starts when that frame's commit is done (in software compositing, once the canvas
    // was read back, i.e. SwiftShader drew it).
    // The same for the first complete frame (views.js: the first frame may leave the surfaces
    // and arrows to the next).
    for (const name of ['velocurve:first-frame', 'velocurve:first-complete']) {
      const done = `${name}-presented`;
      if (performance.getEntriesByName(done).length) continue;
      const mark = performance.getEntriesByName(name)[0];
      if (mark && s > mark.startTime) performance.mark(done, { startTime: s });
    }
    if (!P.recording) return;
    const frame = Number(document.querySelector('[data-tl="slider"]')?.value ?? -1);
    // The bundle revision the canvas shows (views.js stats.shownTag; a result drawn into the
    // scene is on the canvas once the GPU has drawn it), else the one the page drew last.
    const shownTag = window.__velocurveRender?.stats.shownTag;
    P.frames.push([t, e - s, frame, shownTag ?? Number(document.body.dataset.revision)]);
  });
}

async function newPage(browser, viewport, init = []) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  await page.addInitScript(rafProbe);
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
/** How long firstFrame leaves the page alone after navigation. */
const FIRST_QUIET_MS = 3000;

export async function firstFrame(browser, url, viewport) {
  const { context, page, errors } = await newPage(browser, viewport);
  try {
    // Nothing is asked of the page until it has had time to show its first frame: Playwright's
    // first question evaluates its injected script in the page (~60 ms of the main thread),
    // which after a `goto` that waits for the load event fell in the middle of the start-up.
    await page.goto(url, { waitUntil: 'commit' });
    await new Promise((ok) => setTimeout(ok, FIRST_QUIET_MS));
    await page.waitForFunction(
      () => performance.getEntriesByName('velocurve:first-frame-presented').length > 0,
      null,
      {
        timeout: 120000,
      },
    );
    const r = await page.evaluate(() => {
      const m = (n) => performance.getEntriesByName(n)[0]?.startTime ?? null;
      return {
        first_frame_ms: m('velocurve:first-frame'),
        presented_ms: m('velocurve:first-frame-presented'),
        complete_ms: m('velocurve:first-complete'),
        complete_presented_ms: m('velocurve:first-complete-presented'),
        ready_ms: m('velocurve:ready'),
        // The start-up's steps (main.js): views made, first frame's programs warmed, the first
        // answer drawn.
        views_ms: m('velocurve:views'),
        warm_ms: m('velocurve:warm'),
        answer_ms: m('velocurve:first-answer'),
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
    await page.waitForSelector('body[data-ready="true"]', { timeout: 120000 });
    await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 120000 });
    // The static layer is cached in idle frames after a scene is drawn: how long that takes, then
    // playback as a user who presses Play a moment later sees it.
    const c0 = Date.now();
    const cached = await page
      .waitForFunction(() => !window.__velocurveRender || window.__velocurveRender.stats.cacheReady, null, {
        timeout: 120000,
      })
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
      window.__vcFluid.render0 = { ...window.__velocurveRender?.stats };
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
        render: { ...window.__velocurveRender?.stats },
      };
    });
    const secs = r.window / 1000;
    const rafTimes = new Set(r.frames.map((f) => f[0]));
    // Frames shown: animation frames that show another frame number than the one before (a
    // count of distinct numbers would stop at the scene's frame count: a preset loops).
    // The frame number at the end of each animation frame (its last callback).
    const atEnd = new Map(r.frames.map((f) => [f[0], f[2]]));
    let shown = 0;
    let prev = null;
    for (const n of atEnd.values()) {
      if (prev !== null && n !== prev) shown++;
      prev = n;
    }
    return {
      preset,
      ...info,
      render: r.render,
      cache_ready: cached,
      cache_wait_ms: cacheMs,
      seconds: secs,
      raf_per_s: rafTimes.size / secs,
      distinct_frames_per_s: shown / secs,
      main_ms_median: median(r.measures),
      main_ms_p90: r.measures.sort((a, b) => a - b)[Math.floor(0.9 * r.measures.length)],
      raf_ms_median: median(r.frames.map((f) => f[1])),
      errors,
    };
  } finally {
    await context.close();
  }
}

/** Drag the default scene's r slider for `seconds` and count the redraws that showed a new
 * result; then check the final state is drawn. The drag is driven inside the page as Chromium
 * delivers a real one: one `input` event per animation frame (pointer moves are coalesced and
 * aligned to frames), the value moving back and forth over a quarter of the slider's range. */
export async function drag(browser, url, viewport, seconds = 3) {
  const { context, page, errors } = await newPage(browser, viewport);
  try {
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 120000 });
    await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 120000 });
    // On a page at rest, as playback is measured: the static layer's build steps (idle frames,
    // a second after the first frame) would otherwise run into the first part of the drag.
    await page
      .waitForFunction(() => !window.__velocurveRender || window.__velocurveRender.stats.cacheReady, null, {
        timeout: 60000,
      })
      .catch(() => {});
    await page.waitForTimeout(500);
    const rev0 = Number(await page.evaluate(() => document.body.dataset.revision));
    const r0 = await page.evaluate(
      (seconds) =>
        new Promise((resolve) => {
          const P = window.__vcFluid;
          const el = document.getElementById('param-r');
          const lo = parseFloat(el.min);
          const hi = parseFloat(el.max);
          const a = lo + 0.55 * (hi - lo);
          const b = lo + 0.8 * (hi - lo);
          P.frames = [];
          P.recording = true;
          const t0 = performance.now();
          let inputs = 0;
          const move = () => {
            const u = (performance.now() - t0) / (seconds * 1000);
            if (u >= 1) {
              resolve({ t0, tEnd: performance.now(), inputs, value: el.value });
              return;
            }
            const f = u < 0.5 ? 2 * u : 2 - 2 * u;
            el.value = String(a + (b - a) * f);
            el.dispatchEvent(new Event('input', { bubbles: true }));
            inputs++;
            requestAnimationFrame(move);
          };
          requestAnimationFrame(move);
        }),
      seconds,
    );
    await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 120000 });
    await page.waitForTimeout(600);
    const r = await page.evaluate(() => {
      const P = window.__vcFluid;
      P.recording = false;
      return {
        frames: P.frames,
        finalR: window.__velocurve.state.scene.params.r,
        revision: Number(document.body.dataset.revision),
        stats: { ...window.__velocurveRender?.stats },
      };
    });
    // Redraws: animation frames that showed a newer bundle revision than the frame before.
    let last = rev0;
    let redraws = 0;
    const at = [];
    for (const [t, , , rev] of r.frames) {
      if (t > r0.tEnd) break;
      if (rev > last) {
        redraws++;
        at.push(t);
        last = rev;
      }
    }
    const lastFrameRev = r.frames.length ? r.frames[r.frames.length - 1][3] : -1;
    const gaps = at.slice(1).map((t, i) => t - at[i]);
    const secs = (r0.tEnd - r0.t0) / 1000;
    const target = +parseFloat(r0.value).toPrecision(12);
    return {
      ...(await pixelRatio(page)),
      seconds: secs,
      inputs: r0.inputs,
      redraws,
      redraws_per_s: redraws / secs,
      gap_ms_median: median(gaps),
      gap_ms_max: gaps.length ? Math.max(...gaps) : NaN,
      bundles: r.revision - rev0,
      final_value: target,
      final_drawn: Math.abs(r.finalR - target) < 1e-9 && lastFrameRev === r.revision,
      render: r.stats,
      errors,
    };
  } finally {
    await context.close();
  }
}

/** The WebGL renderer string (SwiftShader: no GPU) and the animation-frame rate of a canvas of
 * the views' size that is only cleared every frame: the most this machine delivers right now. */
export async function floor(browser, viewport, size, seconds = 2) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  try {
    const page = await context.newPage();
    await page.setContent(`<canvas id="c" width="${size[0]}" height="${size[1]}"></canvas>`);
    return await page.evaluate(async (seconds) => {
      const gl = document.getElementById('c').getContext('webgl2', { preserveDrawingBuffer: true });
      const info = gl.getExtension('WEBGL_debug_renderer_info');
      const renderer = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
      let n = 0;
      const t0 = performance.now();
      await new Promise((done) => {
        const f = () => {
          gl.clearColor(n % 2, 0, 0, 1);
          gl.clear(gl.COLOR_BUFFER_BIT);
          n++;
          if (performance.now() - t0 < seconds * 1000) requestAnimationFrame(f);
          else done();
        };
        requestAnimationFrame(f);
      });
      return { renderer, raf_per_s: n / ((performance.now() - t0) / 1000) };
    }, seconds);
  } finally {
    await context.close();
  }
}

/** Everything above, `runs` times in turn (so that the load of the machine spreads over all),
 * medians; on the page served at `url`. */
export async function pageFluid(
  browser,
  url,
  { runs = 3, viewport = VIEWPORT, presets = PRESETS_PLAYED, gl = 'forced' } = {},
) {
  const out = { gl, viewport, runs, first: [], playback: {}, drag: [], floor: [] };
  for (const p of presets) out.playback[p] = [];
  for (let i = 0; i < runs; i++) {
    out.first.push(await firstFrame(browser, url, viewport));
    for (const p of presets) out.playback[p].push(await playback(browser, url, viewport, p));
    out.drag.push(await drag(browser, url, viewport));
    out.floor.push(await floor(browser, viewport, out.playback[presets[0]][0].canvas));
    log(
      `fluid ${i + 1}/${runs}: first frame ${out.first[i].first_frame_ms?.toFixed(0)} ms; ` +
        presets
          .map((p) => {
            const r = out.playback[p][i];
            return `${p} ${r.raf_per_s.toFixed(1)} rAF/s, ${r.distinct_frames_per_s.toFixed(1)} frames/s, ${r.main_ms_median.toFixed(2)} ms`;
          })
          .join('; ') +
        `; drag ${out.drag[i].redraws_per_s.toFixed(1)} redraws/s; floor ${out.floor[i].raf_per_s.toFixed(1)} rAF/s`,
    );
  }
  out.summary = summarise(out, presets);
  return out;
}

/** pageFluid() in a browser of its own, launched in configuration `gl` (GL_CONFIGS). */
export async function fluidIn(gl, url, options) {
  const browser = await launch({ gl });
  try {
    const out = await pageFluid(browser, url, { ...options, gl });
    out.summary.runs = out.runs;
    return out;
  } finally {
    await browser.close();
  }
}

function summarise(out, presets) {
  const med = (list, key) => median(list.map((x) => x[key]));
  return {
    gl: out.gl,
    viewport: out.viewport,
    canvas: out.playback[presets[0]][0].canvas,
    pixel_ratio: out.playback[presets[0]][0].render.pixelRatio ?? out.playback[presets[0]][0].dpr,
    renderer: out.floor[0].renderer,
    gpu: !/swiftshader|llvmpipe|software/i.test(out.floor[0].renderer),
    floor_raf_per_s: med(out.floor, 'raf_per_s'),
    first_frame_ms: med(out.first, 'first_frame_ms'),
    presented_ms: med(out.first, 'presented_ms'),
    complete_presented_ms: med(out.first, 'complete_presented_ms'),
    ready_ms: med(out.first, 'ready_ms'),
    views_ms: med(out.first, 'views_ms'),
    warm_ms: med(out.first, 'warm_ms'),
    answer_ms: med(out.first, 'answer_ms'),
    playback: Object.fromEntries(
      presets.map((p) => [
        p,
        {
          raf_per_s: med(out.playback[p], 'raf_per_s'),
          distinct_frames_per_s: med(out.playback[p], 'distinct_frames_per_s'),
          main_ms: med(out.playback[p], 'main_ms_median'),
          cache_wait_ms: med(out.playback[p], 'cache_wait_ms'),
          composited: out.playback[p].map((r) => r.render.composite ?? 0),
        },
      ]),
    ),
    drag: {
      redraws_per_s: med(out.drag, 'redraws_per_s'),
      gap_ms_median: med(out.drag, 'gap_ms_median'),
      final_drawn: out.drag.every((d) => d.final_drawn),
      fast_scale: med(
        out.drag.map((d) => d.render),
        'scale',
      ),
    },
  };
}

/** pageFluid() results of single runs, merged and summarised again. */
function mergeRuns(list) {
  const m = { ...list[0], first: [], drag: [], floor: [], playback: {} };
  for (const r of list) {
    m.first.push(...r.first);
    m.drag.push(...r.drag);
    m.floor.push(...r.floor);
    for (const [p, v] of Object.entries(r.playback)) (m.playback[p] ??= []).push(...v);
  }
  m.runs = list.length;
  m.summary = summarise(m, Object.keys(m.playback));
  return m;
}

export const VIEWPORT = { width: 1400, height: 850 };
export const PRESETS_PLAYED = ['arm-24fps', 'viviani'];

/** The issue-15 budgets. */
export const FLUID_BUDGETS = {
  first_frame_ms: 1000,
  playback_fps: 23,
  frame_main_ms: 4,
  drag_redraws_per_s: 10,
};

/** Budget rows {name, measured, budget, met, note} of a pageFluid() summary. */
export function fluidBudgets(sum, B = FLUID_BUDGETS) {
  const rows = [];
  const tag = sum.gl && sum.gl !== 'fallback' ? ` [${sum.gl}]` : '';
  const add = (name, measured, budget, met, note = '') =>
    rows.push({ name: name + tag, measured, budget, met, note });
  // On screen: the next animation frame after the one that drew it (fluidProbe); the drawing
  // frame's end where that was not seen.
  const shown = Number.isFinite(sum.presented_ms) ? sum.presented_ms : sum.first_frame_ms;
  add(
    `first frame on screen ≤ ${B.first_frame_ms} ms (${sum.viewport.width}×${sum.viewport.height})`,
    shown,
    B.first_frame_ms,
    shown <= B.first_frame_ms,
    `drawn by ${Math.round(sum.first_frame_ms)} ms, data ready at ${Math.round(sum.ready_ms)} ms` +
      (Number.isFinite(sum.complete_presented_ms)
        ? `; surfaces and arrows on screen at ${Math.round(sum.complete_presented_ms)} ms`
        : ''),
  );
  for (const [p, r] of Object.entries(sum.playback)) {
    const fps = Math.min(r.raf_per_s, r.distinct_frames_per_s);
    add(
      `playback ${p}: ≥ ${B.playback_fps} frames shown per s`,
      fps,
      B.playback_fps,
      fps >= B.playback_fps,
      `rAF ${r.raf_per_s.toFixed(1)}/s, distinct frames ${r.distinct_frames_per_s.toFixed(1)}/s`,
    );
    add(
      `playback ${p}: ≤ ${B.frame_main_ms} ms main thread per frame`,
      r.main_ms,
      B.frame_main_ms,
      r.main_ms <= B.frame_main_ms,
      "the page's 'velocurve:frame' measures",
    );
  }
  add(
    `slider drag: ≥ ${B.drag_redraws_per_s} redraws per s, final state drawn`,
    sum.drag.redraws_per_s,
    B.drag_redraws_per_s,
    sum.drag.redraws_per_s >= B.drag_redraws_per_s && sum.drag.final_drawn,
    `final state drawn: ${sum.drag.final_drawn}`,
  );
  return rows;
}

const GL_DESCRIPTIONS = {
  fallback: "Chromium's own choice without a GPU: SwiftShader WebGL, software compositing",
  forced: '--use-angle=swiftshader: SwiftShader also composites the window (a test rig, not a user)',
};

/** Printed lines of a summary: the set-up, then the numbers. */
export function fluidLines(sum) {
  const f = (x, d = 1) => (Number.isFinite(x) ? x.toFixed(d) : String(x));
  const lines = [
    `fluid: browser configuration '${sum.gl}': ${GL_DESCRIPTIONS[sum.gl] ?? GL_CONFIGS[sum.gl]?.join(' ')}`,
    `fluid: viewport ${sum.viewport.width}×${sum.viewport.height} CSS px, device pixel ratio ${sum.pixel_ratio}, canvas ${sum.canvas.join('×')} px, medians of ${sum.runs ?? '?'} runs`,
    `fluid: WebGL renderer "${sum.renderer}"` +
      (sum.gpu ? '' : ' — no GPU here: software WebGL; a real GPU was not measured'),
    `fluid: floor (a canvas of that size only cleared every frame): ${f(sum.floor_raf_per_s)} rAF/s on this machine now`,
    `fluid: first frame (curve, markers, arms) drawn by ${f(sum.first_frame_ms, 0)} ms, on screen at ${f(sum.presented_ms, 0)} ms, the first complete one (surfaces, arrows) at ${f(sum.complete_presented_ms, 0)} ms (data ready ${f(sum.ready_ms, 0)} ms; views made at ${f(sum.views_ms, 0)}, warmed at ${f(sum.warm_ms, 0)}, first answer drawn from ${f(sum.answer_ms, 0)} ms)`,
  ];
  for (const [p, r] of Object.entries(sum.playback))
    lines.push(
      `fluid: playback ${p}: ${f(r.raf_per_s)} rAF/s, ${f(r.distinct_frames_per_s)} distinct frames/s, main thread ${f(r.main_ms, 2)} ms/frame (static layer cached after ${f(r.cache_wait_ms, 0)} ms)`,
    );
  lines.push(
    `fluid: slider drag: ${f(sum.drag.redraws_per_s)} redraws/s (median gap ${f(sum.drag.gap_ms_median, 0)} ms, fast-frame scale ${f(sum.drag.fast_scale, 2)}), final state drawn: ${sum.drag.final_drawn}`,
  );
  return lines;
}

const budgetLine = (b) =>
  `  ${b.met ? 'met   ' : 'MISSED'} ${b.name.padEnd(58)} ${Number.isFinite(b.measured) ? b.measured.toFixed(1).padStart(8) : b.measured}  ${b.note}`;

/** One configuration's numbers (this build's, and another's measured in turn with it). */
async function measureConfig(gl, server, other, { runs, viewport, presets }) {
  const browser = await launch({ gl });
  try {
    if (!other) return { out: await pageFluid(browser, server.url, { runs, viewport, presets, gl }) };
    const a = [];
    const b = [];
    for (let i = 0; i < runs; i++) {
      b.push(await pageFluid(browser, other.url, { runs: 1, viewport, presets, gl }));
      a.push(await pageFluid(browser, server.url, { runs: 1, viewport, presets, gl }));
    }
    return { out: mergeRuns(a), outOther: mergeRuns(b) };
  } finally {
    await browser.close();
  }
}

async function main() {
  const argv = process.argv.slice(2);
  const opt = (n, d) => (argv.includes(n) ? argv[argv.indexOf(n) + 1] : d);
  const dir = path.resolve(opt('--dist', path.join(ROOT, 'web/dist')));
  const runs = Number(opt('--runs', 3));
  const viewport = {
    width: Number(opt('--width', VIEWPORT.width)),
    height: Number(opt('--height', VIEWPORT.height)),
  };
  const presets = opt('--presets', PRESETS_PLAYED.join(',')).split(',');
  const configs = opt('--gl', 'fallback,forced').split(',');
  const server = await startServer({ dir });
  const loadStart = os.loadavg();
  // --compare DIR: another build measured in alternation with this one (before/after pairs).
  const other = opt('--compare') ? await startServer({ dir: path.resolve(opt('--compare')) }) : null;
  const results = {};
  const lines = [];
  try {
    for (const gl of configs) {
      const { out, outOther } = await measureConfig(gl, server, other, { runs, viewport, presets });
      out.summary.runs = runs;
      if (outOther) {
        outOther.summary.runs = runs;
        lines.push(
          `--- ${opt('--compare')} (measured in turn with the next)`,
          ...fluidLines(outOther.summary),
        );
        lines.push(...fluidBudgets(outOther.summary).map(budgetLine));
        lines.push(`--- ${dir}`);
        out.compare = { dir: opt('--compare'), ...outOther };
      }
      lines.push(...fluidLines(out.summary), ...fluidBudgets(out.summary).map(budgetLine));
      results[gl] = out;
    }
  } finally {
    await server.close();
    await other?.close();
  }
  lines.push(
    `fluid: load average ${loadStart.map((x) => x.toFixed(2)).join(' ')} → ${os
      .loadavg()
      .map((x) => x.toFixed(2))
      .join(' ')} (${os.cpus().length} cores)`,
  );
  console.log(lines.join('\n'));
  const file = opt('--out');
  if (file)
    fs.writeFileSync(
      file,
      JSON.stringify({ loadavg: { start: loadStart, end: os.loadavg() }, ...results }, null, 2) + '\n',
    );
}

if (process.argv[1] === fileURLToPath(import.meta.url)) main();
