// The speed-profile editor: v(t) on a 2D canvas with draggable knots (click to add, drag to
// move, double-click or Delete to remove), the interpolation selector, Kochanek–Bartels
// tension/continuity/bias of the selected knot, presets, and s(t) = ∫v beneath. The curves drawn
// are the core's (speedCurve), so what you see is what the sampler uses; the knots are local
// and every edit calls onChange(speed) at once (the page re-samples live). The editing rules
// are knotModel.js's; this file draws the model and turns events into its edits.
import {
  createLayeredCanvas,
  frameOf,
  drawAxes,
  strokeSeries,
  drawCursor,
  PLOT_COLORS,
  TITLE_FONT,
} from '../plots/plotkit.js';
import { wrapText } from '../plots/legendLayout.js';
import { layout as bufferLayout } from '../compute/layout.js';
import { formatField } from '../base/format.js';
import * as knots from './knotModel.js';

/** The plots' left margin (the v and s tick labels) and the height of a caption line. */
const LEFT = 38;
const CAPTION_LINE = 12;

/** The v(t) frame (`fv`) and the s(t) frame beneath it (`fs`) on a w × h px canvas, over the
 * plotted ranges `view` (knotModel.viewOf), with `captionLines` lines of caption above v(t). */
function framesOf(w, h, { tRange, vMax, sMin, sMax }, captionLines = 1) {
  const left = LEFT;
  const right = 10;
  const top = 16 + CAPTION_LINE * (captionLines - 1);
  const gap = 32;
  const bottom = 16;
  const vh = Math.max(40, Math.round((h - top - gap - bottom) * 0.64));
  const fv = frameOf({ x: left, y: top, w: w - left - right, h: vh }, tRange[0], tRange[1], 0, vMax);
  const fs = frameOf(
    { x: left, y: top + vh + gap, w: w - left - right, h: Math.max(20, h - top - vh - gap - bottom) },
    tRange[0],
    tRange[1],
    sMin,
    sMax,
  );
  return { fv, fs };
}

/** The v(t) caption (the canvas's aria-label says it too), as the pieces it wraps between
 * first (a '·' stays with the piece before it). */
const CAPTION = ['v(t): drag a knot ·', 'click to add ·', 'double-click or Delete removes'];

/** The lines of the v(t) caption on a canvas `w` px wide (plotkit's title font): broken
 * between its pieces, and a piece wider than the room between its words. */
function captionLines(ctx, w) {
  ctx.save();
  ctx.font = TITLE_FONT;
  const widthOf = (t) => ctx.measureText(t).width;
  const room = w - LEFT - 2;
  const lines = wrapText(CAPTION, ' ', widthOf, room).flatMap((line) =>
    widthOf(line) <= room ? [line] : wrapText(line.split(' '), ' ', widthOf, room),
  );
  ctx.restore();
  return lines;
}

/** The caption's lines above v(t) plot rectangle `rect`, the last where drawAxes puts a
 * title; `st.captionRight` is where the widest ends (for tests). */
function drawCaption(ctx, st, rect) {
  ctx.save();
  ctx.font = TITLE_FONT;
  ctx.fillStyle = PLOT_COLORS.curve;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'bottom';
  const n = st.caption.length;
  st.captionRight = rect.x;
  st.caption.forEach((line, k) => {
    ctx.fillText(line, rect.x, rect.y - 2 - CAPTION_LINE * (n - 1 - k));
    st.captionRight = Math.max(st.captionRight, rect.x + ctx.measureText(line).width);
  });
  ctx.restore();
}

