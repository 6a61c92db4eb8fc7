// The view: what a share link and a reload bring back besides the scene — the camera, the
// frame, the display settings, the preset shown, which of box and arm the user set (locks) and
// the page-only method.
import { PRESETS } from '../scene/presets.js';
import { sceneText } from '../scene/storage.js';
import { PAGE_METHOD } from '../ui/panel.js';

/**
 * `parts`: views, session, panel, timeline; `drawer` (draw); `applyDisplay()`. Returns
 * `viewState()` (the view now) and `applyView(v)` (display settings, locks, preset and method
 * now; the camera and frame once a scene is drawn; true when the camera was applied).
 */
export function createViewState(store, parts, { drawer, applyDisplay }) {
  const { state } = store;
  const viewState = () => ({
    camera: parts.views.getView(),
    frame: parts.timeline.frame,
    display: { ...state.display },
    preset: state.preset,
    locks: { ...parts.session.locks },
    method: state.pageMethod,
  });

  function applyView(v) {
    if (!v) return false;
    const { session, panel } = parts;
    if (v.display && typeof v.display === 'object') {
      for (const k of Object.keys(state.display)) {
        if (k === 'resolution') continue;
        if (typeof v.display[k] === typeof state.display[k]) state.display[k] = v.display[k];
      }
      applyDisplay();
    }
    if (v.locks) {
      session.locks.bounds = Boolean(v.locks.bounds);
      session.locks.arm = Boolean(v.locks.arm);
    }
    const p = PRESETS.find((x) => x.name === v.preset);
    if (p && sceneText(session.draft) === sceneText(session.valid)) {
      store.setPreset(p.name);
      panel.setPreset(p.name, p.note);
    }
    const m = v.method === PAGE_METHOD ? PAGE_METHOD : '';
    if (m !== state.pageMethod) {
      store.setPageMethod(m);
      panel.setPageMethod(m);
      if (session.draft) panel.render(session.draft);
      if (state.viewModel) drawer.draw(state.viewModel.bundle, false);
    }
    if (Number.isInteger(v.frame)) parts.timeline.setFrame(v.frame);
    return parts.views.setView(v.camera);
  }
  return { viewState, applyView };
}
