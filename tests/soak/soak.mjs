// `npm run soak [-- --seconds N --seed S]`: a seeded monkey soak of the BUILT page (web/dist,
// served like the e2e tests) in headless Chromium. A reproducible stream of random user actions
// (actions.mjs) runs for N seconds while the page is checked after every action:
//   console   no uncaught exception, no console error, no panic in the worker
//   block     no script entry point of the page runs longer than 200 ms of its own work
//             (monitor.mjs: WebGL waiting excluded, and why)
//   busy      body[data-busy] is "false" again within 30 s of every action (the worker answers
//             every request or the page reports an error)
//   memory    JS heap (CDP Runtime.getHeapUsage after a forced GC) and the worker's wasm memory
//             grow by no more than 20 % and GROWTH_FLOOR (2 MiB) over their largest value in
//             the warm-up (the first minute, or the first third of a shorter run, which starts
//             with the heaviest scene the actions can make: 100,000 frames of a Taylor method,
//             three sequences)
//   reload    after every reload the page shows the scene and the draft it showed before, the
//             field errors, the frame and the camera, and every field the driver typed into
//             (since the last whole scene) shows what it typed; a hostile link changes nothing
//   typed     after every action, the fields the driver typed into still show what it typed
//   fault     after each injected worker fault the page restarted the worker, says so in the
//             status line, and kept the draft, the valid scene, the field errors and the frame
// On a failure it prints the seed, shrinks the recorded actions to a shortest sequence that
// still fails the same check (delta debugging, each try in a fresh browser context) and
// writes it to a file; `--replay FILE` runs such a file again.
//
// Options: --seconds N (60)  --seed S (1)  --replay FILE  --out FILE (soak-failure-<seed>.json)
//          --dist DIR (web/dist)  --no-faults  --no-shrink  --shrink-seconds N (300)
//          --trace (print the field errors after every action)
//          --detail (a long task's failure lists what ran inside it: scripts, GC, layout, paint)
//          --report FILE (the figures as JSON)  --block-ms N (200; lower it to see the check fail)
import fs from 'node:fs';
import path from 'node:path';
import assert from 'node:assert/strict';
import { startServer, launch, DIST } from '../e2e/harness.mjs';
import { monitor } from './monitor.mjs';
import { rng, randomAction, perform, shown, shownStart } from './actions.mjs';

export let BLOCK_MS = 200;
let TRACE = false;
let DETAIL = false; // --detail: what a long task did (devtools.timeline events inside it)
export const BUSY_MS = 30_000;
export const GROWTH = 0.2;
/** Growth below this many bytes is not a leak: a page that just reloaded holds up to ~1.5 MiB
 * more than the warm-up's steady heap of 5–6 MiB (seed 1 on 8a7cb31: 7.4 against 6.0 MiB once,
 * the replay then clean twice); a leak passes it within a long run. */
export const GROWTH_FLOOR = 2 * 2 ** 20;
const MEMORY_EVERY_MS = 10_000;

// ---- options ------------------------------------------------------------------------------
function options(argv) {
  const o = {
    seconds: 60,
    seed: 1,
    replay: null,
    out: null,
    dist: DIST,
    faults: true,
    shrink: true,
    shrinkSeconds: 300,
    report: null,
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    const val = () => argv[++i];
    if (a === '--seconds') o.seconds = Number(val());
    else if (a === '--seed') o.seed = Number(val());
    else if (a === '--replay') o.replay = val();
    else if (a === '--out') o.out = val();
    else if (a === '--dist') o.dist = path.resolve(val());
    else if (a === '--no-faults') o.faults = false;
    else if (a === '--no-shrink') o.shrink = false;
    else if (a === '--shrink') o.shrinkReplay = true;
    else if (a === '--shrink-seconds') o.shrinkSeconds = Number(val());
    else if (a === '--report') o.report = val();
    else if (a === '--trace') TRACE = true;
    else if (a === '--detail') DETAIL = true;
    else if (a === '--block-ms')
      BLOCK_MS = Number(val()); // to show the check failing
    else throw new Error(`soak: unknown option ${a}`);
  }
  return o;
}

/** The first actions of every run: the heaviest scene the action grammar can make (for the
 * memory baseline), then back to an ordinary one. */
