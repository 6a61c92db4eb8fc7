// The direct pipeline (pipeline.js): for a GPU. Each view is one renderer.render of the whole
// scene under its viewport and scissor, onto the antialiased canvas, as in three.js's
// webgl_multiple_views example; both views whenever something changed (the canvas is cleared
// after each frame is shown), nothing while nothing did (the canvas keeps showing the last).
import { allOf } from './layers.js';

/** The direct pipeline of `scene` through `renderer` (see pipeline.js for the options and the
 * interface). */
export function createDirectPipeline(renderer, scene, camera, { canvas, viewRects, masks }) {
  /** `version`: the static state, bumped by every change; `shown`: the one the canvas shows;
   * `frameDirty`: a frame change not drawn yet; `tag`: what the scene holds (reported when
   * shown); `complete`: a frame was shown. */
  const state = { version: 0, shown: -1, frameDirty: false, tag: 0, complete: false };
  /** The same counters as the composited pipeline's (one path: every frame is a full one). */
  const stats = {
    mode: 'direct',
    ...{ full: 0, fast: 0, composite: 0, first: 0, cacheSteps: 0 },
    cacheReady: true, // nothing to build
    primed: true,
    get shownCurrent() {
      return state.shown === state.version && !state.frameDirty;
    },
    scale: 1,
    pixelRatio: 1,
    multisample: true,
    gpuWaits: 0,
    shownTag: 0,
    cost: { full: 0, fast: 0, composite: 0 },
  };

  /** Both views, each under its own rect of the canvas (GL origin) and masks. */
  function drawViews(rects) {
    renderer.setRenderTarget(null);
    rects.forEach((r, i) => {
      renderer.setViewport(r.x, r.y, r.w, r.h);
      renderer.setScissor(r.x, r.y, r.w, r.h);
      camera.layers.mask = masks[i].full;
      renderer.render(scene, camera);
    });
  }

  /** Draw both views now, as the canvas shows them. */
  function render() {
    drawViews(viewRects());
    stats.full++;
    state.shown = state.version;
    state.frameDirty = false;
    stats.shownTag = state.tag;
    canvas.style.visibility = '';
    if (!state.complete) {
      state.complete = true;
      performance.mark('velocurve:first-complete');
    }
  }

  return {
    mode: 'direct',
    stats,
    /** The programs of every object, compiled before the first scene arrives (in parallel
     * where the browser can). */
    prepare() {
      const keep = camera.layers.mask;
      camera.layers.mask = allOf(masks, 'full');
      renderer.compile(scene, camera);
      camera.layers.mask = keep;
      performance.mark('velocurve:warm');
    },
    /** One animation-loop step: both views if anything changed. Returns whether it drew. */
    update() {
      if (state.shown === state.version && !state.frameDirty) return false;
      render();
      return true;
    },
    render,
    /** Every path is the full one here. */
    drawAs() {
      render();
      return true;
    },
    snapshot(W, H, background, clear, read) {
      renderer.setClearColor(background, 1);
      drawViews(masks.map((_, i) => ({ x: i * W, y: 0, w: W, h: H })));
      const out = read();
      renderer.setClearColor(clear, 1);
      return out;
    },
    setClearColor: (hex) => renderer.setClearColor(hex, 1),
    resize() {},
    invalidate() {
      state.version++;
    },
    settle() {},
    invalidateFrame() {
      state.frameDirty = true;
    },
    set tag(t) {
      state.tag = t;
    },
  };
}
