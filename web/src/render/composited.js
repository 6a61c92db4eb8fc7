// The composited pipeline (pipeline.js): for software WebGL. frameScheduler.js decides what an
// animation frame draws, compositor.js draws it; this module carries the decisions out against
// the clock and the GPU's fences (fence.js).
//
// GPU back-pressure. Chromium without a GPU composites the page in software: at the commit of
// every frame that drew into the canvas it reads the canvas back, the main thread waiting for
// the WebGL work queued before — a long task for a slow frame. Full frames are drawn into their
// targets, then copied to the canvas in a later animation frame once a fence says the GPU is
// done, nothing drawn meanwhile; the cache's build steps wait for their fences too; playback
// draws no fast frame known to be slow while the cache is built. Fast frames while the camera
// moves or a slider is dragged go onto the canvas at once: their commit paces the page to what
// the renderer shows. The full and fast frames' GPU time is measured by fences (`cost`).
import { createCompositor } from './compositor.js';
import { fenceAfter } from './fence.js';
import * as F from './frameScheduler.js';

/** Frames drawn by each path, the fast scale, whether playback multisamples (bench/fluid.mjs). */
function compositedStats(comp, S) {
  return {
    mode: 'composited',
    ...{ full: 0, fast: 0, composite: 0, first: 0, cacheSteps: 0 },
    get cacheReady() {
      return comp.ready(S.version);
    },
    get primed() {
      return comp.primed;
    },
    get shownCurrent() {
      // Not while a full frame is in flight, nor on the first frame (without the surfaces).
      return F.shownCurrent(S);
    },
    scale: S.scale,
    pixelRatio: 1,
    multisample: S.multisample,
    gpuWaits: 0, // animation frames that drew nothing: the GPU was busy with the last frame
    shownTag: 0, // the tag of the scene the canvas shows (bench/fluid.mjs: results shown)
    cost: S.cost,
  };
}

/** The frames of the composited pipeline: drawn by a path now or later, shown, and the cache's
 * build steps, over compositor `comp` and frame state `S`. */
function createFrames(comp, S, { gl, canvas, viewRects, masks, stats }) {
  /** Warm-up: the first frame's render states made (warm), a complete frame shown. */
  const warmth = { warmed: false, complete: false };
  const now = () => performance.now();
  /** A fence after the work queued so far; the GPU time of `mode`'s frame goes into the cost. */
  const fenced = (mode) => fenceAfter(gl, (ms) => F.measured(S.cost, mode, ms));

  /** A playback frame drawn into the views' targets (compositor.js compositeLater) in a task of
   * its own after this animation frame's commit, shown by the first update after the GPU is
   * done with it or nearly (frameScheduler.js nearlyDone): the commit of a frame drawn onto the
   * canvas waits for the GPU, the copy a frame later costs it little. */
  function drawLater() {
    if (!F.queueLater(S)) return;
    setTimeout(() => {
      const canDraw = !S.pending && !F.fenceBusy(S, gl.isContextLost()) && comp.ready(S.version);
      F.laterRan(S, canDraw);
      if (!canDraw) return;
      viewRects().forEach((_, i) => comp.compositeLater(i, masks[i], S.multisample));
      stats.composite++;
      F.drawn(S, 'composite', true);
      F.holdFor(S, fenced('composite'));
    });
  }

  function step() {
    comp.buildStep(S.version, masks);
    stats.cacheSteps++;
    F.holdFor(S, fenced('step'));
  }

  /** Draw both views by `mode`: a full frame into its targets, shown once the GPU is done with
   * it (update), unless `immediate` (the page's first frame, tools, snapshots: on the canvas at
   * once). */
  function draw(mode, immediate = false) {
    warm(); // made before the first frame, whenever that comes
    if (mode === 'fast') stats.scale = F.adaptScale(S, now());
    const later = !immediate && mode === 'full';
    viewRects().forEach((g, i) => {
      if (mode === 'full') comp.full(i, masks[i], g, later);
      else if (mode === 'fast' || mode === 'first')
        comp.fast(i, masks[i], g, S.scale, mode === 'first' ? 'first' : 'full');
      else comp.composite(i, masks[i], g, S.multisample);
    });
    stats[mode]++;
    F.drawn(S, mode, later);
    if (!later) show(mode);
    // A deferred frame's fence holds the views; a fast frame's only measures.
    if (later) F.holdFor(S, fenced(mode));
    else if (mode === 'fast') F.probeWith(S, () => fenced(mode));
  }

  /** The canvas shows both views drawn by `mode` at static state `v`; `copy`: a frame drawn
   * into the targets earlier, copied to the canvas now. */
  function show(mode, copy = false, v = S.version, t = S.tag) {
    if (copy) viewRects().forEach((g, i) => comp.present(i, mode, g));
    F.shownFrame(S, mode, v);
    stats.shownTag = t;
    canvas.style.visibility = ''; // see prepare
    // What the next frames draw, made once a frame is on the screen (queued before, that
    // frame's commit would wait for it): after the first, the rest of a fast frame; after the
    // first complete one, full frames.
    if (mode === 'first') setTimeout(() => comp.warmRest(masks));
    else if (!warmth.complete) {
      warmth.complete = true;
      performance.mark('velocurve:first-complete');
      setTimeout(() => comp.warmFull());
    }
    if (mode === 'full') {
      stats.multisample = S.multisample; // at rest: playback starts multisampled again
      comp.warmPlayback(masks); // once, after the first full frame
    }
  }

  function warm() {
    if (warmth.warmed) return;
    warmth.warmed = true;
    comp.warm(masks);
    performance.mark('velocurve:warm');
  }

  return { draw, drawLater, step, show, warm };
}

