// Two side-by-side views of one 3D scene, sharing one orbit camera. On narrow screens the views
// stack (embed mode: when the frame is taller than wide). Each view renders the common objects
// (layer 0) plus its own sequence's layer, and the layers of compositor.js (transparent, moving,
// arrows). Frames are drawn on demand (invalidate(), invalidateFrame(), or a camera move), not
// continuously, by one of compositor.js's paths: at rest the full-quality frame; while the camera
// moves or changes come in quick succession (a slider drag) a fast frame at an adaptive
// resolution, back to full quality REST_MS after the last change; during playback (only the frame
// changed) the moving objects over the cached static layer, built in idle frames, drawn after
// the animation frame's commit and shown in a later one (drawLater). snapshot()
// renders both views side by side at any scale (figures).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { createCompositor } from './compositor.js';
import { masks } from './layers.js';
import { fenceAfter } from './fence.js';
import { fitView } from '../view3d/fit.js';
export { glassLayer, movingLayer, overlayLayer, GLASS_COMMON } from './layers.js';

export const LAYER_LINEAR = 1;
export const LAYER_VELOCITY = 2;
export const LAYERS = [LAYER_LINEAR, LAYER_VELOCITY];
const NARROW = 720; // px: below this width the views stack vertically
const CLEAR = 0x15171c;
const VIEW_DIR = new THREE.Vector3(0.75, -1.0, 0.62).normalize();
/** ms without a change after which the views are drawn again at full quality. */
const REST_MS = 250;
/** A change this soon after the previous one is part of a burst (a drag): drawn fast. Longer than
 * REST_MS: on a slow machine a drag's results come seconds apart, each must not pay full quality. */
const BURST_MS = 1000;
/** ms without a change before idle frames build the static cache (it competes with a drag).
 * A Play pressed sooner runs on fast frames while the cache is built (the 100,001-frame scene:
 * 2.8 frames shown/s; bench/heavy.mjs). 400 made that 12.7/s, but a Play right after a pause then
 * waited behind a build step (frames shown 333 ms apart, playback.test.mjs): not kept. */
const CACHE_IDLE_MS = 1000;
/** Playback frames draw the moving objects without multisampling (half their cost in software
 * WebGL) once LAGS_TO_ADAPT of the last LAG_WINDOW frame changes passed over frames, until the
 * next full-quality frame (at rest). */
const LAG_WINDOW = 8;
const LAGS_TO_ADAPT = 3;
/** Playback draws no fast frame expected to take the GPU longer while the cache is built (see
 * gpuBusy): in software compositing, a longer frame onto the canvas is a long task. */
const SLOW_FRAME_MS = 50;
/** See nearlyDone. */
const NEARLY_MS = 20;
/** Fast frames: the resolution scale follows the time between them, within these bounds. */
const SCALE_MIN = 0.35;
const FAST_TARGET_MS = 50;

/** `stacked(w, h)` says when the views stack (default: narrower than NARROW). `onRest()` is called
 * when the camera comes to rest after it moved (a drag and its damping, keys) or was framed again
 * after a resize: the page saves the view then (main.js). */
