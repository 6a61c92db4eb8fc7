// The Display panel (lil-gui): the display settings of the application state (store.state
// .display) bound to toggles and sliders; changes touch materials and visibility only, except
// the mesh resolution, which is a scene field (an edit).
import GUI from 'lil-gui';

/** Toggles that only set the objects' display flag of the same name. */
const OBJECT_TOGGLES = [
  ['surfaceG', 'surface g'],
  ['surfaceQ', 'surface q'],
  ['opacity', 'surface opacity', 0.05, 1, 0.01],
  ['otherComponents', 'other components'],
  ['markers', 'sample markers'],
];

/**
 * The Display panel in `container`. `parts`: views, objects, arms, overlay, session, timeline
 * (read when a control changes); `drawer` (placeMarkers); `onFrame(n)` redraws the frame's
 * arrows. Returns the gui and `applyDisplay()`, which pushes the display settings into the
 * objects (after a saved view or the tour set them).
 */
export function createDisplayGui(container, store, parts, { drawer, onFrame }) {
  const display = store.state.display;
  const gui = new GUI({ container, title: 'Display', width: 320 });
  gui.onChange(() => {
    parts.views.invalidate();
    store.viewChanged();
  });
  gui
    .add(display, 'resolution', 8, 160, 1)
    .name('mesh resolution')
    .onFinishChange((r) => parts.session.edit((d) => (d.resolution = r)));
  for (const [key, label, ...range] of OBJECT_TOGGLES) {
    gui
      .add(display, key, ...range)
      .name(label)
      .onChange((v) => (parts.objects.display[key] = v));
  }
  gui
    .add(display, 'markerSize', 0.3, 3, 0.05)
    .name('marker size')
    .onChange(() => {
      const vm = store.state.viewModel;
      if (vm) {
        drawer.placeMarkers(vm);
        parts.objects.setCurrent(-1);
        parts.objects.setCurrent(parts.timeline.frame);
      }
    });
  gui
    .add(display, 'arm')
    .name('arm')
    .onChange((v) => parts.arms.forEach((a) => (a.enabled = v)));
  gui
    .add(display, 'arrows')
    .name('∇g ∇q k c arrows')
    .onChange((v) => {
      parts.overlay.enabled = v;
      onFrame(parts.timeline.frame);
    });

  function applyDisplay() {
    for (const [key] of OBJECT_TOGGLES) parts.objects.display[key] = display[key];
    parts.arms.forEach((a) => (a.enabled = display.arm));
    parts.overlay.enabled = display.arrows;
    if (store.state.viewModel) drawer.placeMarkers(store.state.viewModel);
    gui.controllersRecursive().forEach((c) => c.updateDisplay());
    parts.views.invalidate();
  }
  return { gui, applyDisplay };
}
