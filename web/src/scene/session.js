// The scene being edited and what the core made of it. The draft is what the user has typed
// (any field may be invalid); the valid scene is the last one the core accepted. Every edit
// sends the draft; when the core names a bad field (Error.field), that field is marked where
// it is typed and the draft is sent again with the field's last valid value, so that the rest
// of the scene goes on being computed (fields.js). A whole scene (preset, import, share link)
// is taken or refused as a whole: a bad one keeps the last valid scene drawn.
//
// The box and the arm follow the curve: when an edit changes the curve (g, q, a parameter) and
// the user has not set the box (or the arm) himself, it becomes "auto". `locks` says which the
// user set; it is saved with the view (view.js).
import { sceneText, saveValid, saveDraft } from './storage.js';
import { fieldKey, getAt, withAt, showFieldErrors } from './fields.js';

/** The keys of the fields that define the curve (g, q, parameters). */
const CURVE_KEY = /^(surfaces\.[gq]|params(\..*)?)$/;

/** Most fields reverted in one recompute (each is one more core call). */
const MAX_REVERTS = 12;

export function createSession({ client, panel, alertEl, drawn, onDrawn, onError, onRender = () => {} }) {
  let draft = null; // the scene as edited (may be invalid)
  let valid = null; // the last scene the core accepted (normalised by the core)
  let text = null; // the scene text the drawn bundle was solved from (for the exports)
  let revision = 0;
  let fieldErrors = new Map(); // field key → message
  let general = ''; // the error that belongs to no one field
  let pageMessage = false; // general is the page's own message (session.fail), not the draft's
  const locks = { bounds: false, arm: false };
  let lastRevert = false; // how the draft was last sent (an edit, or a whole scene)
  let drawnState = null; // {draft, fieldErrors, general, locks} of the scene drawn, for revert()

  /** The messages at their fields and in the alert. */
  function show() {
    showFieldErrors(fieldErrors, general, alertEl);
  }

  /** The draft in the form, then the messages: the form may rebuild rows (the parameters) and
   * their message elements with them (found by the soak, seed 6: a refused import put the form
   * back after showing the messages, and a parameter's message vanished). */
  function render(opts) {
    try {
      panel.render(draft, opts);
      onRender(draft, opts); // the fields outside the panel (fps, duration)
    } catch (e) {
      // A hostile scene may not even fill the form; the core still says what is wrong with it.
      console.warn('velocurve: could not show the scene in the form:', e);
    }
    show();
  }

  function edit(change, { curve = false } = {}) {
    if (!draft) return;
    const d = structuredClone(draft);
    change(d);
    if (curve) {
      if (!locks.bounds) d.bounds = 'auto';
      if (!locks.arm) d.arm = 'auto';
    }
    draft = d;
    panel.setPreset('');
    render();
    return submit({ revert: true });
  }

  /** Send the draft; draw the answer (also one a newer edit superseded, drawn meanwhile: see
   * client.js). With `revert`, a bad field is shown at its input and the rest computed with its
   * last valid value. Resolves the client's answer ({bundle} | {error, field} | {stale}). */
  async function submit({ reframe = false, revert = false, refresh = false, whole = null } = {}) {
    lastRevert = revert;
    const user = draft;
    let sent = draft;
    const errors = new Map();
    let res;
    for (let i = 0; ; i++) {
      res = await client.compute(sceneText(sent), () => drawn);
      if (res.stale || res.cancelled) return res;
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
    revision++;
    if (res.superseded) {
      // A newer draft is being computed (client.js): this answer is drawn meanwhile; the form,
      // the messages and storage wait for the newest (they show what the user typed since).
      text = sceneText(sent);
      valid = sent.arm === 'auto' ? { ...res.bundle.scene, arm: 'auto' } : res.bundle.scene;
      drawnState = {
        draft: structuredClone(valid),
        fieldErrors: new Map(errors),
        general: '',
        locks: { ...locks },
      };
      await onDrawn(res.bundle, { reframe });
      document.body.dataset.revision = String(revision);
      return res;
    }
    if (!refresh) pageMessage = false;
    // A refresh (the same draft on a new worker) keeps the messages shown, also one of the page
    // itself (an unreadable file), found by the soak: a refresh must change nothing.
    const shown = refresh ? { fieldErrors, general } : null;
    if (res.error !== undefined && whole) {
      // A whole scene (a file, a link, an embedding page) refused as a whole: the form goes back
      // to what it showed, with the message; it is about that scene, not the draft, so nothing
      // is saved and a reload does not bring it back (found by the soak, seed 2: a refused
      // import was saved as the draft and a reload then took it field by field).
      draft = whole.draft;
      Object.assign(locks, whole.locks);
      lastRevert = true;
      fieldErrors = whole.fieldErrors;
      general = res.error;
      pageMessage = true;
      if (draft) render({ whole: true });
      else show();
      onError(res);
    } else if (res.error !== undefined) {
      // Nothing to compute: the last valid scene stays drawn, the draft keeps what was typed.
      fieldErrors = revert ? errors : new Map();
      const key = fieldKey(res.field);
      if (key && revert) fieldErrors.set(key, res.error);
      general = key && revert ? '' : res.error;
      if (shown) ({ fieldErrors, general } = shown);
      show();
      if (valid) saveDraft(user, valid);
      onError(res);
    } else {
      fieldErrors = errors;
      general = '';
      if (shown) ({ fieldErrors, general } = shown);
      text = sceneText(sent);
      valid = res.bundle.scene;
      // An automatic box or arm stays automatic (the core writes "auto" for the box, the arm it
      // placed for the arm): in the draft, in storage and in share links, so that a reload or a
      // link keeps Arm → Auto ticked (found by the soak, seed 3).
      if (sent.arm === 'auto') valid = { ...valid, arm: 'auto' };
      // The draft: the valid scene as the core normalised it, with the bad fields as typed.
      let d = structuredClone(valid);
      for (const key of errors.keys()) d = withAt(d, key, getAt(user, key));
      draft = d;
      drawnState = {
        draft: structuredClone(d),
        fieldErrors: new Map(fieldErrors),
        general,
        locks: { ...locks },
      };
      render();
      saveValid(valid);
      if (errors.size) saveDraft(draft, valid);
      await onDrawn(res.bundle, { reframe });
    }
    document.body.dataset.revision = String(revision);
    return res;
  }

  /** Replace the draft with a whole scene (preset, import, share link, start-up). A draft saved
   * from editing is loaded with `revert`, so that its bad fields show where they were typed. */
  function load(scene, { reframe = false, revert = false, keepLocks = false } = {}) {
    // Without `revert` the scene is taken or refused as a whole (see submit).
    const whole = revert ? null : { draft, locks: { ...locks }, fieldErrors };
    draft = scene;
    if (!keepLocks) locks.bounds = locks.arm = false;
    // Every field shows the new scene, also the one the user was in (found by the soak, seed 7:
    // a preset chosen while the duration field still had the focus kept the typed duration).
    render({ whole: true });
    return submit({ reframe, revert, whole });
  }

  return {
    edit,
    load,
    locks,
    get draft() {
      return draft;
    },
    get valid() {
      return valid;
    },
    get text() {
      return text;
    },
    get revision() {
      return revision;
    },
    /** Compute the draft again (a new worker after the old one died): same fields, same errors. */
    refresh() {
      return draft ? submit({ revert: lastRevert, refresh: true }) : Promise.resolve({ stale: true });
    },
    /** Back to the scene drawn (after a Cancel): its draft, messages and locks, in the form and
     * in storage. Nothing is computed: the drawn scene is still the page's. */
    revert() {
      if (!drawnState) return;
      draft = structuredClone(drawnState.draft);
      fieldErrors = new Map(drawnState.fieldErrors);
      general = drawnState.general;
      pageMessage = false;
      Object.assign(locks, drawnState.locks);
      render();
      saveValid(valid);
      if (fieldErrors.size) saveDraft(draft, valid);
    },
    /** A message of the page itself (an unreadable file): shown as the general error until the
     * next compute. It is about the file, not the draft: a reload does not bring it back. */
    fail(message) {
      general = message;
      pageMessage = true;
      show();
    },
    /** Whether the general error shown is the page's own (see fail). */
    get pageMessage() {
      return pageMessage;
    },
  };
}
