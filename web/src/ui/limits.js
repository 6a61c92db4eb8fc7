// Feasible timing on the page (issue #12): the scene's limits in the form, the kinematics of the
// velocity sequence against them (a plot of value / limit per frame, 1 = the limit, violating
// frames in red; red markers in the views and red stretches under the timeline, via
// `violationMask`), a one-line summary, and "Fastest within limits": the worker's fit module
// (velocurve_core::topp) gives the fastest rest-to-rest profile, which replaces the scene's
// speed and duration like any other edit; its phase plane (ṡ against s, with the limit curve)
// is drawn beside it. The numbers come from the core (layout.kinematics, layout.violation,
// layout.phase); nothing here computes kinematics.
import { numberOrText } from '../scene/fields.js';
import { layout } from '../compute/layout.js';
import {
  createLayeredCanvas,
  frameOf,
  drawAxes,
  strokeSeries,
  drawLegend,
  drawCursor,
  PLOT_COLORS,
} from '../plots/plotkit.js';

/** The limits typed in the form as a list of numbers (per axis), in the scene file's keys; the
 * others (speed, tangential_acceleration, normal_acceleration, acceleration, jerk, joint_speed,
 * joint_acceleration) are one number each. */
const VECTOR = ['axis_speed', 'axis_acceleration'];

/** The quantities plotted against their limit: [limit key, KinematicsField, label, colour]. */
const PLOTTED = [
  ['speed', 'Speed', '|ṗ|', '#e6e6e6'],
  ['tangential_acceleration', 'At', 'a_t', '#4fc3f7'],
  ['normal_acceleration', 'An', 'a_n', '#ffb74d'],
  ['acceleration', 'AccelerationNorm', '|p̈|', '#81c784'],
  ['jerk', 'JerkNorm', '|jerk|', '#ce93d8'],
];

const LIMIT_NAMES = [
  'speed',
  'tangential acceleration',
  'normal acceleration',
  '|acceleration|',
  'jerk',
  'axis speed',
  'axis acceleration',
  'joint speed',
  'joint acceleration',
];

/** Frames over any limit in sequence `seq` (0 velocity, 1 linear), from the violations. */
export function violationMask(bundle, seq) {
  const L = bundle.limits;
  if (!L) return null;
  const V = layout.violation;
  const m = new Uint8Array(bundle.count);
  for (let i = 0; i + V.Stride <= L.violations.length; i += V.Stride) {
    if (L.violations[i + V.Sequence] !== seq) continue;
    for (let n = L.violations[i + V.FirstFrame]; n <= L.violations[i + V.LastFrame]; n++) m[n] = 1;
  }
  return m;
}

/** [first, last] of each run of set entries. */
function runs(mask) {
  const out = [];
  for (let i = 0; i < mask.length; i++) {
    if (!mask[i]) continue;
    let j = i;
    while (j + 1 < mask.length && mask[j + 1]) j++;
    out.push([i, j]);
    i = j;
  }
  return out;
}

/** The plotted series of the velocity sequence's kinematics `L.velocity` (layout.kinematics
 * rows, `count` frames) against the limits `lim`: [[label, colour, value / limit per frame]]. */
function seriesOf(L, lim, count) {
  const K = layout.kinematics;
  const series = [];
  for (const [key, field, label, colour] of PLOTTED) {
    const limit = lim[key];
    if (!(typeof limit === 'number' && limit > 0)) continue;
    const r = new Float64Array(count);
    for (let n = 0; n < count; n++) r[n] = Math.abs(L.velocity[n * K.Stride + K[field]]) / limit;
    series.push([label, colour, r]);
  }
  for (const [key, field, label] of [
    ['joint_speed', 'JointRate', 'joint rate'],
    ['joint_acceleration', 'JointAcc', 'joint accel.'],
  ]) {
    const limit = lim[key];
    if (!(typeof limit === 'number' && limit > 0)) continue;
    const r = new Float64Array(count);
    for (let n = 0; n < count; n++) {
      let m = 0;
      for (let j = 0; j < 9; j++) m = Math.max(m, Math.abs(L.velocity[n * K.Stride + K[field] + j]));
      r[n] = m / limit;
    }
    series.push([label, key === 'joint_speed' ? '#fff176' : '#ffab91', r]);
  }
  return series;
}

/** The summary line: per sequence, the limits exceeded and by how much. */
function summaryOf(L) {
  const V = layout.violation;
  const worst = [new Map(), new Map()];
  for (let i = 0; i + V.Stride <= L.violations.length; i += V.Stride) {
    const w = worst[L.violations[i + V.Sequence]];
    const k = L.violations[i + V.Limit];
    w.set(k, Math.max(w.get(k) ?? 0, L.violations[i + V.MaxRatio]));
  }
  const say = (w) =>
    [...w].map(([k, r]) => `${LIMIT_NAMES[k]} ×${r.toFixed(2)}`).join(', ') || 'within every limit';
  return `Velocity: ${say(worst[0])}. Linear: ${say(worst[1])}.`;
}

