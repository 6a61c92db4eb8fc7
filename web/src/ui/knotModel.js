// The speed profile's knots and the rules that edit them, with no canvas and no DOM: the state
// is one object, `{ interp, knots, selected }` (knots sorted by t, each {t, v, tension,
// continuity, bias}; selected the index of the selected knot, -1 for none), and every edit is a
// function that returns a new state. speedEditor.js turns pointer and key events into these
// calls and draws the result.
//
// The rules:
// - a knot keeps its place in t: dragged or nudged, it stays a thousandth of the plotted span
//   (`view.tRange`) from its neighbours; a drag keeps an end knot within the plotted span, a
//   nudge lets it go further;
// - v ≥ 0 always; a drag also stops at the top of the plot (`view.vMax`), a nudge does not;
// - a profile keeps at least MIN_KNOTS knots;
// - a click on the plot adds a knot there, unless one is within NEAR_PX pixels in x.
// Pixel tolerances (hit radius, the click's nearness) are taken with a plot frame (plotkit.js
// frameOf: `px`, `py` map data to pixels), so that a knot is as easy to hit at any zoom.
import { layout as bufferLayout } from '../compute/layout.js';

/** The fewest knots a profile keeps (delete stops there). */
export const MIN_KNOTS = 2;
/** Knot hit radius, in px. */
export const HIT_PX = 8;
/** A click adds no knot within this many px (in x) of an existing one. */
export const NEAR_PX = 3;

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

/** A knot of a scene file ([t, v] or [t, v, tension, continuity, bias]) as an object. */
export const toKnot = (k) => ({
  t: k[0],
  v: k[1],
  tension: k[2] ?? 0,
  continuity: k[3] ?? 0,
  bias: k[4] ?? 0,
});

const newKnot = (t, v) => ({ t, v, tension: 0, continuity: 0, bias: 0 });

/** The empty model. */
export function emptyModel() {
  return { interp: 'linear', knots: [], selected: -1 };
}

/** The model of a profile ({interp, knots}); the selection `selected` is kept if it fits. */
export function loadProfile(speed, selected = -1) {
  const knots = speed.knots.map(toKnot);
  return { interp: speed.interp ?? 'linear', knots, selected: selected >= knots.length ? -1 : selected };
}

/** The profile the model stands for, as a scene file writes it (tension, continuity and bias
 * only for Kochanek–Bartels). */
export function profileOf({ interp, knots }) {
  const kb = interp === 'kochanek-bartels';
  return { interp, knots: knots.map((k) => (kb ? [k.t, k.v, k.tension, k.continuity, k.bias] : [k.t, k.v])) };
}

/** The plotted ranges: t over [min(0, knots), max(duration, knots)], v up to 1.25 × the
 * largest of the knots and of the core's curve (bufferLayout.speed rows), s over the curve. */
export function viewOf(knots, duration, curve) {
  const t0 = Math.min(0, ...knots.map((k) => k.t));
  const t1 = Math.max(duration, ...knots.map((k) => k.t));
  let m = Math.max(...knots.map((k) => k.v), 0);
  let s0 = 0;
  let s1 = 0;
  const L = bufferLayout.speed;
  for (let i = 0; L && i + L.Stride <= curve.length; i += L.Stride) {
    m = Math.max(m, curve[i + L.V]);
    s0 = Math.min(s0, curve[i + L.S]);
    s1 = Math.max(s1, curve[i + L.S]);
  }
  return {
    tRange: [t0, t1 > t0 ? t1 : t0 + 1],
    vMax: m > 0 ? m * 1.25 : 1,
    sMin: s0,
    sMax: s1 > s0 ? s1 * 1.05 : s0 + 1,
  };
}

/** The index of the knot nearest pixel (x, y) of plot frame `f` within HIT_PX, or -1. */
export function hitKnot(knots, f, x, y) {
  let best = -1;
  let bd = HIT_PX * HIT_PX;
  knots.forEach((k, i) => {
    const d = (f.px(k.t) - x) ** 2 + (f.py(k.v) - y) ** 2;
    if (d <= bd) {
      bd = d;
      best = i;
    }
  });
  return best;
}

/** With `selected` changed. */
export const select = (m, i) => ({ ...m, selected: i });

/** With knot i replaced by `knot(old)`. */
function withKnot(m, i, knot) {
  const knots = m.knots.slice();
  knots[i] = knot(knots[i]);
  return { ...m, knots };
}

/** A click at pixel (x, y) of plot frame `f` on no knot: a new knot there (v ≥ 0), selected,
 * in t order; null when the click is outside the plot or within NEAR_PX (in x) of a knot. */
export function addAt(m, f, x, y) {
  const r = f.rect;
  if (x < r.x || x > r.x + r.w || y < r.y || y > r.y + r.h) return null;
  const t = f.vx(x);
  if (m.knots.some((k) => Math.abs(f.px(k.t) - x) < NEAR_PX)) return null;
  let i = m.knots.findIndex((k) => k.t > t);
  if (i < 0) i = m.knots.length;
  const knots = m.knots.slice();
  knots.splice(i, 0, newKnot(t, Math.max(f.vy(y), 0)));
  return { ...m, knots, selected: i };
}

