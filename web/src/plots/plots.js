// Plots in the manner of the paper's Figs. 4–5: the speed v(t) with each sequence's frames on
// it (velocity samples follow v; linear samples move at the constant L/duration), and the
// per-frame arc length Δs of both sequences (the distance between consecutive markers: equal
// steps for linear interpolation, steps that follow v·T for velocity interpolation).
import {
  createLayeredCanvas,
  frameOf,
  drawAxes,
  drawLegend,
  strokeSeries,
  polyline,
  drawCursor,
  PLOT_COLORS,
} from './plotkit.js';
import { layout } from '../compute/layout.js';

/** The largest of `a` and 0. */
function maxOf(a) {
  let m = 0;
  for (let i = 0; i < a.length; i++) if (a[i] > m) m = a[i];
  return m;
}

function dots(ctx, f, xs, ys, color, r = 2) {
  ctx.fillStyle = color;
  const n = Math.min(xs.length, ys.length);
  // Thin out dots on long sequences so they stay readable.
  const step = Math.max(1, Math.ceil(n / (f.rect.w / 3)));
  for (let i = 0; i < n; i += step) {
    ctx.beginPath();
    ctx.arc(f.px(xs[i]), f.py(ys[i]), r, 0, 2 * Math.PI);
    ctx.fill();
  }
}

