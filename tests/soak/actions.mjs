// The soak's user actions: a seeded generator of plain-data actions (every random choice is in
// the action, so a recorded list replays, and any sub-list of it still makes sense), and the
// code that performs one action on the page like a user would (mouse, keyboard, file chooser,
// reload, resize). The driver (soak.mjs) checks the page after each one.
import fs from 'node:fs';
import path from 'node:path';
import { ROOT } from '../e2e/harness.mjs';

const BAD_DIR = path.join(ROOT, 'tests/fixtures/bad');
const PRESET_DIR = path.join(ROOT, 'tests/fixtures/presets');
export const BAD_FILES = fs
  .readdirSync(BAD_DIR)
  .filter((f) => f.endsWith('.json') && f !== 'expect.json')
  .sort();
export const PRESETS = fs
  .readdirSync(PRESET_DIR)
  .filter((f) => f.endsWith('.json'))
  .map((f) => f.replace(/\.json$/, ''))
  .sort();

/** mulberry32: a small seeded PRNG (the same stream for the same seed, everywhere). */
export function rng(seed) {
  let a = seed >>> 0;
  const next = () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const r = {
    next,
    int: (n) => Math.floor(next() * n),
    pick: (list) => list[Math.floor(next() * list.length)],
    chance: (p) => next() < p,
    num: (lo, hi, digits = 3) => +(lo + next() * (hi - lo)).toPrecision(digits),
    /** One of the [weight, value] rows; a value that is a function is called (lazily). */
    weighted(table) {
      const total = table.reduce((s, [w]) => s + w, 0);
      let x = next() * total;
      let v = table[table.length - 1][1];
      for (const [w, value] of table) {
        if ((x -= w) < 0) {
          v = value;
          break;
        }
      }
      return typeof v === 'function' ? v() : v;
    },
  };
  return r;
}

// ---- expressions: a small grammar, whole, half-typed and mistyped --------------------------
const CURVES_G = [
  'x^2 + y^2 + z^2 - r^2',
  'x^2 + y^2 + z^2 - 1',
  'x^2 + y^2 - 1',
  '(sqrt(x^2 + y^2) - 1)^2 + z^2 - 0.25',
  'x^2/4 + y^2 + z^2/2 - 1',
  'x^2 + y^2 + z^2 - 4',
];
const CURVES_Q = [
  'z - 0.6',
  'z - c',
  'x + y + z - 1',
  'z - 0.3',
  '(x - 1)^2 + y^2 - 1',
  'x*sin(z/c) - y*cos(z/c)',
];
const TYPOS = [
  'sinn(x)',
  'x^^2',
  '((x + 1)',
  'x y',
  '2e',
  'w + 1',
  'x +',
  ')',
  'max(x)',
  '1/0',
  'ln(-1) + x',
  'pi',
  '',
];
const FUNCS = ['sin', 'cos', 'exp', 'sqrt', 'abs', 'ln', 'atan'];

function randomExpr(r, depth = 0) {
  const atom = () =>
    r.weighted([
      [4, () => r.pick(['x', 'y', 'z'])],
      [2, () => String(r.num(-2, 2, 2))],
      [1, () => r.pick(['r', 'c', 'k'])],
      [depth < 2 ? 1 : 0, () => `${r.pick(FUNCS)}(${randomExpr(r, depth + 1)})`],
      [depth < 2 ? 1 : 0, () => `(${randomExpr(r, depth + 1)})`],
    ]);
  let s = atom();
  if (r.chance(0.3)) s += `^${r.int(3) + 1}`;
  const n = r.int(depth ? 2 : 4);
  for (let i = 0; i < n; i++) s += ` ${r.pick(['+', '-', '*', '/'])} ${atom()}`;
  return s;
}

function expression(r, which) {
  const good = which === 'g' ? CURVES_G : CURVES_Q;
  return r.weighted([
    [5, () => r.pick(good)],
    [
      3,
      () => {
        const e = r.pick(good);
        return e.slice(0, 1 + r.int(e.length)); // half-typed
      },
    ],
    [2, () => randomExpr(r)],
    [1, () => r.pick(TYPOS)],
  ]);
}

