// The guided tour (the Tour button; this module loads on first use): ten steps through the paper
// on the scene on screen. Each step sets what is shown (surfaces, arrows, markers, arm, camera,
// frame; step 8 also the method) and says it in two or three sentences with the scene's own
// numbers at the current frame, written as the math panel writes them. Every quoted number
// carries data-ref: the math panel cell it is read from, or "#id" of the element that shows it
// (the status line, the error readout). Back/Next, ← and → while the tour has focus; Esc or
// Close leaves it with the page as it was (scene, method, display, camera, frame, playback).
// The tour is a non-modal role="dialog" named "Tour"; the step text is a polite live region.
import * as THREE from 'three';
import { LAYER_VELOCITY } from '../render/views.js';
import { layout } from '../compute/layout.js';
import { fmt, vec, norm, ARROW_COLORS } from '../view3d/overlay.js';
import { fmt as fmtError } from '../ui/panel.js';
import { sceneText } from '../scene/storage.js';
import { TOUR_LENGTH } from './embed.js';

const esc = (s) =>
  String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
/** A number quoted from the panel cell (or "#element") `ref`. */
const num = (ref, text) => `<span class="num" data-ref="${esc(ref)}">${esc(text)}</span>`;
/** A number the tour derives itself (not shown elsewhere on the page). */
const derived = (text) => `<span class="num">${esc(text)}</span>`;

/** The frame records' xyz at field `key` of frame record offset `i`. */
const vecOf = (c, key) => vec(c.f, c.i + layout.frame[key]);

/** The status line's part about the arm ("every target reached" / "… out of reach (red)"). */
function armStatus() {
  const t = document.getElementById('status').textContent;
  const m = t.match(/arm: (.*)$/);
  return m ? m[1] : '';
}