const WARM_UP = [
  { kind: 'preset', name: 'sphere-plane' },
  { kind: 'method', value: 'taylor' },
  { kind: 'typeFps', text: '1000' },
  { kind: 'typeDuration', text: '100' },
  { kind: 'typeDuration', text: '2' },
  { kind: 'typeFps', text: '24' },
  { kind: 'method', value: 'exact' },
];

class Failure extends Error {
  constructor(check, message) {
    super(`${check}: ${message}`);
    this.check = check;
    // What a shrunk sequence must still fail: the check and the words of the message (numbers,
    // quoted values and the action's position left out).
    this.signature = `${check}: ${message.split('\n')[0].replace(/action \d+ \(\w+\)|"[^"]*"|'[^']*'|[\d.]+/g, '…')}`;
  }
}
const fail = (check, message) => {
  throw new Failure(check, message);
};

const INPUTS = {
  'surfaces.g': '#in-g',
  'surfaces.q': '#in-q',
  start: '#in-start',
  fps: '[data-tl=fps]',
  duration: '[data-tl=duration]',
};

/** Chromium's trace of the browser (one for the whole process): take() returns the events
 * since the last take() and goes on tracing (the few ms in between are not seen). */
const tracers = new WeakMap();
async function tracing(browser) {
  if (tracers.has(browser)) return tracers.get(browser);
  const cdp = await browser.newBrowserCDPSession();
  let chunks = [];
  cdp.on('Tracing.dataCollected', ({ value }) => chunks.push(value));
  const start = () =>
    cdp.send('Tracing.start', {
      transferMode: 'ReportEvents',
      traceConfig: {
        includedCategories: [
          'toplevel',
          'blink.user_timing',
          '__metadata',
          ...(DETAIL ? ['devtools.timeline', 'v8'] : []),
        ],
        recordMode: 'recordContinuously',
      },
    });
  await start();
  const t = {
    async take() {
      const done = new Promise((resolve) => cdp.once('Tracing.tracingComplete', resolve));
      await cdp.send('Tracing.end');
      await done;
      const events = chunks.flat();
      chunks = [];
      await start();
      return events;
    },
  };
  tracers.set(browser, t);
  return t;
}

// ---- one browser session over a list (or stream) of actions --------------------------------
/**
 * Run `next()` actions (null ends) on a fresh page; check after each. Returns the figures;
 * throws a Failure (with .index, the action it happened at, and .actions, those performed).
 */
