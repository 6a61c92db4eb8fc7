// The guided tour (the Tour button; this module loads on first use): ten steps through the paper
// on the scene on screen (tourSteps.js, the steps as data; tourVisuals.js, the tour's own
// objects). Each step sets what is shown (display, arrows, camera, frame; step 8 also the
// method) and says it with the scene's own numbers at the current frame. Back/Next, ← and →
// while the tour has focus; Esc or Close leaves it with the page as it was (scene, method,
// display, camera, frame, playback). The tour is a non-modal role="dialog" named "Tour"; the
// step text is a polite live region.
//
// `app`, the port the tour works through: current(), viewState(), applyView(v), display,
// applyDisplay(), frameCamera(b), persistView(), events ('drawn', 'frame'), and the parts
// session, timeline, views, overlay.
import { layout } from '../compute/layout.js';
import { sceneText } from '../scene/storage.js';
import { TOUR_LENGTH } from './embed.js';
import { STEPS } from './tourSteps.js';
import { createVisuals } from './tourVisuals.js';

if (STEPS.length !== TOUR_LENGTH) throw new Error('tour: TOUR_LENGTH is out of date');

/** The tour open, if any (one per page). */
const opened = { tour: null };

/** Open the tour (or go to `step`, 1-based, when it is open). */
export async function openTour(app, step = 1) {
  if (!app.current()) return;
  if (!opened.tour) opened.tour = createTour(app);
  await opened.tour.go(Math.min(Math.max(step, 1), STEPS.length) - 1);
}

const DIALOG = `
    <div class="tour-head">
      <h2 id="tour-title">Tour</h2>
      <span class="tour-count"></span>
      <button type="button" class="tour-close" aria-label="Close the tour (Esc)">Close</button>
    </div>
    <h3 class="tour-step"></h3>
    <div id="tour-text" class="tour-text" aria-live="polite"></div>
    <div class="tour-nav">
      <button type="button" class="tour-back">Back</button>
      <button type="button" class="tour-next">Next</button>
    </div>`;

/** The tour's dialog, appended to #stage: its root and the elements it fills. */
function createDialog() {
  const root = document.createElement('section');
  root.className = 'tour';
  root.setAttribute('role', 'dialog');
  root.setAttribute('aria-modal', 'false');
  root.setAttribute('aria-labelledby', 'tour-title');
  root.setAttribute('aria-describedby', 'tour-text');
  root.tabIndex = -1;
  root.innerHTML = DIALOG;
  document.getElementById('stage').append(root);
  const [count, step, text, back, next, close] = [
    '.tour-count',
    '.tour-step',
    '.tour-text',
    '.tour-back',
    '.tour-next',
    '.tour-close',
  ].map((s) => root.querySelector(s));
  return { root, count, step, text, back, next, close };
}

/** What the tour puts back when it closes: the view, the draft, the math panel, playback. */
function savePage(app) {
  return {
    view: structuredClone(app.viewState()),
    draft: structuredClone(app.session.draft),
    mathOpen: document.getElementById('math').open,
    playing: app.timeline.playing,
  };
}

/** The tour's frame: the one on screen, unless it is the first or the last. */
function tourFrameOf(count, frame) {
  return frame > 0 && frame < count - 1 ? frame : Math.round((count - 1) / 3);
}

/** The scene's numbers at the frame shown, for the steps' text. */
function contextOf(b, frame) {
  const F = layout.frame;
  const n = Math.min(frame, b.count - 1);
  return { b, scene: b.scene, n, f: b.velocity.frames, i: n * F.Stride };
}

/** The points that frame the camera close to the sample: a box a few eq. (10) steps around it. */
function closeUpPoints(b, n) {
  const F = layout.frame;
  const f = b.velocity.frames;
  const i = n * F.Stride;
  const p = f.subarray(i + F.P, i + F.P + 3);
  const h = Math.max(2 * Math.hypot(...f.subarray(i + F.TermV, i + F.TermV + 3)), b.radius * 0.02);
  const pts = [];
  for (let j = 0; j < 8; j++)
    pts.push(p[0] + (j & 1 ? h : -h), p[1] + (j & 2 ? h : -h), p[2] + (j & 4 ? h : -h));
  return [pts];
}

