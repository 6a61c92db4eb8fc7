// Plots in the manner of the paper's Figs. 4–5: the speed v(t) with each sequence's frames on
// it (velocity samples follow v; linear samples move at the constant L/duration), and the
// per-frame arc length Δs of both sequences (the distance between consecutive markers: equal
// steps for linear interpolation, steps that follow v·T for velocity interpolation).
import {
  createLayeredCanvas,
  legendFrame,
  drawAxes,
  drawLegend,
  strokeSeries,
  polyline,
  drawCursor,
  drawDots,
  PLOT_COLORS,
} from './plotkit.js';
import { layout } from '../compute/layout.js';

/** The largest of `a` and 0. */
function maxOf(a) {
  let m = 0;
  for (let i = 0; i < a.length; i++) if (a[i] > m) m = a[i];
  return m;
}

/** The plot rectangle of a w × h px canvas. */
const rectOf = (w, h) => ({ x: 38, y: 17, w: w - 48, h: h - 17 - 18 });

/** What the plots draw of `bundle`: the speed curve, each sequence's frame times and speeds,
 * the chords (Δs per frame) and their largest, and the chosen method's errors per frame as
 * log10 (errT, logP, logS: null without them). */
export function plotData(bundle) {
  const { velocity, linear, speed, length, scene } = bundle;
  const fe = bundle.frameErrors;
  const E = layout.errors;
  let errT = null;
  let logP = null;
  let logS = null;
  if (fe && fe.length > 0) {
    const n = fe.length / E.Stride;
    errT = velocity.t.subarray(0, n);
    logP = new Float64Array(n);
    logS = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      logP[i] = Math.log10(fe[i * E.Stride + E.Position]);
      logS[i] = Math.log10(fe[i * E.Stride + E.Timing]);
    }
  }
  const vLin = new Float64Array(linear.t.length).fill(Math.abs(length) / scene.duration);
  return {
    speed,
    tV: velocity.t,
    vV: velocity.v,
    tL: linear.t,
    vLin,
    chordV: velocity.chord,
    chordL: linear.chord,
    // The Δs plot's scale, here (the data's stage) rather than in the plot's own: a heavy
    // scene's plot stage stays short.
    chordMax: Math.max(maxOf(velocity.chord), maxOf(linear.chord)),
    length,
    duration: scene.duration,
    errT,
    logP,
    logS,
  };
}

/** v(t) with each sequence's frames on it: the core's speed curve, the linear sequence's
 * constant L / duration (dashed) and the frames of both as dots. */
function paintSpeed(ctx, w, h, data) {
  const { speed, tV, vV, tL, length, duration } = data;
  let vmax = Math.abs(length / duration);
  const S = layout.speed;
  for (let i = S.V; i < speed.length; i += S.Stride) vmax = Math.max(vmax, speed[i]);
  const legend = [
    ['● linear: L / duration', PLOT_COLORS.linear],
    ['● velocity v(tₙ)', PLOT_COLORS.velocity],
  ];
  const f = legendFrame(ctx, rectOf(w, h), 'v(t)', legend, 0, duration, 0, vmax > 0 ? vmax * 1.15 : 1);
  drawAxes(ctx, f, { title: 'v(t)', xLabel: 't [s]' });
  strokeSeries(ctx, f, speed, S.Stride, S.T, S.V, PLOT_COLORS.curve, 1.5);
  const vl = Math.abs(length) / duration;
  ctx.save();
  ctx.setLineDash([4, 3]);
  ctx.strokeStyle = PLOT_COLORS.linear;
  ctx.beginPath();
  ctx.moveTo(f.px(0), f.py(vl));
  ctx.lineTo(f.px(duration), f.py(vl));
  ctx.stroke();
  ctx.restore();
  drawDots(ctx, f, tL, data.vLin, PLOT_COLORS.linear, 1.6);
  drawDots(ctx, f, tV, vV, PLOT_COLORS.velocity, 2);
  drawLegend(ctx, f, legend);
  f.series = [
    { n: speed.length / S.Stride, X: speed, xo: S.T, xs: S.Stride, Y: speed, yo: S.V, ys: S.Stride },
    { n: 2, X: [0, duration], xo: 0, xs: 1, Y: [vl, vl], yo: 0, ys: 1 },
    { n: tL.length, X: tL, xo: 0, xs: 1, Y: data.vLin, yo: 0, ys: 1 },
    { n: tV.length, X: tV, xo: 0, xs: 1, Y: vV, yo: 0, ys: 1 },
  ];
  return f;
}

/** Stroke, 1.5 px wide in `color`, the path `trace()` makes; only inside rectangle `clip`
 * when given. */
function strokePath(ctx, color, trace, clip = null) {
  ctx.save();
  if (clip) {
    ctx.beginPath();
    ctx.rect(clip.x, clip.y, clip.w, clip.h);
    ctx.clip();
  }
  ctx.strokeStyle = color;
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  trace();
  ctx.stroke();
  ctx.restore();
}