async function run(
  browser,
  url,
  next,
  { memory = true, warmupMs = 60_000, warmActions = 0, log = () => {} } = {},
) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(url).origin });
  await context.addInitScript(monitor);
  const page = await context.newPage();
  const problems = [];
  const injected = /velocurve test fault/;
  page.on('console', (m) => {
    const text = m.text();
    if (/panicked/.test(text)) problems.push(`panic: ${text}`);
    else if (m.type() === 'error' && !injected.test(text)) problems.push(`console error: ${text}`);
  });
  page.on('pageerror', (e) => !injected.test(String(e)) && problems.push(`uncaught: ${e}`));
  page.on('crash', () => problems.push('the page crashed'));
  const cdp = await context.newCDPSession(page);
  // Main-thread tasks, from Chromium's trace ('toplevel' RunTask events with their thread CPU
  // time, tdur): see the README, Reliability, on what the 200 ms budget measures.
  const tracer = await tracing(browser);
  async function traceTasks() {
    const events = await tracer.take();
    const main = new Set();
    for (const e of events)
      if (e.ph === 'M' && e.name === 'thread_name' && e.args?.name === 'CrRendererMain')
        main.add(`${e.pid}:${e.tid}`);
    // Start-up: from a navigation to the page's ready mark (performance.mark in main.js) the
    // page is loading and says so; reported apart.
    const ready = events.filter((e) => e.name === 'velocurve:ready').map((e) => e.ts);
    const navs = events
      .filter((e) => e.name === 'navigationStart' || e.name === 'velocurve:load')
      .map((e) => e.ts);
    const loading = (ts) => navs.some((n) => n <= ts && !ready.some((r) => r >= n && r < ts));
    const tasks = [];
    for (const e of events) {
      if (e.ph !== 'X' || !main.has(`${e.pid}:${e.tid}`) || !/RunTask/.test(e.name)) continue;
      tasks.push({ cpu: (e.tdur ?? e.dur) / 1000, wall: e.dur / 1000, startup: loading(e.ts), event: e });
    }
    if (DETAIL)
      for (const t of tasks) {
        if (t.cpu <= Math.min(BLOCK_MS, 50)) continue;
        const e = t.event;
        const inside = new Map();
        for (const c of events) {
          if (c === e || c.ph !== 'X' || c.pid !== e.pid || c.tid !== e.tid) continue;
          if (c.ts < e.ts || c.ts + c.dur > e.ts + e.dur) continue;
          const d = c.args?.data ?? {};
          const name = `${c.name}${d.functionName ? ` ${d.functionName}` : ''}${d.url ? ` ${d.url.split('/').pop()}:${d.lineNumber}` : ''}${d.type ? ` ${d.type}` : ''}`;
          inside.set(name, (inside.get(name) ?? 0) + (c.tdur ?? c.dur) / 1000);
        }
        t.detail = [...inside]
          .sort((a, b) => b[1] - a[1])
          .slice(0, 12)
          .map(([k, ms]) => `${k} ${Math.round(ms)} ms`)
          .join('; ');
      }
    return tasks;
  }
  await tracer.take(); // what the previous run left
  const figures = {
    actions: 0,
    faults: {},
    reloads: 0,
    restarts: 0,
    longestOwn: { ms: 0 },
    longestRawScript: 0,
    longestRawFrame: 0,
    longestStartup: 0,
    longestTaskWall: 0,
    longestScriptOwn: { ms: 0 },
    heap: { start: 0, max: 0, end: 0 },
    wasm: { start: 0, max: 0, end: 0 },
    kinds: {},
  };
  const performed = [];
  const t0 = Date.now();
  let lastMemory = 0;

  const summary = () => page.evaluate(() => window.__velocurve.summary);
  async function settle(what) {
    try {
      await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: BUSY_MS });
    } catch {
      fail('busy', `the page was still busy ${BUSY_MS / 1000} s after ${what}`);
    }
  }
  async function fieldValues() {
    return page.evaluate((inputs) => {
      const out = {};
      for (const [k, sel] of Object.entries(inputs)) out[k] = document.querySelector(sel)?.value ?? null;
      for (const row of document.querySelectorAll('.param-list .param')) {
        out[`params.${row.querySelector('label').textContent}`] =
          row.querySelector('input:not([type=range])').value;
      }
      return out;
    }, INPUTS);
  }
  /** The message at each field ({field key: text}). */
  function fieldErrors() {
    return page.evaluate(() =>
      Object.fromEntries(
        [...document.querySelectorAll('.field-error')]
          .filter((e) => !e.hidden)
          .map((e) => [e.dataset.for, e.textContent]),
      ),
    );
  }
  async function checkTyped(ctx, when) {
    const values = await fieldValues();
    for (const [k, text] of Object.entries(ctx.typed)) {
      const have = values[k];
      if (have === undefined) continue; // a parameter that no longer exists
      const norm = (v) => (k.startsWith('surfaces.') ? v : k === 'start' ? shownStart(v) : shown(v));
      const want = norm(text);
      const got = norm(have);
      if (got !== want)
        fail('typed', `${when}: the field ${k} shows ${JSON.stringify(have)}, typed ${JSON.stringify(text)}`);
    }
  }
  function drain() {
    if (problems.length) fail('console', problems.splice(0).join(' | '));
  }
  async function blocks(where) {
    for (const t of await traceTasks()) {
      if (t.startup) {
        figures.longestStartup = Math.max(figures.longestStartup, Math.round(t.cpu));
        continue;
      }
      figures.longestTaskWall = Math.max(figures.longestTaskWall, Math.round(t.wall));
      if (t.detail) console.log(`  task ${Math.round(t.cpu)} ms CPU during ${where}: ${t.detail}`);
      if (t.cpu > figures.longestOwn.ms)
        figures.longestOwn = { ms: Math.round(t.cpu), wall: Math.round(t.wall), where };
      if (t.cpu > BLOCK_MS)
        fail(
          'block',
          `a main-thread task used ${Math.round(t.cpu)} ms of CPU (${Math.round(t.wall)} ms wall) during ${where}${t.detail ? ` (inside: ${t.detail})` : ''}`,
        );
    }
    const b = await page.evaluate(() => window.__soak?.take() ?? null);
    if (!b) return;
    figures.longestRawFrame = Math.max(figures.longestRawFrame, b.rawFrame);
    for (const s of b.scripts) {
      if (s.startup) continue;
      figures.longestRawScript = Math.max(figures.longestRawScript, s.duration);
      if (s.own > figures.longestScriptOwn.ms)
        figures.longestScriptOwn = { ms: s.own, invoker: s.invoker, duration: s.duration, gl: s.gl, where };
    }
  }
  async function sampleMemory(force = false) {
    const now = Date.now();
    if (!memory || (!force && now - lastMemory < MEMORY_EVERY_MS)) return;
    lastMemory = now;
    await cdp.send('HeapProfiler.collectGarbage');
    const heap = (await cdp.send('Runtime.getHeapUsage')).usedSize;
    const wasm = await page.evaluate(() => window.__velocurve.wasmMemory());
    const inWarmup = now - t0 < warmupMs || performed.length <= warmActions;
    for (const [k, v] of [
      ['heap', heap],
      ['wasm', wasm],
    ]) {
      const f = figures[k];
      f.end = v;
      if (inWarmup) f.start = Math.max(f.start, v);
      else {
        f.max = Math.max(f.max, v);
        if (f.start && v > (1 + GROWTH) * f.start && v - f.start > GROWTH_FLOOR)
          fail(
            'memory',
            `${k} ${(v / 2 ** 20).toFixed(1)} MiB, more than ${GROWTH * 100} % and ${GROWTH_FLOOR / 2 ** 20} MiB over the warm-up's ${(f.start / 2 ** 20).toFixed(1)} MiB`,
          );
      }
    }
  }

  const ctx = {
    page,
    typed: {},
    /** Reload (after `url` when given) and check what came back. */
    async reload({ fast = false, link = null, url: to = null } = {}) {
      if (!fast) {
        await settle('the edits before a reload');
        // The camera at rest: OrbitControls' damping decays per frame, so a slow software frame
        // rate keeps it moving for seconds after a drag (a reload then raced the last save:
        // seed 2). Then the view is saved 250 ms later.
        const camera = () => page.evaluate(() => JSON.stringify(window.__velocurve.summary.view.camera));
        for (let last = await camera(), i = 0; i < 60; i++) {
          await page.waitForTimeout(500);
          const now = await camera();
          if (now === last) break;
          last = now;
        }
        await page.waitForTimeout(400);
      }
      const before = await summary();
      const fields = await fieldValues();
      const errorsBefore = await fieldErrors();
      const stored = await page.evaluate(() => JSON.parse(localStorage.getItem('velocurve:v1') ?? '{}'));
      if (to) await page.goto(to);
      await page.reload();
      figures.reloads++;
      await page.waitForSelector('body[data-ready="true"]', { timeout: BUSY_MS });
      await settle('a reload');
      const after = await summary();
      const hostile = link && !['preset', 'bad-view'].includes(link);
      if (hostile && !/share link/.test(after.notice)) fail('reload', `no notice for a ${link} share link`);
      if (link && !hostile) return; // a valid link brings its own scene
      try {
        if (!fast) {
          assert.deepEqual(after.scene, before.scene, 'the valid scene');
          // A message about a refused file is the page's, not the draft's: a reload shows the
          // draft's errors only.
          if (before.pageMessage) assert.deepEqual(await fieldErrors(), errorsBefore, 'the field errors');
          else assert.deepEqual(after.error, before.error, 'the errors');
          if (!before.playing) assert.equal(after.view.frame, before.view.frame, 'the frame');
          // The camera comes back as the page saved it (saved 250 ms after it comes to rest).
          const cam = (v) => [...(v?.camera?.p ?? []), ...(v?.camera?.t ?? [])];
          const a = cam(after.view);
          const b = cam(stored.view);
          assert.ok(
            a.length === b.length && a.every((x, i) => Math.abs(x - b[i]) <= 1e-6 * (1 + Math.abs(b[i]))),
            `the camera: ${JSON.stringify(after.view.camera)} vs ${JSON.stringify(stored.view?.camera)} saved`,
          );
          const norm = (f) =>
            Object.fromEntries(
              Object.entries(f).map(([k, v]) => [
                k,
                k.startsWith('surfaces.') ? v : k === 'start' ? shownStart(v) : shown(v),
              ]),
            );
          assert.deepEqual(norm(await fieldValues()), norm(fields), 'the fields');
        }
        assert.deepEqual(after.draft, before.draft, 'the draft');
      } catch (e) {
        // Why: the saved draft comes back only when it was saved on top of the scene shown.
        let why = '';
        if (stored.draft && stored.draftBase !== JSON.stringify(after.scene)) {
          const base = JSON.parse(stored.draftBase ?? 'null') ?? {};
          const keys = Object.keys({ ...base, ...after.scene }).filter(
            (k) => JSON.stringify(base[k]) !== JSON.stringify(after.scene?.[k]),
          );
          why = ` (the saved draft's base differs from the scene shown in ${keys.join(', ')}: ${keys.map((k) => `${JSON.stringify(base[k])} vs ${JSON.stringify(after.scene?.[k])}`).join('; ')})`;
        }
        fail(
          'reload',
          `${fast ? 'a reload during an edit' : link ? `a ${link} share link` : 'a reload'} changed ${e.message}${why}${after.notice ? ` (the page's notice: ${after.notice})` : ''}`,
        );
      }
      await checkTyped(ctx, 'after a reload');
    },
    async fault(a) {
      await settle('the edits before a fault');
      const before = await summary();
      const errorsBefore = await fieldErrors();
      figures.faults[a.mode] = (figures.faults[a.mode] ?? 0) + 1;
      const methods = ['exact', 'taylor', 'taylor-projected'];
      const other = [a.method, ...methods].find((m) => m !== before.draft?.method);
      const edit = () => page.getByLabel('Method', { exact: true }).selectOption(other);
      if (a.mode === 'terminate-idle') await page.evaluate(() => window.__velocurve.faults.terminate());
      else if (a.mode === 'throw') await page.evaluate(() => window.__velocurve.faults.crash('throw'));
      else if (a.mode === 'terminate-busy') {
        await edit();
        await page.evaluate(() => window.__velocurve.faults.terminate());
      } else {
        await page.evaluate((m) => window.__velocurve.faults.crash(m), a.mode);
        await edit();
      }
      try {
        await page.waitForFunction(
          (n) => window.__velocurve.summary.workerRestarts > n,
          before.workerRestarts,
          {
            timeout: BUSY_MS,
          },
        );
      } catch {
        fail('fault', `${a.mode}: the page did not restart the worker`);
      }
      await settle(`a worker fault (${a.mode})`);
      const after = await summary();
      figures.restarts += after.workerRestarts - before.workerRestarts;
      const errorsAfter = await fieldErrors();
      const edited = a.mode !== 'terminate-idle' && a.mode !== 'throw';
      const strip = (s) => s && { ...s, method: edited ? other : s.method };
      try {
        assert.match(after.notice, /restarted it/, 'the status line');
        // The edit applies, unless the draft cannot be computed at all (then, as without a
        // fault, the last valid scene stays).
        const same = JSON.stringify(after.scene) === JSON.stringify(before.scene);
        if (!(edited && same)) assert.deepEqual(after.scene, strip(before.scene), 'the valid scene');
        assert.deepEqual(after.draft, strip(before.draft), 'the draft');
        // An edit may clear the page's general message, as it does without a fault.
        if (edited) assert.deepEqual(errorsAfter, errorsBefore, 'the field errors');
        else assert.equal(after.error, before.error, 'the errors');
        if (!before.playing && !after.playing) assert.equal(after.view.frame, before.view.frame, 'the frame');
      } catch (e) {
        fail('fault', `after ${a.mode}, ${e.message}`);
      }
    },
  };

  try {
    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: BUSY_MS });
    if (!(await page.evaluate(() => window.__soak?.supported)))
      throw new Error('no long-animation-frame API');
    await settle('the start');
    for (let a; (a = next(performed.length, Date.now() - t0));) {
      performed.push(a);
      log(a, performed.length - 1);
      const where = `action ${performed.length - 1} (${a.kind})`;
      try {
        await perform(ctx, a);
      } catch (e) {
        if (e instanceof Failure) throw e;
        drain();
        fail('unresponsive', `${where}: ${e.message.split('\n')[0]}`);
      }
      figures.actions++;
      figures.kinds[a.kind] = (figures.kinds[a.kind] ?? 0) + 1;
      await settle(where);
      drain();
      await blocks(where);
      await checkTyped(ctx, `after ${where}`);
      if (TRACE)
        console.log(
          `  field errors ${JSON.stringify(await fieldErrors())}; fields ${JSON.stringify(await fieldValues())}; active ${await page.evaluate(() => document.activeElement?.id || document.activeElement?.tagName)}`,
        );
      await sampleMemory(performed.length <= warmActions);
    }
    await settle('the last action');
    await sampleMemory(true);
    await blocks('the end');
    drain();
    figures.seconds = Math.round((Date.now() - t0) / 1000);
    return figures;
  } catch (e) {
    if (!(e instanceof Failure) && process.env.SOAK_VERBOSE) console.error(e);
    const f = e instanceof Failure ? e : new Failure('driver', e.message);
    f.index = performed.length - 1;
    f.actions = performed;
    f.figures = figures;
    throw f;
  } finally {
    await context.close().catch(() => {});
  }
}

