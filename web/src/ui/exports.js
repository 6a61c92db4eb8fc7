// The page's files and links: Export/Import scene, Export samples (CSV), Export BVH, Copy share
// link, and the notice line that reports on them.
import { download, onFilePicked } from './files.js';
import { writeHash } from '../scene/storage.js';

const $ = (id) => document.getElementById(id);

/** Show `msg` in the notice line ('' hides it). */
export function notice(msg) {
  const el = $('notice');
  el.textContent = msg;
  el.hidden = !msg;
}

/** Say how an import went, next to the Import button: `refused` as an alert (it names the
 * file and why), else as a status. '' hides it. */
export function importResult(msg, refused = false) {
  const el = $('import-result');
  el.setAttribute('role', refused ? 'alert' : 'status');
  el.classList.toggle('refused', refused);
  el.textContent = msg;
  el.hidden = !msg;
}

/** Wire the file buttons. `current()` is the view model drawn, `onImport(scene)` loads a scene
 * (resolving the session's answer), `viewState()` the view for share links. */
export function wireExports({ session, client, current, onImport, viewState }) {
  $('btn-export').addEventListener('click', () => {
    const v = session.valid;
    if (v) download('velocurve-scene.json', JSON.stringify(v, null, 2) + '\n', 'application/json');
  });
  $('btn-import').addEventListener('click', () => $('file-import').click());
  onFilePicked(
    $('file-import'),
    async (text, name) => {
      let scene;
      try {
        scene = JSON.parse(text);
      } catch (e) {
        importResult(`Not imported: ${name}: scene: invalid JSON: ${e.message}`, true);
        return;
      }
      importResult(`Importing ${name}…`);
      const res = await onImport(scene);
      if (res?.stale) return importResult(''); // a newer scene took its place
      if (res?.error !== undefined) importResult(`Not imported: ${name}: ${res.error}`, true);
      else importResult(`Imported ${name}.`);
    },
    (e) => importResult(`Not imported: scene: ${e.message}`, true),
  );
  async function exportText(type, name, mime, extra) {
    if (!current()) return;
    try {
      download(name, await client.exportText(type, session.text, extra), mime);
    } catch (e) {
      notice(`${type === 'gltf' ? 'glTF' : type.toUpperCase()} export failed: ${e.message}`);
    }
  }
  $('btn-csv').addEventListener('click', () => exportText('csv', 'velocurve-samples.csv', 'text/csv'));
  $('btn-bvh').addEventListener('click', () => {
    const sequence = $('sel-bvh-seq').value;
    const up = $('chk-bvh-yup').checked ? 'y' : 'z';
    exportText('bvh', `velocurve-${sequence}${up === 'y' ? '-yup' : ''}.bvh`, 'text/plain', { sequence, up });
  });
  $('btn-gltf').addEventListener('click', () =>
    exportText('gltf', 'velocurve.glb', 'model/gltf-binary', { surfaces: true }),
  );
  $('btn-share').addEventListener('click', async () => {
    if (session.valid) writeHash(session.valid, viewState());
    const url = location.href;
    try {
      await navigator.clipboard.writeText(url);
      notice('Share link copied to the clipboard.');
    } catch {
      notice(`Copy this share link: ${url}`);
    }
  });
}