// ---- the steps: what each shows (display, arrows, camera, frame, method) and says ---------
// display: overrides of the page's display settings; arrows: the overlay's kinds shown;
// camera: 'fit' (curve, samples and arm), 'point' (close to the sample), or kept;
// frame: 'last' or the tour's frame; focus: elements outlined.
const STEPS = [
  {
    title: 'The two surfaces (eq. 1)',
    display: { surfaceG: true, surfaceQ: true, opacity: 0.55, markers: false, arm: false, arrows: false },
    camera: 'fit',
    text: (c) =>
      `The motion path is where two surfaces meet: g(x, y, z) = <code>${esc(c.scene.surfaces.g)}</code> = 0 (blue) and ` +
      `q(x, y, z) = <code>${esc(c.scene.surfaces.q)}</code> = 0 (green), eq. (1). Every sample lies on both: ` +
      `at frame ${c.n} the sample is p = ${num('p', vecOf(c, 'P'))}, and its residual ` +
      `max(|g|/|∇g|, |q|/|∇q|) is ${num('residual', fmt(c.f[c.i + layout.frame.Residual]))}.`,
  },
  {
    title: 'Their intersection: the curve',
    display: { surfaceG: true, surfaceQ: true, opacity: 0.12, markers: false, arm: false, arrows: false },
    camera: 'fit',
    text: (c) =>
      `Where g = q = 0 both hold is the curve, drawn as a line (other pieces of it inside the box in grey). ` +
      `The motion follows it for an arc length of ${num('#status', c.b.length.toFixed(4))} in ` +
      `${num('#status', String(c.b.count))} samples per sequence, one every T = ${num('T', fmt(c.f[c.i + layout.frame.Period]))} s ` +
      `(${esc(c.scene.fps)} frames per second).`,
  },
  {
    title: 'Normals and the tangent k (eq. 3)',
    display: { surfaceG: true, surfaceQ: true, opacity: 0.18, markers: true, arm: false, arrows: true },
    arrows: ['gradG', 'gradQ', 'k'],
    camera: 'fit',
    text: (c) =>
      `At the sample of frame ${c.n}, the surfaces' normals are ∇g = ${num('gradG', vecOf(c, 'GradG'))} (blue arrow) ` +
      `and ∇q = ${num('gradQ', vecOf(c, 'GradQ'))} (green). The curve runs across both: its unit tangent is ` +
      `k = (∇g × ∇q)/|∇g × ∇q| = ${num('k', vecOf(c, 'K'))} (eq. 3, the arrow along the curve). ` +
      `σ = ${num('sigma', fmt(c.f[c.i + layout.frame.Sigma]))} is the sine of the angle between the normals; ` +
      `at σ = 0 the surfaces touch and k is undefined (a singular point).`,
  },
  {
    title: 'Curvature c and the osculating circle (eq. 5)',
    display: { surfaceG: true, surfaceQ: true, opacity: 0.12, markers: true, arm: false, arrows: true },
    arrows: ['k', 'c'],
    camera: 'fit',
    circle: true,
    text: (c) => {
      const F = layout.frame;
      const kappa = Math.hypot(c.f[c.i + F.C], c.f[c.i + F.C + 1], c.f[c.i + F.C + 2]);
      const circle =
        kappa > 1e-9
          ? `It points to the centre of the osculating circle (the ring in the right view), the circle that ` +
            `fits the curve best at p, of radius 1/|c| = ${derived(fmt(1 / kappa))}.`
          : 'Here c is zero: the curve is straight at p, and there is no circle to draw.';
      return (
        `The curvature vector c = d²p/ds² = ${num('c', vecOf(c, 'C'))}, |c| = ${num('c', norm(c.f, c.i + F.C))} ` +
        `(red arrow), solves W cᵀ = [−k G₂ kᵀ, −k Q₂ kᵀ, 0]ᵀ with W the rows ∇g, ∇q, k and the Hessians G₂, Q₂ ` +
        `(eq. 5). ${circle}`
      );
    },
  },
  {
    title: 'The speed profile v(t) and s(t) (eq. 6)',
    display: { markers: true, arm: false, arrows: false, opacity: 0.25 },
    focus: ['speed'],
    text: (c) => {
      const F = layout.frame;
      return (
        `The speed profile (outlined, below the views) times the motion: at t = ${num('t', fmt(c.f[c.i + F.Time]))} s ` +
        `the speed is v = ${num('v', fmt(c.f[c.i + F.V]))} and its rate v̇ = ${num('vdot', fmt(c.f[c.i + F.Vdot]))}; ` +
        `the arc length travelled so far, s(t) = ∫₀ᵗ v dt = ${num('s', fmt(c.f[c.i + F.S]))}, is exact in closed form ` +
        `(eq. 6). Drag a knot to change v(t): the samples follow.`
      );
    },
  },
  {
    title: 'One step of eq. (10), term by term',
    display: { markers: false, arm: false, arrows: false, opacity: 0.12 },
    camera: 'point',
    terms: true,
    focus: ['math'],
    text: (c) => {
      const F = layout.frame;
      const dp = [0, 1, 2].map(
        (j) => c.f[c.i + F.TermV + j] + c.f[c.i + F.TermC + j] + c.f[c.i + F.TermA + j],
      );
      const len = (key) => Math.hypot(...c.f.subarray(c.i + F[key], c.i + F[key] + 3));
      const pct = (key) => derived(`${((100 * len(key)) / Math.max(len('TermV'), 1e-300)).toPrecision(2)} %`);
      return (
        `Eq. (10) steps from p to p + vT·k + ½(vT)²·c + ½v̇T²·k. Drawn head to tail at their true size (right view, ` +
        `close up): vT·k of length ${num('term1', norm(c.f, c.i + F.TermV))} (along k), ½(vT)²·c of ` +
        `${num('term2', norm(c.f, c.i + F.TermC))} (red) and ½v̇T²·k of ${num('term3', norm(c.f, c.i + F.TermA))} ` +
        `(grey): ${pct('TermC')} and ${pct('TermA')} of the first, which is why they hardly show. Their sum Δp ` +
        `has length ${num('dp', fmt(Math.hypot(...dp)))}; the dot is p, the ring the next exact sample.`
      );
    },
  },
  {
    title: 'Linear against velocity samples (Δs)',
    display: { markers: true, arm: false, arrows: false, opacity: 0.15 },
    camera: 'fit',
    focus: ['plot-ds'],
    text: (c) => {
      const F = layout.frame;
      const v = c.f[c.i + F.V];
      const T = c.f[c.i + F.Period];
      return (
        `Left, linear interpolation: equal steps of L/N = ${derived(fmt(Math.abs(c.b.length) / Math.max(c.b.count - 1, 1)))} ` +
        `whatever the speed. Right, velocity interpolation: steps of about v·T, here v = ${num('v', fmt(v))} times ` +
        `T = ${num('T', fmt(T))} s = ${derived(fmt(v * T))}. The Δs plot (outlined) shows both, frame by frame.`
      );
    },
  },
  {
    title: 'Eq. (10) drifts: against exact',
    display: { markers: true, arm: false, arrows: false, opacity: 0.15 },
    camera: 'fit',
    frame: 'last',
    method: true,
    focus: ['err-graph', 'errors-readout'],
    text: (c) => {
      const e = c.b.errors;
      return (
        `With Method ${esc(c.b.method)} (set for this step) each sample is eq. (10) from the one before, ` +
        `with nothing pulling it back: it drifts. The ghosts in the right view are the exact samples; ` +
        `over the motion the timing error reaches ${num('#errors-readout', fmtError(e[2]))} and the position ` +
        `error ${num('#errors-readout', fmtError(e[1]))} (the readout under Method, and the error plot).`
      );
    },
  },
  {
    title: 'The arm (inverse kinematics)',
    display: { markers: true, arm: true, arrows: false, opacity: 0.2 },
    camera: 'fit',
    focus: ['arm-ctl'],
    text: (c) =>
      `An arm reaches for every sample: the wrist first (from the hand's direction), then shoulder and ` +
      `elbow by the law of cosines, the elbow bent towards the pole (section 2.4). At frame ${c.n} its hand ` +
      `is on p = ${num('p', vecOf(c, 'P'))}` +
      (armStatus() ? `; ${num('#status', armStatus())}.` : '.'),
  },
  {
    title: 'What to try next',
    display: {},
    text: (c) =>
      `Set Method to taylor and raise fps above ${esc(c.scene.fps)} (T = ${num('T', fmt(c.f[c.i + layout.frame.Period]))} s): ` +
      `the drift shrinks with T². Set Method to three.js arc table: three's CatmullRomCurve3 with its ` +
      `200-division arc-length table, against exact. Try a speed preset (stop-and-go), another preset, or ` +
      `your own g and q. Esc or Close brings the page back as it was.`,
  },
];
if (STEPS.length !== TOUR_LENGTH) throw new Error('tour: TOUR_LENGTH is out of date');

