// The page's first scene and its animation loop. The first scene: the share link's (with the
// tab's newest view, or the link's), else this browser's saved scene, else the default preset;
// then the draft typed on top of it that did not compute yet, with its errors at their fields.
import { DEFAULT_PRESET } from '../scene/presets.js';
import { sceneText } from '../scene/storage.js';
import { notice } from '../ui/exports.js';

/**
 * Load the first scene (`boot`: the scenes main.js read — fromHash, saved, newest, linked) into
 * `session`; `loadPreset(name)`, `applyView(v)`. Resolves once it is drawn and its view applied.
 */
export async function loadFirstScene(session, boot, { loadPreset, applyView }) {
  const { fromHash, saved, newest, linked } = boot;
  let res;
  let view = null;
  if (linked?.scene) {
    res = await session.load(linked.scene, { reframe: true });
    // The tab's newest view; else the link's, or this browser's newer one when the link is the
    // scene it saved.
    const mine = saved.scene && sceneText(saved.scene) === sceneText(linked.scene);
    view = newest ? linked.view : mine && saved.view ? saved.view : linked.view;
    if (res.error !== undefined) {
      notice(`This share link's scene is not valid (${res.error}); showing your last saved scene instead.`);
      res = null;
      view = null;
    }
  } else if (fromHash?.error) {
    notice(`This share link is broken: ${fromHash.error}; showing your last saved scene.`);
  }
  if (!res && saved.scene) {
    res = await session.load(saved.scene, { reframe: true });
    view = saved.view;
    if (res.error !== undefined) res = null;
  }
  if (!res) {
    res = await loadPreset(DEFAULT_PRESET);
    view = null;
  }
  await restoreDraft(session, saved, view);
  if (view) applyView(view);
}

/** An edit that did not compile yet (a half-typed expression, fps 2000) comes back as it was
 * typed, with its errors at their fields, and with the locks it was typed with: a typed
 * (locked) arm keeps its own errors instead of following a curve edit that failed. */
async function restoreDraft(session, saved, view) {
  const valid = session.valid;
  if (
    !valid ||
    !saved.draft ||
    saved.draftBase !== sceneText(valid) ||
    sceneText(saved.draft) === sceneText(valid)
  )
    return;
  if (view?.locks) {
    session.locks.bounds = Boolean(view.locks.bounds);
    session.locks.arm = Boolean(view.locks.arm);
  }
  await session.load(saved.draft, { revert: true, keepLocks: true });
}

/**
 * The animation loop: while no bundle is half-drawn, the timeline's clock, then the views. When
 * the canvas shows a newer bundle, the client may send the scene waiting behind it. Performance
 * marks for the benchmarks (bench/page.mjs, bench/fluid.mjs): the first frame that put the
 * scene on the canvas, and — only when the benchmark's probe (window.__vcProbe) is installed —
 * the main-thread time of every animation frame (otherwise a long session would keep one entry
 * per frame for ever).
 */
export function startLoop(store, { views, timeline, client }) {
  const loop = { first: true, shownTag: views.stats.shownTag, measured: Boolean(window.__vcProbe) };
  views.renderer.setAnimationLoop((now) => {
    const t0 = performance.now();
    // Half-way through drawing a bundle nothing is drawn: a frame of the half-drawn scene costs
    // the GPU what the finished one does, and the finished one would wait behind it.
    let drew = false;
    if (!store.state.drawing && !store.state.restFrame) {
      timeline.tick(now);
      drew = views.update();
    }
    store.setRestFrame(false);
    if (views.stats.shownTag !== loop.shownTag) {
      loop.shownTag = views.stats.shownTag;
      client.drawn();
    }
    if (loop.measured) performance.measure('velocurve:frame', { start: t0, end: performance.now() });
    if (loop.first && drew) {
      loop.first = false;
      performance.mark('velocurve:first-frame');
    }
  });
}
