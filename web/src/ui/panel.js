// The scene panel: preset (with its "what to notice" line), the expressions g and q, named
// parameters (params.js), the start point, Reverse, Method and its error readout, the Box and
// the Arm (Auto, or typed values) and Fit view. Plain labelled HTML; every edit calls
// onEdit(change, {curve}), where change(draft) mutates a copy of the draft scene and `curve`
// says the edit changes the curve (g, q, a parameter), which re-fits an automatic box and arm.
// Errors are shown by fields.js at each input's data-field. Method also lists the page-only
// method "three.js arc table" (arcTable.js): the scene's method stays exact and
// onPageMethod(name) keeps the choice in the view.
import { numberOrText } from '../scene/fields.js';
import { usedParams } from '../scene/paramUse.js';
import { formatError, formatField } from '../base/format.js';
import { createParamList } from './params.js';

/** The page-only method in the Method list (not a scene file's method). */
export const PAGE_METHOD = 'three-arc';

const CURVE = { curve: true };

/** The Box and the Arm: Auto, or the values typed (which lock them: onLock(key, locked)).
 * Returns `render(d, active)` (the draft's) and `showSolved(solved)` (the ones in use). */
function createBoxArm(root, { onEdit, onLock }) {
  const $ = (sel) => root.querySelector(sel);
  const boxAuto = $('#box-auto');
  const boxIns = [...root.querySelectorAll('[data-box]')];
  const boxNote = $('#box-note');
  const armAuto = $('#arm-auto');
  const armIns = [...root.querySelectorAll('[data-arm]')];
  const armNote = $('#arm-note');
  const state = { armUsed: null }; // the arm the core placed, under the one typed

  const boxFromInputs = () => {
    const v = boxIns.map((i) => numberOrText(i.value));
    return [v.slice(0, 3), v.slice(3, 6)];
  };
  /** The arm typed in the form, on top of the other keys of the draft's arm (or the arm used). */
  const armFromInputs = (prev) => {
    const base =
      prev && typeof prev === 'object' ? structuredClone(prev) : structuredClone(state.armUsed ?? {});
    for (const i of armIns) {
      const [k, j] = i.dataset.arm.split('.');
      if (!Array.isArray(base[k])) base[k] = [0, 0, 0];
      base[k][Number(j)] = numberOrText(i.value);
    }
    return base;
  };
  boxAuto.addEventListener('change', () => {
    onLock('bounds', !boxAuto.checked);
    onEdit((d) => (d.bounds = boxAuto.checked ? 'auto' : boxFromInputs()));
  });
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
  for (const i of armIns) {
    i.addEventListener('change', () => {
      onLock('arm', true);
      onEdit((d) => (d.arm = armFromInputs(d.arm)));
    });
  }

  function fillArm(arm, active = document.activeElement) {
    for (const i of armIns) {
      const [k, j] = i.dataset.arm.split('.');
      if (active !== i) i.value = formatField(arm[k]?.[Number(j)]);
    }
  }

  function render(d, active) {
    boxAuto.checked = d.bounds === 'auto';
    if (Array.isArray(d.bounds)) {
      d.bounds.flat().forEach((x, i) => {
        if (boxIns[i] && active !== boxIns[i]) boxIns[i].value = formatField(x);
      });
    }
    armAuto.checked = d.arm === undefined || d.arm === 'auto';
    if (d.arm && typeof d.arm === 'object') fillArm(d.arm, active);
  }

  function showSolved({ bounds, boundsAuto, boundsClipped, arm, locks, draft }) {
    if (boundsAuto) {
      [...bounds].forEach((x, i) => {
        if (document.activeElement !== boxIns[i]) boxIns[i].value = formatField(x);
      });
    }
    boxNote.textContent = boundsAuto
      ? boundsClipped
        ? 'Fitted to the curve, but stopped at its size limit: the curve leaves the box.'
        : 'Fitted to the curve; it follows every change of g, q and the parameters.'
      : locks.bounds
        ? 'Your box: kept when the curve changes (tick Auto to fit it again).'
        : "The scene's own box: re-fitted as soon as you change the curve.";
    state.armUsed = arm;
    if (draft.arm === undefined || draft.arm === 'auto') fillArm(arm);
    armNote.textContent =
      draft.arm === undefined || draft.arm === 'auto'
        ? 'Placed automatically so that every target is within reach.'
        : locks.arm
          ? 'Your arm: kept when the curve changes (tick Auto to place it again).'
          : "The scene's own arm: placed automatically again as soon as you change the curve.";
  }

  return { render, showSolved };
}

