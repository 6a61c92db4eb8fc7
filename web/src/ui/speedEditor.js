// The speed-profile editor: v(t) on a 2D canvas with draggable knots (click to add, drag to
// move, double-click or Delete to remove), the interpolation selector, Kochanek–Bartels
// tension/continuity/bias of the selected knot, presets, and s(t) = ∫v beneath. The curves drawn
// are the core's (speedCurve), so what you see is what the sampler uses; the knots are local
// and every edit calls onChange(speed) at once (the page re-samples live).
import { createLayeredCanvas, frameOf, drawAxes, strokeSeries, drawCursor, PLOT_COLORS } from '../plots/plotkit.js';
import { layout as bufferLayout } from '../compute/layout.js';

const HIT = 8; // px: knot hit radius
const MIN_KNOTS = 2;

/** Speed presets over [0, D] with mean speed m (the same ∫v as a constant m, for linear
 * interpolation; the same length when it matters, e.g. on open curves). */
export const SPEED_PRESETS = {
  constant: (D, m) => ({
    interp: 'linear',
    knots: [
      [0, m],
      [D, m],
    ],
  }),
  'ease-in-out': (D, m) => ({
    interp: 'catmull-rom',
    knots: [
      [0, 0],
      [D / 3, 1.5 * m],
      [(2 * D) / 3, 1.5 * m],
      [D, 0],
    ],
  }),
  accelerate: (D, m) => ({
    interp: 'linear',
    knots: [
      [0, 0.5 * m],
      [D, 1.5 * m],
    ],
  }),
  'stop-and-go': (D, m) => {
    const top = m / 0.75;
    return {
      interp: 'linear',
      knots: [0, 0.15, 0.4, 0.5, 0.6, 0.85, 1].map((f, i) => [f * D, i % 3 === 0 ? 0 : top]),
    };
  },
};

const toKnot = (k) => ({ t: k[0], v: k[1], tension: k[2] ?? 0, continuity: k[3] ?? 0, bias: k[4] ?? 0 });