const FPS = [
  '24',
  '30',
  '12',
  '60',
  '48',
  '25',
  '0',
  '-1',
  '2000',
  'abc',
  '',
  '1e',
  '24.5.1',
  '1e400',
  '240',
  '1000',
];
const DURATIONS = ['2', '1', '3', '5', '0.5', '10', '-1', '0', 'x', '', '100', '1e9', '2.5'];
const PARAM_NAMES = ['r', 'c', 'k', 'a', 'b2', '_t', '2x', 'sin', 'x', 'pi', '', 'r c'];
const PARAM_VALUES = ['1', '0.5', '2', '0.25', '-1', '0', 'abc', '', '1e3', '0.8', '1.2', '1e-9'];
const STARTS = [
  '0.8, 0, 0.6',
  '1 0 0',
  '0, 0',
  'a, b, c',
  '',
  '1e3, 0, 0',
  '0.9, 0.1, 0.3',
  '0 0 0',
  '1, 1, 1',
];
const BOX_VALUES = ['-2', '2', '-1.5', '1.5', '0', '3', '-3', 'x', '', '1e6', '-1e6', '0.1'];
const ARM_VALUES = ['0', '1', '-1.6', '0.6', '1.1', '0.2', '-1', '2', 'abc', '', '0.5'];
const SIZES = [
  [390, 844],
  [360, 640],
  [320, 568],
  [414, 896],
  [768, 1024],
  [1024, 768],
  [1280, 720],
  [1440, 900],
  [1920, 1080],
];
const LINK_KINDS = ['not-base64', 'not-json', 'array', 'invalid-scene', 'too-long', 'bad-view', 'preset'];

/** One random action (plain data). `faults`: include worker faults. */
export function randomAction(r, { faults = true } = {}) {
  const kind = r.weighted([
    [10, 'typeExpr'],
    [3, 'typeStart'],
    [4, 'addParam'],
    [2, 'removeParam'],
    [4, 'dragParam'],
    [3, 'typeParam'],
    [5, 'dragKnot'],
    [2, 'addKnot'],
    [2, 'deleteKnot'],
    [4, 'knotKeys'],
    [3, 'interp'],
    [3, 'method'],
    [2, 'speedPreset'],
    [4, 'preset'],
    [4, 'play'],
    [3, 'scrub'],
    [2, 'rate'],
    [2, 'step'],
    [4, 'typeFps'],
    [4, 'typeDuration'],
    [2, 'boxAuto'],
    [2, 'typeBox'],
    [2, 'armAuto'],
    [2, 'typeArm'],
    [3, 'import'],
    [2, 'link'],
    [2, 'shareReload'],
    [3, 'reload'],
    [3, 'resize'],
    [3, 'orbit'],
    [1, 'pickCurve'],
    [1, 'fit'],
    [faults ? 4 : 0, 'fault'],
  ]);
  switch (kind) {
    case 'typeExpr': {
      const field = r.pick(['g', 'q']);
      return { kind, field, text: expression(r, field), keys: r.chance(0.3) };
    }
    case 'typeStart':
      return { kind, text: r.pick(STARTS) };
    case 'addParam':
      return { kind, name: r.pick(PARAM_NAMES), enter: r.chance(0.5) };
    case 'removeParam':
      return { kind, index: r.int(4) };
    case 'dragParam':
      return { kind, index: r.int(4), from: r.num(0, 1, 2), to: r.num(0, 1, 2), steps: 1 + r.int(8) };
    case 'typeParam':
      return { kind, index: r.int(4), text: r.pick(PARAM_VALUES) };
    case 'dragKnot':
      return { kind, index: r.int(6), dx: r.int(121) - 60, dy: r.int(81) - 40, steps: 1 + r.int(6) };
    case 'addKnot':
      return { kind, fx: r.num(0.05, 0.95, 2), fy: r.num(0.05, 0.6, 2) };
    case 'deleteKnot':
      return { kind, index: r.int(6) };
    case 'knotKeys': {
      const keys = [];
      const n = 1 + r.int(6);
      for (let i = 0; i < n; i++)
        keys.push(
          r.pick([
            '[',
            ']',
            'ArrowUp',
            'ArrowDown',
            'ArrowLeft',
            'ArrowRight',
            'Shift+ArrowUp',
            'Shift+ArrowRight',
            'Insert',
            'Delete',
          ]),
        );
      return { kind, keys };
    }
    case 'interp':
      return { kind, value: r.pick(['linear', 'catmull-rom', 'kochanek-bartels']) };
    case 'method':
      return { kind, value: r.pick(['exact', 'taylor', 'taylor-projected']) };
    case 'speedPreset':
      return { kind, value: r.pick(['constant', 'ease-in-out', 'accelerate', 'stop-and-go']) };
    case 'preset':
      return { kind, name: r.pick(PRESETS) };
    case 'play':
      return { kind, how: r.pick(['button', 'space']), ms: r.int(1500) };
    case 'scrub':
      return { kind, from: r.num(0, 1, 2), to: r.num(0, 1, 2) };
    case 'rate':
      return { kind, value: r.pick(['0.1', '0.25', '0.5', '1', '2', '4']) };
    case 'step':
      return { kind, dir: r.pick(['back', 'forward']), n: 1 + r.int(4) };
    case 'typeFps':
      return { kind, text: r.pick(FPS) };
    case 'typeDuration':
      return { kind, text: r.pick(DURATIONS) };
    case 'boxAuto':
    case 'armAuto':
      return { kind };
    case 'typeBox':
      return { kind, index: r.int(6), text: r.pick(BOX_VALUES) };
    case 'typeArm':
      return { kind, index: r.int(9), text: r.pick(ARM_VALUES) };
    case 'import':
      return r.weighted([
        [3, () => ({ kind, file: r.pick(BAD_FILES), from: 'bad' })],
        [3, () => ({ kind, file: r.pick(PRESETS), from: 'preset', cut: r.num(0.02, 0.98, 2) })],
        [1, () => ({ kind, file: r.pick(PRESETS), from: 'preset', flip: r.int(1 << 16) })],
        [1, () => ({ kind, file: r.pick(PRESETS), from: 'preset' })],
      ]);
    case 'link':
      return { kind, link: r.pick(LINK_KINDS), preset: r.pick(PRESETS) };
    case 'shareReload':
      return { kind };
    case 'reload':
      // fast: reload at once, while the last edit may still be computing
      return { kind, fast: r.chance(0.3) };
    case 'resize': {
      const [width, height] = r.pick(SIZES);
      return { kind, width, height };
    }
    case 'orbit':
      return r.chance(0.6)
        ? {
            kind,
            mouse: true,
            fx: r.num(0.1, 0.9, 2),
            fy: r.num(0.2, 0.8, 2),
            dx: r.int(201) - 100,
            dy: r.int(121) - 60,
          }
        : {
            kind,
            mouse: false,
            keys: Array.from({ length: 1 + r.int(5) }, () =>
              r.pick(['ArrowLeft', 'ArrowRight', 'ArrowUp', 'ArrowDown', '+', '-']),
            ),
          };
    case 'pickCurve':
      return { kind, fx: r.num(0.05, 0.95, 2), fy: r.num(0.1, 0.9, 2) };
    case 'fit':
      return { kind };
    case 'fault':
      return {
        kind,
        mode: r.pick(['terminate-idle', 'terminate-busy', 'trap', 'close', 'throw']),
        method: r.pick(['exact', 'taylor', 'taylor-projected']),
      };
    default:
      throw new Error(kind);
  }
}

