// How the views reach the screen (frameScheduler.js decides when): three render paths over offscreen
// targets, so that software WebGL (SwiftShader, no GPU) stays fluid.
//
// - full(i): the whole scene of view i, 4× multisampled, copied to the canvas: the frame at rest,
//   the same pixels as a direct render.
// - fast(i, s): the whole scene without multisampling at s × the resolution, scaled up: while
//   the camera moves or new results arrive in quick succession (a slider drag); and the page's
//   first frame, without the transparent objects and arrows.
// - composite(i): playback. Only the moving objects (arms, current markers: layer movingLayer;
//   the arrows: overlayLayer) are drawn; the static layer comes from a cache built once per
//   camera/scene/display change (build steps, one per animation frame when idle):
//     A  the static scene (opaque and transparent), multisampled: what the view shows where no
//        moving object is;
//     B  the depth of the static opaque objects: moving objects are depth-tested against it;
//     L₁…L₄ the transparent static objects (the surfaces, ghosts: glassLayer) depth-peeled in
//        front of B: colour, alpha, depth and draw rank of the 1st … 4th nearest transparent
//        fragment, in one float texel per layer (colour packed as a 24-bit integer, exact in a
//        float; the rank: the object's place in A's transparent draw order, ×2, +1 for a front
//        face, as three.js draws a double-sided transparent object's back faces first).
//   Per frame, A is copied over the box the moving objects cover now and covered at the previous
//   frame (the canvas keeps its drawing buffer); the moving objects are drawn over B's depth by
//   copies of their materials that blend the peeled layers nearer than the fragment over its
//   colour, in their draw order (at most 4 are kept; variants.js layeredOf): multisampled into
//   M, then M over A by its coverage; while playback lags not multisampled, straight
//   onto the canvas with B's depth filled in there. The arrows are drawn last, as in a full
//   render (they ignore depth). The surfaces over an arm behind them are blended as in a full
//   render (except the order of two fragments of one object and face at one pixel, e.g. a torus
//   seen edge-on, taken far to near), and a frame costs a few textured quads and the moving
//   objects' triangles instead of the surfaces' triangles.
//
// The units: drawKit.js (the quad, its materials and the moves every path makes), targets.js
// (the views' targets), staticCache.js (A, B, L), playback.js (composite), compositorWarm.js
// (when programs and render states are made).
import { createDrawKit } from './drawKit.js';
import { createViewTargets } from './targets.js';
import { createStaticCache } from './staticCache.js';
import { createPlayback } from './playback.js';
import { createCompositorWarm } from './compositorWarm.js';
import { glassObjects, fastObjects } from './select.js';
import { swapFast } from './contract.js';

/** The compositor of `scene` seen by `camera` through `renderer` (whose canvas keeps its drawing
 * buffer: playback redraws only what changed). Views are numbered; each call takes the view's
 * masks `m` (layers.js masks) and its rect `r` on the canvas (canvas pixels, GL origin). */
export function createCompositor(renderer, scene, camera) {
  const kit = createDrawKit(renderer, scene, camera);
  const targets = createViewTargets();
  const hooks = {
    extraSteps: (allMasks) => playback.primeSteps(allMasks),
    onStart: (allMasks) => warmer.warmPlayback(allMasks),
  };
  const cache = createStaticCache(kit, targets, hooks);
  const playback = createPlayback(kit, targets, cache);
  const warmer = createCompositorWarm(kit, targets, cache, playback);

  /** The whole of view i at full quality; `later`: into its target only (present() shows it). */
  function full(i, m, r, later = false) {
    const v = targets.views[i];
    delete v.prevBox;
    v.synced = false;
    const rt = targets.rtOf(v, 'full', { samples: 4 });
    kit.renderInto(rt, m.full);
    if (!later) kit.toCanvas(rt, r);
  }

  /** The whole of view i (its `key` masks: 'first', the page's first frame, leaves out the
   * transparent objects and the arrows), not multisampled, at `scale` of the resolution. */
  function fast(i, m, r, scale, key = 'full') {
    const v = targets.views[i];
    delete v.prevBox;
    v.synced = false;
    const w = Math.max(1, Math.round(v.w * scale));
    const h = Math.max(1, Math.round(v.h * scale));
    const rt = targets.rtOf(v, 'fast', { linear: true }, w, h);
    // Double-sided transparent surfaces in one pass instead of two (back faces, then front
    // faces): half their triangles, a slightly different blend where a surface overlaps itself.
    const glass = glassObjects(scene, m.glass).filter((o) => !o.material.forceSinglePass);
    for (const o of glass) o.material.forceSinglePass = true;
    // Objects with a coarser geometry for fast frames (contract.js markFast: the surfaces'
    // coarse meshes, coarser marker spheres) draw it: software WebGL pays per triangle.
    const swapped = fastObjects(scene, m.full);
    swapFast(swapped);
    try {
      kit.renderInto(rt, m[key]);
    } finally {
      for (const o of glass) o.material.forceSinglePass = false;
      swapFast(swapped);
    }
    kit.toCanvas(rt, r);
  }

  /** Show view i's last frame drawn `later` in its rect `r`: by full() (`mode` 'full') or by
   * compositeLater() ('composite': only the box it changed, if the canvas showed P before). */
  function present(i, mode, r) {
    if (mode === 'composite') return playback.present(i, r);
    const v = targets.views[i];
    if (v[mode]) kit.toCanvas(v[mode], r);
  }

  function dispose() {
    targets.dispose();
    cache.invalidate();
  }

  return {
    ...warmer,
    /** The views' sizes in device pixels (width, height each): targets and cache made anew
     * when they change. */
    resize(sizes) {
      if (targets.resize(sizes)) cache.invalidate();
    },
    full,
    fast,
    present,
    composite: playback.composite,
    compositeLater: playback.compositeLater,
    buildStep: cache.buildStep,
    ready: cache.ready,
    dispose,
    /** Whether playback's frames were primed (tests). */
    get primed() {
      return playback.primed;
    },
    invalidate: cache.invalidate,
    set clearColor(hex) {
      kit.clear.hex = hex;
    },
  };
}