export function createSpeedEditor(root, { onChange }) {
  const canvas = root.querySelector('canvas');
  const interpSel = root.querySelector('[name=interp]');
  const presetSel = root.querySelector('[name=speed-preset]');
  const tcb = root.querySelector('.tcb');
  const tcbInputs = {
    tension: root.querySelector('[name=tension]'),
    continuity: root.querySelector('[name=continuity]'),
    bias: root.querySelector('[name=bias]'),
  };
  const knotLabel = root.querySelector('.knot-label');
  const knotTv = root.querySelector('.knot-tv');
  const tIn = root.querySelector('[name=knot-t]');
  const vIn = root.querySelector('[name=knot-v]');

  let interp = 'linear';
  let knots = [];
  let duration = 1;
  let curve = new Float64Array(0); // bufferLayout.speed rows (t, v, v̇, s), from the core
  let selected = -1;
  let drag = null; // {index}
  let vMax = 1;
  let sMin = 0;
  let sMax = 1;
  let cursorT = 0;
  let tRange = [0, 1];
  let fv = null;
  let fs = null;

  function layout(w, h) {
    const left = 38;
    const right = 10;
    const top = 16;
    const gap = 32;
    const bottom = 16;
    const vh = Math.max(40, Math.round((h - top - gap - bottom) * 0.64));
    fv = frameOf({ x: left, y: top, w: w - left - right, h: vh }, tRange[0], tRange[1], 0, vMax);
    fs = frameOf(
      { x: left, y: top + vh + gap, w: w - left - right, h: Math.max(20, h - top - vh - gap - bottom) },
      tRange[0],
      tRange[1],
      sMin,
      sMax,
    );
  }

  function ranges() {
    const t0 = Math.min(0, ...knots.map((k) => k.t));
    const t1 = Math.max(duration, ...knots.map((k) => k.t));
    tRange = [t0, t1 > t0 ? t1 : t0 + 1];
    let m = Math.max(...knots.map((k) => k.v), 0);
    let s0 = 0;
    let s1 = 0;
    const L = bufferLayout.speed;
    for (let i = 0; i + L.Stride <= curve.length; i += L.Stride) {
      m = Math.max(m, curve[i + L.V]);
      s0 = Math.min(s0, curve[i + L.S]);
      s1 = Math.max(s1, curve[i + L.S]);
    }
    vMax = m > 0 ? m * 1.25 : 1;
    sMin = s0;
    sMax = s1 > s0 ? s1 * 1.05 : s0 + 1;
  }

  const plot = createLayeredCanvas(canvas, (ctx, w, h) => {
    layout(w, h);
    drawAxes(ctx, fv, { title: 'v(t): drag a knot · click to add · double-click or Delete removes' });
    const L = bufferLayout.speed;
    strokeSeries(ctx, fv, curve, L.Stride, L.T, L.V, PLOT_COLORS.velocity, 2);
    ctx.save();
    knots.forEach((k, i) => {
      const x = fv.px(k.t);
      const y = fv.py(k.v);
      ctx.beginPath();
      ctx.arc(x, y, i === selected ? 6 : 5, 0, 2 * Math.PI);
      ctx.fillStyle = i === selected ? '#ffffff' : '#15171c';
      ctx.strokeStyle = i === selected ? PLOT_COLORS.cursor : '#ffffff';
      ctx.lineWidth = 2;
      ctx.fill();
      ctx.stroke();
    });
    ctx.restore();
    drawAxes(ctx, fs, { title: 's(t) = ∫₀ᵗ v dt' });
    strokeSeries(
      ctx,
      fs,
      curve,
      bufferLayout.speed.Stride,
      bufferLayout.speed.T,
      bufferLayout.speed.S,
      PLOT_COLORS.s,
      1.5,
    );
  });
  plot.overlay = (ctx) => {
    if (!fv) return;
    drawCursor(ctx, fv, cursorT);
    drawCursor(ctx, fs, cursorT);
  };

  function emit() {
    const kb = interp === 'kochanek-bartels';
    onChange({
      interp,
      knots: knots.map((k) => (kb ? [k.t, k.v, k.tension, k.continuity, k.bias] : [k.t, k.v])),
    });
  }

  function syncControls() {
    interpSel.value = interp;
    const kb = interp === 'kochanek-bartels';
    tcb.hidden = !kb;
    const k = knots[selected];
    knotLabel.textContent = k ? `knot ${selected}:` : 'no knot selected';
    knotTv.hidden = !k;
    if (k && document.activeElement !== tIn) tIn.value = String(+Number(k.t).toPrecision(6));
    if (k && document.activeElement !== vIn) vIn.value = String(+Number(k.v).toPrecision(6));
    for (const [name, input] of Object.entries(tcbInputs)) {
      input.disabled = !k;
      if (k && document.activeElement !== input) input.value = k[name];
    }
  }

  function select(i) {
    selected = i;
    syncControls();
    plot.redraw();
  }

  /** Load a profile ({interp, knots}) and the scene duration; keeps the selection if it fits. */
  function setProfile(speed, d) {
    if (drag) return; // the user's drag wins over a round trip
    interp = speed.interp ?? 'linear';
    knots = speed.knots.map(toKnot);
    duration = d;
    if (selected >= knots.length) selected = -1;
    ranges();
    syncControls();
    plot.redraw();
  }

  /** The core's speed curve (bufferLayout.speed rows: t, v, v̇, s) for the current profile. */
  function setCurve(data, d) {
    curve = data;
    duration = d;
    if (!drag) ranges();
    plot.redraw();
  }

  function setTime(t) {
    cursorT = t;
    plot.present();
  }

  /** The frames for the data and canvas size now (the plot paints in the next animation frame:
   * plotkit.js; a pointer or a test may come before). */
  function fresh() {
    const { w, h } = plot.size;
    layout(w, h);
  }

  function local(e) {
    fresh();
    const r = canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  function hit(x, y) {
    let best = -1;
    let bd = HIT * HIT;
    knots.forEach((k, i) => {
      const d = (fv.px(k.t) - x) ** 2 + (fv.py(k.v) - y) ** 2;
      if (d <= bd) {
        bd = d;
        best = i;
      }
    });
    return best;
  }

  function moveKnot(i, x, y) {
    const eps = (tRange[1] - tRange[0]) / 1000;
    const lo = i > 0 ? knots[i - 1].t + eps : tRange[0];
    const hi = i < knots.length - 1 ? knots[i + 1].t - eps : tRange[1];
    const k = knots[i];
    k.t = Math.min(Math.max(fv.vx(x), lo), hi);
    k.v = Math.min(Math.max(fv.vy(y), 0), vMax);
  }

  canvas.addEventListener('pointerdown', (e) => {
    if (e.button !== 0) return;
    const [x, y] = local(e);
    let i = hit(x, y);
    const r = fv.rect;
    if (i < 0) {
      if (x < r.x || x > r.x + r.w || y < r.y || y > r.y + r.h) return;
      // Click on empty plot: a new knot there.
      const t = fv.vx(x);
      if (knots.some((k) => Math.abs(fv.px(k.t) - x) < 3)) return;
      i = knots.findIndex((k) => k.t > t);
      if (i < 0) i = knots.length;
      knots.splice(i, 0, { t, v: Math.max(fv.vy(y), 0), tension: 0, continuity: 0, bias: 0 });
      emit();
    }
    drag = { index: i };
    canvas.setPointerCapture(e.pointerId);
    canvas.focus();
    select(i);
    e.preventDefault();
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) {
      const [x, y] = local(e);
      canvas.style.cursor = hit(x, y) >= 0 ? 'grab' : 'crosshair';
      return;
    }
    const [x, y] = local(e);
    moveKnot(drag.index, x, y);
    syncControls();
    plot.redraw();
    emit();
  });
  const endDrag = () => {
    if (!drag) return;
    drag = null;
    ranges();
    plot.redraw();
  };
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);

  function remove(i) {
    if (i < 0 || i >= knots.length || knots.length <= MIN_KNOTS) return;
    knots.splice(i, 1);
    selected = Math.min(i, knots.length - 1);
    drag = null;
    syncControls();
    ranges();
    plot.redraw();
    emit();
  }
  canvas.addEventListener('dblclick', (e) => {
    const [x, y] = local(e);
    remove(hit(x, y));
  });
  // The keyboard: [ and ] (or Page Up / Page Down) select a knot, ← → move it in t, ↑ ↓ in v
  // (Shift: 5× further), Insert or + adds a knot after it, Delete removes it.
  canvas.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const big = e.shiftKey ? 5 : 1;
    const k = knots[selected];
    let handled = true;
    if (e.key === 'Delete' || e.key === 'Backspace') remove(selected);
    else if (e.key === '[' || e.key === 'PageUp') select(Math.max(selected - 1, 0));
    else if (e.key === ']' || e.key === 'PageDown') select(Math.min(selected + 1, knots.length - 1));
    else if ((e.key === 'ArrowUp' || e.key === 'ArrowDown') && k) {
      k.v = Math.max(k.v + (e.key === 'ArrowUp' ? 1 : -1) * big * 0.02 * vMax, 0);
      afterKey();
    } else if ((e.key === 'ArrowLeft' || e.key === 'ArrowRight') && k) {
      const span = tRange[1] - tRange[0];
      const eps = span / 1000;
      const lo = selected > 0 ? knots[selected - 1].t + eps : -Infinity;
      const hi = selected < knots.length - 1 ? knots[selected + 1].t - eps : Infinity;
      k.t = Math.min(Math.max(k.t + (e.key === 'ArrowRight' ? 1 : -1) * big * 0.01 * span, lo), hi);
      afterKey();
    } else if ((e.key === 'Insert' || e.key === '+') && knots.length) {
      const i = Math.max(selected, 0);
      const a = knots[i];
      const b = knots[i + 1];
      const t = b ? 0.5 * (a.t + b.t) : a.t + 0.1 * (tRange[1] - tRange[0]);
      knots.splice(i + 1, 0, { t, v: b ? 0.5 * (a.v + b.v) : a.v, tension: 0, continuity: 0, bias: 0 });
      selected = i + 1;
      afterKey();
    } else handled = false;
    if (handled) {
      e.preventDefault();
      e.stopPropagation();
    }
  });
  function afterKey() {
    syncControls();
    ranges();
    plot.redraw();
    emit();
  }
  if (!canvas.hasAttribute('tabindex')) canvas.tabIndex = 0;
  // Exact values of the selected knot, typed.
  for (const [input, key] of [
    [tIn, 't'],
    [vIn, 'v'],
  ]) {
    input.addEventListener('change', () => {
      const k = knots[selected];
      if (!k) return;
      const t = input.value.trim();
      const x = Number(t);
      k[key] = t !== '' && Number.isFinite(x) ? x : t;
      emit();
    });
  }

  interpSel.addEventListener('change', () => {
    interp = interpSel.value;
    syncControls();
    emit();
  });
  for (const [name, input] of Object.entries(tcbInputs)) {
    input.addEventListener('input', () => {
      const k = knots[selected];
      const x = parseFloat(input.value);
      if (!k || !Number.isFinite(x)) return;
      k[name] = x;
      emit();
    });
  }
  presetSel.addEventListener('change', () => {
    const make = SPEED_PRESETS[presetSel.value];
    presetSel.value = '';
    if (!make) return;
    // Keep the distance travelled: the mean speed of the current profile.
    let s = 0;
    const L = bufferLayout.speed;
    if (curve.length >= L.Stride) s = curve[curve.length - L.Stride + L.S];
    const m = s > 0 ? s / duration : 1;
    const p = make(duration, m);
    interp = p.interp;
    knots = p.knots.map(toKnot);
    selected = -1;
    ranges();
    syncControls();
    plot.redraw();
    emit();
  });

  /** Client coordinates of each knot (for tests and tooling). */
  function knotClientPositions() {
    fresh();
    const r = canvas.getBoundingClientRect();
    return knots.map((k) => [r.left + fv.px(k.t), r.top + fv.py(k.v)]);
  }

  return { setProfile, setCurve, setTime, knotClientPositions };
}
