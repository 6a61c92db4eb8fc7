// When the compositor's programs and render states are made (warmup.js says how): the first
// frame's before the first scene, the rest of the first complete frame once it is shown, full
// frames' after that, and what playback and the static cache need once the first full frame
// is drawn. Each once.
import * as THREE from 'three';
import { layeredOf, withVariants } from './variants.js';
import { warmKinds, warmOnCanvas } from './warmup.js';
import { allOf } from './layers.js';
import { isWarmLater } from './contract.js';
import { objectsOf } from './select.js';
import { target } from './targets.js';

/** Kinds made at start-up (the others: warmPlayback). */
const early = (o) => !isWarmLater(o);

/** The warm-up over `kit` (drawKit.js), `targets`, `cache` (staticCache.js) and `playback`. */
export function createCompositorWarm(kit, targets, cache, playback) {
  const { renderer, scene, camera, ortho, quad, copyMat, fillMat, fillQuad, overMat } = kit;
  const state = { full: false, playback: false };

  /** Start compiling the shaders of the objects under the views' `key` masks ('first': what
   * the page's first frame draws, 'full': all) and the copy quad's, without waiting for them:
   * the GPU process compiles while this thread goes on (warm then finds them linked). */
  function compile(allMasks, key = 'full') {
    const keep = camera.layers.mask;
    camera.layers.mask = allOf(allMasks, key);
    renderer.compile(scene, camera);
    camera.layers.mask = keep;
    renderer.compile(new THREE.Mesh(quad.geometry, copyMat), ortho);
  }

  /** warmup.js warmKinds for the kinds of `keep`, in the formats of `path`'s frames. */
  function warmPath(keep, path) {
    const fast = path === 'fast';
    warmKinds(renderer, scene, (o) => o !== fillQuad && keep(o), {
      makeTarget: () => (fast ? target(1, 1, { linear: true }) : target(1, 1, { samples: 4 })),
      render: kit.renderInto,
      copy: (rt, texture) => {
        renderer.setRenderTarget(rt);
        copyMat.uniforms.tSrc.value = texture;
        kit.drawQuad(copyMat);
      },
      singlePass: fast, // as fast frames draw double-sided glass (compositor.js fast)
    });
  }

  /** Make the render states of the page's first frame (fast, the curve, markers and arms only,
   * 'first' masks) before any object has vertices, while the worker computes the first scene:
   * the first frame then finds its programs and pipelines made. Kinds only some scenes draw
   * (contract.js warmLater) are left to warmPlayback. The canvas is not drawn into: in software
   * compositing the page's next commit would read it back, waiting for all this. Waits for the
   * GPU process to link the programs (three.js reads their uniforms); the pipelines are made
   * after it returns. */
  function warm(allMasks) {
    const first = allOf(allMasks, 'first');
    warmPath((o) => early(o) && (o.layers.mask & first) !== 0, 'fast');
  }

  /** The rest of the first complete frame's programs and render states (the surfaces, the
   * arrows): called once the first frame is shown (queued before, its commit waited for them). */
  function warmRest(allMasks) {
    compile(allMasks, 'full');
    const first = allOf(allMasks, 'first');
    warmPath((o) => early(o) && (o.layers.mask & first) === 0, 'fast');
  }

  /** The same for full frames (multisampled), once: called when the first complete frame is
   * shown. */
  function warmFull() {
    if (state.full) return;
    state.full = true;
    warmPath(early, 'full');
  }

  /** The programs' first use and the render states of playback, on one pixel: the moving
   * objects into a target of one pixel in M's formats and onto the canvas (behind a depth of 0
   * there: nothing drawn), the arrows into one in the canvas's, M over A with nothing covered;
   * then the kinds the start-up left out (a later scene may draw them). */
  function firstUse(allMasks) {
    if (!targets.views[0]) return;
    const none = { B: { depthTexture: null }, L: [] };
    const masks = { moving: allOf(allMasks, 'moving') };
    const origin = new THREE.Vector2();
    const rt = target(1, 1, { samples: 4 });
    renderer.setRenderTarget(rt);
    renderer.clear();
    const auto = renderer.autoClear;
    renderer.autoClear = false;
    playback.renderMoving(none, masks, origin);
    renderer.setRenderTarget(null);
    renderer.setViewport(0, 0, 1, 1);
    renderer.setScissor(0, 0, 1, 1);
    playback.renderMoving(none, masks, origin);
    overMat.uniforms.tM.value = null; // nothing covered: every fragment is discarded
    kit.drawQuad(overMat);
    renderer.autoClear = auto;
    rt.dispose();
    const overlay = allOf(allMasks, 'overlay');
    warmOnCanvas(renderer, scene, camera, (o) => (o.layers.mask & overlay) !== 0);
    warmPath(isWarmLater, 'full');
  }

  /** Start compiling what the static cache and playback need and the first frame does not: the
   * peeling copies of the transparent materials, the moving objects' layered copies and
   * playback's quads. Called once the first full frame is drawn: software WebGL compiles on the
   * thread that draws, so before the first frame they would delay it, and compiled by the
   * cache's first build step itself they made a long task. Without KHR_parallel_shader_compile
   * (SwiftShader has none) the compile goes on in the GPU process; their first use (firstUse,
   * half a second later: made by the first composite, it waited behind the frames queued
   * before it) finds it done, and the cache is built a second after the last change at least
   * (frameScheduler.js CACHE_IDLE_MS). */
  function warmPlayback(allMasks) {
    if (state.playback) return;
    state.playback = true;
    const quads = new THREE.Scene();
    for (const mat of [fillMat, overMat]) quads.add(new THREE.Mesh(quad.geometry, mat));
    renderer.compile(quads, ortho);
    cache.withPeelMaterials({ ranks: new Map() }, allOf(allMasks, 'glass'), () =>
      renderer.compile(scene, camera),
    );
    const moving = allOf(allMasks, 'moving');
    withVariants(objectsOf(scene, moving, fillQuad), layeredOf, () => renderer.compile(scene, camera));
    setTimeout(() => firstUse(allMasks), 500);
  }

  return { compile, warm, warmRest, warmFull, warmPlayback };
}