/** Paint the editor's state `st` (the curve, the knots, s(t)) into frames `st.frames`. */
function paint(ctx, st) {
  const { fv, fs } = st.frames;
  const L = bufferLayout.speed;
  drawAxes(ctx, fv);
  drawCaption(ctx, st, fv.rect);
  strokeSeries(ctx, fv, st.curve, L.Stride, L.T, L.V, PLOT_COLORS.velocity, 2);
  ctx.save();
  const { selected } = st.model;
  st.model.knots.forEach((k, i) => {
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
  strokeSeries(ctx, fs, st.curve, L.Stride, L.T, L.S, PLOT_COLORS.s, 1.5);
}

/** The form beside the plot: interpolation, preset, the selected knot's t, v and T/C/B. `ed`
 * is the editor (state, apply, emit). Returns `sync()`, which shows the model in the form. */
function createKnotForm(root, ed) {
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
  const st = ed.state;

  function sync() {
    const { interp, knots: ks, selected } = st.model;
    interpSel.value = interp;
    tcb.hidden = interp !== 'kochanek-bartels';
    const k = ks[selected];
    knotLabel.textContent = k ? `knot ${selected}:` : 'no knot selected';
    knotTv.hidden = !k;
    if (k && document.activeElement !== tIn) tIn.value = formatField(Number(k.t));
    if (k && document.activeElement !== vIn) vIn.value = formatField(Number(k.v));
    for (const [name, input] of Object.entries(tcbInputs)) {
      input.disabled = !k;
      if (k && document.activeElement !== input) input.value = k[name];
    }
  }

  // Exact values of the selected knot, typed (the text as typed when it is not a number: the
  // core says what is wrong with it).
  for (const [input, key] of [
    [tIn, 't'],
    [vIn, 'v'],
  ]) {
    input.addEventListener('change', () => {
      if (!st.model.knots[st.model.selected]) return;
      const t = input.value.trim();
      const x = Number(t);
      st.model = knots.setField(st.model, key, t !== '' && Number.isFinite(x) ? x : t);
      ed.emit();
    });
  }
  interpSel.addEventListener('change', () => {
    st.model = knots.setInterp(st.model, interpSel.value);
    sync();
    ed.emit();
  });
  for (const [name, input] of Object.entries(tcbInputs)) {
    input.addEventListener('input', () => {
      const x = parseFloat(input.value);
      if (!st.model.knots[st.model.selected] || !Number.isFinite(x)) return;
      st.model = knots.setField(st.model, name, x);
      ed.emit();
    });
  }
  presetSel.addEventListener('change', () => {
    const m = knots.applyPreset(presetSel.value, st.duration, st.curve);
    presetSel.value = '';
    if (m) ed.apply(m, 'edit');
  });
  return sync;
}

/** The pointer on the canvas: press on a knot to drag it, on the plot to add one there;
 * double-click a knot to remove it. */
function wirePointer(canvas, ed) {
  const st = ed.state;
  const local = (e) => {
    ed.fresh();
    const r = canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  };
  canvas.addEventListener('pointerdown', (e) => {
    if (e.button !== 0) return;
    const [x, y] = local(e);
    let i = knots.hitKnot(st.model.knots, st.frames.fv, x, y);
    if (i < 0) {
      const m = knots.addAt(st.model, st.frames.fv, x, y);
      if (!m) return;
      i = m.selected;
      st.model = m;
      ed.emit();
    }
    st.drag = { index: i };
    canvas.setPointerCapture(e.pointerId);
    canvas.focus();
    ed.apply(knots.select(st.model, i), 'select');
    e.preventDefault();
  });
  canvas.addEventListener('pointermove', (e) => {
    const [x, y] = local(e);
    const { fv } = st.frames;
    if (!st.drag) {
      canvas.style.cursor = knots.hitKnot(st.model.knots, fv, x, y) >= 0 ? 'grab' : 'crosshair';
      return;
    }
    st.model = knots.dragTo(st.model, st.drag.index, fv.vx(x), fv.vy(y), st.view);
    ed.sync();
    ed.redraw();
    ed.emit();
  });
  const endDrag = () => {
    if (!st.drag) return;
    st.drag = null;
    ed.rerange();
    ed.redraw();
  };
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  canvas.addEventListener('dblclick', (e) => {
    const [x, y] = local(e);
    const m = knots.remove(st.model, knots.hitKnot(st.model.knots, st.frames.fv, x, y));
    if (m) ed.apply(m, 'remove');
  });
}

/** The keyboard on the canvas (knotModel.keyEdit): [ ] select, arrows move (Shift: 5×), Insert
 * or + adds, Delete removes. */
function wireKeys(canvas, ed) {
  canvas.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const r = knots.keyEdit(ed.state.model, e.key, e.shiftKey, ed.state.view);
    if (!r) return;
    if (r.change !== 'none') ed.apply(r.model, r.change);
    e.preventDefault();
    e.stopPropagation();
  });
  if (!canvas.hasAttribute('tabindex')) canvas.tabIndex = 0;
}

