// The tour's ten steps as data: what each shows (display overrides, arrows, camera, frame, the
// drift method) and what it says, with the scene's own numbers at the current frame written as
// the math panel writes them. Every quoted number carries data-ref: the math panel cell it is
// read from, or "#id" of the element that shows it (the status line, the error readout).
import { layout } from '../compute/layout.js';
import { formatValue as fmt, formatError as fmtError } from '../base/format.js';
import { vec, norm } from '../view3d/overlay.js';
import { armText } from '../ui/status.js';

const esc = (s) =>
  String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
/** A number quoted from the panel cell (or "#element") `ref`. */
const num = (ref, text) => `<span class="num" data-ref="${esc(ref)}">${esc(text)}</span>`;
/** A number the tour derives itself (not shown elsewhere on the page). */
const derived = (text) => `<span class="num">${esc(text)}</span>`;

/** The frame records' xyz at field `key` of frame record offset `i`. */
const vecOf = (c, key) => vec(c.f, c.i + layout.frame[key]);

/** The status line's part about the arm ("every target reached" / "… out of reach (red)"). */
const armStatus = (b) => armText(b);

// ---- the steps: what each shows (display, arrows, camera, frame, method) and says ---------
// display: overrides of the page's display settings; arrows: the overlay's kinds shown;
// camera: 'fit' (curve, samples and arm), 'point' (close to the sample), or kept;
// frame: 'last' or the tour's frame; focus: elements outlined.
export const STEPS = [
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
      (armStatus(c.b) ? `; ${num('#status', armStatus(c.b))}.` : '.'),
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