// ---- doing it on the page -------------------------------------------------------------------
const T = { timeout: 15_000 };

/** Normalised as the page shows a number field (fields.js numberOrText). */
export function shown(text) {
  const t = String(text).trim();
  const x = Number(t);
  return t !== '' && Number.isFinite(x) ? String(x) : t;
}

/** Normalised as the page shows the start field: three parts as "x, y, z", else as typed. */
export function shownStart(text) {
  const parts = String(text)
    .split(/[\s,;]+/)
    .filter(Boolean);
  return parts.length === 3 ? parts.map(shown).join(', ') : String(text);
}

function b64url(text) {
  return Buffer.from(text).toString('base64url');
}

function linkHash(a) {
  const preset = fs.readFileSync(path.join(PRESET_DIR, `${a.preset}.json`), 'utf8');
  switch (a.link) {
    case 'not-base64':
      return '#scene=%%%not-base64';
    case 'not-json':
      return `#scene=${b64url('{"surfaces": ')}`;
    case 'array':
      return `#scene=${b64url('[1, 2, 3]')}`;
    case 'invalid-scene':
      return `#scene=${b64url('{"surfaces": 1}')}`;
    case 'too-long':
      return `#scene=${'A'.repeat(250_000)}`;
    case 'bad-view':
      return `#scene=${b64url(JSON.stringify(JSON.parse(preset)))}&view=%%%`;
    case 'preset':
      return `#scene=${b64url(JSON.stringify(JSON.parse(preset)))}`;
    default:
      throw new Error(a.link);
  }
}