let tour = null;

/** Open the tour (or go to `step`, 1-based, when it is open). */
export async function openTour(app, step = 1) {
  if (!app.current()) return;
  if (!tour) tour = start(app);
  await tour.go(Math.min(Math.max(step, 1), STEPS.length) - 1);
}

/** The tour's own objects in the velocity view: the osculating circle, eq. (10)'s three
 * terms and the next exact sample. */
function createVisuals(scene) {
  const group = new THREE.Group();
  const circleGeo = new THREE.BufferGeometry();
  circleGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(129 * 3), 3));
  const circle = new THREE.Line(circleGeo, new THREE.LineBasicMaterial({ color: ARROW_COLORS.c }));
  circle.frustumCulled = false;
  const light = document.documentElement.dataset.theme === 'light';
  const ink = light ? 0x111111 : 0xffffff;
  const terms = [ink, ARROW_COLORS.c, 0x9e9e9e].map((color) => {
    const a = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, color);
    a.traverse((o) => o.material && ((o.material.depthTest = false), (o.renderOrder = 12)));
    return a;
  });
  const next = new THREE.Mesh(
    new THREE.TorusGeometry(1, 0.18, 8, 24),
    new THREE.MeshBasicMaterial({ color: ink, depthTest: false }),
  );
  const here = new THREE.Mesh(
    new THREE.SphereGeometry(1, 12, 8),
    new THREE.MeshBasicMaterial({ color: 0xff4081 }),
  );
  group.add(circle, ...terms, next, here);
  group.traverse((o) => o.layers.set(LAYER_VELOCITY));
  scene.add(group);
  const _p = new THREE.Vector3();
  const _d = new THREE.Vector3();
  const _u = new THREE.Vector3();
  const _w = new THREE.Vector3();
  return {
    /** Show what step `s` draws at frame record f[i..]; `nextP` the next exact sample. */
    show(s, f, i, nextP) {
      const F = layout.frame;
      circle.visible = false;
      terms.forEach((a) => (a.visible = false));
      next.visible = false;
      here.visible = false;
      _p.fromArray(f, i + F.P);
      if (s.circle) {
        _d.fromArray(f, i + F.C);
        const kappa = _d.length();
        if (kappa > 1e-9) {
          const r = 1 / kappa;
          const centre = _w.copy(_p).addScaledVector(_d, r * r);
          _u.fromArray(f, i + F.K).normalize();
          _d.normalize();
          const pos = circleGeo.attributes.position;
          for (let j = 0; j <= 128; j++) {
            const a = (j / 128) * 2 * Math.PI;
            // p = centre − r·ĉ at a = 0, along k first.
            pos.setXYZ(
              j,
              centre.x + r * (-Math.cos(a) * _d.x + Math.sin(a) * _u.x),
              centre.y + r * (-Math.cos(a) * _d.y + Math.sin(a) * _u.y),
              centre.z + r * (-Math.cos(a) * _d.z + Math.sin(a) * _u.z),
            );
          }
          pos.needsUpdate = true;
          circle.visible = true;
        }
      }
      if (s.terms) {
        const start = _w.copy(_p);
        let total = 0;
        for (const key of ['TermV', 'TermC', 'TermA'])
          total += Math.hypot(...f.subarray(i + F[key], i + F[key] + 3));
        [F.TermV, F.TermC, F.TermA].forEach((off, j) => {
          _d.fromArray(f, i + off);
          const len = _d.length();
          const a = terms[j];
          if (len > 1e-15) {
            a.position.copy(start);
            a.setDirection(_d.clone().normalize());
            const head = Math.min(0.25 * len, 0.06 * total);
            a.setLength(len, head, head * 0.5);
            a.visible = true;
          }
          start.add(_d);
        });
        here.position.copy(_p);
        here.scale.setScalar(0.04 * total);
        here.visible = true;
        if (nextP) {
          next.position.fromArray(nextP);
          next.scale.setScalar(0.08 * total);
          next.lookAt(next.position.clone().add(_u.fromArray(f, i + F.K)));
          next.visible = true;
        }
      }
    },
    dispose() {
      scene.remove(group);
      group.traverse((o) => {
        o.geometry?.dispose();
        o.material?.dispose();
      });
    },
  };
}