/** The composited pipeline of `scene` through `renderer` (see pipeline.js for the options and
 * the interface). */
export function createCompositedPipeline(renderer, scene, camera, { canvas, viewRects, masks }) {
  const comp = createCompositor(renderer, scene, camera);
  const gl = renderer.getContext();
  const S = F.createFrameState();
  const stats = compositedStats(comp, S);
  const frames = createFrames(comp, S, { gl, canvas, viewRects, masks, stats });
  const { draw, drawLater, step, show, warm } = frames;
  const now = () => performance.now();

  /** One animation-loop step (see frameScheduler.js decide). Nothing while the GPU is busy with
   * a full frame or a build step; a frame drawn into the targets is shown in the first step
   * after the GPU finished it. `moving`: the camera moves. Returns whether the canvas changed. */
  function update(moving) {
    if (F.gpuWait(S, now(), gl.isContextLost())) {
      stats.gpuWaits++;
      return false;
    }
    const p = F.takePending(S);
    if (p) {
      // No fence: the copy is cheap, and in software compositing this frame's commit waits for it.
      show(p.mode, true, p.version, p.tag);
      if (F.continuePlayback(S, p, comp.ready(S.version))) drawLater(); // after this commit
      return true;
    }
    const d = F.decide(S, now(), { moving, cacheReady: comp.ready(S.version), fastCost: F.fastCost(S.cost) });
    if (d.draw) draw(d.draw, d.now);
    if (d.later) drawLater(); // shown by a later update
    if (d.step) step();
    F.endFrame(S);
    return d.drew && !S.pending;
  }

  /** Make the first frame's programs (compositor.js compile) and render states (compositor.js
   * warm, which waits for the GPU process to link the programs): called once the scene has its
   * objects, before the first scene arrives. The render states are made while the page is
   * built and the first scene's answer drawn: the canvas stays hidden until its first frame,
   * for in software compositing a commit with the canvas reads it back, and the main thread
   * would wait for all the WebGL work queued before. The first frame leaves out the surfaces
   * and arrows (sooner on the screen, the complete frame as soon as before). */
  function prepare() {
    comp.compile(masks, 'first');
    warm();
  }
  /** Draw both views now by one path ('full', 'fast', 'composite', 'composite-later', and the
   * last two '-single': as while playback lags, not multisampled): for tools comparing them.
   * 'composite-later': drawn into the views' targets and copied at once (drawLater). */
  function drawAs(mode) {
    if (mode !== 'full' && mode !== 'fast' && !comp.ready(S.version)) return false;
    const keep = S.multisample;
    S.multisample = !mode.endsWith('-single'); // whatever the frame changes before said
    try {
      if (mode.startsWith('composite-later')) {
        viewRects().forEach((g, i) => {
          comp.compositeLater(i, masks[i], S.multisample);
          comp.present(i, 'composite', g);
        });
        show('composite');
      } else draw(mode.startsWith('composite') ? 'composite' : mode, true);
    } finally {
      S.multisample = keep;
    }
    return true;
  }

  /** Both views at full quality, side by side in W × H px each from the canvas's origin, on
   * clear colour `background`; returns `read()`'s result, read before the clear colour is
   * restored to `clear`. */
  function snapshot(W, H, background, clear, read) {
    setClearColor(background);
    comp.resize([
      [W, H],
      [W, H],
    ]);
    masks.forEach((m, i) => comp.full(i, m, { x: i * W, y: 0, w: W, h: H }));
    const out = read();
    setClearColor(clear);
    return out;
  }

  function setClearColor(hex) {
    renderer.setClearColor(hex, 1);
    comp.clearColor = hex;
  }

  return {
    mode: 'composited',
    stats,
    prepare,
    update,
    drawAs,
    snapshot,
    setClearColor,
    /** Both views at full quality, now. */
    render: () => draw('full', true),
    /** The views' sizes in device pixels ([w, h] each). */
    resize: (sizes) => comp.resize(sizes),
    invalidate: () => F.changed(S, now()),
    settle: () => F.settle(S),
    invalidateFrame(lagging = false) {
      F.frameChanged(S, now(), lagging);
      stats.multisample = S.multisample;
    },
    set tag(t) {
      S.tag = t;
    },
  };
}