/** The bytes of the file an import action picks. */
export function importFile(a) {
  if (a.from === 'bad') return { name: a.file, buffer: fs.readFileSync(path.join(BAD_DIR, a.file)) };
  let buffer = fs.readFileSync(path.join(PRESET_DIR, `${a.file}.json`));
  if (a.cut !== undefined) buffer = buffer.subarray(0, Math.max(1, Math.floor(a.cut * buffer.length)));
  if (a.flip !== undefined) {
    buffer = Buffer.from(buffer);
    const i = a.flip % buffer.length;
    buffer[i] ^= 1 << ((a.flip >> 13) % 8);
  }
  return {
    name: `${a.file}${a.cut !== undefined ? '-truncated' : a.flip !== undefined ? '-corrupted' : ''}.json`,
    buffer,
  };
}

async function box(page, selector) {
  const b = await page.locator(selector).first().boundingBox(T);
  return b && b.width > 0 && b.height > 0 ? b : null;
}

async function commit(page, locator, text) {
  await locator.fill(text, T);
  await locator.press('Enter', T);
}

const summary = (page) => page.evaluate(() => window.__velocurve.summary);

/**
 * Perform action `a` on `ctx.page`. `ctx.typed` is the driver's record of the text typed in
 * each field since the last whole scene was loaded (checked after reloads); `ctx.reload()`
 * reloads and waits for the page (the driver checks around it). Returns nothing; throws when
 * the page could not be used.
 */
