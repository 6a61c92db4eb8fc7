// Drawing a bundle: in stages, a task holding a few ms of light stages and at most one heavy one
// (drawing.js runInSlices), so that a large scene never blocks the page; a newer bundle drawn
// meanwhile supersedes the rest. While a bundle is being drawn the page stays busy
// (body[data-busy]), playback holds its frame (the arms and the timeline would not agree on
// the frame count half-way) and the views draw nothing (app/loop.js). Every stage reads the
// view model (compute/viewModel.js), never a changed bundle.
import { toViewModel } from '../compute/viewModel.js';
import { saveNewest } from '../scene/storage.js';
import { statusText, boxWarningText } from '../ui/status.js';
import { runInSlices, sliceFor, HEAVY_COUNT, markerStagesOf, framingPoints } from './drawing.js';

const $ = (id) => document.getElementById(id);

/**
 * The drawer of bundles into the page's parts. `parts`: the composed page (views, objects,
 * arms, overlay, plots, limits, editor, panel, timeline, gui, session, client; the timeline and
 * gui may be added after this is made), `store` (app/store.js), `drawn` (the mesh and trace
 * keys the worker is told the page has), and the callbacks `onFrame(n)`, `viewState()`,
 * `linkSoon()` and `events` ('drawn' after each bundle's last stage).
 */
export function createBundleDrawer(parts, store, { drawn, onFrame, viewState, linkSoon, events }) {
  const run = { token: 0, lastBounds: '' }; // the newest draw; the bounds last framed

  function showIdle() {
    if (!store.state.drawing) document.body.dataset.busy = String(parts.client.busy);
  }

  async function draw(bundle, reframe) {
    if (run.token === 0) performance.mark('velocurve:first-answer');
    const token = ++run.token;
    const b = toViewModel(bundle, store.state.viewModel, store.state.pageMethod);
    store.setViewModel(b);
    store.setDrawing(true);
    document.body.dataset.busy = 'true';
    try {
      await runInSlices(drawStages(b, reframe, token === 1), () => token !== run.token, sliceFor(b.count));
    } finally {
      if (token === run.token) {
        store.setDrawing(false);
        showIdle();
      }
    }
  }

  /** The stages of drawing view model `b` (see draw). */
  function drawStages(b, reframe, first) {
    const { objects, arms, overlay, plots, limits, views, session } = parts;
    const revision = session.revision; // this bundle's (session.js counts before drawing)
    const shown = { start: null, framing: null };
    return [
      () => drawGeometry(b),
      ...markerStages(b),
      () => {
        // The start marker: where the motion starts, the typed point projected onto the curve.
        shown.start = b.velocity.positions.subarray(0, 3);
        objects.setPoints(b.singular, shown.start, b.radius * 0.025);
        arms[0].setPoses(b.linear.arm, b.linear.positions, b.radius);
        arms[1].setPoses(b.velocity.arm, b.velocity.positions, b.radius);
        overlay.setFrames(b.linear.frames, b.velocity.frames, b.radius);
      },
      ...plots.dataStages(b),
      () => limits.setData(b, b.scene),
      () => showForm(b, shown.start),
      () => {
        // The points to frame, then the fit: two stages (each heavy for a large scene).
        const boundsKey = String(Array.from(b.bounds));
        shown.framing = reframe || boundsKey !== run.lastBounds ? framingPoints(b) : null;
        run.lastBounds = boundsKey;
      },
      () => shown.framing && frameCamera(b, shown.framing),
      () => {
        // The stages after the first changed the static scene too (markers, arms, points): a
        // static layer cached in between is stale.
        views.invalidate();
        views.tag = revision; // the canvas says when it shows this bundle (stats.shownTag)
        // A scene loaded (a preset, a file) is drawn at full quality at once; an edit may be one
        // of a burst (a slider drag): the views decide. Not the page's first scene: its first
        // frame stays the fast one, whose programs the start-up warmed (startup.test.mjs).
        if (reframe && !first) views.settle();
        const s = b.scene;
        parts.timeline.setTiming(b.count, s.fps, s.duration);
        parts.timeline.showTiming(session.draft.fps, session.draft.duration);
        store.setDrawing(false); // onFrame waits while a bundle is drawn: this stage shows it
        store.setRestFrame(b.count > HEAVY_COUNT);
        onFrame(parts.timeline.frame);
        saveNewest(session.valid, viewState());
        linkSoon();
        events.dispatchEvent(new Event('drawn'));
      },
    ];
  }

  /** The first stage: surfaces and curves (when the bundle has them). */
  function drawGeometry(b) {
    parts.views.invalidate();
    if (b.meshes) {
      b.meshes.forEach((m, i) => parts.objects.setSurface(i, m.positions, m.normals, m.indices, m.coarse));
      drawn.meshKey = b.meshKey;
    }
    if (b.trace) {
      parts.objects.setCurves(b.trace.components, b.trace.closed, b.trace.active);
      drawn.traceKey = b.traceKey;
    }
  }

  /** The speed editor, the errors, the solved box and arm, the status line and box warning. */
  function showForm(b, start) {
    const { editor, panel, session } = parts;
    const s = b.scene;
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
    store.state.display.resolution = s.resolution;
    parts.gui.controllersRecursive().forEach((c) => c.updateDisplay());
  }

  function markerStages(b) {
    return markerStagesOf(b, parts.objects, parts.limits.violationMask, () => store.state.display.markerSize);
  }

  /** The markers of view model `b` again (a new marker size, theme or display). */
  function placeMarkers(b) {
    for (const stage of markerStages(b)) stage();
  }

  /** Fit the camera to what matters: the curve inside the bounds, the samples, the arm. */
  function frameCamera(b, points = framingPoints(b)) {
    if (!parts.views.fitPoints(points)) {
      const [x0, y0, z0, x1, y1, z1] = b.bounds;
      parts.views.frame([
        [x0, y0, z0],
        [x1, y1, z1],
      ]);
    }
    store.viewChanged();
  }

  return { draw, placeMarkers, frameCamera, showIdle };
}
