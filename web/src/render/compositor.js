// How the views reach the screen (views.js decides when): three render paths over offscreen
// targets, so that software WebGL (SwiftShader, no GPU) stays fluid.
//
// - full(i): the whole scene of view i, 4× multisampled, copied to the canvas: the frame at rest,
//   the same pixels as a direct render.
// - fast(i, s): the whole scene without multisampling at s × the resolution, scaled up: while
//   the camera moves or new results arrive in quick succession (a slider drag); and the page's
//   first frame, without the transparent objects and arrows (views.js).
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
//   M, then M over A by its coverage; while playback lags (views.js) not multisampled, straight
//   onto the canvas with B's depth filled in there. The arrows are drawn last, as in a full
//   render (they ignore depth). The surfaces over an arm behind them are blended as in a full
//   render (except the order of two fragments of one object and face at one pixel, e.g. a torus
//   seen edge-on, taken far to near), and a frame costs a few textured quads and the moving
//   objects' triangles instead of the surfaces' triangles.
//
// Render targets hold the colour exactly as the canvas would (sRGB-encoded bytes, blending in
// that space): three.js writes a render target's colour in linear space unless it is an XR
// target, whose texture colour space it writes; the targets are flagged so, with an RGBA8
// format (no sRGB decoding on write or read).
import * as THREE from 'three';
import { PEELS, QUAD_VERTEX, COPY, DEPTH_FILL, OVER } from './shaders.js';
import { peelOf, peelUniforms, layeredOf, layerUniforms, withVariants } from './variants.js';
import { warmKinds, warmOnCanvas } from './warmup.js';
import { screenBox, union } from './screenBox.js';
import { allOf } from './layers.js';

const CLEAR_NONE = new THREE.Color(0, 0, 0);

function target(w, h, { samples = 0, depth = false, linear = false, float = false } = {}) {
  const filter = linear ? THREE.LinearFilter : THREE.NearestFilter;
  const rt = new THREE.WebGLRenderTarget(w, h, {
    samples,
    minFilter: filter,
    magFilter: filter,
    depthBuffer: true,
    type: float ? THREE.FloatType : THREE.UnsignedByteType,
    depthTexture: depth ? new THREE.DepthTexture(w, h, THREE.FloatType) : null,
  });
  rt.isXRRenderTarget = true; // see the header: colour written as the canvas holds it
  rt.texture.colorSpace = THREE.SRGBColorSpace;
  rt.texture.internalFormat = float ? 'RGBA32F' : 'RGBA8';
  return rt;
}

function quadMaterial(fragmentShader, uniforms, extra = {}) {
  return new THREE.ShaderMaterial({
    uniforms,
    vertexShader: QUAD_VERTEX,
    fragmentShader,
    depthTest: false,
    depthWrite: false,
    ...extra,
  });
}