/** The panel in `root` (the side bar); `presets` fills the Preset list. */
export function createPanel(root, { onEdit, onPreset, onLock, onFit, onPageMethod, presets }) {
  const $ = (sel) => root.querySelector(sel);
  const gIn = $('#in-g');
  const qIn = $('#in-q');
  const reverse = $('#in-reverse');
  const method = $('#in-method');
  const startIn = $('#in-start');
  const startOut = $('#start-readout');
  const readout = $('#errors-readout');
  const presetSel = $('#in-preset');
  const presetNote = $('#preset-note');
  const state = { pageMethod: '' }; // PAGE_METHOD when chosen in Method, else ''

  for (const p of presets) presetSel.add(new Option(p.label, p.name));
  presetSel.value = '';
  presetSel.addEventListener('change', () => {
    if (presetSel.value) onPreset(presetSel.value);
  });
  gIn.addEventListener('input', () => onEdit((d) => (d.surfaces = { ...d.surfaces, g: gIn.value }), CURVE));
  qIn.addEventListener('input', () => onEdit((d) => (d.surfaces = { ...d.surfaces, q: qIn.value }), CURVE));
  reverse.addEventListener('change', () => onEdit((d) => (d.reverse = reverse.checked)));
  method.addEventListener('change', () => {
    state.pageMethod = method.value === PAGE_METHOD ? PAGE_METHOD : '';
    onPageMethod(state.pageMethod);
    onEdit((d) => (d.method = state.pageMethod ? 'exact' : method.value));
  });
  startIn.addEventListener('change', () =>
    onEdit((d) => {
      const parts = startIn.value.split(/[\s,;]+/).filter(Boolean);
      d.start = parts.length === 3 ? parts.map(numberOrText) : startIn.value;
    }),
  );
  $('#btn-fit').addEventListener('click', () => onFit());
  const renderParams = createParamList($('.param-list'), $('#new-param'), $('#add-param'), onEdit);
  const boxArm = createBoxArm(root, { onEdit, onLock });

  /** Show a draft scene in the fields (not while the user is in a field it would change,
   * unless the scene is a `whole` new one: a preset, a file, a link, the form put back). */
  function render(d, { whole = false } = {}) {
    const active = whole ? null : document.activeElement;
    if (active !== gIn) gIn.value = d.surfaces?.g ?? '';
    if (active !== qIn) qIn.value = d.surfaces?.q ?? '';
    reverse.checked = Boolean(d.reverse);
    const m = d.method ?? 'exact';
    method.value = state.pageMethod && m === 'exact' ? state.pageMethod : m;
    renderParams(d.params ?? {}, active, usedParams(d));
    if (active !== startIn) {
      startIn.value = Array.isArray(d.start) ? d.start.map(formatField).join(', ') : String(d.start ?? '');
    }
    boxArm.render(d, active);
  }

  /** What the core made of the scene: the box and arm in use, where the motion starts. */
  function showSolved(solved) {
    boxArm.showSolved(solved);
    const start = [...solved.start].map((x) => (Math.abs(x) < 5e-5 ? 0 : x).toFixed(4));
    startOut.textContent = `(${start.join(', ')})`;
  }

  /** The chosen method's errors against exact: [residual, position error, timing error]. */
  function showErrors(methodName, e, extra = '') {
    readout.textContent =
      methodName === 'exact'
        ? `exact: max residual ${formatError(e[0])} (on the curve, timing exact by construction)`
        : `${methodName} vs exact: ${Number.isFinite(e[0]) ? `max residual ${formatError(e[0])} · ` : ''}` +
          `timing error ${formatError(e[2])} · position error ${formatError(e[1])}${extra}`;
  }

  /** Show which preset is loaded ('' = a custom scene) and what to notice in it. */
  function setPreset(name, note = '') {
    presetSel.value = name;
    presetNote.textContent = note;
    presetNote.hidden = !note;
  }

  /** Show the page-only method ('' for the scene's own). */
  function setPageMethod(name) {
    state.pageMethod = name === PAGE_METHOD ? name : '';
  }

  return { render, showSolved, showErrors, setPreset, setPageMethod };
}
