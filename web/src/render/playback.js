// The compositor's playback path (see compositor.js): the moving objects over the cached static
// layer, redrawing only the box they cover now and covered at the previous frame, onto the
// canvas or into a view's target P to be copied later (present).
import * as THREE from 'three';
import { layeredOf, layerUniforms, withVariants } from './variants.js';
import { screenBox, union } from './screenBox.js';
import { objectsOf } from './select.js';

/** The moving objects drawn over B's depth under the peeled layers (compositor.js), into the
 * bound target: `renderMoving(v, m, origin)`. */
function createMovingPass({ renderer, scene, camera, fillMat, fillQuad }) {
  /** B's depth (the fill quad: it ignores the camera and is drawn before every opaque object),
   * then the moving objects of `m` under the peeled layers of view `v` (their layered copies),
   * in one render into the bound target; `origin`: where the view's pixel (0, 0) is in it. */
  function renderMoving(v, m, origin) {
    fillMat.uniforms.tDepth.value = v.B.depthTexture;
    fillMat.uniforms.uOrigin.value.copy(origin);
    layerUniforms.tLayers.value = v.L.map((l) => l.texture);
    layerUniforms.uLayerOrigin.value.copy(origin);
    fillQuad.layers.mask = m.moving;
    fillQuad.visible = true;
    camera.layers.mask = m.moving;
    try {
      withVariants(objectsOf(scene, m.moving, fillQuad), layeredOf, () => renderer.render(scene, camera));
    } finally {
      fillQuad.visible = false;
    }
  }

  return renderMoving;
}