export function createCompositor(renderer, scene, camera) {
  const ortho = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);
  const quad = new THREE.Mesh(new THREE.PlaneGeometry(2, 2));
  quad.frustumCulled = false;
  const copyMat = quadMaterial(COPY, { tSrc: { value: null } });
  const fillMat = quadMaterial(
    DEPTH_FILL,
    { tDepth: { value: null }, uOrigin: { value: new THREE.Vector2() } },
    { depthTest: true, depthWrite: true, depthFunc: THREE.AlwaysDepth, colorWrite: false },
  );
  const fillQuad = new THREE.Mesh(quad.geometry, fillMat);
  fillQuad.frustumCulled = false;
  fillQuad.renderOrder = -1e9;
  fillQuad.visible = false;
  scene.add(fillQuad);
  const overMat = quadMaterial(
    OVER,
    { tM: { value: null }, uOrigin: { value: new THREE.Vector2() } },
    { transparent: true, blending: THREE.NormalBlending },
  );

  // Per view: {w, h, full, fast, A, B, L[], M}; built lazily at the view's size in device px.
  let views = [];
  let clearHex = 0x000000;
  const cache = { version: -1, steps: null };

  function drawQuad(material) {
    quad.material = material;
    const auto = renderer.autoClear;
    renderer.autoClear = false;
    renderer.render(quad, ortho);
    renderer.autoClear = auto;
  }

  function dispose() {
    for (const v of views)
      for (const rt of [v.full, v.fast, v.A, v.B, v.M, v.P, ...v.L]) {
        rt?.depthTexture?.dispose();
        rt?.dispose();
      }
    views = [];
    cache.version = -1;
    cache.steps = null;
  }

  /** The views' sizes in device pixels (width, height each). */
  function resize(sizes) {
    if (views.length === sizes.length && views.every((v, i) => v.w === sizes[i][0] && v.h === sizes[i][1]))
      return;
    dispose();
    views = sizes.map(([w, h]) => ({
      w,
      h,
      full: null,
      fast: null,
      A: null,
      B: null,
      M: null,
      P: null, // playback frames drawn later (compositeLater)
      L: [],
    }));
  }

  const rtOf = (v, key, opts, w = v.w, h = v.h) => {
    if (!v[key] || v[key].width !== w || v[key].height !== h) {
      v[key]?.depthTexture?.dispose();
      v[key]?.dispose();
      v[key] = target(w, h, opts);
    }
    return v[key];
  };

  /** Render `layersMask` of the scene into `rt`, cleared to the clear colour (or to nothing). */
  function renderInto(rt, layersMask, { transparentClear = false } = {}) {
    renderer.setRenderTarget(rt);
    if (transparentClear) renderer.setClearColor(CLEAR_NONE, 0);
    renderer.clear();
    camera.layers.mask = layersMask;
    const auto = renderer.autoClear;
    renderer.autoClear = false;
    renderer.render(scene, camera);
    renderer.autoClear = auto;
    if (transparentClear) renderer.setClearColor(clearHex, 1);
  }

  /** Copy `rt`'s colour into view rect `r` (canvas pixels, GL origin) of the canvas. */
  function toCanvas(rt, r) {
    renderer.setRenderTarget(null);
    renderer.setViewport(r.x, r.y, r.w, r.h);
    renderer.setScissor(r.x, r.y, r.w, r.h);
    copyMat.uniforms.tSrc.value = rt.texture;
    drawQuad(copyMat);
  }

  /** The whole of view i at full quality; `later`: into its target only (present() shows it). */
  function full(i, m, r, later = false) {
    const v = views[i];
    delete v.prevBox;
    v.synced = false;
    const rt = rtOf(v, 'full', { samples: 4 });
    renderInto(rt, m.full);
    if (!later) toCanvas(rt, r);
  }

  /** Show view i's last frame drawn `later` in its rect `r`: by full() (`mode` 'full') or by
   * compositeLater() ('composite': only the box it changed, if the canvas showed P before). */
  function present(i, mode, r) {
    const v = views[i];
    if (mode !== 'composite') {
      if (v[mode]) toCanvas(v[mode], r);
      return;
    }
    if (!v.P || !v.later) return; // resized (or primed) since it was drawn
    const d = v.synced ? v.later.damage : [0, 0, v.w, v.h];
    if (d) {
      const pr = renderer.getPixelRatio();
      renderer.setRenderTarget(null);
      renderer.setViewport(r.x, r.y, r.w, r.h);
      renderer.setScissor(r.x + d[0] / pr, r.y + d[1] / pr, (d[2] - d[0]) / pr, (d[3] - d[1]) / pr);
      copyMat.uniforms.tSrc.value = v.P.texture;
      drawQuad(copyMat);
    }
    v.later.damage = null;
    v.synced = true; // the canvas shows P
    v.prevBox = v.later.prevBox;
  }

  /** The whole of view i (its `key` masks: 'first', the page's first frame, leaves out the
   * transparent objects and the arrows), not multisampled, at `scale` of the resolution. */
  function fast(i, m, r, scale, key = 'full') {
    const v = views[i];
    delete v.prevBox;
    v.synced = false;
    const w = Math.max(1, Math.round(v.w * scale));
    const h = Math.max(1, Math.round(v.h * scale));
    const rt = rtOf(v, 'fast', { linear: true }, w, h);
    // Double-sided transparent surfaces in one pass instead of two (back faces, then front
    // faces): half their triangles, a slightly different blend where a surface overlaps itself.
    const glass = glassObjects(m.glass).filter((o) => !o.material.forceSinglePass);
    for (const o of glass) o.material.forceSinglePass = true;
    // Objects with a coarser geometry for fast frames (userData.fastGeometry: the surfaces'
    // coarse meshes, coarser marker spheres) draw it: software WebGL pays per triangle (a fast
    // frame of the default scene: 72,000 triangles, 70 ms at a third of the resolution).
    const swapped = fastObjects(m.full);
    for (const o of swapped) [o.geometry, o.userData.fastGeometry] = [o.userData.fastGeometry, o.geometry];
    try {
      renderInto(rt, m[key]);
    } finally {
      for (const o of glass) o.material.forceSinglePass = false;
      for (const o of swapped) [o.geometry, o.userData.fastGeometry] = [o.userData.fastGeometry, o.geometry];
    }
    toCanvas(rt, r);
  }

  /** The visible objects under `mask` that have a fast geometry. */
  function fastObjects(mask) {
    const out = [];
    const test = new THREE.Layers();
    test.mask = mask;
    scene.traverseVisible((o) => {
      if (o.userData.fastGeometry && o.layers.test(test)) out.push(o);
    });
    return out;
  }

  // ---- the static cache ----------------------------------------------------------------------

  function glassObjects(glassMask) {
    const out = [];
    const test = new THREE.Layers();
    test.mask = glassMask;
    scene.traverse((o) => {
      if ((o.isMesh || o.isInstancedMesh) && o.layers.test(test) && o.material?.transparent) out.push(o);
    });
    return out;
  }

  /** Render A, noting the order in which the transparent objects are drawn. */
  function renderA(v, m) {
    const glass = glassObjects(m.glass);
    v.ranks = new Map();
    const hooks = glass.map((o) => {
      const before = o.onBeforeRender;
      o.onBeforeRender = (...args) => {
        if (!v.ranks.has(o)) v.ranks.set(o, v.ranks.size);
        before.apply(o, args);
      };
      return [o, before];
    });
    try {
      renderInto(rtOf(v, 'A', { samples: 4 }), m.static);
    } finally {
      for (const [o, before] of hooks) o.onBeforeRender = before;
    }
  }

  /** Run `fn` with the transparent objects of `glassMask` drawn by their peeling copies. */
  function withPeelMaterials(v, glassMask, fn) {
    const peel = (mat, o) => {
      const p = peelOf(mat);
      p.userData.rank.value = v.ranks.get(o) ?? 0;
      return p;
    };
    withVariants(glassObjects(glassMask), peel, fn);
  }

  /** The cache's build steps for the views' masks, as functions. */
  function steps(allMasks) {
    const out = [];
    allMasks.forEach((m, i) => {
      const v = views[i];
      out.push(() => renderA(v, m));
      out.push(() => renderInto(rtOf(v, 'B', { depth: true }), m.opaque));
      for (let k = 0; k < PEELS; k++) {
        out.push(() => {
          rtOf(v.L, k, { float: true }, v.w, v.h);
          peelUniforms.tPeelOpaque.value = v.B.depthTexture;
          peelUniforms.uPeelFirst.value = k === 0;
          peelUniforms.tPeelPrev.value = k > 0 ? v.L[k - 1].texture : v.B.depthTexture;
          withPeelMaterials(v, m.glass, () => renderInto(v.L[k], m.glass, { transparentClear: true }));
        });
      }
    });
    out.push(...primeSteps(allMasks));
    return out;
  }

  /** One build step of the cache for scene state `version`; true when the cache is complete. */
  function buildStep(version, allMasks) {
    if (cache.version === version && cache.steps === null) return true;
    if (cache.version !== version || !cache.steps) {
      cache.version = version;
      cache.steps = steps(allMasks);
      warmPlayback(allMasks);
    }
    cache.steps.shift()();
    renderer.setRenderTarget(null);
    if (cache.steps.length === 0) cache.steps = null;
    return cache.steps === null;
  }

  const ready = (version) => cache.version === version && cache.steps === null;

  /** Playback frame of view i: moving objects over the cached static layer. Only the box of the
   * moving objects now and at the previous composite is drawn (the canvas keeps its drawing
   * buffer); after another path drew the view, all of it. The moving objects are multisampled
   * unless `multisample` is false (views.js: while playback cannot keep up). `dst`: drawn into
   * that target instead of the canvas (`r` then in its pixels: three.js scales a target's
   * viewport and scissor by 1, the canvas's by the pixel ratio), the moving objects' boxes kept
   * in `boxes`. Returns the box drawn (device pixels of the view, null for none). */
  function composite(i, m, r, multisample = true, dst = null, boxes = views[i]) {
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
    const P = rtOf(v, 'P', {});
    P.scissorTest = true;
    return P;
  }

  /** A playback frame of view i drawn into the view's target P instead of the canvas, for
   * present(i, 'composite') to copy to it later (views.js: once the GPU is nearly done). In
   * software compositing the commit of a frame that drew into the canvas waits for the GPU to
   * finish all it was given: the 100,001-frame scene's composite (~16 ms of SwiftShader) made
   * its playback frames tasks of 35–67 ms on a main thread 1.5× slower (bench/heavy.mjs
   * --slowdown 1.5); drawn after the commit and copied in the next animation frame, the commit
   * waits for the copy only. P keeps its frame: only the box that changed is drawn and copied. */
  function compositeLater(i, m, multisample) {
    const v = views[i];
    const P = targetP(v);
    // P's frame stands on the static layer of the cache's version: all of it on a new one.
    if (!v.later || v.later.version !== cache.version) v.later = { version: cache.version, damage: null };
    const d = composite(i, m, { x: 0, y: 0, w: v.w, h: v.h }, multisample, P, v.later);
    v.later.damage = union(v.later.damage, d); // until present() copies it
    renderer.setRenderTarget(null);
  }

  /** Playback's frames, multisampled and not, drawn once into targets of the views' sizes (in
   * the canvas's formats) instead of the canvas: the page's first playback frame cost
   * SwiftShader 35–75 ms more than the next (a first use; afterwards a new scene's first
   * playback frame costs what the next ones do), and on the canvas its commit waited for it.
   * Once, as the cache's last build steps (fenced): one per view and kind (all four in one
   * step took 46 ms of a 1.5× slower main thread). */
  let primed = false;
  function primeSteps(allMasks) {
    if (primed) return [];
    return allMasks.flatMap((m, i) =>
      [true, false].map((multisample) => () => {
        const v = views[i];
        composite(i, m, { x: 0, y: 0, w: v.w, h: v.h }, multisample, targetP(v), {}); // all of it
        delete v.later; // compositeLater draws all of P first
        primed ||= i === allMasks.length - 1 && !multisample;
      }),
    );
  }

  /** The objects of `layersMask` with a material (the fill quad aside). */
  const _test = new THREE.Layers();
  function objectsOf(layersMask) {
    const out = [];
    _test.mask = layersMask;
    scene.traverse((o) => {
      if (o.material && o !== fillQuad && o.layers.test(_test)) out.push(o);
    });
    return out;
  }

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
      withVariants(objectsOf(m.moving), layeredOf, () => renderer.render(scene, camera));
    } finally {
      fillQuad.visible = false;
    }
  }

  const _origin = new THREE.Vector2();
  function compositeView(i, m, r, multisample, dst, boxes) {
    const v = views[i];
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
    if (mBox && multisample) {
      // Multisampled: into M (cleared to nothing), then M over A.
      const M = rtOf(v, 'M', { samples: 4 });
      M.scissor.set(mBox[0], mBox[1], mBox[2] - mBox[0], mBox[3] - mBox[1]);
      M.scissorTest = true;
      renderer.setRenderTarget(M);
      renderer.setClearColor(CLEAR_NONE, 0);
      renderer.clear();
      renderer.setClearColor(clearHex, 1);
      renderMoving(v, m, _origin.set(0, 0));
    }
    renderer.setRenderTarget(dst);
    renderer.setViewport(r.x, r.y, r.w, r.h);
    scissor(damage);
    copyMat.uniforms.tSrc.value = v.A.texture;
    drawQuad(copyMat);
    if (mBox) {
      scissor(mBox);
      _origin.set(Math.round(r.x * pr), Math.round(r.y * pr));
      if (multisample) {
        overMat.uniforms.tM.value = v.M.texture;
        overMat.uniforms.uOrigin.value.copy(_origin);
        drawQuad(overMat);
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
      render: renderInto,
      copy: (rt, texture) => {
        renderer.setRenderTarget(rt);
        copyMat.uniforms.tSrc.value = texture;
        drawQuad(copyMat);
      },
      singlePass: fast, // as fast frames draw double-sided glass (see fast)
    });
  }

  /** Kinds made at start-up (the others: warmPlayback). */
  const early = (o) => !o.userData.warmLater;

  /** Make the render states of the page's first frame (views.js: fast, the curve, markers and
   * arms only, 'first' masks) before any object has vertices, while the worker computes the
   * first scene (views.js prepare): the first frame then finds its programs and pipelines made.
   * Kinds only some scenes draw (`userData.warmLater`: ghosts, singular points) are left to
   * warmPlayback. The canvas is not drawn into: in software compositing the page's next commit
   * would read it back, waiting for all this. Waits for the GPU process to link the programs
   * (three.js reads their uniforms); the pipelines are made after it returns. */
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
  let fullWarm = false;
  function warmFull() {
    if (fullWarm) return;
    fullWarm = true;
    warmPath(early, 'full');
  }

  /** Start compiling what the static cache and playback need and the first frame does not: the
   * peeling copies of the transparent materials, the moving objects' layered copies and
   * composite()'s quads. Called once the first full frame is drawn: software WebGL compiles on
   * the thread that draws, so before the first frame they would delay it, and compiled by the
   * cache's first build step itself they made a long task of 400–700 ms (bench/heavy.mjs
   * --profile: getProgramInfoLog). Without KHR_parallel_shader_compile (SwiftShader has none)
   * the compile goes on in the GPU process; the first use, a second later at least (views.js
   * CACHE_IDLE_MS), finds it done. */
  let playbackWarm = false;
  function warmPlayback(allMasks) {
    if (playbackWarm) return;
    playbackWarm = true;
    const quads = new THREE.Scene();
    for (const mat of [fillMat, overMat]) quads.add(new THREE.Mesh(quad.geometry, mat));
    renderer.compile(quads, ortho);
    withPeelMaterials({ ranks: new Map() }, allOf(allMasks, 'glass'), () => renderer.compile(scene, camera));
    const moving = allOf(allMasks, 'moving');
    withVariants(objectsOf(moving), layeredOf, () => renderer.compile(scene, camera));
    // The programs' first use (three.js then asks WebGL for a program's uniforms, a call that
    // waits for the GPU process to finish all it was given) half a second later, on one pixel:
    // made by the first composite, it waited 350 ms behind the frames queued before it (the
    // 100,001-frame scene's first Play, bench/heavy.mjs profiled from the click). The render
    // states too (SwiftShader makes them at their first draw): the moving objects into a target
    // of one pixel in M's formats and onto the canvas (behind a depth of 0 there: nothing
    // drawn), the arrows into one in the canvas's, M over A with nothing covered.
    setTimeout(() => {
      if (!views[0]) return;
      const none = { B: { depthTexture: null }, L: [] };
      const masks = { moving };
      const rt = target(1, 1, { samples: 4 });
      renderer.setRenderTarget(rt);
      renderer.clear();
      const auto = renderer.autoClear;
      renderer.autoClear = false;
      renderMoving(none, masks, _origin.set(0, 0));
      renderer.setRenderTarget(null);
      renderer.setViewport(0, 0, 1, 1);
      renderer.setScissor(0, 0, 1, 1);
      renderMoving(none, masks, _origin);
      overMat.uniforms.tM.value = null; // nothing covered: every fragment is discarded
      drawQuad(overMat);
      renderer.autoClear = auto;
      rt.dispose();
      const overlay = allOf(allMasks, 'overlay');
      warmOnCanvas(renderer, scene, camera, (o) => (o.layers.mask & overlay) !== 0);
      // The kinds the start-up left out (warm): a later scene may draw them.
      warmPath((o) => o.userData.warmLater, 'full');
    }, 500);
  }

  return {
    compile,
    warm,
    warmRest,
    warmFull,
    warmPlayback,
    resize,
    full,
    fast,
    present,
    composite,
    compositeLater,
    buildStep,
    ready,
    dispose,
    /** Whether prime drew playback's frames (tests). */
    get primed() {
      return primed;
    },
    invalidate() {
      cache.version = -1;
      cache.steps = null;
    },
    set clearColor(hex) {
      clearHex = hex;
    },
  };
}
