// The scene being edited and what the core made of it. The draft is what the user has typed
// (any field may be invalid); the valid scene is the last one the core accepted. Every edit
// sends the draft; when the core names a bad field (Error.field), that field is marked where
// it is typed and the draft is sent again with the field's last valid value, so that the rest
// of the scene goes on being computed (fields.js). A whole scene (preset, import, share link)
// is taken or refused as a whole: a bad one keeps the last valid scene drawn.
//
// The box and the arm follow the curve: when an edit changes the curve (g, q, a parameter) and
// the user has not set the box (or the arm) himself, it becomes "auto". `locks` says which the
// user set; it is saved with the view (app/persist.js).
import { sceneText, saveValid, saveDraft } from './storage.js';
import { fieldKey, getAt, withAt, showFieldErrors } from './fields.js';

/** The keys of the fields that define the curve (g, q, parameters). */
const CURVE_KEY = /^(surfaces\.[gq]|params(\..*)?)$/;

/** Most fields reverted in one recompute (each is one more core call). */
const MAX_REVERTS = 12;

/**
 * The editing session: the scene part of the application state (draft, valid scene, messages,
 * locks) and its transitions (edit, load, refresh, revert). `ports`: the worker `client`,
 * the `panel` form it fills, the `alertEl` for the general message, `drawn` (the keys of the
 * mesh and trace the page shows, sent with each request), `onDrawn(bundle, {reframe})`,
 * `onError(res)` and `onRender(draft, opts)` (the fields outside the panel).
 */
export function createSession({ client, panel, alertEl, drawn, onDrawn, onError, onRender = () => {} }) {
  const state = {
    draft: null, // the scene as edited (may be invalid)
    valid: null, // the last scene the core accepted (normalised by the core)
    text: null, // the scene text the drawn bundle was solved from (for the exports)
    revision: 0,
    fieldErrors: new Map(), // field key → message
    general: '', // the error that belongs to no one field
    pageMessage: false, // general is about a whole scene refused (a link, an embedding page), not the draft
    locks: { bounds: false, arm: false },
    lastRevert: false, // how the draft was last sent (an edit, or a whole scene)
    drawnState: null, // {draft, fieldErrors, general, locks} of the scene drawn, for revert()
  };
  const ui = { panel, alertEl, onRender };
  const submit = (opts) => submitDraft(state, ui, { client, drawn, onDrawn, onError }, opts);

  function edit(change, { curve = false } = {}) {
    if (!state.draft) return;
    const d = structuredClone(state.draft);
    change(d);
    if (curve) {
      if (!state.locks.bounds) d.bounds = 'auto';
      if (!state.locks.arm) d.arm = 'auto';
    }
    state.draft = d;
    panel.setPreset('');
    render(state, ui);
    return submit({ revert: true });
  }

  /** Replace the draft with a whole scene (preset, import, share link, start-up). A draft saved
   * from editing is loaded with `revert`, so that its bad fields show where they were typed.
   * With `quiet`, a refusal leaves the form's messages as they were: the caller says it where
   * the scene came from (an imported file, next to its button). */
  function load(scene, { reframe = false, revert = false, keepLocks = false, quiet = false } = {}) {
    // Without `revert` the scene is taken or refused as a whole (see submitDraft).
    const whole = revert
      ? null
      : {
          draft: state.draft,
          locks: { ...state.locks },
          fieldErrors: state.fieldErrors,
          general: state.general,
          pageMessage: state.pageMessage,
          quiet,
        };
    state.draft = scene;
    if (!keepLocks) state.locks.bounds = state.locks.arm = false;
    // Every field shows the new scene, also the one the user was in (a preset chosen while the
    // duration field still had the focus must not keep the typed duration).
    render(state, ui, { whole: true });
    return submit({ reframe, revert, whole });
  }

  return {
    edit,
    load,
    locks: state.locks,
    get draft() {
      return state.draft;
    },
    get valid() {
      return state.valid;
    },
    get text() {
      return state.text;
    },
    get revision() {
      return state.revision;
    },
    /** Compute the draft again (a new worker after the old one died): same fields, same errors. */
    refresh() {
      return state.draft
        ? submit({ revert: state.lastRevert, refresh: true })
        : Promise.resolve({ stale: true });
    },
    /** Back to the scene drawn (after a Cancel): its draft, messages and locks, in the form and
     * in storage. Nothing is computed: the drawn scene is still the page's. */
    revert() {
      const d = state.drawnState;
      if (!d) return;
      state.draft = structuredClone(d.draft);
      state.fieldErrors = new Map(d.fieldErrors);
      state.general = d.general;
      state.pageMessage = false;
      Object.assign(state.locks, d.locks);
      render(state, ui);
      saveValid(state.valid);
      if (state.fieldErrors.size) saveDraft(state.draft, state.valid);
    },
    /** Whether the general error shown is about a whole scene refused, not the draft. */
    get pageMessage() {
      return state.pageMessage;
    },
  };
}

/** The messages at their fields and in the alert. */
function show(state, ui) {
  showFieldErrors(state.fieldErrors, state.general, ui.alertEl);
}

/** The draft in the form, then the messages: the form may rebuild rows (the parameters) and
 * their message elements with them, so the messages come after it. */
