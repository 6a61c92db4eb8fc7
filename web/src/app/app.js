// Composes the page around the application state (store.js). The scene being edited (the
// draft, scene/session.js) goes to the worker on every edit; each answer (a bundle with
// everything computed) becomes a view model and is drawn once, in stages (bundleDrawer.js);
// playback only moves what is already there. The scene and the view (viewState.js) live in the
// URL hash and localStorage (persist.js). The teaching features (tour, embed mode, figures,
// theme, offline) get narrow ports (teaching/teaching.js); `events` says when a bundle was
// drawn ('drawn'), the frame changed ('frame') and the page is ready ('ready').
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
import { PRESETS, presetScene } from '../scene/presets.js';
import { createPersistence } from './persist.js';
import { wireExports, notice } from '../ui/exports.js';
import { installDebugView } from '../debug/debugView.js';
import { wireTeaching } from '../teaching/teaching.js';
import { createProgress } from '../ui/progress.js';
import { createStore } from './store.js';
import { createBundleDrawer } from './bundleDrawer.js';
import { createDisplayGui } from './displayGui.js';
import { wirePicking } from './picking.js';
import { createViewState } from './viewState.js';
import { loadFirstScene, startLoop } from './startup.js';

const $ = (id) => document.getElementById(id);

/** Build the page around the worker client main.js started (`boot`: the client, its `hooks`,
 * embed mode and the scenes read at start-up, the first of which the worker is computing). */
export async function main(boot) {
  const { client, embed } = boot;
  const store = createStore();
  const events = new EventTarget();
  const parts = { client }; // the page's parts, filled below
  const drawn = { meshKey: null, traceKey: null };
  // The share link and the saved view; saved whenever the store says the view changed.
  const persist = createPersistence({ scene: () => parts.session?.valid, view: () => parts.viewState() });
  store.events.addEventListener('view', () => persist.saveViewSoon());
  document.body.classList.toggle('embed', embed);
  const onFrame = createFrameHandler(store, parts, events);
  const drawer = createBundleDrawer(parts, store, {
    drawn,
    onFrame,
    viewState: () => parts.viewState(),
    linkSoon: persist.linkSoon,
    events,
  });
  wireWorker(boot, parts, drawer);
  await createScene3d(store, parts, boot);
  // The buffer layouts come from the core; every module reads them.
  setLayout(await client.layout());
  parts.plots = createPlots($('plot-v'), $('plot-ds'), $('plot-err'));
  createForm(store, parts, { drawn, drawer, onFrame });
  const { gui, applyDisplay } = createDisplayGui($('gui'), store, parts, { drawer, onFrame });
  parts.gui = gui;
  const { viewState, applyView } = createViewState(store, parts, { drawer, applyDisplay });
  parts.viewState = viewState;
  $('math').addEventListener('toggle', () => onFrame(parts.timeline.frame));
  wirePicking($('gl'), store, parts);
  const loadPreset = (name) => loadPresetInto(store, parts, name);
  const ports = { store, parts, drawer, events, persist, viewState, applyView, applyDisplay };
  wireFeatures(ports, embed);
  await loadFirstScene(parts.session, boot, { loadPreset, applyView });
  persist.writeNow();
  // The render paths' counters, a way to draw by one path (bench/fluid.mjs, bench/screens.mjs)
  // and the views, for such tools.
  const { views, timeline } = parts;
  window.__velocurveRender = {
    stats: views.stats,
    drawAs: views.drawAs,
    setFrame: (n) => timeline.setFrame(n),
    views,
  };
  startLoop(store, parts);
  performance.mark('velocurve:ready'); // the end of the start-up, for the soak's trace
  document.body.dataset.ready = 'true';
  events.dispatchEvent(new Event('ready'));
}

/** The worker's callbacks: busy (with Cancel after a while) and restarts. The draft, the valid
 * scene, the field errors and the view are the page's: a worker that dies loses none of them. */
function wireWorker({ client, hooks }, parts, drawer) {
  // Cancel: stop the worker, keep the scene drawn and its draft.
  const progress = createProgress($('busy'), {
    onCancel() {
      if (!client.cancel()) return;
      parts.session?.revert();
      notice('Cancelled: the scene shown is the last one computed.');
    },
  });
  hooks.onBusy = (b) => {
    progress(b);
    // The drawing of an answer runs after this callback: report idle once it is done.
    if (b) document.body.dataset.busy = 'true';
    else setTimeout(drawer.showIdle, 0);
  };
  // The worker died (a trap, an error, the browser stopped it) and a new one was started: say
  // so; when nothing was pending, compute the scene again on the new worker.
  hooks.onRestart = ({ reason, resent, hung, gaveUp }) => {
    document.body.dataset.workerRestarts = String(client.restarts);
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
    if (!resent && parts.session?.valid) parts.session.refresh();
  };
  // The first scene is being computed since main.js asked for it.
  if (client.busy) hooks.onBusy(true);
}

/** The views, the drawable objects, the two arms and the arrows. */
async function createScene3d(store, parts, { embed }) {
  const views = createViews($('gl'), [$('label-linear'), $('label-velocity')], {
    stacked: embed ? (w, h) => h > w : undefined,
    onRest: () => store.viewChanged(),
  });
  parts.views = views;
  parts.objects = createObjects(views.scene);
  parts.arms = [
    createArm(views.scene, LAYER_LINEAR, COLORS.linear),
    createArm(views.scene, LAYER_VELOCITY, COLORS.velocity),
  ];
  parts.overlay = createOverlay(views.scene, $('math'));
  performance.mark('velocurve:views');
  // The first frame's shaders and render states are made while the page is built and the
  // worker computes.
  views.prepare();
  views.controls.addEventListener('end', () => store.viewChanged());
  $('gl').addEventListener('keyup', () => store.viewChanged());
}