/** The limit inputs ([data-limit]): onEdit on a change; returns `render(d, {whole})`. */
function createLimitInputs(inputs, onEdit) {
  /** The limits object of the inputs (undefined when all are empty). */
  function fromInputs() {
    const out = {};
    for (const i of inputs) {
      const t = i.value.trim();
      if (!t) continue;
      const key = i.dataset.limit;
      out[key] = VECTOR.includes(key)
        ? t
            .split(/[\s,;]+/)
            .filter(Boolean)
            .map(numberOrText)
        : numberOrText(t);
    }
    return Object.keys(out).length ? out : undefined;
  }
  for (const i of inputs) {
    i.addEventListener('change', () =>
      onEdit((d) => {
        const l = fromInputs();
        if (l) d.limits = l;
        else delete d.limits;
      }),
    );
  }

  /** Show the draft's limits in the inputs (not the one being typed in, unless `whole`: see
   * panel.render). */
  return function render(d, { whole = false } = {}) {
    const l = d.limits && typeof d.limits === 'object' ? d.limits : {};
    const active = whole ? null : document.activeElement;
    for (const i of inputs) {
      if (active === i) continue;
      const v = l[i.dataset.limit];
      i.value = v === undefined ? '' : Array.isArray(v) ? v.join(', ') : String(v);
    }
  };
}

/** The plot of value / limit per frame (1 = the limit, violating frames marked in red) with
 * the cursor at the time shown. Returns {show(data), setTime(t)}; data: {t, series, bad,
 * duration} or null. */
function createKinematicsPlot(canvas) {
  const state = { data: null, frame: null, cursorT: 0 };
  const plot = createLayeredCanvas(canvas, (ctx, w, h) => {
    if (!state.data) return;
    const { t, series, bad, duration } = state.data;
    let hi = 1.2;
    for (const [, , r] of series) for (const x of r) if (Number.isFinite(x)) hi = Math.max(hi, x * 1.1);
    const fK = frameOf({ x: 34, y: 16, w: w - 42, h: h - 16 - 18 }, 0, duration, 0, hi);
    state.frame = fK;
    drawAxes(ctx, fK, { title: 'value / limit', xLabel: 't [s]' });
    ctx.save();
    ctx.setLineDash([4, 3]);
    ctx.strokeStyle = PLOT_COLORS.cursor;
    ctx.beginPath();
    ctx.moveTo(fK.px(0), fK.py(1));
    ctx.lineTo(fK.px(duration), fK.py(1));
    ctx.stroke();
    ctx.restore();
    for (const [, colour, r] of series) {
      const xy = new Float64Array(2 * r.length);
      r.forEach((x, i) => {
        xy[2 * i] = t[i];
        xy[2 * i + 1] = x;
      });
      strokeSeries(ctx, fK, xy, 2, 0, 1, colour, 1.3);
    }
    ctx.fillStyle = '#e57373';
    for (let i = 0; i < bad.length; i++) {
      if (bad[i]) ctx.fillRect(fK.px(t[i]) - 1, fK.rect.y + fK.rect.h - 4, 2, 4);
    }
    drawLegend(
      ctx,
      fK,
      series.map(([label, colour]) => [`— ${label}`, colour]),
    );
  });
  plot.overlay = (ctx) => state.frame && drawCursor(ctx, state.frame, state.cursorT);
  return {
    show(data) {
      state.data = data;
      if (data) plot.redraw();
    },
    setTime(t) {
      state.cursorT = t;
      if (state.data) plot.present();
    },
  };
}

/** The phase plane of a fit: ṡ against s, with the limit curve ṡ_max(s). Returns
 * `show(phase)` (layout.phase rows). */
function createPhasePlot(canvas) {
  const state = { phase: null };
  const plot = createLayeredCanvas(canvas, (ctx, w, h) => {
    const { phase } = state;
    if (!phase) return;
    const P = layout.phase;
    const n = phase.length / P.Stride;
    let hi = 0;
    for (let i = 0; i < n; i++) {
      for (const k of [P.SdotMax, P.Sdot]) {
        const x = phase[i * P.Stride + k];
        if (Number.isFinite(x)) hi = Math.max(hi, x);
      }
    }
    const s1 = phase[(n - 1) * P.Stride + P.S];
    const f = frameOf({ x: 34, y: 16, w: w - 42, h: h - 16 - 18 }, 0, s1 || 1, 0, hi > 0 ? hi * 1.15 : 1);
    drawAxes(ctx, f, { title: 'phase plane ṡ(s)', xLabel: 's' });
    const clipped = (k) => {
      const out = new Float64Array(2 * n);
      for (let i = 0; i < n; i++) {
        out[2 * i] = phase[i * P.Stride + P.S];
        out[2 * i + 1] = Math.min(phase[i * P.Stride + k], hi * 1.15);
      }
      return out;
    };
    strokeSeries(ctx, f, clipped(P.SdotMax), 2, 0, 1, '#e57373', 1.2);
    strokeSeries(ctx, f, clipped(P.Sdot), 2, 0, 1, PLOT_COLORS.velocity, 1.8);
    drawLegend(ctx, f, [
      ['— ṡ_max(s)', '#e57373'],
      ['— fitted', PLOT_COLORS.velocity],
    ]);
  });
  return (phase) => {
    state.phase = phase;
    plot.redraw();
  };
}

