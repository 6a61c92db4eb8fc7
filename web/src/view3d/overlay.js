// The math overlay at the current frame: arrows for ∇g, ∇q, the travel tangent k (eq. 3) and
// the curvature vector c (eq. 5) at each view's sample, and a panel with their values and the
// three terms of eq. (10), p_{n+1} = p_n + vT·k + ½(vT)²·c + ½v̇T²·k, read from the core's
// frame records (layout.frame: FrameField of rust/wasm, precomputed for every frame).
import * as THREE from 'three';
import { LAYERS } from '../render/layers.js';
import { onOverlayLayer } from '../render/contract.js';
import { layout } from '../compute/layout.js';
import { formatValue as fmt } from '../base/format.js';

export const ARROW_COLORS = { gradG: 0x8c9eff, gradQ: 0x64ffda, k: 0xffffff, c: 0xff5252 };
/** The arrows: kind and its field in layout.frame. */
const KINDS = [
  ['gradG', 'GradG'],
  ['gradQ', 'GradQ'],
  ['k', 'K'],
  ['c', 'C'],
];

/** The panel's xyz triple at f[i..i+3], and its length. */
export const vec = (f, i) => `(${fmt(f[i])}, ${fmt(f[i + 1])}, ${fmt(f[i + 2])})`;
export const norm = (f, i) => fmt(Math.hypot(f[i], f[i + 1], f[i + 2]));
/** Arrow colours on the light background (theme.js). */
const LIGHT_COLORS = { gradG: 0x3949ab, gradQ: 0x00796b, k: 0x111111, c: 0xd50000 };

const _o = new THREE.Vector3();
const _v = new THREE.Vector3();

/** The math panel's cells (`[data-cell]` in `panel`) filled from frame record `f` at `i`. */
function fillPanel(cells, f, i) {
  const L = layout.frame;
  const [TERM1, TERM2, TERM3] = [L.TermV, L.TermC, L.TermA];
  cells.p.textContent = vec(f, i + L.P);
  cells.gradG.textContent = vec(f, i + L.GradG);
  cells.gradQ.textContent = vec(f, i + L.GradQ);
  cells.k.textContent = vec(f, i + L.K);
  cells.c.textContent = `${vec(f, i + L.C)}  |c| = ${norm(f, i + L.C)}`;
  cells.sigma.textContent = fmt(f[i + L.Sigma]);
  cells.v.textContent = fmt(f[i + L.V]);
  cells.vdot.textContent = fmt(f[i + L.Vdot]);
  cells.T.textContent = fmt(f[i + L.Period]);
  cells.t.textContent = fmt(f[i + L.Time]);
  cells.s.textContent = fmt(f[i + L.S]);
  cells.residual.textContent = fmt(f[i + L.Residual]);
  cells.term1.textContent = `${vec(f, i + TERM1)}  |·| = ${norm(f, i + TERM1)}`;
  cells.term2.textContent = `${vec(f, i + TERM2)}  |·| = ${norm(f, i + TERM2)}`;
  cells.term3.textContent = `${vec(f, i + TERM3)}  |·| = ${norm(f, i + TERM3)}`;
  const dx = f[i + TERM1] + f[i + TERM2] + f[i + TERM3];
  const dy = f[i + TERM1 + 1] + f[i + TERM2 + 1] + f[i + TERM3 + 1];
  const dz = f[i + TERM1 + 2] + f[i + TERM2 + 2] + f[i + TERM3 + 2];
  cells.dp.textContent = `(${fmt(dx)}, ${fmt(dy)}, ${fmt(dz)})  |Δp| = ${fmt(Math.hypot(dx, dy, dz))}`;
}

/** The panel while playing: its numbers at most every PLAYING_FILL_MS (at 24 frames a second
 * they cannot be read, and each change re-rasterises the panel, which on software WebGL costs
 * about as much as drawing the views), and not while it is scrolled out of sight. The frame
 * shown when playback stops (or the panel comes into sight) is filled at once. */
const PLAYING_FILL_MS = 250;