/** The tour on `app`: shows step `index` (go), follows the scene and frame, closes (close). */
function createTour(app) {
  const { session, timeline, views, overlay } = app;
  const math = document.getElementById('math');
  const saved = savePage(app);
  // The method step 8 shows: taylor, unless the scene already uses a Taylor method.
  const originalMethod = saved.draft?.method ?? 'exact';
  const state = {
    open: true,
    index: 0,
    token: 0, // the newest go(); an older one still waiting on a recompute stops there
    focused: [], // the elements the step outlines
    frame: tourFrameOf(app.current().count, timeline.frame),
    driftMethod: originalMethod === 'exact' ? 'taylor' : originalMethod,
    originalMethod,
  };
  timeline.setPlaying(false);
  math.open = true;
  const ui = createDialog();
  const visuals = createVisuals(views.scene);

  /** Text and drawings of the step shown, at the frame shown (after any change). */
  function update() {
    if (!state.open) return;
    const s = STEPS[state.index];
    const c = contextOf(app.current(), timeline.frame);
    ui.count.textContent = `step ${state.index + 1} of ${STEPS.length}`;
    ui.step.textContent = s.title;
    ui.text.innerHTML = `<p>${s.text(c)}</p>`;
    const pos = c.b.exact ?? c.b.velocity.positions;
    const nextP = c.n + 1 < c.b.count ? Array.from(pos.subarray(3 * (c.n + 1), 3 * (c.n + 2))) : null;
    visuals.show(s, c.f, c.i, nextP);
    // A focused button that becomes disabled would drop the focus out of the tour.
    if (state.index === 0 && document.activeElement === ui.back) ui.next.focus();
    ui.back.disabled = state.index === 0;
    ui.next.textContent = state.index === STEPS.length - 1 ? 'Done' : 'Next';
    views.invalidate();
  }

  /** The method step `s` wants (the drift step's, else the page's own), recomputed if needed. */
  async function setMethod(s) {
    const want = s.method ? state.driftMethod : state.originalMethod;
    if ((session.draft?.method ?? 'exact') === want) return;
    await session.edit((d) => (d.method = want));
    // Back to the scene as it was: the preset it is shows again.
    if (sceneText(session.draft) === sceneText(saved.draft))
      app.applyView({ preset: saved.view.preset, method: saved.view.method });
  }

  /** Outline the elements step `s` names. */
  function focusOn(s) {
    for (const el of state.focused) el.classList.remove('tour-focus');
    const $ = (id) => document.getElementById(id);
    state.focused = (s.focus ?? []).map((id) => $(id)?.closest('figure') ?? $(id)).filter(Boolean);
    for (const el of state.focused) el.classList.add('tour-focus');
  }

  async function go(k) {
    const my = ++state.token;
    state.index = k;
    const s = STEPS[k];
    await setMethod(s);
    if (my !== state.token || !state.open) return;
    Object.assign(app.display, saved.view.display, s.display);
    app.applyDisplay();
    overlay.only(s.arrows ?? null);
    const b = app.current();
    timeline.setFrame(s.frame === 'last' ? b.count - 1 : Math.min(state.frame, b.count - 1));
    overlay.show(timeline.frame); // the arrows just enabled, at the frame shown
    if (s.camera === 'fit') app.frameCamera(b);
    else if (s.camera === 'point') views.fitPoints(closeUpPoints(b, timeline.frame));
    focusOn(s);
    update();
    if (!ui.root.contains(document.activeElement)) ui.root.focus();
  }

  async function close() {
    if (!state.open) return;
    state.open = false;
    opened.tour = null;
    state.token++;
    document.removeEventListener('keydown', onDocKey, true);
    app.events.removeEventListener('drawn', update);
    app.events.removeEventListener('frame', update);
    ui.root.remove();
    visuals.dispose();
    focusOn({});
    overlay.only(null);
    if (saved.draft && sceneText(session.draft) !== sceneText(saved.draft))
      await session.load(saved.draft, { revert: true, keepLocks: true });
    app.applyView(saved.view);
    math.open = saved.mathOpen;
    timeline.setPlaying(saved.playing);
    app.persistView();
    views.invalidate();
    const btn = document.getElementById('btn-tour');
    if (btn && btn.offsetParent !== null) btn.focus();
    else document.getElementById('gl').focus();
    document.body.dataset.tour = 'closed';
  }

  const onDocKey = (e) => {
    if (e.key === 'Escape') {
      e.preventDefault();
      close();
    }
  };
  wireKeys(ui, state, go, close);
  document.addEventListener('keydown', onDocKey, true);
  app.events.addEventListener('drawn', update);
  app.events.addEventListener('frame', update);
  document.body.dataset.tour = 'open';
  return { go, close };
}

/** Back/Next and ← → while the tour has focus; Close. */
function wireKeys(ui, state, go, close) {
  ui.root.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      e.preventDefault();
      e.stopPropagation();
      const k = state.index + (e.key === 'ArrowRight' ? 1 : -1);
      if (k >= 0 && k < STEPS.length) go(k);
    }
  });
  ui.back.addEventListener('click', () => state.index > 0 && go(state.index - 1));
  ui.next.addEventListener('click', () => (state.index < STEPS.length - 1 ? go(state.index + 1) : close()));
  ui.close.addEventListener('click', close);
}
