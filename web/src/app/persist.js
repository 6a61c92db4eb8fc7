// Where the page keeps the scene it shows and its view (scene/storage.js does the writing): the
// share link in the URL and the saved view follow every drawn scene — at once after a pause, at
// most every LINK_MS while scenes come in quick succession (a slider drag): each
// history.replaceState of the hash costs the browser process part of a drag frame. A reload in
// between still gets the newest scene: the tab keeps it with the links it wrote
// (scene/storage.js saveNewest, newestOfTab). A camera
// change alone saves the view in localStorage only, after VIEW_MS (a timer must never overwrite
// a link the user has just pasted).
import { writeHash, saveView, forgetTabLinks } from '../scene/storage.js';

export const LINK_MS = 500;
const VIEW_MS = 250;

/** `scene()` is the valid scene shown (or null), `view()` the view state (app/viewState.js). */
export function createPersistence({ scene, view }) {
  let viewTimer = 0;
  let linkTimer = 0;
  let linkAt = -Infinity;

  /** The link and the saved view, now. */
  function writeNow() {
    clearTimeout(linkTimer);
    linkTimer = 0;
    linkAt = performance.now();
    if (!scene()) return;
    const v = view();
    writeHash(scene(), v);
    saveView(v);
  }

  /** The link and the saved view after a drawn scene: now, or LINK_MS after the last write. */
  function linkSoon() {
    const wait = linkAt + LINK_MS - performance.now();
    if (wait <= 0 && !linkTimer) writeNow();
    else if (!linkTimer) linkTimer = setTimeout(writeNow, Math.max(0, wait));
  }

  /** The saved view (not the link) a moment after the camera or a setting changed. */
  function saveViewSoon() {
    clearTimeout(viewTimer);
    viewTimer = setTimeout(() => scene() && saveView(view()), VIEW_MS);
  }

  // A link the user navigated to (a hash-only change) is not overwritten by a pending write, and
  // a reload shows it, not the tab's newest scene. Nothing is written when the page is left: a
  // reload has taken the URL by then (a write in pagehide would not reach it).
  window.addEventListener('hashchange', () => {
    clearTimeout(linkTimer);
    linkTimer = 0;
    forgetTabLinks();
  });

  return { writeNow, linkSoon, saveViewSoon, pending: () => linkTimer !== 0 };
}
