// Composes the page. The scene being edited (the draft, session.js) goes to the worker on every
// edit; each answer (a bundle with everything computed) is drawn once, then playback only moves
// what is already there. The scene lives in the URL hash and localStorage (state.js), with the
// view (camera, frame, display settings, preset, which of box and arm the user set, the
// page-only method). The teaching features (tour, embed mode, figures, theme, offline) are
// wired by teaching.js on the `app` object below; `app.events` says when a bundle was drawn
// ('drawn'), the frame changed ('frame') and the page is ready ('ready').
import * as THREE from 'three';
import GUI from 'lil-gui';
import { createViews, LAYER_LINEAR, LAYER_VELOCITY } from '../view3d/views.js';
import { createObjects, COLORS } from '../view3d/objects.js';
import { createArm } from '../view3d/arm.js';
import { setLayout } from '../compute/layout.js';
import { createOverlay } from '../view3d/overlay.js';
import { createSpeedEditor } from '../ui/speedEditor.js';
import { createPlots } from '../plots/plots.js';
import { createTimeline } from '../ui/timeline.js';
import { createPanel } from '../ui/panel.js';
import { createSession } from '../scene/session.js';
import { createLimits } from '../ui/limits.js';
import { numberOrText } from '../scene/fields.js';
import { PRESETS, DEFAULT_PRESET, presetScene } from '../scene/presets.js';
import { saveNewest, sceneText } from '../scene/storage.js';
import { createPersistence } from './persist.js';
import { wireExports, notice } from '../ui/exports.js';
import { installDebugView } from '../debug/debugView.js';
import { PAGE_METHOD } from '../ui/panel.js';
import { toViewModel } from '../compute/viewModel.js';
import { wireTeaching } from '../teaching/teaching.js';
import { createProgress } from '../ui/progress.js';
import {
  runInSlices,
  sliceFor,
  HEAVY_COUNT,
  statusText,
  boxWarningText,
  markerStagesOf,
  framingPoints,
} from './drawing.js';

const $ = (id) => document.getElementById(id);
const body = document.body;

// Display settings (lil-gui); changes touch materials and visibility only.
const display = {
  surfaceG: true,
  surfaceQ: true,
  opacity: 0.38,
  otherComponents: true,
  markers: true,
  markerSize: 1,
  arm: true,
  arrows: true,
  resolution: 48,
};

/** Build the page around the worker client boot.js started (`boot`: the client, its `hooks`,
 * embed mode and the scenes read at start-up, the first of which the worker is computing). */