/** The math panel `panel`, showing frame `wanted` of `frames()` (the velocity sequence's). */
function createPanel(panel, frames) {
  const cells = {};
  for (const el of panel.querySelectorAll('[data-cell]')) cells[el.dataset.cell] = el;
  /** The frame it should show (−1: none), when it was last filled, its pending fill's timer,
   * whether it is in sight. */
  const state = { wanted: -1, lastFill: -Infinity, timer: 0, inSight: true };
  new IntersectionObserver((entries) => {
    state.inSight = entries[entries.length - 1].isIntersecting;
    if (state.inSight) fillWanted();
  }).observe(panel);

  function fillWanted() {
    clearTimeout(state.timer);
    state.timer = 0;
    const stride = layout.frame?.Stride ?? Infinity;
    const f = frames();
    const n = state.wanted;
    if (n < 0 || !f || (n + 1) * stride > f.length || panel.open === false) return;
    fillPanel(cells, f, n * stride);
    state.lastFill = performance.now();
  }

  /** Show frame n (throttled while `playing`). */
  function show(n, playing) {
    state.wanted = n;
    if (!playing) return fillWanted();
    if (!state.inSight || state.timer) return;
    const wait = state.lastFill + PLAYING_FILL_MS - performance.now();
    if (wait <= 0) fillWanted();
    else state.timer = setTimeout(fillWanted, wait);
  }
  return { show };
}

/** The arrows of both views in `scene` and the math panel `panel`. */
export function createOverlay(scene, panel) {
  // One set of four arrows per view (layer).
  const sets = LAYERS.map((layer) =>
    KINDS.map(([kind]) => {
      const a = new THREE.ArrowHelper(_v.set(1, 0, 0), _o, 1, ARROW_COLORS[kind]);
      onOverlayLayer(a, layer); // drawn last, over everything
      a.traverse((o) => (o.renderOrder = 10));
      a.visible = false;
      scene.add(a);
      return a;
    }),
  );
  /** Both sequences' frame records, the arrows' length, whether they are shown, and the kinds
   * not drawn (the tour shows some arrows only). */
  const state = { frames: [null, null], length: 0.3, enabled: true, hidden: new Set() };
  const panelView = createPanel(panel, () => state.frames[1]);

  /** Per-frame data of both sequences (Float64Array, layout.frame.Stride floats per frame). */
  function setFrames(linearFrames, velocityFrames, sceneRadius) {
    state.frames = [linearFrames, velocityFrames];
    state.length = sceneRadius * 0.3;
  }

  function placeArrows(set, f, i) {
    const length = state.length;
    _o.fromArray(f, i + layout.frame.P);
    for (let j = 0; j < KINDS.length; j++) {
      const a = set[j];
      _v.fromArray(f, i + layout.frame[KINDS[j][1]]);
      const m = _v.length();
      a.visible = state.enabled && !state.hidden.has(KINDS[j][0]) && m > 1e-12 && Number.isFinite(m);
      if (!a.visible) continue;
      // Directions at a common length; c shrinks for gentle curvature: |c|·L ≪ 1 gives a
      // short arrow, a tight turn one of full length.
      const len = KINDS[j][0] === 'c' ? length * Math.tanh(m * length) : length;
      a.position.copy(_o);
      a.setDirection(_v.multiplyScalar(1 / m));
      a.setLength(len, Math.min(len * 0.3, length * 0.12), Math.min(len * 0.15, length * 0.06));
    }
  }

  /** Show frame n: arrows in both views, the panel for the velocity sequence (throttled while
   * `playing`, see createPanel). */
  function show(n, { playing = false } = {}) {
    const stride = layout.frame?.Stride ?? Infinity;
    for (let v = 0; v < 2; v++) {
      const f = state.frames[v];
      if (!f || (n + 1) * stride > f.length) {
        for (const a of sets[v]) a.visible = false;
        continue;
      }
      placeArrows(sets[v], f, n * stride);
    }
    panelView.show(n, playing);
  }

  /** Colours for a light (true) or dark background. */
  function setPalette(light) {
    for (const set of sets)
      set.forEach((a, j) => a.setColor((light ? LIGHT_COLORS : ARROW_COLORS)[KINDS[j][0]]));
  }

  return {
    setFrames,
    show,
    setPalette,
    /** Draw only some arrows: a list of kinds (gradG, gradQ, k, c), or null for all. */
    only(kinds) {
      state.hidden = new Set(kinds ? KINDS.map(([k]) => k).filter((k) => !kinds.includes(k)) : []);
    },
    set enabled(v) {
      state.enabled = v;
      if (!v) for (const set of sets) for (const a of set) a.visible = false;
    },
  };
}