/** What a frame change shows: markers, arms, arrows, the plots' and editors' time cursor. */
function createFrameHandler(store, parts, events) {
  return function onFrame(n, lagging = false) {
    // Half-way through drawing a bundle the frame waits: the last stage shows it.
    if (store.state.drawing) return;
    const { views, objects, arms, overlay, plots, editor, limits, timeline } = parts;
    const vm = store.state.viewModel;
    views.invalidateFrame(lagging);
    objects.setCurrent(n);
    arms[0].show(n);
    arms[1].show(n);
    overlay.show(n, { playing: timeline.playing });
    const t = vm ? vm.velocity.t[Math.min(n, vm.velocity.t.length - 1)] : 0;
    plots.setTime(t);
    editor.setTime(t);
    limits.setTime(t);
    store.setFrame(n);
    events.dispatchEvent(new CustomEvent('frame', { detail: { n, t } }));
  };
}

/** The form: panel, limits, speed editor and timeline around the editing session. Every edit
 * goes through `edit`, which says the scene is no longer the preset. */
function createForm(store, parts, { drawn, drawer, onFrame }) {
  const edit = (change, opts) => {
    store.edited();
    return parts.session.edit(change, opts);
  };
  parts.panel = createPanel($('side'), {
    presets: PRESETS,
    onEdit: edit,
    onPreset: (name) => loadPresetInto(store, parts, name),
    onLock: (kind, locked) => {
      parts.session.locks[kind] = locked;
      store.viewChanged();
    },
    onFit: () => store.state.viewModel && drawer.frameCamera(store.state.viewModel),
    onPageMethod: (m) => store.setPageMethod(m),
  });
  parts.limits = createLimits($('side'), {
    onEdit: (change) => edit(change),
    fit: (length) => parts.client.exportText('fit', parts.session.text, { length }),
  });
  // The form the session fills: the panel and the limits.
  const form = {
    render(d, opts) {
      parts.panel.render(d, opts);
      parts.limits.render(d, opts);
    },
    setPreset: (...a) => parts.panel.setPreset(...a),
  };
  parts.session = createSession({
    client: parts.client,
    panel: form,
    alertEl: $('error'),
    drawn,
    onDrawn: (b, { reframe }) => drawer.draw(b, reframe),
    onError: () => {},
    // A draft the core refused as a whole (nothing drawn) still shows its fps and duration as
    // typed.
    onRender: (d, o) => parts.timeline?.showTiming(d.fps, d.duration, o),
  });
  store.attachSession(parts.session);
  parts.editor = createSpeedEditor($('speed'), { onChange: (speed) => edit((d) => (d.speed = speed)) });
  parts.timeline = createTimeline($('timeline'), {
    onFrame,
    // The math panel is filled less often while playing: the frame paused at, now.
    onPause: (n) => !store.state.drawing && parts.overlay.show(n),
    onTiming: (key, text) => edit((d) => (d[key] = numberOrText(text))),
  });
}

/** Load preset `name`: shown as the preset once drawn; a refusal keeps the preset shown. */
function loadPresetInto(store, parts, name) {
  const p = PRESETS.find((x) => x.name === name);
  const before = store.state.preset;
  store.setPreset(name); // in the view written with the drawn scene
  return parts.session.load(presetScene(name), { reframe: true }).then((res) => {
    if (res.bundle) {
      parts.panel.setPreset(name, p?.note ?? '');
      store.viewChanged();
    } else if (!res.stale) {
      store.setPreset(before);
    }
    return res;
  });
}

/** Exports, the teaching features and the debug view, each through its port. */
function wireFeatures(ports, embed) {
  const { store, parts, drawer, events, persist, viewState, applyView, applyDisplay } = ports;
  const current = () => store.state.viewModel;
  const loadWhole = (scene, opts) => {
    store.edited();
    return parts.session.load(scene, { reframe: true, ...opts });
  };
  wireExports({
    session: parts.session,
    client: parts.client,
    current,
    viewState,
    // A refused file is said next to the Import button and changes nothing else: not the
    // form's messages (quiet), not the preset shown.
    onImport: (scene) => {
      const before = store.state.preset;
      return loadWhole(scene, { quiet: true }).then((res) => {
        if (res.bundle) parts.panel.setPreset('');
        else if (!res.stale) store.setPreset(before);
        return res;
      });
    },
  });
  wireTeaching(parts, {
    events,
    embed,
    display: store.state.display,
    applyDisplay,
    applyView,
    viewState,
    frameCamera: drawer.frameCamera,
    current,
    placeMarkers: () => current() && drawer.placeMarkers(current()),
    // A whole scene from outside (an embed message): taken or refused as a whole.
    loadScene: loadWhole,
    persistView: () => persist.writeNow(),
  });
  installDebugView(() => ({
    session: parts.session,
    client: parts.client,
    timeline: parts.timeline,
    editor: parts.editor,
    plots: parts.plots,
    current: current(),
    preset: store.state.preset,
    viewState,
    views: parts.views,
    linkPending: persist.pending,
  }));
}