function start(app) {
  const { session, timeline, views, overlay } = app;
  const $ = (id) => document.getElementById(id);
  const math = $('math');
  const saved = {
    view: structuredClone(app.viewState()),
    draft: structuredClone(session.draft),
    mathOpen: math.open,
    playing: timeline.playing,
  };
  const count0 = app.current().count;
  const f0 = timeline.frame;
  // The tour's frame: the one on screen, unless it is the first or the last.
  const tourFrame = f0 > 0 && f0 < count0 - 1 ? f0 : Math.round((count0 - 1) / 3);
  timeline.setPlaying(false);
  math.open = true;

  const root = document.createElement('section');
  root.className = 'tour';
  root.setAttribute('role', 'dialog');
  root.setAttribute('aria-modal', 'false');
  root.setAttribute('aria-labelledby', 'tour-title');
  root.setAttribute('aria-describedby', 'tour-text');
  root.tabIndex = -1;
  root.innerHTML = `
    <div class="tour-head">
      <h2 id="tour-title">Tour</h2>
      <span class="tour-count"></span>
      <button type="button" class="tour-close" aria-label="Close the tour (Esc)">Close</button>
    </div>
    <h3 class="tour-step"></h3>
    <div id="tour-text" class="tour-text" aria-live="polite"></div>
    <div class="tour-nav">
      <button type="button" class="tour-back">Back</button>
      <button type="button" class="tour-next">Next</button>
    </div>`;
  $('stage').append(root);
  const [countEl, stepEl, textEl, back, next] = [
    '.tour-count',
    '.tour-step',
    '.tour-text',
    '.tour-back',
    '.tour-next',
  ].map((s) => root.querySelector(s));
  const visuals = createVisuals(views.scene);
  let index = 0;
  let token = 0;
  let focused = [];

  /** The method step 8 shows: taylor, unless the scene already uses a Taylor method. */
  const originalMethod = saved.draft?.method ?? 'exact';
  const driftMethod = originalMethod === 'exact' ? 'taylor' : originalMethod;

  function context() {
    const b = app.current();
    const F = layout.frame;
    const n = Math.min(timeline.frame, b.count - 1);
    return { b, scene: b.scene, n, f: b.velocity.frames, i: n * F.Stride };
  }

  /** Text and drawings of the step shown, at the frame shown (after any change). */
  function update() {
    if (!tour) return;
    const s = STEPS[index];
    const c = context();
    countEl.textContent = `step ${index + 1} of ${STEPS.length}`;
    stepEl.textContent = s.title;
    textEl.innerHTML = `<p>${s.text(c)}</p>`;
    const pos = c.b.exact ?? c.b.velocity.positions;
    const nextP = c.n + 1 < c.b.count ? Array.from(pos.subarray(3 * (c.n + 1), 3 * (c.n + 2))) : null;
    visuals.show(s, c.f, c.i, nextP);
    // A focused button that becomes disabled would drop the focus out of the tour.
    if (index === 0 && document.activeElement === back) next.focus();
    back.disabled = index === 0;
    next.textContent = index === STEPS.length - 1 ? 'Done' : 'Next';
    views.invalidate();
  }

  async function go(k) {
    const my = ++token;
    index = k;
    const s = STEPS[k];
    // The method: the drift step's, else the page's own.
    const want = s.method ? driftMethod : originalMethod;
    if ((session.draft?.method ?? 'exact') !== want) {
      await session.edit((d) => (d.method = want));
      // Back to the scene as it was: the preset it is shows again.
      if (sceneText(session.draft) === sceneText(saved.draft))
        app.applyView({ preset: saved.view.preset, method: saved.view.method });
    }
    if (my !== token || !tour) return;
    Object.assign(app.display, saved.view.display, s.display);
    app.applyDisplay();
    overlay.only(s.arrows ?? null);
    const b = app.current();
    timeline.setFrame(s.frame === 'last' ? b.count - 1 : Math.min(tourFrame, b.count - 1));
    overlay.show(timeline.frame); // the arrows just enabled, at the frame shown
    if (s.camera === 'fit') app.frameCamera(b);
    else if (s.camera === 'point') closeUp(b);
    for (const el of focused) el.classList.remove('tour-focus');
    focused = (s.focus ?? []).map((id) => $(id)?.closest('figure') ?? $(id)).filter(Boolean);
    for (const el of focused) el.classList.add('tour-focus');
    update();
    if (!root.contains(document.activeElement)) root.focus();
  }

  /** The camera close to the sample: a box a few eq. (10) steps around it. */
  function closeUp(b) {
    const F = layout.frame;
    const n = timeline.frame;
    const f = b.velocity.frames;
    const i = n * F.Stride;
    const p = f.subarray(i + F.P, i + F.P + 3);
    const h = Math.max(2 * Math.hypot(...f.subarray(i + F.TermV, i + F.TermV + 3)), b.radius * 0.02);
    const pts = [];
    for (let j = 0; j < 8; j++)
      pts.push(p[0] + (j & 1 ? h : -h), p[1] + (j & 2 ? h : -h), p[2] + (j & 4 ? h : -h));
    views.fitPoints([pts]);
  }

  async function close() {
    if (!tour) return;
    tour = null;
    token++;
    document.removeEventListener('keydown', onDocKey, true);
    app.events.removeEventListener('drawn', update);
    app.events.removeEventListener('frame', update);
    root.remove();
    visuals.dispose();
    for (const el of focused) el.classList.remove('tour-focus');
    overlay.only(null);
    if (saved.draft && sceneText(session.draft) !== sceneText(saved.draft))
      await session.load(saved.draft, { revert: true, keepLocks: true });
    app.applyView(saved.view);
    math.open = saved.mathOpen;
    timeline.setPlaying(saved.playing);
    app.persistView();
    views.invalidate();
    const btn = $('btn-tour');
    if (btn && btn.offsetParent !== null) btn.focus();
    else $('gl').focus();
    document.body.dataset.tour = 'closed';
  }

  const onDocKey = (e) => {
    if (e.key === 'Escape') {
      e.preventDefault();
      close();
    }
  };
  root.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      e.preventDefault();
      e.stopPropagation();
      const k = index + (e.key === 'ArrowRight' ? 1 : -1);
      if (k >= 0 && k < STEPS.length) go(k);
    }
  });
  back.addEventListener('click', () => index > 0 && go(index - 1));
  next.addEventListener('click', () => (index < STEPS.length - 1 ? go(index + 1) : close()));
  root.querySelector('.tour-close').addEventListener('click', close);
  document.addEventListener('keydown', onDocKey, true);
  app.events.addEventListener('drawn', update);
  app.events.addEventListener('frame', update);
  document.body.dataset.tour = 'open';
  return { go, close };
}