/** The timeline's strip of violating stretches: one span per run of frames over a limit, in
 * the track (see createStrip), from frame a's position to frame b's, 2 px wider so that a single
 * frame shows too. */
function stripSpans(bad, count) {
  const at = (n) => (100 * n) / Math.max(count - 1, 1);
  return runs(bad).map(([a, b]) => {
    const span = document.createElement('span');
    span.style.left = `calc(${at(a)}% - 1px)`;
    span.style.width = `calc(${at(b) - at(a)}% + 2px)`;
    return span;
  });
}

/** The strip `strip` under the frame slider `slider`: a track laid over the timeline (the
 * slider's positioned parent) from the thumb's centre at frame 0 to its centre at the last frame,
 * just below the slider, kept there by a ResizeObserver on the slider and the timeline (a resize
 * or a wrap of the timeline moves the slider). The thumb's width is the slider's `--thumb`
 * (style.css draws the thumb at that width), so that no browser default is guessed.
 * Returns show(spans). */
function createStrip(strip, slider) {
  const track = document.createElement('div');
  track.className = 'tl-track';
  strip.replaceChildren(track);
  function place() {
    const parent = slider.offsetParent;
    if (!parent) return;
    const cs = getComputedStyle(slider);
    const thumb = parseFloat(cs.getPropertyValue('--thumb')) || 0;
    const padL = parseFloat(cs.paddingLeft) || 0;
    const padR = parseFloat(cs.paddingRight) || 0;
    const r = slider.getBoundingClientRect();
    const p = parent.getBoundingClientRect();
    const left = r.left - p.left - parent.clientLeft + slider.clientLeft + padL + thumb / 2;
    track.style.left = `${left}px`;
    track.style.width = `${Math.max(slider.clientWidth - padL - padR - thumb, 0)}px`;
    track.style.top = `${r.bottom - p.top - parent.clientTop}px`;
  }
  const observer = new ResizeObserver(place);
  observer.observe(slider);
  if (slider.parentElement) observer.observe(slider.parentElement);
  return function show(spans) {
    track.replaceChildren(...spans);
    place();
  };
}

/** The limits section in `root`; `fit(length)` asks the worker for the fastest profile. */
export function createLimits(root, { onEdit, fit }) {
  const summary = root.querySelector('#limits-summary');
  const readout = root.querySelector('#fit-readout');
  const lengthIn = root.querySelector('#fit-length');
  const kinFig = root.querySelector('#kin-graph');
  const phaseFig = root.querySelector('#phase-graph');
  const showStrip = createStrip(
    document.getElementById('tl-violations'),
    document.querySelector('#timeline [data-tl=slider]'),
  );
  const render = createLimitInputs([...root.querySelectorAll('[data-limit]')], onEdit);
  const kin = createKinematicsPlot(root.querySelector('#plot-kin'));
  const showPhase = createPhasePlot(root.querySelector('#plot-phase'));

  /** A new bundle: the plot, the summary and the timeline strip. */
  function setData(bundle, draft) {
    const L = bundle.limits;
    kinFig.hidden = !L;
    if (!L) {
      kin.show(null);
      summary.textContent = '';
      showStrip([]);
      return;
    }
    const lim = draft.limits && typeof draft.limits === 'object' ? draft.limits : {};
    const bad = violationMask(bundle, 0);
    const series = seriesOf(L, lim, bundle.count);
    kin.show({ t: bundle.velocity.t, series, bad, duration: bundle.scene.duration });
    summary.textContent = summaryOf(L);
    showStrip(stripSpans(bad, bundle.count));
  }

  root.querySelector('#btn-fastest').addEventListener('click', async () => {
    readout.textContent = 'Fitting…';
    const t = lengthIn.value.trim();
    const length = t === '' ? undefined : Number(t);
    try {
      const f = await fit(length);
      phaseFig.hidden = false;
      showPhase(f.phase);
      readout.textContent =
        `Fastest within the limits: ${f.duration.toFixed(4)} s over arc length ${f.length.toFixed(4)}` +
        (f.jerk ? ' (jerk-limited).' : '.');
      onEdit((d) => {
        d.speed = f.scene.speed;
        d.duration = f.scene.duration;
      });
    } catch (e) {
      readout.textContent = e.message;
    }
  });

  return { render, setData, setTime: kin.setTime, violationMask };
}
