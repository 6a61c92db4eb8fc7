// The scene panel: preset, the expressions g and q, named parameters (sliders, add/remove),
// start point, Reverse, Method, the error readout of the chosen method and the inline error
// (role="alert") with the core's one-line message. Plain labelled HTML; every edit calls
// onEdit(change), where change(draft) mutates a copy of the draft scene.

const NAME_RE = /^[A-Za-z_][A-Za-z0-9_]*$/;

/** A slider range around a value, fixed while the slider is dragged. */
function rangeFor(v) {
  const w = Math.max(Math.abs(v), 1);
  return [v - w, v + w];
}

const fmt = (x) => (Math.abs(x) !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : x.toPrecision(3));

export function createPanel(root, { onEdit, onPreset, presets }) {
  const $ = (sel) => root.querySelector(sel);
  const gIn = $('#in-g');
  const qIn = $('#in-q');
  const list = $('.param-list');
  const newName = $('#new-param');
  const addBtn = $('#add-param');
  const reverse = $('#in-reverse');
  const method = $('#in-method');
  const start = $('#start-readout');
  const alert = $('#error');
  const readout = $('#errors-readout');
  const presetSel = $('#in-preset');

  for (const p of presets) presetSel.add(new Option(p.label, p.name));
  presetSel.value = '';
  presetSel.addEventListener('change', () => {
    if (presetSel.value) onPreset(presetSel.value);
  });

  gIn.addEventListener('input', () => onEdit((d) => (d.surfaces = { ...d.surfaces, g: gIn.value })));
  qIn.addEventListener('input', () => onEdit((d) => (d.surfaces = { ...d.surfaces, q: qIn.value })));
  reverse.addEventListener('change', () => onEdit((d) => (d.reverse = reverse.checked)));
  method.addEventListener('change', () => onEdit((d) => (d.method = method.value)));

  function addParam() {
    const name = newName.value.trim();
    if (!NAME_RE.test(name)) {
      showError(
        `params: '${name}' is not a parameter name (a letter, then letters, digits or '_')`,
        'params',
      );
      return;
    }
    newName.value = '';
    onEdit((d) => {
      d.params = { ...(d.params ?? {}), [name]: d.params?.[name] ?? 1 };
    });
  }
  addBtn.addEventListener('click', addParam);
  newName.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') {
      e.preventDefault();
      addParam();
    }
  });

  const rows = new Map(); // name → {row, range, number}

  function paramRow(name, value) {
    const row = document.createElement('div');
    row.className = 'param';
    const id = `param-${name}`;
    const label = document.createElement('label');
    label.htmlFor = id;
    label.textContent = name;
    const range = document.createElement('input');
    range.type = 'range';
    range.id = id;
    range.step = 'any';
    const number = document.createElement('input');
    number.type = 'number';
    number.step = 'any';
    number.setAttribute('aria-label', `${name} value`);
    const del = document.createElement('button');
    del.type = 'button';
    del.className = 'icon';
    del.textContent = '×';
    del.setAttribute('aria-label', `Remove parameter ${name}`);
    row.append(label, range, number, del);
    const setRange = (v) => {
      const [lo, hi] = rangeFor(v);
      range.min = String(lo);
      range.max = String(hi);
      range.value = String(v);
    };
    setRange(value);
    number.value = String(value);
    range.addEventListener('input', () => {
      const v = parseFloat(range.value);
      number.value = String(+v.toPrecision(6));
      onEdit((d) => (d.params[name] = +v.toPrecision(12)));
    });
    number.addEventListener('input', () => {
      const v = parseFloat(number.value);
      if (!Number.isFinite(v)) return;
      if (v < parseFloat(range.min) || v > parseFloat(range.max)) setRange(v);
      else range.value = String(v);
      onEdit((d) => (d.params[name] = v));
    });
    del.addEventListener('click', () =>
      onEdit((d) => {
        const p = { ...d.params };
        delete p[name];
        d.params = p;
      }),
    );
    return { row, range, number, setRange };
  }

  /** Show a draft scene in the fields (not while the user is in a field it would change). */
  function render(d) {
    const active = document.activeElement;
    if (active !== gIn) gIn.value = d.surfaces?.g ?? '';
    if (active !== qIn) qIn.value = d.surfaces?.q ?? '';
    reverse.checked = Boolean(d.reverse);
    method.value = d.method ?? 'exact';
    const params = d.params ?? {};
    for (const [name, r] of rows) {
      if (!(name in params)) {
        r.row.remove();
        rows.delete(name);
      }
    }
    for (const [name, value] of Object.entries(params)) {
      let r = rows.get(name);
      if (!r) {
        r = paramRow(name, value);
        rows.set(name, r);
        list.append(r.row);
      } else if (active !== r.range && active !== r.number) {
        r.setRange(value);
        r.number.value = String(value);
      }
    }
    list.classList.toggle('empty', rows.size === 0);
    if (Array.isArray(d.start)) {
      start.value = d.start.map((x) => (typeof x === 'number' ? x.toFixed(4) : String(x))).join(', ');
    }
  }

  /** The core's message inline; `field` (the core's Error.field, null when the error is about
   * no one field) is marked invalid. '' clears. */
  function showError(msg, field = null) {
    alert.textContent = msg;
    alert.hidden = !msg;
    gIn.setAttribute('aria-invalid', String(field === 'surfaces.g'));
    qIn.setAttribute('aria-invalid', String(field === 'surfaces.q'));
    for (const [name, r] of rows) {
      const bad = field === `params.${name}`;
      r.range.setAttribute('aria-invalid', String(bad));
      r.number.setAttribute('aria-invalid', String(bad));
    }
  }

  /** The chosen method's errors against exact: [residual, position error, timing error]. */
  function showErrors(methodName, e) {
    readout.textContent =
      methodName === 'exact'
        ? `exact: max residual ${fmt(e[0])} (on the curve, timing exact by construction)`
        : `${methodName} vs exact: max residual ${fmt(e[0])} · timing error ${fmt(e[2])} · ` +
          `position error ${fmt(e[1])}`;
  }

  /** Show which preset is loaded ('' once the scene is edited). */
  function setPreset(name) {
    presetSel.value = name;
  }

  return { render, showError, showErrors, setPreset };
}