export async function perform(ctx, a) {
  const { page } = ctx;
  const label = (name) => page.getByLabel(name, { exact: true });
  switch (a.kind) {
    case 'typeExpr': {
      const input = label(`${a.field}(x, y, z)`);
      if (a.keys) {
        await input.fill('', T);
        await input.pressSequentially(a.text, { ...T, delay: 0 });
      } else {
        await input.fill(a.text, T);
      }
      ctx.typed[`surfaces.${a.field}`] = a.text;
      return;
    }
    case 'typeStart': {
      await commit(page, label('Start (x, y, z)'), a.text);
      ctx.typed.start = a.text;
      return;
    }
    case 'addParam': {
      const input = label('New parameter name');
      await input.fill(a.name, T);
      if (a.enter) await input.press('Enter', T);
      else await page.getByRole('button', { name: 'Add parameter', exact: true }).click(T);
      return;
    }
    case 'removeParam': {
      const buttons = page.locator('.param-list .param button.icon');
      const n = await buttons.count();
      if (!n) return;
      const name = await page
        .locator('.param-list .param label')
        .nth(a.index % n)
        .textContent(T);
      await buttons.nth(a.index % n).click(T);
      delete ctx.typed[`params.${name}`];
      return;
    }
    case 'dragParam': {
      const rows = page.locator('.param-list .param input[type=range]');
      const n = await rows.count();
      if (!n) return;
      const b = await rows.nth(a.index % n).boundingBox(T);
      if (!b) return;
      const name = await page
        .locator('.param-list .param label')
        .nth(a.index % n)
        .textContent(T);
      delete ctx.typed[`params.${name}`]; // the slider writes its value into the field
      const y = b.y + b.height / 2;
      await page.mouse.move(b.x + a.from * b.width, y);
      await page.mouse.down();
      await page.mouse.move(b.x + a.to * b.width, y, { steps: a.steps });
      await page.mouse.up();
      return;
    }
    case 'typeParam': {
      const rows = page.locator('.param-list .param');
      const n = await rows.count();
      if (!n) return;
      const row = rows.nth(a.index % n);
      const name = await row.locator('label').textContent(T);
      await row.locator('input:not([type=range])').fill(a.text, T);
      ctx.typed[`params.${name}`] = shown(a.text);
      return;
    }
    case 'dragKnot':
    case 'deleteKnot': {
      const { knots } = await summary(page);
      if (!knots.length) return;
      const [x, y] = knots[a.index % knots.length];
      if (a.kind === 'deleteKnot') {
        await page.mouse.dblclick(x, y);
        return;
      }
      await page.mouse.move(x, y);
      await page.mouse.down();
      await page.mouse.move(x + a.dx, y + a.dy, { steps: a.steps });
      await page.mouse.up();
      return;
    }
    case 'addKnot': {
      const b = await box(page, '#speed canvas');
      if (b) await page.mouse.click(b.x + a.fx * b.width, b.y + a.fy * b.height);
      return;
    }
    case 'knotKeys': {
      const canvas = page.locator('#speed canvas');
      await canvas.focus(T);
      for (const k of a.keys) await page.keyboard.press(k);
      return;
    }
    case 'interp':
      await page.getByLabel('Interpolation', { exact: true }).selectOption(a.value, T);
      return;
    case 'method':
      await page.getByLabel('Method', { exact: true }).selectOption(a.value, T);
      return;
    case 'speedPreset':
      await page.getByLabel('Speed preset', { exact: true }).selectOption(a.value, T);
      return;
    case 'preset':
      await label('Preset').selectOption(a.name, T);
      ctx.typed = {};
      return;
    case 'play': {
      if (a.how === 'button') await page.locator('[data-tl=play]').click(T);
      else {
        await page.locator('#gl').focus(T);
        await page.keyboard.press('Space');
      }
      await page.waitForTimeout(a.ms);
      return;
    }
    case 'scrub': {
      const b = await box(page, '[data-tl=slider]');
      if (!b) return;
      const y = b.y + b.height / 2;
      await page.mouse.move(b.x + a.from * b.width, y);
      await page.mouse.down();
      await page.mouse.move(b.x + a.to * b.width, y, { steps: 4 });
      await page.mouse.up();
      return;
    }
    case 'rate':
      await page.locator('[data-tl=rate]').selectOption(a.value, T);
      return;
    case 'step':
      for (let i = 0; i < a.n; i++) await page.locator(`[data-tl=${a.dir}]`).click(T);
      return;
    case 'typeFps':
      await commit(page, page.locator('[data-tl=fps]'), a.text);
      ctx.typed.fps = shown(a.text);
      return;
    case 'typeDuration':
      await commit(page, page.locator('[data-tl=duration]'), a.text);
      ctx.typed.duration = shown(a.text);
      return;
    case 'boxAuto':
      await page.locator('#box-auto').click(T);
      return;
    case 'armAuto':
      await page.locator('#arm-auto').click(T);
      return;
    case 'typeBox':
      await commit(page, page.locator(`[data-box="${a.index}"]`), a.text);
      return;
    case 'typeArm':
      await commit(page, page.locator('[data-arm]').nth(a.index), a.text);
      return;
    case 'import': {
      const file = importFile(a);
      const [chooser] = await Promise.all([
        page.waitForEvent('filechooser', T),
        page.getByRole('button', { name: 'Import scene', exact: true }).click(T),
      ]);
      await chooser.setFiles({ name: file.name, mimeType: 'application/json', buffer: file.buffer });
      // A file that is a JSON object replaces the draft (valid or not); an unreadable one does not.
      try {
        const v = JSON.parse(file.buffer.toString('utf8'));
        if (v && typeof v === 'object' && !Array.isArray(v)) ctx.typed = {};
      } catch {
        // not JSON: the page refuses it and keeps the draft
      }
      return;
    }
    case 'link': {
      const url = new URL(page.url());
      await page.goto(`${url.origin}${url.pathname}${linkHash(a)}`, T);
      await ctx.reload({ link: a.link });
      if (a.link === 'preset' || a.link === 'bad-view') ctx.typed = {};
      return;
    }
    case 'shareReload': {
      await page.getByRole('button', { name: 'Copy share link', exact: true }).click(T);
      await page.waitForFunction(
        () => /share link/i.test(document.getElementById('notice').textContent),
        null,
        T,
      );
      const copied = await page.evaluate(() => navigator.clipboard.readText());
      await page.goto(copied, T);
      await ctx.reload({});
      return;
    }
    case 'reload':
      await ctx.reload({ fast: a.fast });
      return;
    case 'resize':
      await page.setViewportSize({ width: a.width, height: a.height });
      return;
    case 'orbit': {
      const b = await box(page, '#gl');
      if (!b) return;
      if (a.mouse) {
        const x = b.x + a.fx * b.width;
        const y = b.y + a.fy * b.height;
        await page.mouse.move(x, y);
        await page.mouse.down();
        await page.mouse.move(x + a.dx, y + a.dy, { steps: 5 });
        await page.mouse.up();
      } else {
        await page.locator('#gl').focus(T);
        for (const k of a.keys) await page.keyboard.press(k);
      }
      return;
    }
    case 'pickCurve': {
      const b = await box(page, '#gl');
      if (b) await page.mouse.click(b.x + a.fx * b.width, b.y + a.fy * b.height);
      delete ctx.typed.start; // a click on the curve sets the start
      return;
    }
    case 'fit':
      await page.locator('#btn-fit').click(T);
      return;
    case 'fault':
      await ctx.fault(a);
      return;
    default:
      throw new Error(`unknown action ${a.kind}`);
  }
}
