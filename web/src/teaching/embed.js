// Embed mode (?embed=1 — a query, so that the hash keeps the scene; &theme=light|dark picks the
// theme): the two views, the timeline and a compact legend fill any frame from 320×240 up, and
// a postMessage API talks to the parent page.
//   to the page:  {velocurve: "play"} | {velocurve: "pause"} | {velocurve: "seek", frame: n}
//                 | {velocurve: "scene", scene: {…scene file…}} | {velocurve: "tour", step: n}
//   to the parent: {velocurve: "ready"} | {velocurve: "frame", frame: n, t: seconds}
//                 | {velocurve: "error", message}
// Only messages from the parent window with exactly these keys are handled (frame an integer
// ≥ 0, clamped to the last frame; step an integer 1–TOUR_LENGTH); any other message is ignored,
// without an answer. A scene is checked like a share link: the share-link size limit, then the
// core's validator; a refused scene is answered with "error" and the scene shown stays. "frame"
// is sent on every change of the frame shown (playing, seeking, a new scene), after "ready".
// An embedded page never reads or writes this browser's saved scene (scene/storage.js setStorage).
import { hashFor, MAX_HASH_CHARS } from '../scene/storage.js';

/** Steps of the tour (tour.js checks it has this many). */
export const TOUR_LENGTH = 10;

export const isEmbed = (search = location.search) => new URLSearchParams(search).get('embed') === '1';

/** The keys each command takes besides `velocurve`. */
const SHAPES = { play: [], pause: [], seek: ['frame'], scene: ['scene'], tour: ['step'] };

/** The message when it has exactly one of the accepted shapes, else null (ignored). */
export function parseMessage(d) {
  if (!d || typeof d !== 'object' || Object.getPrototypeOf(d) !== Object.prototype) return null;
  if (typeof d.velocurve !== 'string' || !Object.hasOwn(SHAPES, d.velocurve)) return null;
  const want = SHAPES[d.velocurve];
  const keys = Object.keys(d);
  if (keys.length !== want.length + 1 || !want.every((k) => Object.hasOwn(d, k))) return null;
  if (d.velocurve === 'seek' && !(Number.isInteger(d.frame) && d.frame >= 0)) return null;
  if (d.velocurve === 'tour' && !(Number.isInteger(d.step) && d.step >= 1 && d.step <= TOUR_LENGTH))
    return null;
  return d;
}

/** What is wrong with a scene sent by the parent before the core sees it, like a share link. */
function sceneProblem(scene) {
  if (!scene || typeof scene !== 'object' || Array.isArray(scene)) return 'the scene is not a scene object';
  let hash;
  try {
    hash = hashFor(scene);
  } catch (e) {
    return `the scene could not be read (${e.message})`;
  }
  if (hash.length > MAX_HASH_CHARS)
    return `the scene is ${hash.length} characters as a share link, the limit is ${MAX_HASH_CHARS}`;
  return '';
}

/** The full page's address for the page shown (the embed's address without embed/theme). */
export function fullPageUrl(href = location.href) {
  const u = new URL(href);
  u.searchParams.delete('embed');
  u.searchParams.delete('theme');
  return u.href;
}

/** The iframe snippet that embeds the scene of `href` (the page's address with its hash). */
export function embedCode(href = location.href, { width = 800, height = 450 } = {}) {
  const u = new URL(fullPageUrl(href));
  u.searchParams.set('embed', '1');
  const attr = (s) => s.replace(/&/g, '&amp;').replace(/"/g, '&quot;');
  return (
    `<iframe src="${attr(u.href)}" width="${width}" height="${height}" style="border: 0" ` +
    `title="velocurve: velocity interpolation along an implicit curve" loading="lazy"></iframe>`
  );
}

/** Start the API (embed mode only). */
export function createEmbed(app) {
  const parent = window.parent !== window ? window.parent : null;
  const post = (msg) => parent?.postMessage(msg, '*');
  const link = document.getElementById('embed-open');
  let resolveReady;
  let chain = new Promise((r) => (resolveReady = r));
  let ready = false;
  let last = null;

  app.events.addEventListener(
    'ready',
    () => {
      ready = true;
      post({ velocurve: 'ready' });
      resolveReady();
    },
    { once: true },
  );
  app.events.addEventListener('frame', ({ detail: { n, t } }) => {
    if (!ready || (last && last.n === n && last.t === t)) return;
    last = { n, t };
    post({ velocurve: 'frame', frame: n, t });
  });
  app.events.addEventListener('drawn', () => {
    if (link) link.href = fullPageUrl();
    document.getElementById('embed-ghost').hidden = !app.current()?.exact;
  });

  async function handle(d) {
    const { timeline, session } = app;
    if (d.velocurve === 'play') timeline.setPlaying(true);
    else if (d.velocurve === 'pause') timeline.setPlaying(false);
    else if (d.velocurve === 'seek') {
      timeline.setFrame(d.frame);
      if (timeline.playing) timeline.setPlaying(true); // the clock follows the new frame
    } else if (d.velocurve === 'tour') await app.openTour(d.step);
    else if (d.velocurve === 'scene') {
      const problem = sceneProblem(d.scene);
      if (problem) return post({ velocurve: 'error', message: `This scene is not valid: ${problem}` });
      const before = session.valid;
      const res = await app.loadScene(d.scene);
      if (res.error !== undefined) {
        post({ velocurve: 'error', message: `This scene is not valid: ${res.error}` });
        // The form and the draft go back to the scene shown.
        if (before) await session.load(before, { keepLocks: true });
      }
    }
  }

  window.addEventListener('message', (e) => {
    if (!parent || e.source !== parent) return;
    const d = parseMessage(e.data);
    if (!d) return;
    chain = chain
      .then(() => handle(d))
      .catch((err) => post({ velocurve: 'error', message: String(err?.message ?? err) }));
  });
}
