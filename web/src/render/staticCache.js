// The compositor's static cache (see compositor.js): per view A (the static scene,
// multisampled), B (the static opaque depth) and L₁…L₄ (the glass layers depth-peeled in front
// of B), built in steps (one per idle animation frame) for one static state at a time.
import { PEELS } from './shaders.js';
import { peelOf, peelUniforms, withVariants } from './variants.js';
import { glassObjects } from './select.js';

/**
 * The cache over `kit` (drawKit.js) and `targets` (targets.js). `hooks.extraSteps(allMasks)`:
 * steps run after the views' own (playback's priming); `hooks.onStart(allMasks)`: called when a
 * build starts (warm-up of playback's programs).
 */
export function createStaticCache(kit, targets, hooks) {
  const { renderer, scene } = kit;
  /** The static state built (`version`) and the steps left (null: none, complete if built). */
  const state = { version: -1, steps: null };

  /** Render A, noting the order in which the transparent objects are drawn (their ranks). */
  function renderA(v, m) {
    const glass = glassObjects(scene, m.glass);
    v.ranks = new Map();
    const hooked = glass.map((o) => {
      const before = o.onBeforeRender;
      o.onBeforeRender = (...args) => {
        if (!v.ranks.has(o)) v.ranks.set(o, v.ranks.size);
        before.apply(o, args);
      };
      return [o, before];
    });
    try {
      kit.renderInto(targets.rtOf(v, 'A', { samples: 4 }), m.static);
    } finally {
      for (const [o, before] of hooked) o.onBeforeRender = before;
    }
  }

  /** Run `fn` with the transparent objects of `glassMask` drawn by their peeling copies, ranked
   * as view `v` drew them into A. */
  function withPeelMaterials(v, glassMask, fn) {
    const peel = (mat, o) => {
      const p = peelOf(mat);
      p.userData.rank.value = v.ranks.get(o) ?? 0;
      return p;
    };
    withVariants(glassObjects(scene, glassMask), peel, fn);
  }

  /** Peeled layer k of view v: the nearest glass fragment behind layer k − 1 (or B's depth). */
  function peelStep(v, m, k) {
    targets.rtOf(v.L, k, { float: true }, v.w, v.h);
    peelUniforms.tPeelOpaque.value = v.B.depthTexture;
    peelUniforms.uPeelFirst.value = k === 0;
    peelUniforms.tPeelPrev.value = k > 0 ? v.L[k - 1].texture : v.B.depthTexture;
    withPeelMaterials(v, m.glass, () => kit.renderInto(v.L[k], m.glass, { transparentClear: true }));
  }

  /** The build steps for the views' masks, as functions. */
  function steps(allMasks) {
    const out = [];
    allMasks.forEach((m, i) => {
      const v = targets.views[i];
      out.push(() => renderA(v, m));
      out.push(() => kit.renderInto(targets.rtOf(v, 'B', { depth: true }), m.opaque));
      for (let k = 0; k < PEELS; k++) out.push(() => peelStep(v, m, k));
    });
    out.push(...hooks.extraSteps(allMasks));
    return out;
  }

  /** One build step of the cache for static state `version`; true when the cache is complete. */
  function buildStep(version, allMasks) {
    if (state.version === version && state.steps === null) return true;
    if (state.version !== version || !state.steps) {
      state.version = version;
      state.steps = steps(allMasks);
      hooks.onStart(allMasks);
    }
    state.steps.shift()();
    renderer.setRenderTarget(null);
    if (state.steps.length === 0) state.steps = null;
    return state.steps === null;
  }

  return {
    buildStep,
    withPeelMaterials,
    /** Whether the cache is complete for static state `version`. */
    ready: (version) => state.version === version && state.steps === null,
    /** The static state the cache is (being) built for. */
    get version() {
      return state.version;
    },
    /** Drop the cache (built again by the next steps). */
    invalidate() {
      state.version = -1;
      state.steps = null;
    },
  };
}
