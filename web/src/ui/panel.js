// The scene panel: preset (with its "what to notice" line), the expressions g and q, named
// parameters (sliders, add/remove), the start point, Reverse, Method and its error readout, the
// Box and the Arm (Auto, or typed values) and Fit view. Plain labelled HTML; every edit calls
// onEdit(change, {curve}), where change(draft) mutates a copy of the draft scene and `curve`
// says the edit changes the curve (g, q, a parameter), which re-fits an automatic box and arm.
// Errors are shown by fields.js at each input's data-field. Method also lists the page-only
// method "three.js arc table" (arcTable.js): the scene's method stays exact and
// onPageMethod(name) keeps the choice in the view.
import { numberOrText } from '../scene/fields.js';

const NAME_RE = /^[A-Za-z_][A-Za-z0-9_]*$/;

/** A slider range around a value, fixed while the slider is dragged. */
function rangeFor(v) {
  const w = Math.max(Math.abs(v), 1);
  return [v - w, v + w];
}

/** The page-only method in the Method list (not a scene file's method). */
export const PAGE_METHOD = 'three-arc';

/** How the error readout writes a number. */
export const fmt = (x) => (Math.abs(x) !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : x.toPrecision(3));
const show = (x) => (typeof x === 'number' ? String(+x.toPrecision(6)) : String(x ?? ''));