/** Playback over `kit` (drawKit.js), `targets` (targets.js) and `cache` (staticCache.js). */
export function createPlayback(kit, targets, cache) {
  const { renderer, scene, camera, overMat, copyMat } = kit;
  const renderMoving = createMovingPass(kit);
  const state = { primed: false };
  const _origin = new THREE.Vector2();

  /** The moving objects of view v multisampled into its target M (cleared to nothing) over
   * the box `mBox`. */
  function renderM(v, m, mBox) {
    const M = targets.rtOf(v, 'M', { samples: 4 });
    M.scissor.set(mBox[0], mBox[1], mBox[2] - mBox[0], mBox[3] - mBox[1]);
    M.scissorTest = true;
    renderer.setRenderTarget(M);
    kit.clearToNothing();
    renderMoving(v, m, _origin.set(0, 0));
  }

  function compositeView(i, m, r, multisample, dst, boxes) {
    const v = targets.views[i];
    const mBox = screenBox(scene, camera, m.moving, v.w, v.h);
    const all = union(mBox, screenBox(scene, camera, m.overlay, v.w, v.h));
    const damage = boxes.prevBox === undefined ? [0, 0, v.w, v.h] : union(all, boxes.prevBox);
    boxes.prevBox = all;
    if (!dst) v.synced = false; // the canvas no longer shows P
    if (!damage) return null;
    const pr = dst ? 1 : renderer.getPixelRatio();
    const scissor = ([x0, y0, x1, y1]) =>
      renderer.setScissor(r.x + x0 / pr, r.y + y0 / pr, (x1 - x0) / pr, (y1 - y0) / pr);
    const auto = renderer.autoClear;
    renderer.autoClear = false;
    if (mBox && multisample) renderM(v, m, mBox); // then M over A below
    renderer.setRenderTarget(dst);
    renderer.setViewport(r.x, r.y, r.w, r.h);
    scissor(damage);
    copyMat.uniforms.tSrc.value = v.A.texture;
    kit.drawQuad(copyMat);
    if (mBox) {
      scissor(mBox);
      _origin.set(Math.round(r.x * pr), Math.round(r.y * pr));
      if (multisample) {
        overMat.uniforms.tM.value = v.M.texture;
        overMat.uniforms.uOrigin.value.copy(_origin);
        kit.drawQuad(overMat);
      } else {
        // Not multisampled: straight onto the canvas over A, depth-tested against B there.
        renderMoving(v, m, _origin);
      }
    }
    scissor(damage);
    camera.layers.mask = m.overlay;
    renderer.render(scene, camera);
    renderer.autoClear = auto;
    return damage;
  }

  /** Playback frame of view i: moving objects over the cached static layer. Only the box of the
   * moving objects now and at the previous composite is drawn (the canvas keeps its drawing
   * buffer); after another path drew the view, all of it. The moving objects are multisampled
   * unless `multisample` is false (while playback cannot keep up). `dst`: drawn into that
   * target instead of the canvas (`r` then in its pixels: three.js scales a target's viewport
   * and scissor by 1, the canvas's by the pixel ratio), the moving objects' boxes kept in
   * `boxes`. Returns the box drawn (device pixels of the view, null for none). */
  function composite(i, m, r, multisample = true, dst = null, boxes = targets.views[i]) {
    // The world matrices once for the frame (the boxes below and the two scene renders).
    scene.updateMatrixWorld();
    camera.matrixWorldInverse.copy(camera.matrixWorld).invert();
    scene.matrixWorldAutoUpdate = false;
    try {
      return compositeView(i, m, r, multisample, dst, boxes);
    } finally {
      scene.matrixWorldAutoUpdate = true;
    }
  }

  /** View v's target P (compositeLater), scissored as the canvas is (setScissor's boxes). */
  function targetP(v) {
    const P = targets.rtOf(v, 'P', {});
    P.scissorTest = true;
    return P;
  }

  /** A playback frame of view i drawn into the view's target P instead of the canvas, for
   * present to copy later (once the GPU is nearly done): in software compositing the commit
   * of a frame that drew into the canvas waits for the GPU to finish all it was given; drawn
   * after the commit and copied in the next animation frame, the commit waits for the copy
   * only. P keeps its frame: only the box that changed is drawn and copied. */
  function compositeLater(i, m, multisample) {
    const v = targets.views[i];
    const P = targetP(v);
    // P's frame stands on the static layer of the cache's version: all of it on a new one.
    if (!v.later || v.later.version !== cache.version) v.later = { version: cache.version, damage: null };
    const d = composite(i, m, { x: 0, y: 0, w: v.w, h: v.h }, multisample, P, v.later);
    v.later.damage = union(v.later.damage, d); // until present() copies it
    renderer.setRenderTarget(null);
  }

  /** Show view i's last frame drawn by compositeLater in its rect `r`: only the box it changed,
   * if the canvas showed P before. */
  function present(i, r) {
    const v = targets.views[i];
    if (!v.P || !v.later) return; // resized (or primed) since it was drawn
    const d = v.synced ? v.later.damage : [0, 0, v.w, v.h];
    if (d) {
      const pr = renderer.getPixelRatio();
      renderer.setRenderTarget(null);
      renderer.setViewport(r.x, r.y, r.w, r.h);
      renderer.setScissor(r.x + d[0] / pr, r.y + d[1] / pr, (d[2] - d[0]) / pr, (d[3] - d[1]) / pr);
      copyMat.uniforms.tSrc.value = v.P.texture;
      kit.drawQuad(copyMat);
    }
    v.later.damage = null;
    v.synced = true; // the canvas shows P
    v.prevBox = v.later.prevBox;
  }

  /** Playback's frames, multisampled and not, drawn once into targets of the views' sizes (in
   * the canvas's formats) instead of the canvas: a first use costs software WebGL more than the
   * next frames, and on the canvas its commit waited for it. Once, as the cache's last build
   * steps (fenced): one per view and kind. */
  function primeSteps(allMasks) {
    if (state.primed) return [];
    return allMasks.flatMap((m, i) =>
      [true, false].map((multisample) => () => {
        const v = targets.views[i];
        composite(i, m, { x: 0, y: 0, w: v.w, h: v.h }, multisample, targetP(v), {}); // all of it
        delete v.later; // compositeLater draws all of P first
        state.primed ||= i === allMasks.length - 1 && !multisample;
      }),
    );
  }

  return {
    composite,
    compositeLater,
    present,
    primeSteps,
    renderMoving,
    /** Whether primeSteps drew playback's frames (tests). */
    get primed() {
      return state.primed;
    },
  };
}