/** Does `actions` still fail the check `check`? (a fresh context, no memory check) */
async function fails(browser, url, actions, signature) {
  try {
    await run(browser, url, (i) => actions[i] ?? null, { memory: false });
    return false;
  } catch (e) {
    if (process.env.SOAK_VERBOSE)
      console.log(`soak:   try of ${actions.length}: ${e.signature ?? e.message}`);
    return e.signature === signature ? e : false;
  }
}

/** Delta debugging (ddmin) of a failing action list, within `seconds`. */
async function shrink(browser, url, actions, signature, seconds) {
  const until = Date.now() + seconds * 1000;
  let best = actions;
  let n = 2;
  let tries = 0;
  while (best.length >= 2 && Date.now() < until) {
    const size = Math.ceil(best.length / n);
    let reduced = false;
    for (let i = 0; i < n && Date.now() < until; i++) {
      // Try without the i-th chunk (the complement), then the chunk alone when chunks are few.
      const without = [...best.slice(0, i * size), ...best.slice((i + 1) * size)];
      tries++;
      if (without.length && (await fails(browser, url, without, signature))) {
        best = without;
        n = Math.max(n - 1, 2);
        reduced = true;
        break;
      }
    }
    if (!reduced) {
      if (n >= best.length) break;
      n = Math.min(n * 2, best.length);
    }
    process.stdout.write(`soak: shrinking: ${best.length} actions (${tries} tries)\n`);
  }
  return { actions: best, tries, complete: Date.now() < until };
}