/** The editor in `root` (its canvas and form); `onChange(speed)` gets every edit's profile. */
export function createSpeedEditor(root, { onChange }) {
  const canvas = root.querySelector('canvas');
  const curve = new Float64Array(0); // bufferLayout.speed rows (t, v, v̇, s), from the core
  const state = {
    model: knots.emptyModel(),
    duration: 1,
    curve,
    view: knots.viewOf([], 1, curve), // the plotted ranges: kept while a knot is dragged
    frames: null, // {fv, fs}: the plot frames for the canvas size and `view`
    drag: null, // {index}: the knot being dragged
    cursorT: 0,
    caption: [CAPTION.join(' ')], // the v(t) caption's lines (captionLines)
    captionRight: 0, // where its widest line ends
  };
  const plot = createLayeredCanvas(canvas, (ctx, w, h) => {
    state.caption = captionLines(ctx, w);
    state.frames = framesOf(w, h, state.view, state.caption.length);
    paint(ctx, state);
  });
  plot.overlay = (ctx) => {
    if (!state.frames) return;
    drawCursor(ctx, state.frames.fv, state.cursorT);
    drawCursor(ctx, state.frames.fs, state.cursorT);
  };

  const ed = {
    state,
    emit: () => onChange(knots.profileOf(state.model)),
    rerange: () => (state.view = knots.viewOf(state.model.knots, state.duration, state.curve)),
    redraw: () => plot.redraw(),
    /** The frames for the data and canvas size now (the plot paints in the next animation
     * frame: plotkit.js; a pointer or a test may come before). */
    fresh() {
      const { w, h } = plot.size;
      state.frames = framesOf(w, h, state.view, state.caption.length);
    },
    /** Take model `m`: 'select' shows the selection; 'edit' and 'remove' (which also ends a
     * drag) re-range, show and emit the profile. */
    apply(m, change) {
      state.model = m;
      if (change === 'remove') state.drag = null;
      ed.sync();
      if (change !== 'select') ed.rerange();
      ed.redraw();
      if (change !== 'select') ed.emit();
    },
    sync: () => {},
  };
  ed.sync = createKnotForm(root, ed);
  wirePointer(canvas, ed);
  wireKeys(canvas, ed);

  /** Load a profile ({interp, knots}) and the scene duration; keeps the selection if it fits. */
  function setProfile(speed, d) {
    if (state.drag) return; // the user's drag wins over a round trip
    state.model = knots.loadProfile(speed, state.model.selected);
    state.duration = d;
    ed.rerange();
    ed.sync();
    ed.redraw();
  }

  /** The core's speed curve (bufferLayout.speed rows: t, v, v̇, s) for the current profile. */
  function setCurve(data, d) {
    state.curve = data;
    state.duration = d;
    if (!state.drag) ed.rerange();
    ed.redraw();
  }

  function setTime(t) {
    state.cursorT = t;
    plot.present();
  }

  /** Client coordinates of each knot (for tests and tooling). */
  function knotClientPositions() {
    ed.fresh();
    const r = canvas.getBoundingClientRect();
    return state.model.knots.map((k) => [r.left + state.frames.fv.px(k.t), r.top + state.frames.fv.py(k.v)]);
  }

  /** For tests: the caption drawn (its lines joined by newlines), where its widest line ends
   * and the canvas's width (CSS px). */
  function captionBox() {
    return { text: state.caption.join('\n'), right: state.captionRight, width: plot.size.w };
  }

  return { setProfile, setCurve, setTime, knotClientPositions, captionBox };
}