export async function main({ client, hooks, embed, fromHash, saved, newest, linked }) {
  let session = null; // created below; the worker may die before
  // The bundle being drawn (see draw): declared before anything the worker's first answer calls
  // back (showIdle), since boot.js asked for it before this function ran.
  let drawToken = 0;
  let drawing = false;
  // After a heavy bundle's last stage, one animation frame draws no view: the page lays out and
  // paints what the stages changed (panel, editor, plots: 20–30 ms for a 100,001-frame scene on
  // a 1.5× slower main thread) apart from the scene's first frame (20–35 ms): together one task
  // of 68–85 ms (bench/heavy.mjs --slowdown 1.5).
  let restFrame = false;
  // Cancel (after 200 ms of computing): stop the worker, keep the scene drawn and its draft.
  const progress = createProgress($('busy'), {
    onCancel() {
      if (!client.cancel()) return;
      session?.revert();
      notice('Cancelled: the scene shown is the last one computed.');
    },
  });
  hooks.onBusy = (b) => {
    progress(b);
    // The drawing of an answer runs after this callback: report idle once it is done.
    if (b) body.dataset.busy = 'true';
    else setTimeout(showIdle, 0);
  };
  // The worker died (a trap, an error, the browser stopped it) and a new one was started
  // (client.js): say so; when nothing was pending, compute the scene again on the new worker.
  // The draft, the valid scene, the field errors and the view are the page's: nothing is lost.
  hooks.onRestart = ({ reason, resent, hung, gaveUp }) => {
    body.dataset.workerRestarts = String(client.restarts);
    if (gaveUp) {
      notice(`The computing worker keeps stopping (${reason}); edit the scene to try again.`);
      return;
    }
    if (hung && !resent) {
      // The scene it hung on is not sent again (it would hang again); the error says so.
      notice(`The computing worker gave ${reason}; restarted it. Edit the scene to try again.`);
      return;
    }
    notice(`The computing worker stopped (${reason}); restarted it and recomputed the scene.`);
    if (!resent && session?.valid) session.refresh();
  };
  // The first scene is being computed since boot.js asked for it (its answer is drawn below).
  if (client.busy) hooks.onBusy(true);
  const events = new EventTarget();
  // The share link and the saved view (persist.js); the view state is defined below.
  const persist = createPersistence({ scene: () => session?.valid, view: () => viewState() });
  const { saveViewSoon, linkSoon } = persist;
  body.classList.toggle('embed', embed);

  const views = createViews($('gl'), [$('label-linear'), $('label-velocity')], {
    stacked: embed ? (w, h) => h > w : undefined,
    onRest: () => saveViewSoon(),
  });
  const objects = createObjects(views.scene);
  const arms = [
    createArm(views.scene, LAYER_LINEAR, COLORS.linear),
    createArm(views.scene, LAYER_VELOCITY, COLORS.velocity),
  ];
  const overlay = createOverlay(views.scene, $('math'));
  performance.mark('velocurve:views');
  // The first frame's shaders and render states are made while the page is built and the
  // worker computes (views.prepare).
  views.prepare();
  // The buffer layouts come from the core; every module reads them.
  setLayout(await client.layout());
  const plots = createPlots($('plot-v'), $('plot-ds'), $('plot-err'));

  let current = null; // the view model drawn: the bundle and what the page derives (viewModel.js)
  let preset = ''; // the preset shown unchanged, '' for a custom scene
  let pageMethod = ''; // PAGE_METHOD: the three.js arc table on top of method exact (arcTable.js)
  const drawn = { meshKey: null, traceKey: null };

  const panel = createPanel($('side'), {
    presets: PRESETS,
    onEdit: (change, opts) => {
      preset = '';
      session.edit(change, opts);
    },
    onPreset: (name) => loadPreset(name),
    onLock: (kind, locked) => {
      session.locks[kind] = locked;
      saveViewSoon();
    },
    onFit: () => current && frameCamera(current),
    onPageMethod: (m) => (pageMethod = m),
  });
  const limits = createLimits($('side'), {
    onEdit: (change) => {
      preset = '';
      session.edit(change);
    },
    fit: (length) => client.exportText('fit', session.text, { length }),
  });
  // The form the session fills: the panel and the limits.
  const form = {
    render(d, opts) {
      panel.render(d, opts);
      limits.render(d, opts);
    },
    setPreset: (...a) => panel.setPreset(...a),
  };
  let timeline = null; // created below, shown by the session's render
  session = createSession({
    client,
    panel: form,
    alertEl: $('error'),
    drawn,
    onDrawn: (b, { reframe }) => draw(b, reframe),
    onError: () => {},
    // A draft the core refused as a whole (nothing drawn) still shows its fps and duration as
    // typed: found by the soak (a reload brought back 24 and 2 next to "fps: … got 2000").
    onRender: (d, o) => timeline?.showTiming(d.fps, d.duration, o),
  });
  const editor = createSpeedEditor($('speed'), {
    onChange: (speed) => {
      preset = '';
      session.edit((d) => (d.speed = speed));
    },
  });

  function onFrame(n, lagging = false) {
    // Half-way through drawing a bundle the frame waits: the last stage shows it (see draw).
    if (drawing) return;
    views.invalidateFrame(lagging);
    objects.setCurrent(n);
    arms[0].show(n);
    arms[1].show(n);
    overlay.show(n, { playing: timeline.playing });
    const t = current ? current.velocity.t[Math.min(n, current.velocity.t.length - 1)] : 0;
    plots.setTime(t);
    editor.setTime(t);
    limits.setTime(t);
    saveViewSoon();
    events.dispatchEvent(new CustomEvent('frame', { detail: { n, t } }));
  }
  timeline = createTimeline($('timeline'), {
    onFrame,
    // The math panel is filled less often while playing (overlay.js): the frame paused at, now.
    onPause: (n) => !drawing && overlay.show(n),
    onTiming: (key, text) => {
      preset = '';
      session.edit((d) => (d[key] = numberOrText(text)));
    },
  });

  function loadPreset(name) {
    const p = PRESETS.find((x) => x.name === name);
    const before = preset;
    preset = name; // in the view written with the drawn scene
    return session.load(presetScene(name), { reframe: true }).then((res) => {
      if (res.bundle) {
        panel.setPreset(name, p?.note ?? '');
        saveViewSoon();
      } else if (!res.stale) {
        preset = before;
      }
      return res;
    });
  }

  // ---- the view: camera, frame, display, preset, locks (share links and reloads) ------------
  const viewState = () => ({
    camera: views.getView(),
    frame: timeline.frame,
    display: { ...display },
    preset,
    locks: { ...session.locks },
    method: pageMethod,
  });
  views.controls.addEventListener('end', saveViewSoon);
  $('gl').addEventListener('keyup', saveViewSoon);

  /** Apply a saved view: display settings now; camera and frame once a scene is drawn. */
  function applyView(v) {
    if (!v) return false;
    if (v.display && typeof v.display === 'object') {
      for (const k of Object.keys(display)) {
        if (k === 'resolution') continue;
        if (typeof v.display[k] === typeof display[k]) display[k] = v.display[k];
      }
      applyDisplay();
    }
    if (v.locks) {
      session.locks.bounds = Boolean(v.locks.bounds);
      session.locks.arm = Boolean(v.locks.arm);
    }
    const p = PRESETS.find((x) => x.name === v.preset);
    if (p && sceneText(session.draft) === sceneText(session.valid)) {
      preset = p.name;
      panel.setPreset(p.name, p.note);
    }
    const m = v.method === PAGE_METHOD ? PAGE_METHOD : '';
    if (m !== pageMethod) {
      pageMethod = m;
      panel.setPageMethod(m);
      if (session.draft) panel.render(session.draft);
      if (current) draw(current.bundle, false);
    }
    if (Number.isInteger(v.frame)) timeline.setFrame(v.frame);
    return views.setView(v.camera);
  }

  // ---- drawing a bundle ------------------------------------------------------------------
  // A bundle is drawn in stages, a task holding a few ms of light stages and at most one heavy
  // one (drawing.js runInSlices); a newer bundle drawn meanwhile supersedes the rest. While a
  // bundle is being drawn the page stays busy (body[data-busy]), playback holds its frame (the
  // arms and the timeline would not agree on the frame count half-way) and the views draw
  // nothing (see the animation loop).
  let lastBounds = '';
  function showIdle() {
    if (!drawing) body.dataset.busy = String(client.busy);
  }
  async function draw(bundle, reframe) {
    if (drawToken === 0) performance.mark('velocurve:first-answer');
    const token = ++drawToken;
    // Every stage and every reader of `current` reads the view model, never a changed bundle.
    const b = (current = toViewModel(bundle, current, pageMethod));
    drawing = true;
    body.dataset.busy = 'true';
    try {
      await runInSlices(drawStages(b, reframe, token === 1), () => token !== drawToken, sliceFor(b.count));
    } finally {
      if (token === drawToken) {
        drawing = false;
        showIdle();
      }
    }
  }

  /** The stages of drawing bundle `b` (see draw). */
  function drawStages(b, reframe, first) {
    const s = b.scene;
    const revision = session.revision; // this bundle's (session.js counts before drawing)
    let start;
    let framing = null;
    return [
      () => drawGeometry(b),
      ...markerStages(b),
      () => {
        // The start marker: where the motion starts, the typed point projected onto the curve.
        start = b.velocity.positions.subarray(0, 3);
        objects.setPoints(b.singular, start, b.radius * 0.025);
        for (const [i, name] of [
          [0, 'linear'],
          [1, 'velocity'],
        ]) {
          arms[i].setPoses(b[name].arm, b[name].positions, b.radius);
        }
        overlay.setFrames(b.linear.frames, b.velocity.frames, b.radius);
      },
      ...plots.dataStages(b),
      () => limits.setData(b, b.scene), // 27 ms with the next, for 100,001 frames
      () => {
        editor.setProfile(s.speed, s.duration);
        editor.setCurve(b.speed, s.duration);
        panel.showErrors(b.methodLabel ?? b.method, b.errors);
        panel.showSolved({
          bounds: b.bounds,
          boundsAuto: b.boundsAuto,
          boundsClipped: b.boundsClipped,
          arm: b.arm,
          start,
          locks: session.locks,
          draft: session.draft,
        });
        $('status').textContent = statusText(b);
        const warning = $('box-warning');
        warning.textContent = boxWarningText(b);
        warning.hidden = !warning.textContent;
        display.resolution = s.resolution;
        gui.controllersRecursive().forEach((c) => c.updateDisplay());
      },
      () => {
        // The points to frame, then the fit: two stages (19 and 30–64 ms, 100,001 frames).
        const boundsKey = String(Array.from(b.bounds));
        framing = reframe || boundsKey !== lastBounds ? framingPoints(b) : null;
        lastBounds = boundsKey;
      },
      () => framing && frameCamera(b, framing),
      () => {
        // The stages after the first changed the static scene too (markers, arms, points): a
        // static layer cached in between (views.js, after a second without change) is stale.
        views.invalidate();
        views.tag = revision; // the canvas says when it shows this bundle (stats.shownTag)
        // A scene loaded (a preset, a file) is drawn at full quality at once; an edit may be one
        // of a burst (a slider drag): views.js decides. Not the page's first scene: its first
        // frame stays the fast one, whose programs the start-up warmed (startup.test.mjs).
        if (reframe && !first) views.settle();
        timeline.setTiming(b.count, s.fps, s.duration);
        timeline.showTiming(session.draft.fps, session.draft.duration);
        drawing = false; // onFrame waits while a bundle is drawn: this is the stage that shows it
        restFrame = b.count > HEAVY_COUNT;
        onFrame(timeline.frame);
        saveNewest(session.valid, viewState());
        linkSoon();
        events.dispatchEvent(new Event('drawn'));
      },
    ];
  }

  /** The first stage: surfaces and curves (when the bundle has them). */
  function drawGeometry(b) {
    views.invalidate();
    if (b.meshes) {
      b.meshes.forEach((m, i) => objects.setSurface(i, m.positions, m.normals, m.indices, m.coarse));
      drawn.meshKey = b.meshKey;
    }
    if (b.trace) {
      objects.setCurves(b.trace.components, b.trace.closed, b.trace.active);
      drawn.traceKey = b.traceKey;
    }
  }

  function markerStages(b) {
    return markerStagesOf(b, objects, limits.violationMask, () => display.markerSize);
  }
  function placeMarkers(b) {
    for (const stage of markerStages(b)) stage();
  }

  /** Fit the camera to what matters: the curve inside the bounds, the samples, the arm. */
  function frameCamera(b, points = framingPoints(b)) {
    if (!views.fitPoints(points)) {
      const [x0, y0, z0, x1, y1, z1] = b.bounds;
      views.frame([
        [x0, y0, z0],
        [x1, y1, z1],
      ]);
    }
    saveViewSoon();
  }

  // ---- lil-gui: display toggles and the mesh resolution -------------------------------------
  const gui = new GUI({ container: $('gui'), title: 'Display', width: 320 });
  gui.onChange(() => {
    views.invalidate();
    saveViewSoon();
  });
  gui
    .add(display, 'resolution', 8, 160, 1)
    .name('mesh resolution')
    .onFinishChange((r) => session.edit((d) => (d.resolution = r)));
  // Toggles that only set the objects' display flag of the same name.
  const OBJECT_TOGGLES = [
    ['surfaceG', 'surface g'],
    ['surfaceQ', 'surface q'],
    ['opacity', 'surface opacity', 0.05, 1, 0.01],
    ['otherComponents', 'other components'],
    ['markers', 'sample markers'],
  ];
  for (const [key, label, ...range] of OBJECT_TOGGLES) {
    gui
      .add(display, key, ...range)
      .name(label)
      .onChange((v) => (objects.display[key] = v));
  }
  gui
    .add(display, 'markerSize', 0.3, 3, 0.05)
    .name('marker size')
    .onChange(() => {
      if (current) {
        placeMarkers(current);
        objects.setCurrent(-1);
        objects.setCurrent(timeline.frame);
      }
    });
  gui
    .add(display, 'arm')
    .name('arm')
    .onChange((v) => arms.forEach((a) => (a.enabled = v)));
  gui
    .add(display, 'arrows')
    .name('∇g ∇q k c arrows')
    .onChange((v) => {
      overlay.enabled = v;
      onFrame(timeline.frame);
    });
  /** Push `display` into the objects (after a saved view set it). */
  function applyDisplay() {
    for (const [key] of OBJECT_TOGGLES) objects.display[key] = display[key];
    arms.forEach((a) => (a.enabled = display.arm));
    overlay.enabled = display.arrows;
    if (current) placeMarkers(current);
    gui.controllersRecursive().forEach((c) => c.updateDisplay());
    views.invalidate();
  }

  $('math').addEventListener('toggle', () => onFrame(timeline.frame));

  // ---- picking the start point on the curve -------------------------------------------------
  const raycaster = new THREE.Raycaster();
  const ndc = new THREE.Vector2();
  let down = null;
  const gl = $('gl');
  gl.addEventListener('pointerdown', (e) => (down = { x: e.clientX, y: e.clientY, t: performance.now() }));
  gl.addEventListener('pointerup', (e) => {
    if (!down || !current) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    const quick = performance.now() - down.t < 600;
    down = null;
    if (moved > 4 || !quick || e.button !== 0) return;
    if (views.viewAt(e.clientX, e.clientY, ndc) < 0) return;
    raycaster.setFromCamera(ndc, views.camera);
    raycaster.params.Line.threshold = current.radius * 0.02;
    const hit = raycaster.intersectObjects(objects.pickables(), false)[0];
    if (!hit) return;
    const p = hit.point;
    preset = '';
    session.edit((d) => (d.start = [p.x, p.y, p.z].map((x) => +x.toPrecision(12))));
  });

  // ---- files, share link ---------------------------------------------------------------------
  wireExports({
    session,
    client,
    current: () => current,
    viewState,
    onImport: (scene) => {
      preset = '';
      session.load(scene, { reframe: true }).then(() => panel.setPreset(''));
    },
  });

  // ---- the teaching features (teaching.js): tour, embed, figures, theme, offline -------------
  const parts = { views, objects, overlay, plots, editor, timeline, session, panel, display };
  wireTeaching(parts, {
    events,
    embed,
    applyDisplay,
    applyView,
    viewState,
    frameCamera,
    current: () => current,
    placeMarkers: () => current && placeMarkers(current),
    // A whole scene from outside (an embed message): taken or refused as a whole.
    loadScene: (scene) => ((preset = ''), session.load(scene, { reframe: true })),
    persistView: () => persist.writeNow(),
  });

  // ---- read-only view for tests and tooling (debugView.js) ----------------------------------
  installDebugView(() => ({
    session,
    client,
    timeline,
    editor,
    current,
    preset,
    viewState,
    views,
    linkPending: persist.pending,
  }));

  // ---- start-up: the hash, else the last saved scene, else the default preset -----------------
  async function start() {
    // The scenes read above (fromHash, saved, newest, linked), in that order of preference.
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
    // An edit that did not compile yet (e.g. a half-typed expression, fps 2000) comes back as
    // it was typed, with its errors at their fields.
    const valid = session.valid;
    if (
      valid &&
      saved.draft &&
      saved.draftBase === sceneText(valid) &&
      sceneText(saved.draft) !== sceneText(valid)
    ) {
      // With the locks it was typed with: a typed (locked) arm keeps its own errors instead of
      // following a curve edit that failed (found by the soak, seed 4).
      if (view?.locks) {
        session.locks.bounds = Boolean(view.locks.bounds);
        session.locks.arm = Boolean(view.locks.arm);
      }
      await session.load(saved.draft, { revert: true, keepLocks: true });
    }
    if (view) applyView(view);
    persist.writeNow();
    // Performance marks read by the benchmark (bench/page.mjs, bench/fluid.mjs): the first rendered
    // frame, and the main-thread time of every animation frame — the per-frame measures only when
    // the benchmark's probe is installed (window.__vcProbe, before the page's scripts): otherwise a
    // long session would keep one entry per frame for ever. The render paths' counters, a way
    // to draw by one path (bench/fluid.mjs, bench/screens.mjs) and the views (for such tools).
    window.__velocurveRender = {
      stats: views.stats,
      drawAs: views.drawAs,
      setFrame: (n) => timeline.setFrame(n),
      views,
    };
    let first = true;
    let shownTag = views.stats.shownTag;
    const measured = Boolean(window.__vcProbe);
    views.renderer.setAnimationLoop((now) => {
      const t0 = performance.now();
      // Half-way through drawing a bundle nothing is drawn: a frame of the half-drawn scene cost
      // the GPU what the finished one does (300–500 ms), and the finished one waited behind it.
      let drew = false;
      if (!drawing && !restFrame) {
        timeline.tick(now);
        drew = views.update();
      }
      restFrame = false;
      // The canvas shows a newer bundle: a scene waiting behind it goes to the worker (client.js).
      if (views.stats.shownTag !== shownTag) {
        shownTag = views.stats.shownTag;
        client.drawn();
      }
      if (measured) performance.measure('velocurve:frame', { start: t0, end: performance.now() });
      // The first frame that put the scene on the canvas.
      if (first && drew) {
        first = false;
        performance.mark('velocurve:first-frame');
      }
    });
    performance.mark('velocurve:ready'); // the end of the start-up, for the soak's trace
    body.dataset.ready = 'true';
    events.dispatchEvent(new Event('ready'));
  }
  return start();
}
