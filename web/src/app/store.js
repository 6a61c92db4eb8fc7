// The application state: one object the page's parts read, changed only by the transitions
// below, each announced by a change event. The scene part (the draft as typed, the last valid
// scene, the messages and the locks of box and arm) is the editing session's
// (scene/session.js): the store holds the session and reads through it.
//
//   viewModel   the bundle drawn and what the page derives from it (compute/viewModel.js)
//   preset      the preset shown unchanged, '' for a custom scene
//   pageMethod  PAGE_METHOD (the three.js arc table on top of method exact) or ''
//   display     the display settings (lil-gui): materials and visibility only
//   frame       the frame shown
//   drawing     a bundle is half-drawn (drawing stages, app/bundleDrawer.js): nothing is drawn
//   restFrame   the next animation frame draws no view (after a heavy bundle's last stage)
//
// Events (store.events): 'preset', 'pageMethod', 'viewModel', 'frame', and 'view' when the
// frame or something else the saved view holds changed (viewChanged): app/app.js saves the view
// on it, in one place (app/persist.js, soon after).

/** The display settings a page starts with. */
export const DISPLAY_DEFAULTS = Object.freeze({
  surfaceG: true,
  surfaceQ: true,
  opacity: 0.38,
  otherComponents: true,
  markers: true,
  markerSize: 1,
  arm: true,
  arrows: true,
  resolution: 48,
});

/** A new application state; `session` is attached once it exists (attachSession). */
export function createStore() {
  const state = {
    session: null,
    viewModel: null,
    preset: '',
    pageMethod: '',
    display: { ...DISPLAY_DEFAULTS },
    frame: 0,
    drawing: false,
    restFrame: false,
  };
  const events = new EventTarget();
  const emit = (type, detail) => events.dispatchEvent(new CustomEvent(type, { detail }));
  return {
    events,
    /** The state, read-only by convention: change it through the transitions. */
    get state() {
      return state;
    },
    attachSession(session) {
      state.session = session;
    },
    get draft() {
      return state.session?.draft ?? null;
    },
    get valid() {
      return state.session?.valid ?? null;
    },
    get locks() {
      return state.session.locks;
    },
    /** The user changed the scene: it is no longer the preset (the one place it is cleared). */
    edited() {
      if (state.preset === '') return;
      state.preset = '';
      emit('preset', '');
    },
    /** Preset `name` is shown unchanged ('' for none). */
    setPreset(name) {
      if (state.preset === name) return;
      state.preset = name;
      emit('preset', name);
    },
    setPageMethod(m) {
      if (state.pageMethod === m) return;
      state.pageMethod = m;
      emit('pageMethod', m);
    },
    setViewModel(vm) {
      state.viewModel = vm;
      emit('viewModel', vm);
    },
    setFrame(n) {
      state.frame = n;
      emit('frame', n);
      emit('view');
    },
    setDrawing(on) {
      state.drawing = on;
    },
    setRestFrame(on) {
      state.restFrame = on;
    },
    /** Something the saved view holds changed (camera, display, locks): save it soon. */
    viewChanged() {
      emit('view');
    },
  };
}