export function createViews(
  canvas,
  labels,
  { stacked: stackedWhen = (w) => w < NARROW, onRest = () => {} } = {},
) {
  // Not antialiased: compositor.js multisamples its own targets (the canvas's multisampling made
  // every frame of software WebGL pay for it, also those that only copy a cached layer).
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
  canvas.style.visibility = 'hidden'; // until the first frame (see prepare)
  let clear = CLEAR;
  renderer.setClearColor(clear, 1);
  renderer.setScissorTest(true);
  const scene = new THREE.Scene();
  const ambient = new THREE.AmbientLight(0xffffff, 0.7);
  scene.add(ambient);
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  // Lights light every layer (three.js gathers only the lights the camera's layers see).
  for (const light of [ambient, sun]) light.layers.enableAll();
  const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  const MASKS = LAYERS.map(masks);
  const comp = createCompositor(renderer, scene, camera);
  comp.clearColor = clear;
  camera.up.set(0, 0, 1); // scenes are z-up
  camera.position.set(3.2, -4.2, 2.6);
  const controls = new OrbitControls(camera, canvas);
  controls.enableDamping = true;
  // OrbitControls claims every touch gesture (touch-action: none); let a vertical swipe scroll
  // the page instead (a phone's views would otherwise trap it), horizontal drags still orbit.
  canvas.style.touchAction = 'pan-y';
  // The light follows the camera, so the side facing the viewer is lit whatever the orbit.
  camera.add(sun);
  sun.position.set(2, 3, 4);
  scene.add(camera);

  // Render on demand: when something changed (invalidate), the frame changed (invalidateFrame)
  // or the camera moved (including the damping after a drag). An idle page draws nothing once
  // the full-quality frame and the static cache are done.
  let version = 0; // the static state: every change but a frame change bumps it
  let lastChange = -Infinity; // time of the last static change
  let prevChange = -Infinity; // and of the one before
  let lastFrameChange = -Infinity;
  let frameDirty = false;
  let shown = { version: -1, mode: 'none' }; // what the canvas shows
  let scale = 0.6; // fast frames' resolution scale (adaptive)
  let lastFast = -Infinity;
  let multisample = true; // playback's moving objects (see LAG_WINDOW)
  let lags = []; // whether each of the last frame changes passed over frames
  /** Frames drawn by each path, the fast scale, whether playback multisamples (bench/fluid.mjs). */
  const stats = {
    ...{ full: 0, fast: 0, composite: 0, first: 0, cacheSteps: 0 },
    get cacheReady() {
      return comp.ready(version);
    },
    get primed() {
      return comp.primed; // compositor.js prime
    },
    get shownCurrent() {
      // Not while a full frame is in flight, nor on the first frame (without the surfaces).
      return shown.version === version && shown.mode !== 'first' && !pending;
    },
    scale,
    pixelRatio: 1,
    multisample,
    gpuWaits: 0, // animation frames that drew nothing: the GPU was busy with the last frame
    shownTag: 0, // the tag of the scene the canvas shows (bench/fluid.mjs: results shown)
  };
  // GPU back-pressure. Chromium without a GPU composites the page in software: at the commit of
  // every frame that drew into the canvas it reads the canvas back, the main thread waiting for
  // the WebGL work queued before — a long task for a frame over 50 ms of SwiftShader: a full
  // frame (150–310 ms for the presets, 300–500 ms for the 100,001-frame scene), a fast frame of
  // that scene (~200 ms). Full frames are drawn into their targets, then copied to the canvas in
  // a later animation frame once a fence says the GPU is done, nothing drawn meanwhile; the
  // cache's build steps wait for their fences too; playback draws no fast frame known to be slow
  // while the cache is built. Fast frames while the camera moves or a slider is dragged go onto
  // the canvas at once: their commit paces the page to what SwiftShader shows (deferred, a drag
  // showed 5–8 results a second instead of 13–17: bench/fluid.mjs, fallback). The full and fast
  // frames' GPU time is measured by a fence polled in short timeouts (`cost`).
  const gl = renderer.getContext();
  let fence = null; // the last deferred frame's or build step's: nothing is drawn until it is done
  let probe = null; // a direct frame's, measuring only
  let pending = null; // { mode, version, tag }: a frame drawn into the targets, not shown yet
  let tag = 0; // what the scene holds (main.js: the bundle's revision), reported when shown
  /** Measured GPU ms of a full frame and of a fast frame (0: not yet). */
  const cost = { full: 0, fast: 0, composite: 0 };
  stats.cost = cost;
  /** A fast frame's expected GPU ms: measured, else half a full frame's (0.18 of it for the
   * default scene, 0.42 for the 100,001-frame one). */
  const fastCost = () => cost.fast || 0.5 * cost.full;
  /** A playback frame drawn later (drawLater) is shown once the GPU is expected to finish it
   * within NEARLY_MS (its measured cost: the time its fence took to signal, which overstates it
   * while playing: 25–30 ms against 11–15 for the 100,001-frame scene's frame synchronised
   * alone): this frame's commit waits for that rest. Shown only once the fence signalled, every
   * other animation frame showed one (30 frames a second, against 50 drawn onto the canvas
   * directly); shown at the next animation frame whatever the cost, tasks of 51–60 ms came back
   * at a main thread 1.5–2× slower (bench/heavy.mjs --slowdown). */
  function nearlyDone() {
    if (pending?.mode !== 'composite' || !cost.composite) return false;
    if (performance.now() - fence.at < cost.composite - NEARLY_MS) return false;
    fence = null; // still measured (fenceAfter polls on)
    return true;
  }
  function gpuBusy() {
    if (!fence) return false;
    if (!fence.done && !gl.isContextLost()) return true;
    fence = null;
    return false;
  }
  /** A fence after the work queued so far; the GPU time of `mode`'s frame goes into `cost`. */
  const fenced = (mode) =>
    fenceAfter(gl, (ms) => {
      if (mode in cost) cost[mode] = cost[mode] ? 0.5 * (cost[mode] + ms) : ms; // not 'step'
    });

  function changed() {
    version++;
    prevChange = lastChange;
    lastChange = performance.now();
  }

  const rects = [
    { x: 0, y: 0, w: 1, h: 1 },
    { x: 0, y: 0, w: 1, h: 1 },
  ];

  // The drawing buffer's size: resized only when it changes (setting a canvas's width, even to
  // the same value, reallocates its buffer and waits for the GPU process). Not a measured
  // speed-up: the profile that pointed here (bench/heavy.mjs --profile) charged setSize with the
  // time the main thread waited for software WebGL to finish earlier frames.
  let size = null;
  function layout() {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    if (!size || size.w !== w || size.h !== h || size.ratio !== ratio) {
      renderer.setPixelRatio(ratio);
      renderer.setSize(w, h, false);
      size = { w, h, ratio };
    }
    stats.pixelRatio = ratio;
    const stacked = stackedWhen(w, h);
    if (stacked) {
      rects[0] = { x: 0, y: 0, w, h: Math.floor(h / 2) };
      rects[1] = { x: 0, y: Math.floor(h / 2), w, h: h - Math.floor(h / 2) };
    } else {
      rects[0] = { x: 0, y: 0, w: Math.floor(w / 2), h };
      rects[1] = { x: Math.floor(w / 2), y: 0, w: w - Math.floor(w / 2), h };
    }
    camera.aspect = rects[0].w / Math.max(rects[0].h, 1);
    camera.updateProjectionMatrix();
    labels.forEach((el, i) => {
      el.style.left = `${rects[i].x + 8}px`;
      el.style.top = `${rects[i].y + 8}px`;
    });
    comp.resize(rects.map((r) => [Math.round(r.w * ratio), Math.round(r.h * ratio)]));
    if (refit) {
      refit();
      onRest();
    }
    changed();
  }

  // The last automatic framing, redone on resize until the user moves the camera.
  let refit = null;
  controls.addEventListener('start', () => (refit = null));

  /** Aim along the default direction at the centre of `points` (flat xyz arrays) from the
   * nearest distance at which every point is inside both views (with a small margin). */
  function fitPoints(arrays) {
    const fit = fitView(arrays, camera, VIEW_DIR);
    if (!fit) return false;
    const { center, dist, radius } = fit;
    refit = () => fitPoints(arrays);
    controls.target.copy(center);
    camera.position.copy(center).addScaledVector(VIEW_DIR, Math.max(dist, radius * 0.5));
    camera.near = radius / 100;
    camera.far = dist + radius * 100;
    camera.updateProjectionMatrix();
    controls.update();
    changed();
    return true;
  }

  /** Frame the camera on a box [[x0,y0,z0],[x1,y1,z1]]. */
  function frame([lo, hi]) {
    const corners = [];
    for (let i = 0; i < 8; i++)
      corners.push(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
    fitPoints([corners]);
  }

  new ResizeObserver(layout).observe(canvas);
  window.addEventListener('resize', layout);
  layout();

  /** Which view (0 or 1) a client point is in, −1 for neither; writes its normalised device
   * coordinates there into `ndc`. */
  function viewAt(clientX, clientY, ndc) {
    const box = canvas.getBoundingClientRect();
    const x = clientX - box.left;
    const y = clientY - box.top;
    for (let i = 0; i < 2; i++) {
      const r = rects[i];
      if (x >= r.x && x < r.x + r.w && y >= r.y && y < r.y + r.h) {
        ndc.set(((x - r.x) / r.w) * 2 - 1, -((y - r.y) / r.h) * 2 + 1);
        return i;
      }
    }
    return -1;
  }

  /** Something static changed (a scene, a display setting, the theme): draw everything again. */
  const invalidate = () => changed();
  /** The last change ends its burst (a scene loaded, not an edit while dragging): the next frame
   * draws at full quality instead of fast then full REST_MS later. */
  function settle() {
    prevChange = -Infinity;
  }
  /** Only the frame changed (playback, scrubbing): the moving objects moved. `lagging`: playback
   * is more than a frame late (timeline.js). The drawing lags too when the last frame change is
   * not drawn yet (the GPU still busy with the frame before: the 100,001-frame scene's frames
   * multisampled took SwiftShader 28 ms, animation frames 17 ms apart). */
  function invalidateFrame(lagging = false) {
    const behind = frameDirty || later || pending?.mode === 'composite';
    frameDirty = true;
    lastFrameChange = performance.now();
    lags.push(lagging || behind);
    if (lags.length > LAG_WINDOW) lags.shift();
    if (lags.filter(Boolean).length >= LAGS_TO_ADAPT) multisample = false;
    stats.multisample = multisample;
  }

  // Keyboard: with the views focused, arrow keys orbit (Shift: faster), + and − zoom.
  const _off = new THREE.Vector3();
  const _sph = new THREE.Spherical();
  const _zUp = new THREE.Quaternion().setFromUnitVectors(camera.up, new THREE.Vector3(0, 1, 0));
  canvas.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const step = e.shiftKey ? 0.25 : 0.08;
    const turn = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] }[
      e.key
    ];
    const zoom = { '+': 0.85, '=': 0.85, '-': 1 / 0.85, _: 1 / 0.85 }[e.key];
    if (!turn && !zoom) return;
    e.preventDefault();
    _off.subVectors(camera.position, controls.target).applyQuaternion(_zUp);
    _sph.setFromVector3(_off);
    if (turn) {
      _sph.theta += turn[0];
      _sph.phi = Math.min(Math.max(_sph.phi + turn[1], 0.05), Math.PI - 0.05);
    } else {
      _sph.radius *= zoom;
    }
    _off.setFromSpherical(_sph).applyQuaternion(_zUp.clone().invert());
    camera.position.copy(controls.target).add(_off);
    camera.lookAt(controls.target);
    refit = null;
    changed();
  });

  /** The camera, for share links and reloads: {p: position, t: orbit target}. */
  function getView() {
    return { p: camera.position.toArray(), t: controls.target.toArray() };
  }
  /** Put the camera back where getView() saw it (ignored unless both are finite triples). */
  function setView(v) {
    const ok = (a) => Array.isArray(a) && a.length === 3 && a.every(Number.isFinite);
    if (!v || !ok(v.p) || !ok(v.t)) return false;
    controls.target.fromArray(v.t);
    camera.position.fromArray(v.p);
    camera.lookAt(controls.target);
    controls.update();
    refit = null;
    changed();
    return true;
  }

  /** One animation-loop step: draw both views if needed, by the cheapest path that shows the
   * current state; else restore full quality at rest; else build the static cache. Nothing while
   * the GPU is busy with a full frame or a build step (see gpuBusy); a full frame drawn into the
   * targets is shown in the first step after the GPU finished it. Returns whether the canvas
   * changed. */
  let moving = false;
  function update() {
    const moved = controls.update();
    if (moved) {
      moving = true;
      changed();
    } else if (moving) {
      // The camera came to rest (the damping after a drag ends later than the drag). The damping
      // has a tail below OrbitControls' change threshold that would go on moving the camera
      // unreported (up to 1e-3 in position), so that the camera saved now would not be the one
      // shown later (found by the soak, seed 9): one update without damping takes the camera
      // where the tail would, at once, and ends it.
      moving = false;
      controls.enableDamping = false;
      if (controls.update()) changed();
      controls.enableDamping = true;
      onRest();
    }
    if (gpuBusy() && !nearlyDone()) {
      stats.gpuWaits++;
      return false;
    }
    if (pending?.mode === 'composite' && pending.version !== version) {
      // A playback frame of a scene changed since (drawLater's task may have run half-way
      // through a bundle's drawing stages): not shown, the change is drawn below.
      pending = null;
    } else if (pending) {
      // Shown even if something changed since it was drawn (the next step draws the change). No
      // fence: the copy is cheap, and in software compositing this frame's commit waits for it.
      const was = pending.mode;
      show(pending.mode, true, pending.version, pending.tag);
      pending = null;
      if (was === 'composite' && frameDirty && comp.ready(version)) {
        drawLater(); // the next playback frame, after this frame's commit
        frameDirty = false;
      }
      return true;
    }
    const t = performance.now();
    const settled = t - lastChange >= REST_MS;
    let drew = true;
    if (shown.mode === 'none') {
      // The page's first frame: fast, the curve, markers and arms only (their render states
      // are the ones prepare() made), at once (shown a frame later it came 100 ms later:
      // bench/fluid.mjs); everything in the next, the full frame at rest.
      draw('first', true);
    } else if (shown.version !== version || shown.mode === 'first') {
      // A burst: the camera moves, or this change came soon after the previous one.
      const burst = moving || lastChange - prevChange < BURST_MS;
      const first = shown.mode === 'first';
      draw(burst || first ? 'fast' : 'full', first);
    } else if (frameDirty) {
      if (comp.ready(version)) {
        drawLater(); // shown by a later update
        drew = false;
      } else if (fastCost() > SLOW_FRAME_MS) {
        // Playback before the static layer is cached, fast frames slow (the 100,001-frame
        // scene's: ~200 ms, a long task each): the cache is built first, the timeline going on.
        if (settled) step();
      } else {
        draw('fast');
        if (settled) step();
      }
    } else if (shown.mode !== 'full' && settled && t - lastFrameChange >= REST_MS) {
      draw('full');
    } else if (shown.mode === 'full' && t - lastChange >= CACHE_IDLE_MS && !comp.ready(version)) {
      step();
      drew = false;
    } else drew = false;
    frameDirty = false;
    return drew && !pending;
  }

  /** A playback frame drawn into the views' targets (compositor.js compositeLater) in a task of
   * its own after this animation frame's commit, shown by the first update after the GPU is done
   * with it or nearly (nearlyDone): the commit of a frame drawn onto the canvas waits for the GPU (see gpuBusy), the
   * copy a frame later costs it little. A frame shown an animation frame late, against a main
   * thread that does not wait for the GPU's work of each (the 100,001-frame scene's: 16–23 ms
   * of SwiftShader, its playback frames tasks of 35–67 ms on a main thread 1.5× slower). */
  let later = false; // drawLater's task is queued
  function drawLater() {
    if (later) return;
    later = true;
    setTimeout(() => {
      later = false;
      if (pending || gpuBusy() || !comp.ready(version)) {
        frameDirty = true; // drawn by a later update
        return;
      }
      viewRects().forEach((_, i) => comp.compositeLater(i, MASKS[i], multisample));
      stats.composite++;
      pending = { mode: 'composite', version, tag };
      fence = fenced('composite');
    });
  }

  function step() {
    comp.buildStep(version, MASKS);
    stats.cacheSteps++;
    fence = fenced('step');
  }

  /** Draw both views by `mode`: a full frame into its targets, shown once the GPU is done with
   * it (update), unless `now` (the page's first frame, tools, snapshots: on the canvas at once). */
  function draw(mode, now = false) {
    warm(); // made before the first frame, whenever that comes
    if (mode === 'fast') {
      // Adapt the resolution to the time between fast frames (what the renderer keeps up with).
      const t = performance.now();
      const dt = t - lastFast;
      lastFast = t;
      if (dt < 1000) {
        if (dt > FAST_TARGET_MS * 1.2) scale = Math.max(SCALE_MIN, scale * 0.85);
        else if (dt < FAST_TARGET_MS * 0.6) scale = Math.min(1, scale * 1.1);
      }
      stats.scale = scale;
    }
    const later = !now && mode === 'full';
    viewRects().forEach((g, i) => {
      if (mode === 'full') comp.full(i, MASKS[i], g, later);
      else if (mode === 'fast' || mode === 'first')
        comp.fast(i, MASKS[i], g, scale, mode === 'first' ? 'first' : 'full');
      else comp.composite(i, MASKS[i], g, multisample);
    });
    stats[mode]++;
    pending = later ? { mode, version, tag } : null;
    if (!later) show(mode);
    // A deferred frame's fence holds the views; a fast frame's only measures (one at a time).
    if (later) fence = fenced(mode);
    else if (mode === 'fast' && (!probe || probe.done)) probe = fenced(mode);
  }

  /** The views' rects in canvas pixels, WebGL's origin (bottom-left). The size layout() saw (kept
   * by a ResizeObserver): reading clientHeight here would force a layout of the page in every
   * animation frame (the readout and cursors changed), 2 ms each. */
  function viewRects() {
    const h = size ? size.h : canvas.clientHeight;
    return rects.map((r) => ({ x: r.x, y: h - r.y - r.h, w: r.w, h: r.h }));
  }

  /** The canvas shows both views drawn by `mode` at static state `v`; `copy`: a full frame drawn
   * into the targets earlier, copied to the canvas now. */
  function show(mode, copy = false, v = version, t = tag) {
    if (copy) viewRects().forEach((g, i) => comp.present(i, mode, g));
    shown = { version: v, mode };
    stats.shownTag = t;
    canvas.style.visibility = ''; // see prepare
    // What the next frames draw, made once a frame is on the screen (queued before, that
    // frame's commit would wait for it): after the first, the rest of a fast frame; after the
    // first complete one, full frames.
    if (mode === 'first') setTimeout(() => comp.warmRest(MASKS));
    else if (!complete) {
      complete = true;
      performance.mark('velocurve:first-complete');
      setTimeout(() => comp.warmFull());
    }
    if (mode === 'full') {
      // At rest: playback starts multisampled again.
      stats.multisample = multisample = true;
      lags = [];
      comp.warmPlayback(MASKS); // once, after the first full frame
    }
  }

  /** Make the first frame's programs (compositor.js compile) and render states (compositor.js
   * warm, which waits for the GPU process to link the programs): called once the scene has its
   * objects, before the first scene arrives. The render states (~150 ms of SwiftShader) are made
   * while the page is built and the first scene's answer drawn: the canvas stays hidden until
   * its first frame, for in software compositing a commit with the canvas reads it back, and
   * the main thread would wait for all the WebGL work queued before. The first frame leaves out
   * the surfaces and arrows (0.15 s sooner on the screen, the complete frame as soon as before:
   * bench/fluid.mjs, README). */
  let warmed = false;
  let complete = false; // a complete frame was shown
  function prepare() {
    comp.compile(MASKS, 'first');
    warm();
  }
  function warm() {
    if (warmed) return;
    warmed = true;
    comp.warm(MASKS);
    performance.mark('velocurve:warm');
  }

  /** Both views at full quality, now. */
  const render = () => draw('full', true);

  /** Both views side by side, each `scale` × the on-screen size of the first view, on clear
   * colour `background` (default: the page's): a new 2D canvas. The page's canvas is restored. */
  function snapshot(scale, background = clear) {
    const W = Math.max(1, Math.round(rects[0].w * scale));
    const H = Math.max(1, Math.round(rects[0].h * scale));
    const max = renderer.getContext().getParameter(renderer.getContext().MAX_VIEWPORT_DIMS);
    if (2 * W > max[0] || H > max[1]) throw new Error(`${2 * W}×${H} px is larger than WebGL allows here`);
    renderer.setPixelRatio(1);
    renderer.setSize(2 * W, H, false);
    renderer.setClearColor(background, 1);
    comp.clearColor = background;
    comp.resize([
      [W, H],
      [W, H],
    ]);
    camera.aspect = W / H;
    camera.updateProjectionMatrix();
    LAYERS.forEach((layer, i) => comp.full(i, MASKS[i], { x: i * W, y: 0, w: W, h: H }));
    const out = document.createElement('canvas');
    out.width = 2 * W;
    out.height = H;
    out.getContext('2d').drawImage(canvas, 0, 0);
    renderer.setClearColor(clear, 1);
    comp.clearColor = clear;
    const keep = refit;
    refit = null; // the camera stays where it is
    size = null; // the buffer was resized for the snapshot
    layout();
    refit = keep;
    render();
    return out;
  }

  /** The clear colour (a theme). */
  function setClearColor(hex) {
    clear = hex;
    renderer.setClearColor(clear, 1);
    comp.clearColor = clear;
    changed();
  }

  return {
    renderer,
    snapshot,
    setClearColor,
    get clearColor() {
      return clear;
    },
    scene,
    camera,
    controls,
    frame,
    fitPoints,
    render,
    update,
    invalidate,
    settle,
    invalidateFrame,
    /** What the scene holds now (any number; main.js: the bundle's revision): stats.shownTag
     * says when the canvas shows it. */
    set tag(t) {
      tag = t;
    },
    prepare,
    stats,
    /** Draw both views now by one path ('full', 'fast', 'composite', 'composite-later', and
     * the last two '-single': as while playback lags, not multisampled): for tools comparing
     * them. 'composite-later': drawn into the views' targets and copied at once (drawLater). */
    drawAs(mode) {
      if (mode !== 'full' && mode !== 'fast' && !comp.ready(version)) return false;
      const keep = multisample;
      multisample = !mode.endsWith('-single'); // whatever the frame changes before said
      try {
        if (mode.startsWith('composite-later')) {
          viewRects().forEach((g, i) => {
            comp.compositeLater(i, MASKS[i], multisample);
            comp.present(i, 'composite', g);
          });
          show('composite');
        } else draw(mode.startsWith('composite') ? 'composite' : mode, true);
      } finally {
        multisample = keep;
      }
      return true;
    },
    rects,
    viewAt,
    getView,
    setView,
  };
}
