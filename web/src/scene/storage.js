// Where the scene is kept between visits: the URL hash (#scene=<base64url of the scene JSON>
// &view=<base64url of the view JSON>, the share link) and localStorage (the last valid scene,
// the user's draft, which may hold an expression that does not parse yet, and the view). The
// view is what is not part of the scene file: the camera, the current frame, the display
// settings, the preset shown and which of box and arm the user set (see app/viewState.js).
// Per tab (sessionStorage): the links it wrote last and its newest scene, for a reload while the
// link lags a drag (writeHash). Nothing here ever clears localStorage; in embed mode
// (setStorage(false)) nothing touches either storage.

const KEY = 'velocurve:v1';
const HASH_KEY = 'scene';
const VIEW_KEY = 'view';
/** Longest share-link hash accepted, in characters (≈ 150 KB of scene JSON). */
export const MAX_HASH_CHARS = 200_000;

function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) {
    bin += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  }
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(s) {
  const b64 = s.replace(/-/g, '+').replace(/_/g, '/');
  const bin = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
  const bytes = Uint8Array.from(bin, (c) => c.charCodeAt(0));
  return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
}

/** The canonical text of a scene object (the key of drafts and the hash payload). */
export const sceneText = (scene) => JSON.stringify(scene);

/** The hash for a scene (and a view): `#scene=…&view=…`. */
export function hashFor(scene, view = null) {
  const v = view ? `&${VIEW_KEY}=${toBase64Url(JSON.stringify(view))}` : '';
  return `#${HASH_KEY}=${toBase64Url(sceneText(scene))}${v}`;
}

/** Read the scene from a location hash. Returns null when the hash holds no scene,
 * {scene} when it decodes, {error} when it is there but unreadable. */
export function readHash(hash = location.hash) {
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  if (hash.length > MAX_HASH_CHARS) {
    return { error: `the link is ${hash.length} characters long, the limit is ${MAX_HASH_CHARS}` };
  }
  const raw = params.get(HASH_KEY);
  if (raw === null) return null;
  try {
    const scene = JSON.parse(fromBase64Url(raw));
    if (!scene || typeof scene !== 'object' || Array.isArray(scene)) throw new Error('not a scene object');
    let view = null;
    try {
      const v = params.get(VIEW_KEY);
      view = v === null ? null : JSON.parse(fromBase64Url(v));
      if (!view || typeof view !== 'object' || Array.isArray(view)) view = null;
    } catch {
      view = null; // a broken view never costs the scene
    }
    return { scene, view };
  } catch (e) {
    return { error: `the link's scene could not be decoded (${e.message})` };
  }
}

/** Put a scene (and a view) in the URL without adding a history entry. The tab remembers the
 * last links it wrote (sessionStorage): app/persist.js writes the link at most every LINK_MS while a
 * drag goes on, and a reload of one of them takes the tab's newest scene instead (newestOfTab). */
export function writeHash(scene, view = null) {
  const h = hashFor(scene, view);
  if (location.hash !== h) history.replaceState(null, '', h);
  const tab = readTab();
  if (tab.links.at(-1) !== h) writeTab({ ...tab, links: [...tab.links, h].slice(-TAB_LINKS) });
}

// Per tab (sessionStorage survives a reload, not a new tab or visitor): the last links written
// and the newest scene drawn with its view. A write of the link can land after a reload has
// taken the URL (a timer firing as the page unloads), hence more than one link.
const TAB_KEY = 'velocurve:tab';
const TAB_LINKS = 4;
function readTab() {
  if (!where.storage) return { links: [] };
  try {
    const v = JSON.parse(sessionStorage.getItem(TAB_KEY) ?? 'null');
    return v && typeof v === 'object' && Array.isArray(v.links) ? v : { links: [] };
  } catch {
    return { links: [] };
  }
}
function writeTab(v) {
  if (!where.storage) return;
  try {
    sessionStorage.setItem(TAB_KEY, JSON.stringify(v));
  } catch {
    // storage full or disabled: the link itself still holds a scene
  }
}

/** Remember the scene this tab drew last (and its view): what a reload of one of the tab's own
 * links shows. */
export function saveNewest(scene, view) {
  writeTab({ ...readTab(), scene, view });
}

/** Forget the links this tab wrote: the user navigated to a link of their own (hashchange), and
 * a reload must show that one. */
export function forgetTabLinks() {
  writeTab({ ...readTab(), links: [] });
}

/** The tab's newest {scene, view} when `hash` is a link this tab wrote (a reload), else null. */
export function newestOfTab(hash = location.hash) {
  const tab = readTab();
  return tab.links.includes(hash) && tab.scene && typeof tab.scene === 'object'
    ? { scene: tab.scene, view: tab.view && typeof tab.view === 'object' ? tab.view : null }
    : null;
}

/** False in embed mode: an embedded page neither reads nor writes this browser's saved scene. */
const where = { storage: true };
export function setStorage(on) {
  where.storage = on;
}

function readStore() {
  if (!where.storage) return {};
  try {
    const v = JSON.parse(localStorage.getItem(KEY) ?? 'null');
    return v && typeof v === 'object' ? v : {};
  } catch {
    return {};
  }
}

function writeStore(v) {
  if (!where.storage) return;
  try {
    localStorage.setItem(KEY, JSON.stringify(v));
  } catch {
    // storage full or disabled: the hash still holds the scene
  }
}

/** {scene, draft, draftBase}: the last valid scene, and the draft typed on top of it. */
export function loadSaved() {
  const v = readStore();
  return {
    scene: v.scene && typeof v.scene === 'object' ? v.scene : null,
    draft: v.draft && typeof v.draft === 'object' ? v.draft : null,
    draftBase: typeof v.draftBase === 'string' ? v.draftBase : null,
    view: v.view && typeof v.view === 'object' && !Array.isArray(v.view) ? v.view : null,
  };
}

/** Remember the view (camera, frame, display settings, preset, locks), in this tab's too. */
export function saveView(view) {
  const v = readStore();
  v.view = view;
  writeStore(v);
  writeTab({ ...readTab(), view });
}

/** Remember a scene the core accepted (the newest edit): the draft it came from is done. */
export function saveValid(scene) {
  const v = readStore();
  v.scene = scene;
  delete v.draft;
  delete v.draftBase;
  writeStore(v);
}

/** Remember what the user typed (possibly invalid), tied to the valid scene it edits. */
export function saveDraft(draft, base) {
  const v = readStore();
  v.draft = draft;
  v.draftBase = sceneText(base);
  writeStore(v);
}