export function createPanel(root, { onEdit, onPreset, onLock, onFit, onPageMethod, presets }) {
  const $ = (sel) => root.querySelector(sel);
  const gIn = $('#in-g');
  const qIn = $('#in-q');
  const list = $('.param-list');
  const newName = $('#new-param');
  const addBtn = $('#add-param');
  const reverse = $('#in-reverse');
  const method = $('#in-method');
  const startIn = $('#in-start');
  const startOut = $('#start-readout');
  const readout = $('#errors-readout');
  const presetSel = $('#in-preset');
  const presetNote = $('#preset-note');
  const boxAuto = $('#box-auto');
  const boxIns = [...root.querySelectorAll('[data-box]')];
  const boxNote = $('#box-note');
  const armAuto = $('#arm-auto');
  const armIns = [...root.querySelectorAll('[data-arm]')];
  const armNote = $('#arm-note');
  const curve = { curve: true };

  for (const p of presets) presetSel.add(new Option(p.label, p.name));
  presetSel.value = '';
  presetSel.addEventListener('change', () => {
    if (presetSel.value) onPreset(presetSel.value);
  });

  gIn.addEventListener('input', () => onEdit((d) => (d.surfaces = { ...d.surfaces, g: gIn.value }), curve));
  qIn.addEventListener('input', () => onEdit((d) => (d.surfaces = { ...d.surfaces, q: qIn.value }), curve));
  reverse.addEventListener('change', () => onEdit((d) => (d.reverse = reverse.checked)));
  let pageMethod = '';
  method.addEventListener('change', () => {
    pageMethod = method.value === PAGE_METHOD ? PAGE_METHOD : '';
    onPageMethod(pageMethod);
    onEdit((d) => (d.method = pageMethod ? 'exact' : method.value));
  });
  startIn.addEventListener('change', () =>
    onEdit((d) => {
      const parts = startIn.value.split(/[\s,;]+/).filter(Boolean);
      d.start = parts.length === 3 ? parts.map(numberOrText) : startIn.value;
    }),
  );
  $('#btn-fit').addEventListener('click', () => onFit());

  function addParam() {
    const name = newName.value.trim();
    if (!NAME_RE.test(name)) {
      // The core would say the same of the scene file; say it here, where the name is typed.
      onEdit((d) => (d.params = { ...(d.params ?? {}), [name]: 1 }), curve);
      return;
    }
    newName.value = '';
    onEdit((d) => {
      d.params = { ...(d.params ?? {}), [name]: d.params?.[name] ?? 1 };
    }, curve);
  }
  addBtn.addEventListener('click', addParam);
  newName.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') {
      e.preventDefault();
      addParam();
    }
  });

  const rows = new Map(); // name → {row, range, number, setRange}

  function paramRow(name, value) {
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
    for (const el of [range, number]) {
      el.dataset.field = key;
      el.setAttribute('aria-describedby', err.id);
    }
    row.append(label, range, number, del, err);
    const setRange = (v) => {
      const [lo, hi] = rangeFor(v);
      range.min = String(lo);
      range.max = String(hi);
      range.value = String(v);
    };
    if (typeof value === 'number') setRange(value);
    number.value = show(value);
    range.addEventListener('input', () => {
      const v = parseFloat(range.value);
      number.value = String(+v.toPrecision(6));
      onEdit((d) => (d.params[name] = +v.toPrecision(12)), curve);
    });
    number.addEventListener('input', () => {
      const v = numberOrText(number.value);
      if (typeof v === 'number') {
        if (v < parseFloat(range.min) || v > parseFloat(range.max)) setRange(v);
        else range.value = String(v);
      }
      onEdit((d) => (d.params[name] = v), curve);
    });
    del.addEventListener('click', () =>
      onEdit((d) => {
        const p = { ...d.params };
        delete p[name];
        d.params = p;
      }, curve),
    );
    return { row, range, number, setRange };
  }

  // ---- box and arm: Auto, or the values typed (locked) ----------------------------------------
  boxAuto.addEventListener('change', () => {
    onLock('bounds', !boxAuto.checked);
    onEdit((d) => (d.bounds = boxAuto.checked ? 'auto' : boxFromInputs()));
  });
  const boxFromInputs = () => {
    const v = boxIns.map((i) => numberOrText(i.value));
    return [v.slice(0, 3), v.slice(3, 6)];
  };
  for (const i of boxIns) {
    i.addEventListener('change', () => {
      onLock('bounds', true);
      onEdit((d) => (d.bounds = boxFromInputs()));
    });
  }
  armAuto.addEventListener('change', () => {
    onLock('arm', !armAuto.checked);
    onEdit((d) => (d.arm = armAuto.checked ? 'auto' : armFromInputs(d.arm)));
  });
  /** The arm typed in the form, on top of the other keys of the draft's arm (or the arm used). */
  let armUsed = null;
  const armFromInputs = (prev) => {
    const base = prev && typeof prev === 'object' ? structuredClone(prev) : structuredClone(armUsed ?? {});
    for (const i of armIns) {
      const [k, j] = i.dataset.arm.split('.');
      if (!Array.isArray(base[k])) base[k] = [0, 0, 0];
      base[k][Number(j)] = numberOrText(i.value);
    }
    return base;
  };
  for (const i of armIns) {
    i.addEventListener('change', () => {
      onLock('arm', true);
      onEdit((d) => (d.arm = armFromInputs(d.arm)));
    });
  }

  /** Show a draft scene in the fields (not while the user is in a field it would change,
   * unless the scene is a `whole` new one: a preset, a file, a link, the form put back). */
  function render(d, { whole = false } = {}) {
    const active = whole ? null : document.activeElement;
    if (active !== gIn) gIn.value = d.surfaces?.g ?? '';
    if (active !== qIn) qIn.value = d.surfaces?.q ?? '';
    reverse.checked = Boolean(d.reverse);
    const m = d.method ?? 'exact';
    method.value = pageMethod && m === 'exact' ? pageMethod : m;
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
        if (typeof value === 'number') r.setRange(value);
        r.number.value = show(value);
      }
    }
    list.classList.toggle('empty', rows.size === 0);
    if (active !== startIn) {
      startIn.value = Array.isArray(d.start) ? d.start.map(show).join(', ') : String(d.start ?? '');
    }
    boxAuto.checked = d.bounds === 'auto';
    if (Array.isArray(d.bounds)) {
      d.bounds.flat().forEach((x, i) => {
        if (boxIns[i] && active !== boxIns[i]) boxIns[i].value = show(x);
      });
    }
    armAuto.checked = d.arm === undefined || d.arm === 'auto';
    if (d.arm && typeof d.arm === 'object') fillArm(d.arm, active);
  }

  function fillArm(arm, active = document.activeElement) {
    for (const i of armIns) {
      const [k, j] = i.dataset.arm.split('.');
      if (active !== i) i.value = show(arm[k]?.[Number(j)]);
    }
  }

  /** What the core made of the scene: the box and arm in use, where the motion starts. */
  function showSolved({ bounds, boundsAuto, boundsClipped, arm, start, locks, draft }) {
    if (boundsAuto) {
      [...bounds].forEach((x, i) => {
        if (document.activeElement !== boxIns[i]) boxIns[i].value = show(x);
      });
    }
    boxNote.textContent = boundsAuto
      ? boundsClipped
        ? 'Fitted to the curve, but stopped at its size limit: the curve leaves the box.'
        : 'Fitted to the curve; it follows every change of g, q and the parameters.'
      : locks.bounds
        ? 'Your box: kept when the curve changes (tick Auto to fit it again).'
        : "The scene's own box: re-fitted as soon as you change the curve.";
    armUsed = arm;
    if (draft.arm === undefined || draft.arm === 'auto') fillArm(arm);
    armNote.textContent =
      draft.arm === undefined || draft.arm === 'auto'
        ? 'Placed automatically so that every target is within reach.'
        : locks.arm
          ? 'Your arm: kept when the curve changes (tick Auto to place it again).'
          : "The scene's own arm: placed automatically again as soon as you change the curve.";
    startOut.textContent = `(${[...start].map((x) => (Math.abs(x) < 5e-5 ? 0 : x).toFixed(4)).join(', ')})`;
  }

  /** The chosen method's errors against exact: [residual, position error, timing error]. */
  function showErrors(methodName, e, extra = '') {
    readout.textContent =
      methodName === 'exact'
        ? `exact: max residual ${fmt(e[0])} (on the curve, timing exact by construction)`
        : `${methodName} vs exact: ${Number.isFinite(e[0]) ? `max residual ${fmt(e[0])} · ` : ''}` +
          `timing error ${fmt(e[2])} · position error ${fmt(e[1])}${extra}`;
  }

  /** Show which preset is loaded ('' = a custom scene) and what to notice in it. */
  function setPreset(name, note = '') {
    presetSel.value = name;
    presetNote.textContent = note;
    presetNote.hidden = !note;
  }

  /** Show the page-only method ('' for the scene's own). */
  function setPageMethod(name) {
    pageMethod = name === PAGE_METHOD ? name : '';
  }

  return { render, showSolved, showErrors, setPreset, setPageMethod };
}
