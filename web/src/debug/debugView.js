// The page's read-only view for tests and tooling: window.__velocurve.state (the scene, the
// draft, positions, frame, view, counted calls …), summary (the cheap part, for the soak),
// bundleStrings(), project(), and the fault hooks of client.js. Nothing in the page reads it.
import * as THREE from 'three';
import { layout } from '../compute/layout.js';

/** The bundle's limit violations as [{sequence, limit, first, last}] (null without limits). */
function violationsOf(current) {
  const L = current?.limits;
  if (!L) return null;
  const V = layout.violation;
  const out = [];
  for (let i = 0; i + V.Stride <= L.violations.length; i += V.Stride) {
    const row = (k) => L.violations[i + V[k]];
    out.push({
      sequence: row('Sequence'),
      limit: row('Limit'),
      first: row('FirstFrame'),
      last: row('LastFrame'),
    });
  }
  return out;
}

/** Install window.__velocurve over the page's parts; `get()` returns the live ones. */
export function installDebugView(get) {
  const $ = (id) => document.getElementById(id);
  Object.defineProperty(window, '__velocurve', {
    value: Object.freeze({
      get state() {
        const { current } = get();
        return {
          ...this.summary,
          linear: current ? Array.from(current.linear.positions) : [],
          velocity: current ? Array.from(current.velocity.positions) : [],
          exact: current?.exact ? Array.from(current.exact) : null,
          arc: current?.arc ? Array.from(current.arc) : null,
          errors: current ? Array.from(current.errors) : [],
          bounds: current ? Array.from(current.bounds) : [],
          boundsAuto: Boolean(current?.boundsAuto),
          components: current?.components?.length ?? 0,
          hasArm: Boolean(current?.velocity.arm),
          arm: {
            linear: current?.linear.arm ? Array.from(current.linear.arm) : [],
            velocity: current?.velocity.arm ? Array.from(current.velocity.arm) : [],
          },
          hasBvh: Boolean(current?.hasBvh),
          violations: violationsOf(current),
          calls: current?.calls ? { ...current.calls } : null,
          stats: current?.stats ? [...current.stats] : null,
        };
      },
      /** The part of `state` that does not grow with the scene (no positions, arm): cheap
       * to read on every step of the soak, also with 100,000 frames. */
      get summary() {
        const { session, client, timeline, editor, current, preset, viewState } = get();
        return {
          revision: session.revision,
          busy: client.busy,
          error: $('error').hidden ? '' : $('error').textContent,
          notice: $('notice').hidden ? '' : $('notice').textContent,
          pageMessage: session.pageMessage,
          scene: session.valid && structuredClone(session.valid),
          draft: session.draft && structuredClone(session.draft),
          count: current?.count ?? 0,
          frame: timeline.frame,
          playing: timeline.playing,
          preset,
          view: viewState(),
          knots: editor.knotClientPositions(),
          wasmMemory: current?.memory ?? 0,
          workerRestarts: client.restarts,
          // The share link in the URL lags a drag by up to app/persist.js LINK_MS.
          linkPending: get().linkPending(),
        };
      },
      /** The plots' layout (plots.js debug: each legend's box and the pixels of the series
       * drawn) and the speed editor's caption, only when the page was opened with test hooks. */
      get plots() {
        if (!globalThis.__velocurveTestHooks) return null;
        const { plots, editor } = get();
        return { plots: plots.debug(), caption: editor.captionBox() };
      },
      /** Fault injection (client.js), only when the page was opened with test hooks. */
      get faults() {
        return get().client.faults;
      },
      /** The worker's wasm memory in bytes (a new worker starts small). */
      wasmMemory: () => get().client.memory(),
      /** Every string in the last bundle outside its `scene` object, with its path: the core
       * sends data as typed arrays and numbers, so only short keys and names may appear. */
      bundleStrings() {
        const out = [];
        const walk = (v, path) => {
          if (typeof v === 'string') out.push([path, v]);
          else if (v && typeof v === 'object' && !ArrayBuffer.isView(v))
            for (const [k, x] of Object.entries(v))
              if (!(path === '' && ['scene', 'arm'].includes(k))) walk(x, `${path}.${k}`);
        };
        walk(get().current, '');
        return out;
      },
      /** Client coordinates of world point `xyz` in view 0 (linear) or 1 (velocity). */
      project(xyz, view) {
        const { views } = get();
        const p = new THREE.Vector3(...xyz).project(views.camera);
        const r = views.rects[view];
        const box = $('gl').getBoundingClientRect();
        return [box.left + r.x + ((p.x + 1) / 2) * r.w, box.top + r.y + ((1 - p.y) / 2) * r.h];
      },
    }),
  });
}
