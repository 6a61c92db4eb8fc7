// web/src/view3d/: the 3D scene's content and the views onto it — the objects (objects.js:
// surfaces, curves, markers; arm.js; overlay.js: arrows and the math panel), the camera
// (cameraRig.js, fit.js) and the two side-by-side views (this module). It imports render/ (the
// renderer, the pipelines, the layer contract: render/contract.js), compute/ (buffer layouts)
// and the folders before them (eslint.config.js FOLDERS), never plots/, ui/ or later.
//
// Two side-by-side views of one 3D scene, sharing one orbit camera. On narrow screens the views
// stack (embed mode: when the frame is taller than wide). Each view renders the common objects
// (layer 0) plus its own sequence's layer, and the layers of render/layers.js (transparent,
// moving, arrows). Frames are drawn on demand (invalidate(), invalidateFrame(), or a camera
// move), not continuously, by the render pipeline render/context.js chose for this browser
// (render/pipeline.js). snapshot() renders both views side by side at any scale (figures).
import * as THREE from 'three';
import { createRenderer } from '../render/context.js';
import { createRenderPipeline } from '../render/pipeline.js';
import { masks, LAYERS } from '../render/layers.js';
import { createCameraRig } from './cameraRig.js';
export { LAYER_LINEAR, LAYER_VELOCITY, LAYERS } from '../render/layers.js';

const NARROW = 720; // px: below this width the views stack vertically
const CLEAR = 0x15171c;

/** The scene with its lights: they follow the camera (added to it by the caller), so the side
 * facing the viewer is lit whatever the orbit, and light every layer (three.js gathers only the
 * lights the camera's layers see). */
function litScene() {
  const scene = new THREE.Scene();
  const ambient = new THREE.AmbientLight(0xffffff, 0.7);
  scene.add(ambient);
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  for (const light of [ambient, sun]) light.layers.enableAll();
  sun.position.set(2, 3, 4);
  return { scene, sun };
}

/** The two views' rects in CSS px of the canvas (y down): side by side, or stacked. */
function splitRects(w, h, stacked) {
  if (stacked)
    return [
      { x: 0, y: 0, w, h: Math.floor(h / 2) },
      { x: 0, y: Math.floor(h / 2), w, h: h - Math.floor(h / 2) },
    ];
  return [
    { x: 0, y: 0, w: Math.floor(w / 2), h },
    { x: Math.floor(w / 2), y: 0, w: w - Math.floor(w / 2), h },
  ];
}

/** Which of `rects` (CSS px of `canvas`) a client point is in, −1 for none; writes its
 * normalised device coordinates there into `ndc`. */
function viewAtIn(canvas, rects, clientX, clientY, ndc) {
  const box = canvas.getBoundingClientRect();
  const x = clientX - box.left;
  const y = clientY - box.top;
  for (let i = 0; i < rects.length; i++) {
    const r = rects[i];
    if (x >= r.x && x < r.x + r.w && y >= r.y && y < r.y + r.h) {
      ndc.set(((x - r.x) / r.w) * 2 - 1, -((y - r.y) / r.h) * 2 + 1);
      return i;
    }
  }
  return -1;
}

/** `stacked(w, h)` says when the views stack (default: narrower than NARROW). `onRest()` is called
 * when the camera comes to rest after it moved (a drag and its damping, keys) or was framed again
 * after a resize: the page saves the view then (app.js). */