function render(state, ui, opts) {
  try {
    ui.panel.render(state.draft, opts);
    ui.onRender(state.draft, opts); // the fields outside the panel (fps, duration)
  } catch (e) {
    // A hostile scene may not even fill the form; the core still says what is wrong with it.
    console.warn('velocurve: could not show the scene in the form:', e);
  }
  show(state, ui);
}

/** Compute `draft`; with `revert`, each bad field the core names is put back to its last valid
 * value (and the box and arm that were to follow a bad curve with it) and the rest computed
 * again, at most MAX_REVERTS times. Resolves {res, sent, errors}. */
async function computeReverting(state, client, drawn, revert) {
  const { valid, locks } = state;
  let sent = state.draft;
  const errors = new Map();
  let res;
  for (let i = 0; ; i++) {
    res = await client.compute(sceneText(sent), () => drawn);
    if (res.stale || res.cancelled) return { res, sent, errors };
    if (res.error === undefined) break;
    const key = revert && valid && i < MAX_REVERTS ? fieldKey(res.field) : null;
    if (key === null || errors.has(key)) break;
    errors.set(key, res.error);
    sent = withAt(sent, key, getAt(valid, key));
    // The curve stays as it was: so do the box and the arm that were to follow it.
    if (CURVE_KEY.test(key)) {
      if (!locks.bounds) sent = withAt(sent, 'bounds', valid.bounds);
      if (!locks.arm) sent = withAt(sent, 'arm', valid.arm);
    }
  }
  return { res, sent, errors };
}

/** The valid scene of an answer: an automatic arm stays "auto" (the core writes the arm it
 * placed), in the draft, in storage and in share links, so that a reload keeps Arm → Auto. */
const validOf = (res, sent) =>
  sent.arm === 'auto' ? { ...res.bundle.scene, arm: 'auto' } : res.bundle.scene;

/** Send the draft; draw the answer (also one a newer edit superseded, drawn meanwhile: see
 * compute/client.js). With `revert`, a bad field is shown at its input and the rest computed
 * with its last valid value. Resolves the client's answer ({bundle} | {error, field} | {stale}). */
async function submitDraft(
  state,
  ui,
  ports,
  { reframe = false, revert = false, refresh = false, whole = null } = {},
) {
  state.lastRevert = revert;
  const user = state.draft;
  const { res, sent, errors } = await computeReverting(state, ports.client, ports.drawn, revert);
  if (res.stale || res.cancelled) return res;
  state.revision++;
  if (res.superseded) {
    // A newer draft is being computed: this answer is drawn meanwhile; the form, the messages
    // and storage wait for the newest (they show what the user typed since).
    state.text = sceneText(sent);
    state.valid = validOf(res, sent);
    state.drawnState = {
      draft: structuredClone(state.valid),
      fieldErrors: new Map(errors),
      general: '',
      locks: { ...state.locks },
    };
    await ports.onDrawn(res.bundle, { reframe });
  } else if (res.error !== undefined && whole) {
    refuseWhole(state, ui, whole, res);
    ports.onError(res);
  } else if (res.error !== undefined) {
    refuseDraft(state, ui, { res, errors, revert, refresh, user });
    ports.onError(res);
  } else {
    accept(state, ui, { res, sent, errors, refresh, user });
    await ports.onDrawn(res.bundle, { reframe });
  }
  document.body.dataset.revision = String(state.revision);
  return res;
}

/** A whole scene (a file, a link, an embedding page) refused as a whole: the form goes back to
 * what it showed, with the message (unless `quiet`: then with its own messages, the caller
 * shows the refusal). The message is about that scene, not the draft: nothing is saved, so a
 * reload does not bring the refused scene back. */
function refuseWhole(state, ui, whole, res) {
  state.draft = whole.draft;
  Object.assign(state.locks, whole.locks);
  state.lastRevert = true;
  state.fieldErrors = whole.fieldErrors;
  state.general = whole.quiet ? whole.general : res.error;
  state.pageMessage = whole.quiet ? whole.pageMessage : true;
  if (state.draft) render(state, ui, { whole: true });
  else show(state, ui);
}

/** Nothing to compute: the last valid scene stays drawn, the draft keeps what was typed. A
 * refresh (the same draft on a new worker) keeps the messages shown, the page's own included. */
function refuseDraft(state, ui, { res, errors, revert, refresh, user }) {
  if (!refresh) {
    state.pageMessage = false;
    const key = fieldKey(res.field);
    state.fieldErrors = revert ? errors : new Map();
    if (key && revert) state.fieldErrors.set(key, res.error);
    state.general = key && revert ? '' : res.error;
  }
  show(state, ui);
  if (state.valid) saveDraft(user, state.valid);
}

/** The answer accepted: the draft becomes the valid scene as the core normalised it, with the
 * bad fields as typed; the form, the messages and storage follow. */
function accept(state, ui, { res, sent, errors, refresh, user }) {
  if (!refresh) {
    state.pageMessage = false;
    state.fieldErrors = errors;
    state.general = '';
  }
  state.text = sceneText(sent);
  state.valid = validOf(res, sent);
  let d = structuredClone(state.valid);
  for (const key of errors.keys()) d = withAt(d, key, getAt(user, key));
  state.draft = d;
  state.drawnState = {
    draft: structuredClone(d),
    fieldErrors: new Map(state.fieldErrors),
    general: state.general,
    locks: { ...state.locks },
  };
  render(state, ui);
  saveValid(state.valid);
  if (errors.size) saveDraft(state.draft, state.valid);
}