/** Δs per frame of both sequences, as steps (frame i's Δs from tᵢ to tᵢ₊₁). */
function paintChords(ctx, w, h, data) {
  const { chordV, chordL, tV, duration, chordMax: m } = data;
  const legend = [
    ['— linear', PLOT_COLORS.linear],
    ['— velocity', PLOT_COLORS.velocity],
  ];
  const f = legendFrame(ctx, rectOf(w, h), 'Δs per frame', legend, 0, duration, 0, m > 0 ? m * 1.2 : 1);
  drawAxes(ctx, f, { title: 'Δs per frame', xLabel: 't [s]' });
  for (const [c, color] of [
    [chordL, PLOT_COLORS.linear],
    [chordV, PLOT_COLORS.velocity],
  ]) {
    strokePath(ctx, color, () => {
      if (c.length <= 2 * f.rect.w) {
        for (let i = 0; i < c.length; i++) {
          const y = f.py(c[i]);
          if (i === 0) ctx.moveTo(f.px(tV[i]), y);
          else ctx.lineTo(f.px(tV[i]), y);
          ctx.lineTo(f.px(tV[i + 1]), y);
        }
      } else {
        // More frames than pixels: the steps are too narrow to see; draw the values.
        polyline(ctx, f, c.length, tV, 0, 1, c, 0, 1);
      }
    });
  }
  drawLegend(ctx, f, legend);
  f.series = [chordL, chordV].map((c) => ({ n: c.length, X: tV, xo: 0, xs: 1, Y: c, yo: 0, ys: 1 }));
  return f;
}

/** The chosen method's error against exact per frame, on a log scale (Taylor methods only):
 * log10 of the errors (0 → −Infinity: drawn at the bottom), over at most 14 decades. */
function paintErrors(ctx, w, h, data) {
  const { errT, logP, logS, duration } = data;
  let lo = Infinity;
  let hi = -Infinity;
  for (const a of [logP, logS]) {
    for (let i = 0; i < a.length; i++) {
      const x = a[i];
      if (x > -Infinity) {
        if (x < lo) lo = x;
        if (x > hi) hi = x;
      }
    }
  }
  if (!(hi >= lo)) [lo, hi] = [-16, -15];
  lo = Math.floor(Math.max(lo, hi - 14));
  hi = Math.ceil(hi + 0.1);
  const legend = [
    ['— position', PLOT_COLORS.velocity],
    ['— timing', PLOT_COLORS.curve],
  ];
  const f = legendFrame(ctx, rectOf(w, h), 'log₁₀ error vs exact', legend, 0, duration, lo, hi);
  drawAxes(ctx, f, { title: 'log₁₀ error vs exact', xLabel: 't [s]' });
  const series = (a) => {
    const out = new Float64Array(a.length);
    for (let i = 0; i < a.length; i++) out[i] = a[i] > lo ? a[i] : lo;
    return out;
  };
  f.series = [];
  for (const [a, color] of [
    [logP, PLOT_COLORS.velocity],
    [logS, PLOT_COLORS.curve],
  ]) {
    const y = series(a);
    strokePath(ctx, color, () => polyline(ctx, f, a.length, errT, 0, 1, y, 0, 1), f.rect);
    f.series.push({ n: a.length, X: errT, xo: 0, xs: 1, Y: y, yo: 0, ys: 1 });
  }
  drawLegend(ctx, f, legend);
  return f;
}

/** A plot of `state.data` on `canvas` by `paint(ctx, w, h, data) → frame` (drawn only when
 * `has(data)`), with the cursor at state.cursorT. */
function dataPlot(canvas, state, paint, has = (d) => d) {
  const plot = { frame: null };
  const layered = createLayeredCanvas(canvas, (ctx, w, h) => {
    if (has(state.data)) plot.frame = paint(ctx, w, h, state.data);
  });
  layered.overlay = (ctx) => plot.frame && drawCursor(ctx, plot.frame, state.cursorT);
  plot.redraw = () => layered.redraw();
  plot.present = () => layered.present();
  return plot;
}

/** The three plots on their canvases: v(t), Δs per frame, and the error per frame. */
export function createPlots(canvasV, canvasDs, canvasErr) {
  const state = { data: null, cursorT: 0 }; // data: plotData(bundle)
  const plotV = dataPlot(canvasV, state, paintSpeed);
  const plotD = dataPlot(canvasDs, state, paintChords);
  const plotE = dataPlot(canvasErr, state, paintErrors, (d) => d?.errT);

  /** Show `bundle`'s data, at once. */
  function setData(bundle) {
    for (const stage of dataStages(bundle)) stage();
  }

  /** The plots of `bundle`, as stages: its data, then each plot drawn (a heavy scene's plots
   * together would make a long task). */
  function dataStages(bundle) {
    return [
      () => {
        const fe = bundle.frameErrors;
        canvasErr.closest('figure').hidden = !(fe && fe.length > 0);
        state.data = plotData(bundle);
        plotV.redraw();
      },
      () => plotD.redraw(),
      () => state.data.errT && plotE.redraw(),
    ];
  }

  function setTime(t) {
    state.cursorT = t;
    plotV.present();
    plotD.present();
    if (state.data?.errT) plotE.present();
  }

  /** For tests: per plot shown, its canvas's CSS size, its legend's box and the pixel
   * positions of the points of every series it draws (in canvas CSS px). */
  function debug() {
    return [
      ['v', canvasV, plotV],
      ['ds', canvasDs, plotD],
      ['err', canvasErr, plotE],
    ]
      .filter(([, canvas, p]) => p.frame && !canvas.closest('figure').hidden)
      .map(([name, canvas, p]) => ({
        name,
        width: canvas.clientWidth,
        height: canvas.clientHeight,
        legend: p.frame.legendBox ?? null,
        points: seriesPixels(p.frame),
      }));
  }

  return { setData, dataStages, setTime, debug };
}

/** The pixel positions [x, y] of the points of each series plot frame `f` records. */
function seriesPixels(f) {
  const out = [];
  for (const { n, X, xo, xs, Y, yo, ys } of f.series ?? [])
    for (let i = 0; i < n; i++) out.push([f.px(X[xo + i * xs]), f.py(Y[yo + i * ys])]);
  return out;
}
