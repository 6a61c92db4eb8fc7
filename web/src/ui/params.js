// The scene's named parameters in the panel: one row per parameter (a slider around its value,
// its number, a remove button, its error line and its "unused" line), and the name field with
// Add. Every edit calls onEdit(change, {curve: true}): a parameter changes the curve. A
// parameter that neither g nor q names (scene/paramUse.js) says so on its row, and its remove
// button then reads "Remove": it changes nothing and would only travel with the scene file.
import { numberOrText } from '../scene/fields.js';
import { formatField } from '../base/format.js';

const NAME_RE = /^[A-Za-z_][A-Za-z0-9_]*$/;
const CURVE = { curve: true };

/** A slider range around a value, fixed while the slider is dragged. */
function rangeFor(v) {
  const w = Math.max(Math.abs(v), 1);
  return [v - w, v + w];
}

/** The elements of parameter `name`'s row: label, slider, number, remove button, error line,
 * unused line. */
function rowElements(name) {
  const row = document.createElement('div');
  row.className = 'param';
  const id = `param-${name}`;
  const key = `params.${name}`;
  const label = document.createElement('label');
  label.htmlFor = id;
  label.textContent = name;
  const range = document.createElement('input');
  range.type = 'range';
  range.id = id;
  range.step = 'any';
  const number = document.createElement('input');
  number.inputMode = 'decimal';
  number.setAttribute('aria-label', `${name} value`);
  const del = document.createElement('button');
  del.type = 'button';
  del.className = 'icon';
  del.textContent = '×';
  del.setAttribute('aria-label', `Remove parameter ${name}`);
  const err = document.createElement('p');
  err.className = 'field-error';
  err.id = `err-${key}`;
  err.dataset.for = key;
  err.hidden = true;
  const unused = document.createElement('p');
  unused.className = 'param-unused';
  unused.id = `unused-${key}`;
  unused.textContent = 'unused: in neither g nor q';
  unused.hidden = true;
  for (const el of [range, number]) {
    el.dataset.field = key;
    el.setAttribute('aria-describedby', `${err.id} ${unused.id}`);
  }
  del.setAttribute('aria-describedby', unused.id);
  row.append(label, range, number, del, err, unused);
  return { row, range, number, del, unused };
}

/** Show row `r` as used by g or q, or as unused (its note shown, its button reading Remove). */
function showUse(r, used) {
  r.unused.hidden = used;
  r.row.classList.toggle('unused', !used);
  r.del.textContent = used ? '×' : 'Remove';
}

/** Parameter `name`'s row, wired: the slider and the number follow each other. */
function paramRow(name, value, onEdit) {
  const { row, range, number, del, unused } = rowElements(name);
  const setRange = (v) => {
    const [lo, hi] = rangeFor(v);
    range.min = String(lo);
    range.max = String(hi);
    range.value = String(v);
  };
  if (typeof value === 'number') setRange(value);
  number.value = formatField(value);
  range.addEventListener('input', () => {
    const v = parseFloat(range.value);
    number.value = formatField(v);
    onEdit((d) => (d.params[name] = +v.toPrecision(12)), CURVE);
  });
  number.addEventListener('input', () => {
    const v = numberOrText(number.value);
    if (typeof v === 'number') {
      if (v < parseFloat(range.min) || v > parseFloat(range.max)) setRange(v);
      else range.value = String(v);
    }
    onEdit((d) => (d.params[name] = v), CURVE);
  });
  del.addEventListener('click', () =>
    onEdit((d) => {
      const p = { ...d.params };
      delete p[name];
      d.params = p;
    }, CURVE),
  );
  return { row, range, number, del, unused, setRange };
}

/** The parameter list in `list`, the name field `newName` and its Add button. Returns
 * `render(params, active, used)`, which shows the draft's parameters (not in the field
 * `active`), each marked unused unless its name is in the Set `used`. */
export function createParamList(list, newName, addBtn, onEdit) {
  const rows = new Map(); // name → {row, range, number, del, unused, setRange}

  function addParam() {
    const name = newName.value.trim();
    if (!NAME_RE.test(name)) {
      // The core would say the same of the scene file; say it here, where the name is typed.
      onEdit((d) => (d.params = { ...(d.params ?? {}), [name]: 1 }), CURVE);
      return;
    }
    newName.value = '';
    onEdit((d) => {
      d.params = { ...(d.params ?? {}), [name]: d.params?.[name] ?? 1 };
    }, CURVE);
  }
  addBtn.addEventListener('click', addParam);
  newName.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') {
      e.preventDefault();
      addParam();
    }
  });

  return function render(params, active, used) {
    for (const [name, r] of rows) {
      if (!(name in params)) {
        r.row.remove();
        rows.delete(name);
      }
    }
    for (const [name, value] of Object.entries(params)) {
      let r = rows.get(name);
      if (!r) {
        r = paramRow(name, value, onEdit);
        rows.set(name, r);
        list.append(r.row);
      } else if (active !== r.range && active !== r.number) {
        if (typeof value === 'number') r.setRange(value);
        r.number.value = formatField(value);
      }
      showUse(r, used.has(name));
    }
    list.classList.toggle('empty', rows.size === 0);
  };
}