export function createPlots(canvasV, canvasDs, canvasErr) {
  let data = null; // {speed, tV, vV, tL, vLin, chordV, chordL, chordMax, length, duration, …}: see computeData
  let fV = null;
  let fD = null;
  let cursorT = 0;
  const rectOf = (w, h) => ({ x: 38, y: 17, w: w - 48, h: h - 17 - 18 });

  const plotV = createLayeredCanvas(canvasV, (ctx, w, h) => {
    if (!data) return;
    const { speed, tV, vV, tL, length, duration } = data;
    let vmax = Math.abs(length / duration);
    const S = layout.speed;
    for (let i = S.V; i < speed.length; i += S.Stride) vmax = Math.max(vmax, speed[i]);
    fV = frameOf(rectOf(w, h), 0, duration, 0, vmax > 0 ? vmax * 1.15 : 1);
    drawAxes(ctx, fV, { title: 'v(t)', xLabel: 't [s]' });
    strokeSeries(ctx, fV, speed, S.Stride, S.T, S.V, PLOT_COLORS.curve, 1.5);
    const vl = Math.abs(length) / duration;
    ctx.save();
    ctx.setLineDash([4, 3]);
    ctx.strokeStyle = PLOT_COLORS.linear;
    ctx.beginPath();
    ctx.moveTo(fV.px(0), fV.py(vl));
    ctx.lineTo(fV.px(duration), fV.py(vl));
    ctx.stroke();
    ctx.restore();
    dots(ctx, fV, tL, data.vLin, PLOT_COLORS.linear, 1.6);
    dots(ctx, fV, tV, vV, PLOT_COLORS.velocity, 2);
    drawLegend(ctx, fV, [
      ['● linear: L / duration', PLOT_COLORS.linear],
      ['● velocity v(tₙ)', PLOT_COLORS.velocity],
    ]);
  });
  plotV.overlay = (ctx) => fV && drawCursor(ctx, fV, cursorT);

  const plotD = createLayeredCanvas(canvasDs, (ctx, w, h) => {
    if (!data) return;
    const { chordV, chordL, tV, duration, chordMax: m } = data;
    fD = frameOf(rectOf(w, h), 0, duration, 0, m > 0 ? m * 1.2 : 1);
    drawAxes(ctx, fD, { title: 'Δs per frame', xLabel: 't [s]' });
    for (const [c, color] of [
      [chordL, PLOT_COLORS.linear],
      [chordV, PLOT_COLORS.velocity],
    ]) {
      ctx.save();
      ctx.strokeStyle = color;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      if (c.length <= 2 * fD.rect.w) {
        // Steps: frame i's Δs from tᵢ to tᵢ₊₁.
        for (let i = 0; i < c.length; i++) {
          const y = fD.py(c[i]);
          if (i === 0) ctx.moveTo(fD.px(tV[i]), y);
          else ctx.lineTo(fD.px(tV[i]), y);
          ctx.lineTo(fD.px(tV[i + 1]), y);
        }
      } else {
        // More frames than pixels: the steps are too narrow to see; draw the values.
        polyline(ctx, fD, c.length, tV, 0, 1, c, 0, 1);
      }
      ctx.stroke();
      ctx.restore();
    }
    drawLegend(ctx, fD, [
      ['— linear', PLOT_COLORS.linear],
      ['— velocity', PLOT_COLORS.velocity],
    ]);
  });
  plotD.overlay = (ctx) => fD && drawCursor(ctx, fD, cursorT);

  // The chosen method's error against exact per frame, on a log scale (Taylor methods only).
  let fE = null;
  const plotE = createLayeredCanvas(canvasErr, (ctx, w, h) => {
    if (!data?.errT) return;
    const { errT, logP, logS, duration } = data;
    // log10 of the errors (0 → −Infinity: drawn at the bottom), over at most 14 decades.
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
    fE = frameOf(rectOf(w, h), 0, duration, lo, hi);
    drawAxes(ctx, fE, { title: 'log₁₀ error vs exact', xLabel: 't [s]' });
    const series = (a) => {
      const out = new Float64Array(a.length);
      for (let i = 0; i < a.length; i++) out[i] = a[i] > lo ? a[i] : lo;
      return out;
    };
    for (const [a, color] of [
      [logP, PLOT_COLORS.velocity],
      [logS, PLOT_COLORS.curve],
    ]) {
      ctx.save();
      ctx.beginPath();
      ctx.rect(fE.rect.x, fE.rect.y, fE.rect.w, fE.rect.h);
      ctx.clip();
      ctx.strokeStyle = color;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      polyline(ctx, fE, a.length, errT, 0, 1, series(a), 0, 1);
      ctx.stroke();
      ctx.restore();
    }
    drawLegend(ctx, fE, [
      ['— position', PLOT_COLORS.velocity],
      ['— timing', PLOT_COLORS.curve],
    ]);
  });
  plotE.overlay = (ctx) => fE && drawCursor(ctx, fE, cursorT);

  /** Show `bundle`'s data, at once. */
  function setData(bundle) {
    for (const stage of dataStages(bundle)) stage();
  }

  function computeData(bundle) {
    const { velocity, linear, speed, length, scene } = bundle;
    const fe = bundle.frameErrors;
    const E = layout.errors;
    const hasErr = fe && fe.length > 0;
    canvasErr.closest('figure').hidden = !hasErr;
    let errT = null;
    let logP = null;
    let logS = null;
    if (hasErr) {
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
    data = {
      speed,
      tV: velocity.t,
      vV: velocity.v,
      tL: linear.t,
      vLin,
      chordV: velocity.chord,
      chordL: linear.chord,
      // The Δs plot's scale, here (the data's stage) rather than in the plot's own (a
      // 100,001-frame scene's plot stage came to 50 ms).
      chordMax: Math.max(maxOf(velocity.chord), maxOf(linear.chord)),
      length,
      duration: scene.duration,
      errT,
      logP,
      logS,
    };
  }

  /** The plots of `bundle`, as stages: its data, then each plot drawn (a 100,001-frame scene's
   * plots took 55–60 ms together, a long task). */
  function dataStages(bundle) {
    return [
      () => {
        computeData(bundle);
        plotV.redraw();
      },
      () => plotD.redraw(),
      () => data.errT && plotE.redraw(),
    ];
  }

  function setTime(t) {
    cursorT = t;
    plotV.present();
    plotD.present();
    if (data?.errT) plotE.present();
  }

  return { setData, dataStages, setTime };
}