/** Shrink a failure (unless it is about memory, which needs the whole run) and write it out. */
async function report(browser, url, o, seed, e, actions) {
  let note = 'not shrunk';
  if (o.shrink && e.check !== 'memory') {
    const s = await shrink(browser, url, actions, e.signature, o.shrinkSeconds);
    note = `shrunk from ${actions.length} in ${s.tries} tries${s.complete ? '' : ' (time budget reached)'}`;
    actions = s.actions;
  }
  const out = o.out ?? `soak-failure-${seed}.json`;
  const record = { seed, check: e.check, signature: e.signature, message: e.message, note, actions };
  fs.writeFileSync(out, JSON.stringify(record, null, 1) + '\n');
  console.log(`soak: shortest failing sequence (${actions.length} actions, ${note}), seed ${seed}:`);
  for (const a of actions) console.log(`  ${JSON.stringify(a)}`);
  console.log(`soak: written to ${out}; replay with: npm run soak -- --replay ${out}`);
}

function describe(f) {
  return `${f.actions.length} actions, failed at action ${f.index} (${f.actions[f.index]?.kind}): ${f.message}`;
}

async function main() {
  const o = options(process.argv.slice(2));
  if (!fs.existsSync(path.join(o.dist, 'index.html')))
    throw new Error(`soak: ${o.dist} has no built page: run vite build first`);
  const server = await startServer({ dir: o.dist });
  const browser = await launch();
  const started = Date.now();
  let code = 0;
  try {
    if (o.replay) {
      const file = JSON.parse(fs.readFileSync(o.replay, 'utf8'));
      console.log(
        `soak: replaying ${file.actions.length} actions from ${o.replay} (seed ${file.seed}, check ${file.check})`,
      );
      try {
        const fig = await run(browser, server.url, (i) => file.actions[i] ?? null, { memory: false });
        console.log(
          `soak: replay passed: ${fig.actions} actions, no failure (${((Date.now() - started) / 1000).toFixed(1)} s)`,
        );
      } catch (e) {
        console.log(`soak: replay FAILED as recorded: ${describe(e)}`);
        console.log(`soak: replay time ${((Date.now() - started) / 1000).toFixed(1)} s`);
        code = 1;
        if (o.shrinkReplay)
          await report(browser, server.url, o, file.seed, e, e.actions.slice(0, e.index + 1));
      }
      return;
    }
    const r = rng(o.seed);
    const warmupMs = Math.min(60_000, (o.seconds * 1000) / 3);
    const next = (i, elapsed) =>
      i < WARM_UP.length
        ? WARM_UP[i]
        : elapsed < o.seconds * 1000
          ? randomAction(r, { faults: o.faults })
          : null;
    console.log(`soak: seed ${o.seed}, ${o.seconds} s, faults ${o.faults ? 'on' : 'off'}, ${server.url}`);
    let fig;
    try {
      fig = await run(browser, server.url, next, {
        warmupMs,
        warmActions: WARM_UP.length,
        log: (a, i) => process.env.SOAK_VERBOSE && console.log(i, JSON.stringify(a)),
      });
    } catch (e) {
      code = 1;
      console.log(`\nsoak: FAILED with seed ${o.seed}: ${describe(e)}`);
      await report(browser, server.url, o, o.seed, e, e.actions.slice(0, e.index + 1));
      return;
    }
    const mib = (x) => (x / 2 ** 20).toFixed(1);
    const faults = Object.values(fig.faults).reduce((s, n) => s + n, 0);
    console.log(
      [
        `soak: passed, seed ${o.seed}: ${fig.actions} actions in ${fig.seconds} s, 0 errors`,
        `  faults injected ${faults} (${
          Object.entries(fig.faults)
            .map(([k, n]) => `${k} ${n}`)
            .join(', ') || 'none'
        }), worker restarts ${fig.restarts}, reloads ${fig.reloads}`,
        `  longest main-thread task ${fig.longestOwn.ms} ms of CPU (${fig.longestOwn.wall ?? 0} ms wall, ${fig.longestOwn.where ?? '-'}); longest task wall time ${fig.longestTaskWall} ms; start-up tasks up to ${fig.longestStartup} ms of CPU`,
        `  long animation frames: longest script ${fig.longestScriptOwn.ms} ms without WebGL (${fig.longestScriptOwn.invoker ?? '-'}, ${fig.longestScriptOwn.duration ?? 0} ms with ${fig.longestScriptOwn.gl ?? 0} ms in WebGL), longest raw script ${Math.round(fig.longestRawScript)} ms, longest raw frame ${Math.round(fig.longestRawFrame)} ms`,
        `  JS heap ${mib(fig.heap.start)} MiB (warm-up max) → ${mib(fig.heap.end)} MiB (end), max after warm-up ${mib(fig.heap.max)} MiB`,
        `  wasm memory ${mib(fig.wasm.start)} MiB (warm-up max) → ${mib(fig.wasm.end)} MiB (end), max after warm-up ${mib(fig.wasm.max)} MiB`,
      ].join('\n'),
    );
    if (o.report) fs.writeFileSync(o.report, JSON.stringify({ seed: o.seed, ...fig }, null, 1) + '\n');
  } finally {
    await browser.close();
    await server.close();
    process.exitCode = code;
  }
}

main().catch((e) => {
  console.error(e);
  process.exit(2);
});
