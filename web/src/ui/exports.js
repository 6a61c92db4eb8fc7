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

/** Wire the file buttons. `current()` is the bundle drawn, `onImport(scene)` loads a scene,
 * `viewState()` the view for share links. */
export function wireExports({ session, client, current, onImport, viewState }) {
  $('btn-export').addEventListener('click', () => {
    const v = session.valid;
    if (v) download('velocurve-scene.json', JSON.stringify(v, null, 2) + '\n', 'application/json');
  });
  $('btn-import').addEventListener('click', () => $('file-import').click());
  onFilePicked(
    $('file-import'),
    (text, name) => {
      let scene;
      try {
        scene = JSON.parse(text);
      } catch (e) {
        session.fail(`scene: invalid JSON in ${name}: ${e.message}`);
        return;
      }
      notice(`Imported ${name}.`);
      onImport(scene);
    },
    (e) => session.fail(`scene: ${e.message}`),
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
