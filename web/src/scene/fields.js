// Errors that belong to one field of the scene. The core names the field of every error it can
// pin on one (Error.field: "fps", "speed.knots[2]", "surfaces.g", "arm.lengths", …). The page
// maps that path to the field's key (the part of the scene an input edits), shows the message
// next to the input (aria-invalid, aria-describedby → the message) and in the page's alert, and
// goes on computing with that field's last valid value: one bad field never blocks the others.

/** The scene key an error's field path belongs to, or null when no one input owns it. */
export function fieldKey(path) {
  if (!path) return null;
  if (path === 'surfaces.g' || path === 'surfaces.q') return path;
  const m = /^params\.(.+)$/.exec(path);
  if (m) return `params.${m[1]}`;
  const top = path.split(/[.[]/, 1)[0];
  return [
    'fps',
    'duration',
    'speed',
    'start',
    'bounds',
    'arm',
    'limits',
    'method',
    'reverse',
    'resolution',
    'params',
  ].includes(top)
    ? top
    : null;
}

function parts(key) {
  if (key.startsWith('params.')) return ['params', key.slice('params.'.length)];
  return key.split('.');
}

/** The value at `key` of a scene (undefined when absent). */
export function getAt(scene, key) {
  let v = scene;
  for (const p of parts(key)) v = v?.[p];
  return v;
}

/** A copy of `scene` with `key` set to `value` (removed when `value` is undefined). */
export function withAt(scene, key, value) {
  const out = structuredClone(scene);
  const ps = parts(key);
  let o = out;
  for (const p of ps.slice(0, -1)) {
    if (!o[p] || typeof o[p] !== 'object') o[p] = {};
    o = o[p];
  }
  const last = ps[ps.length - 1];
  if (value === undefined) delete o[last];
  else o[last] = structuredClone(value);
  return out;
}

/** What a typed number field holds: the number, or the text itself when it is not one (the
 * core then says what is wrong with it, and the text survives a reload as typed). */
export function numberOrText(text) {
  const t = String(text).trim();
  const x = Number(t);
  return t !== '' && Number.isFinite(x) ? x : t;
}

/** Show `errors` (Map key → message) at their fields, and all of them in `alertEl`
 * (role="alert"), with `general` (an error of no one field) first. */
export function showFieldErrors(errors, general, alertEl) {
  for (const el of document.querySelectorAll('[data-field]')) {
    el.setAttribute('aria-invalid', String(errors.has(el.dataset.field)));
  }
  for (const el of document.querySelectorAll('.field-error')) {
    const msg = errors.get(el.dataset.for);
    el.textContent = msg ?? '';
    el.hidden = !msg;
  }
  const lines = [general, ...errors.values()].filter(Boolean);
  alertEl.textContent = lines.join('\n');
  alertEl.hidden = lines.length === 0;
}