export function createViews(
  canvas,
  labels,
  { stacked: stackedWhen = (w) => w < NARROW, onRest = () => {} } = {},
) {
  const { renderer, mode, rendererString } = createRenderer(canvas);
  canvas.style.visibility = 'hidden'; // until the first frame (the pipeline shows it)
  renderer.setScissorTest(true);
  const { scene, sun } = litScene();
  const rig = createCameraRig(canvas, { onChange: () => pipeline.invalidate(), onRest });
  const { camera, controls } = rig;
  /** The drawing buffer's size `size` ({w, h, ratio}, null: to be set), the views' rects in CSS
   * px (`rects`, y down) and the clear colour. */
  const state = { size: null, clear: CLEAR };
  const rects = [
    { x: 0, y: 0, w: 1, h: 1 },
    { x: 0, y: 0, w: 1, h: 1 },
  ];
  const MASKS = LAYERS.map(masks);
  const pipeline = createRenderPipeline(renderer, scene, camera, { mode, canvas, viewRects, masks: MASKS });
  pipeline.stats.renderer = rendererString;
  pipeline.setClearColor(state.clear);
  camera.add(sun);
  scene.add(camera);

  /** The views' rects in canvas pixels, WebGL's origin (bottom-left). The size layout() saw (kept
   * by a ResizeObserver): reading clientHeight here would force a layout of the page in every
   * animation frame. */
  function viewRects() {
    const h = state.size ? state.size.h : canvas.clientHeight;
    return rects.map((r) => ({ x: r.x, y: h - r.y - r.h, w: r.w, h: r.h }));
  }

  // The drawing buffer is resized only when its size changes: setting a canvas's width, even to
  // the same value, reallocates its buffer and waits for the GPU process.
  function layout() {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    const ratio = Math.min(window.devicePixelRatio || 1, 2);
    const size = state.size;
    if (!size || size.w !== w || size.h !== h || size.ratio !== ratio) {
      renderer.setPixelRatio(ratio);
      renderer.setSize(w, h, false);
      state.size = { w, h, ratio };
    }
    pipeline.stats.pixelRatio = ratio;
    splitRects(w, h, stackedWhen(w, h)).forEach((r, i) => (rects[i] = r));
    camera.aspect = rects[0].w / Math.max(rects[0].h, 1);
    camera.updateProjectionMatrix();
    labels.forEach((el, i) => {
      el.style.left = `${rects[i].x + 8}px`;
      el.style.top = `${rects[i].y + 8}px`;
    });
    pipeline.resize(rects.map((r) => [Math.round(r.w * ratio), Math.round(r.h * ratio)]));
    if (rig.refit()) onRest();
    pipeline.invalidate();
  }
  new ResizeObserver(layout).observe(canvas);
  window.addEventListener('resize', layout);
  layout();

  /** Both views side by side, each `scale` × the on-screen size of the first view, on clear
   * colour `background` (default: the page's): a new 2D canvas. The page's canvas is restored. */
  function snapshot(scale, background = state.clear) {
    const W = Math.max(1, Math.round(rects[0].w * scale));
    const H = Math.max(1, Math.round(rects[0].h * scale));
    const max = renderer.getContext().getParameter(renderer.getContext().MAX_VIEWPORT_DIMS);
    if (2 * W > max[0] || H > max[1]) throw new Error(`${2 * W}×${H} px is larger than WebGL allows here`);
    renderer.setPixelRatio(1);
    renderer.setSize(2 * W, H, false);
    camera.aspect = W / H;
    camera.updateProjectionMatrix();
    const out = pipeline.snapshot(W, H, background, state.clear, () => {
      const c = document.createElement('canvas');
      c.width = 2 * W;
      c.height = H;
      c.getContext('2d').drawImage(canvas, 0, 0);
      return c;
    });
    state.size = null; // the buffer was resized for the snapshot
    rig.withoutRefit(layout); // the camera stays where it is
    pipeline.render();
    return out;
  }

  return {
    renderer,
    /** The render pipeline's name: 'direct' or 'composited' (render/pipeline.js). */
    mode,
    snapshot,
    /** The clear colour (a theme). */
    setClearColor(hex) {
      state.clear = hex;
      pipeline.setClearColor(hex);
      pipeline.invalidate();
    },
    get clearColor() {
      return state.clear;
    },
    scene,
    camera,
    controls,
    frame: rig.frame,
    fitPoints: rig.fitPoints,
    /** Both views at full quality, now. */
    render: () => pipeline.render(),
    /** One animation-loop step: the camera's, then the pipeline's; whether the canvas changed. */
    update: () => pipeline.update(rig.update()),
    /** Something static changed (a scene, a display setting, the theme): draw everything again. */
    invalidate: () => pipeline.invalidate(),
    /** The last change ends its burst (a scene loaded, not an edit while dragging): the next
     * frame draws at full quality at once. */
    settle: () => pipeline.settle(),
    /** Only the frame changed (playback, scrubbing). `lagging`: playback is more than a frame
     * late (timeline.js). */
    invalidateFrame: (lagging = false) => pipeline.invalidateFrame(lagging),
    /** What the scene holds now (any number; app.js: the bundle's revision): stats.shownTag
     * says when the canvas shows it. */
    set tag(t) {
      pipeline.tag = t;
    },
    /** Make the first frame's programs: called once the scene has its objects, before the
     * first scene arrives. */
    prepare: () => pipeline.prepare(),
    stats: pipeline.stats,
    /** Draw both views now by one path (render/composited.js drawAs): for tools comparing them. */
    drawAs: (path) => pipeline.drawAs(path),
    rects,
    /** Which view (0 or 1) a client point is in, −1 for neither; writes its normalised device
     * coordinates there into `ndc`. */
    viewAt: (clientX, clientY, ndc) => viewAtIn(canvas, rects, clientX, clientY, ndc),
    getView: rig.getView,
    setView: rig.setView,
  };
}
