// The page's entry, and all it does is boot: start the computing worker and ask it for the first
// scene, then load the rest of the page (app/app.js: three.js, lil-gui, the views). The worker
// loads the wasm core and solves the first scene while this thread evaluates the rest and
// creates the WebGL context. The folders under web/src and what each may import: see their
// README.md files and eslint.config.js (FOLDERS).
import { createClient } from './compute/client.js';
import { readHash, loadSaved, newestOfTab, sceneText, setStorage } from './scene/storage.js';
import { presetScene, DEFAULT_PRESET } from './scene/presets.js';
import { isEmbed } from './teaching/embed.js';
import { probeEarly } from './render/probe.js';

/** The client's callbacks, set by app/app.js; until then a busy change is picked up by main.js
 * (client.busy) and a restart goes unannounced (the client sends the first scene again). */
const hooks = { onBusy: () => {}, onRestart: () => {} };
const client = createClient({
  onBusy: (b) => hooks.onBusy(b),
  onRestart: (e) => hooks.onRestart(e),
});

// Embed mode (?embed=1): views, timeline and legend only; this browser's saved scene untouched.
const embed = isEmbed();
if (embed) setStorage(false);
// The scene shown first: the tab's newest scene when this is a reload of a link it wrote (the
// link follows a drag at most every LINK_MS, persist.js), else the link's, else this browser's
// saved one, else the default preset.
const fromHash = readHash();
const saved = loadSaved();
const newest = fromHash?.scene ? newestOfTab() : null;
const linked = newest ? { scene: newest.scene, view: newest.view ?? fromHash.view } : fromHash;
client.prefetch(sceneText(linked?.scene ?? saved.scene ?? presetScene(DEFAULT_PRESET)));

const app = import('./app/app.js');
// The renderer string, on a throwaway WebGL context, while app/app.js loads: the render pipeline
// is chosen from it (render/context.js), and the GPU process's first context is made meanwhile.
probeEarly();
app
  .then((m) => m.main({ client, hooks, embed, fromHash, saved, newest, linked }))
  .catch((e) => {
    const el = document.getElementById('error');
    el.textContent = `velocurve failed to start: ${e.message ?? e}`;
    el.hidden = false;
    console.error(e);
  });