/** Knot i dragged to (t, v): t kept between its neighbours (a thousandth of the plotted span
 * away) and within the plotted span, v within [0, view.vMax]. */
export function dragTo(m, i, t, v, view) {
  const { tRange, vMax } = view;
  const eps = (tRange[1] - tRange[0]) / 1000;
  const lo = i > 0 ? m.knots[i - 1].t + eps : tRange[0];
  const hi = i < m.knots.length - 1 ? m.knots[i + 1].t - eps : tRange[1];
  return withKnot(m, i, (k) => ({
    ...k,
    t: Math.min(Math.max(t, lo), hi),
    v: Math.min(Math.max(v, 0), vMax),
  }));
}

/** Knot i removed (the next one selected), or null when i is no knot or the profile has only
 * MIN_KNOTS. */
export function remove(m, i) {
  if (i < 0 || i >= m.knots.length || m.knots.length <= MIN_KNOTS) return null;
  const knots = m.knots.slice();
  knots.splice(i, 1);
  return { ...m, knots, selected: Math.min(i, knots.length - 1) };
}

/** The selected knot's v nudged by `steps` × 2 % of view.vMax, not below 0. */
export function nudgeV(m, steps, view) {
  return withKnot(m, m.selected, (k) => ({ ...k, v: Math.max(k.v + steps * 0.02 * view.vMax, 0) }));
}

/** The selected knot's t nudged by `steps` × 1 % of the plotted span, kept a thousandth of the
 * span from its neighbours (an end knot may leave the span). */
export function nudgeT(m, steps, view) {
  const span = view.tRange[1] - view.tRange[0];
  const eps = span / 1000;
  const s = m.selected;
  const lo = s > 0 ? m.knots[s - 1].t + eps : -Infinity;
  const hi = s < m.knots.length - 1 ? m.knots[s + 1].t - eps : Infinity;
  return withKnot(m, s, (k) => ({ ...k, t: Math.min(Math.max(k.t + steps * 0.01 * span, lo), hi) }));
}

/** A knot after the selected one (after the first with none selected), selected: half-way to
 * the next knot, or a tenth of the plotted span after the last at its v. */
export function insertAfter(m, view) {
  const i = Math.max(m.selected, 0);
  const a = m.knots[i];
  const b = m.knots[i + 1];
  const t = b ? 0.5 * (a.t + b.t) : a.t + 0.1 * (view.tRange[1] - view.tRange[0]);
  const knots = m.knots.slice();
  knots.splice(i + 1, 0, newKnot(t, b ? 0.5 * (a.v + b.v) : a.v));
  return { ...m, knots, selected: i + 1 };
}

/** The selected knot's `key` (t, v, tension, continuity or bias) set to `value` (a number, or
 * the text typed, which the core then reports on). */
export const setField = (m, key, value) => withKnot(m, m.selected, (k) => ({ ...k, [key]: value }));

/** With interpolation `interp`. */
export const setInterp = (m, interp) => ({ ...m, interp });

/** Preset `name` (SPEED_PRESETS) over [0, duration] with the distance travelled of the core's
 * curve kept (its mean speed; 1 without a curve), nothing selected; null for no preset. */
export function applyPreset(name, duration, curve) {
  const make = SPEED_PRESETS[name];
  if (!make) return null;
  let s = 0;
  const L = bufferLayout.speed;
  if (L && curve.length >= L.Stride) s = curve[curve.length - L.Stride + L.S];
  const p = make(duration, s > 0 ? s / duration : 1);
  return { interp: p.interp, knots: p.knots.map(toKnot), selected: -1 };
}

/** What a key does to the model: `{ model, change }` with change 'select' (the selection
 * moved), 'edit' (the profile changed), 'remove' (a knot removed) or 'none' (a key of the
 * editor's that changed nothing);
 * null for a key the editor leaves alone. [ and ] (or Page Up / Page Down) select a knot, ← →
 * move it in t, ↑ ↓ in v (`big`: 5× further), Insert or + adds a knot after it, Delete or
 * Backspace removes it. */
export function keyEdit(m, key, big, view) {
  const k = m.knots[m.selected];
  const steps = big ? 5 : 1;
  if (key === 'Delete' || key === 'Backspace') {
    const r = remove(m, m.selected);
    return r ? { model: r, change: 'remove' } : { model: m, change: 'none' };
  }
  if (key === '[' || key === 'PageUp')
    return { model: select(m, Math.max(m.selected - 1, 0)), change: 'select' };
  if (key === ']' || key === 'PageDown')
    return { model: select(m, Math.min(m.selected + 1, m.knots.length - 1)), change: 'select' };
  if ((key === 'ArrowUp' || key === 'ArrowDown') && k)
    return { model: nudgeV(m, key === 'ArrowUp' ? steps : -steps, view), change: 'edit' };
  if ((key === 'ArrowLeft' || key === 'ArrowRight') && k)
    return { model: nudgeT(m, key === 'ArrowRight' ? steps : -steps, view), change: 'edit' };
  if ((key === 'Insert' || key === '+') && m.knots.length)
    return { model: insertAfter(m, view), change: 'edit' };
  return null;
}
