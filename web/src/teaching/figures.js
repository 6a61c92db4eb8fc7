// Figures for handouts and slides (loaded on first use). exportPng: both views side by side,
// each `scale` (1, 2 or 4) × the on-screen size of a view, with the view labels and a legend
// band (34 px × scale) beneath, on the page's background or a light one. exportSvg: the v(t),
// Δs and error plots (the error plot with a Taylor method or the three.js arc table) as one SVG
// of text and path elements, on white — a parallel writer of plots.js's plots, with plotkit's
// ticks and value↔pixel mapping.
import { ticks, frameOf, dotStride } from '../plots/plotkit.js';
import { formatTick as tickText } from '../base/format.js';
import { layout } from '../compute/layout.js';
import { CLEAR } from './theme.js';
import { download } from '../ui/files.js';

const INK = { dark: '#e6e6e6', light: '#1b1e24' };
const MUTED = { dark: '#9aa0a6', light: '#4a5058' };
const SAMPLE = {
  dark: { linear: '#4fc3f7', velocity: '#ffb74d', ghost: 'rgba(255,255,255,0.5)', current: '#ff4081' },
  light: { linear: '#0277bd', velocity: '#e65100', ghost: 'rgba(27,30,36,0.45)', current: '#ff4081' },
};
const hex = (n) => `#${n.toString(16).padStart(6, '0')}`;

/** Both views as a PNG download. Resolves the canvas written (for tests: its size). */
export async function exportPng(app, { scale = 2, light = false } = {}) {
  const { views, objects, overlay } = app;
  const pageLight = document.documentElement.dataset.theme === 'light';
  const theme = light || pageLight ? 'light' : 'dark';
  if (theme === 'light' && !pageLight) {
    objects.setPalette(true);
    overlay.setPalette(true);
    app.placeMarkers();
  }
  let shot;
  try {
    shot = views.snapshot(scale, theme === 'light' ? CLEAR.light : views.clearColor);
  } finally {
    if (theme === 'light' && !pageLight) {
      objects.setPalette(false);
      overlay.setPalette(false);
      app.placeMarkers();
      views.invalidate();
    }
  }
  const band = Math.round(34 * scale);
  const out = document.createElement('canvas');
  out.width = shot.width;
  out.height = shot.height + band;
  const ctx = out.getContext('2d');
  ctx.fillStyle = hex(theme === 'light' ? CLEAR.light : views.clearColor);
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.drawImage(shot, 0, 0);
  const s = scale;
  const half = shot.width / 2;
  // The view labels, as on the page.
  ctx.font = `600 ${13 * s}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  for (const [i, label, key] of [
    [0, 'Linear interpolation', 'linear'],
    [1, 'Velocity interpolation', 'velocity'],
  ]) {
    const w = ctx.measureText(label).width;
    ctx.fillStyle = theme === 'light' ? 'rgba(255,255,255,0.85)' : 'rgba(0,0,0,0.55)';
    ctx.fillRect(i * half + 8 * s, 8 * s, w + 12 * s, 20 * s);
    ctx.fillStyle = SAMPLE[theme][key];
    ctx.fillText(label, i * half + 14 * s, 11 * s);
  }
  if (theme === 'light') {
    ctx.fillStyle = 'rgba(0,0,0,0.15)';
    ctx.fillRect(half - s / 2, 0, s, shot.height);
  }
  // The legend band.
  const b = app.current();
  const items = [
    ['linear samples', SAMPLE[theme].linear],
    ['velocity samples', SAMPLE[theme].velocity],
    ...(b?.exact ? [['exact samples (ghosts)', SAMPLE[theme].ghost]] : []),
    ['current frame', SAMPLE[theme].current],
  ];
  ctx.font = `${12 * s}px system-ui, sans-serif`;
  ctx.textBaseline = 'middle';
  const y = shot.height + band / 2;
  let x = 12 * s;
  for (const [label, color] of items) {
    ctx.fillStyle = color;
    ctx.beginPath();
    ctx.arc(x + 5 * s, y, 5 * s, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = INK[theme];
    ctx.fillText(label, x + 14 * s, y);
    x += 14 * s + ctx.measureText(label).width + 18 * s;
  }
  if (b) {
    const n = app.timeline.frame;
    ctx.textAlign = 'right';
    ctx.fillStyle = MUTED[theme];
    const t = b.velocity.t[Math.min(n, b.count - 1)];
    ctx.fillText(
      `g = ${b.scene.surfaces.g} · q = ${b.scene.surfaces.q} · ${b.methodLabel ?? b.method} · frame ${n}, t = ${t.toFixed(3)} s`,
      out.width - 12 * s,
      y,
      Math.max(out.width - x - 24 * s, 40 * s),
    );
  }
  const blob = await new Promise((resolve, reject) =>
    out.toBlob((bl) => (bl ? resolve(bl) : reject(new Error('the image could not be encoded'))), 'image/png'),
  );
  download(`velocurve-views@${scale}x.png`, blob, 'image/png');
  return { width: out.width, height: out.height };
}

// ---- SVG plots -------------------------------------------------------------------------
const W = 420;
const H = 260;
const C = {
  grid: '#e3e5e8',
  axis: '#7a8089',
  text: '#4a5058',
  curve: '#1b1e24',
  linear: '#0277bd',
  velocity: '#e65100',
};
const escXml = (t) =>
  String(t).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
const n2 = (x) => (Math.round(x * 100) / 100).toString();

function text(x, y, t, { anchor = 'start', size = 11, fill = C.text, weight = 400, baseline = 'auto' } = {}) {
  return (
    `<text x="${n2(x)}" y="${n2(y)}" font-size="${size}" fill="${fill}" text-anchor="${anchor}"` +
    `${weight !== 400 ? ` font-weight="${weight}"` : ''}${baseline !== 'auto' ? ` dominant-baseline="${baseline}"` : ''}>` +
    `${escXml(t)}</text>`
  );
}

/** One plot: grid, ticks, frame, title, x label and the series (as path data). */
function plotSvg(ox, title, f, series, legend, yTick = tickText) {
  const r = f.rect;
  const out = [`<g transform="translate(${ox} 0)">`, `<rect width="${W}" height="${H}" fill="#ffffff"/>`];
  const grid = [];
  for (const y of ticks(f.y0, f.y1, Math.max(2, Math.floor(r.h / 28)))) {
    const py = f.py(y);
    grid.push(`M${n2(r.x)} ${n2(py)}H${n2(r.x + r.w)}`);
    out.push(text(r.x - 5, py, yTick(y), { anchor: 'end', size: 10, baseline: 'middle' }));
  }
  for (const x of ticks(f.x0, f.x1, Math.max(2, Math.floor(r.w / 60)))) {
    const px = f.px(x);
    grid.push(`M${n2(px)} ${n2(r.y)}V${n2(r.y + r.h)}`);
    out.push(text(px, r.y + r.h + 14, tickText(x), { anchor: 'middle', size: 10 }));
  }
  out.push(`<path d="${grid.join('')}" stroke="${C.grid}" stroke-width="1" fill="none"/>`);
  out.push(`<rect x="${r.x}" y="${r.y}" width="${r.w}" height="${r.h}" stroke="${C.axis}" fill="none"/>`);
  out.push(
    `<clipPath id="clip-${ox}"><rect x="${r.x}" y="${r.y}" width="${r.w}" height="${r.h}"/></clipPath>`,
  );
  out.push(`<g clip-path="url(#clip-${ox})">`);
  for (const s of series) out.push(s);
  out.push('</g>');
  out.push(text(r.x, r.y - 7, title, { size: 12, fill: C.curve, weight: 600 }));
  out.push(text(r.x + r.w / 2, H - 6, 't [s]', { anchor: 'middle', size: 10 }));
  let lx = r.x + r.w;
  for (const [label, color] of [...legend].reverse()) {
    out.push(text(lx, r.y - 7, label, { anchor: 'end', size: 10, fill: color }));
    lx -= 7 * label.length + 12;
  }
  out.push('</g>');
  return out.join('\n');
}

/** A polyline through (xs[i], ys[i]) as a path. */
function line(f, xs, ys, color, { width = 1.5, dash = '', steps = false } = {}) {
  const d = [];
  for (let i = 0; i < ys.length; i++) {
    const x = f.px(xs[i]);
    const y = f.py(ys[i]);
    d.push(`${i ? 'L' : 'M'}${n2(x)} ${n2(y)}`);
    if (steps && i + 1 < xs.length) d.push(`L${n2(f.px(xs[i + 1]))} ${n2(y)}`);
  }
  return `<path d="${d.join('')}" stroke="${color}" stroke-width="${width}" fill="none"${dash ? ` stroke-dasharray="${dash}"` : ''}/>`;
}

/** Dots as one path of small squares-turned-circles (arcs). */
function dots(f, xs, ys, color, r = 2) {
  const n = Math.min(xs.length, ys.length);
  const step = dotStride(n, f);
  const d = [];
  for (let i = 0; i < n; i += step) {
    const x = f.px(xs[i]);
    const y = f.py(ys[i]);
    d.push(`M${n2(x - r)} ${n2(y)}a${r} ${r} 0 1 0 ${2 * r} 0a${r} ${r} 0 1 0 ${-2 * r} 0`);
  }
  return `<path d="${d.join('')}" fill="${color}"/>`;
}

/** The SVG text of the plots of bundle `b`. */
export function plotsSvg(b) {
  const rect = { x: 46, y: 24, w: W - 58, h: H - 24 - 34 };
  const S = layout.speed;
  const duration = b.scene.duration;
  const panels = [];
  // v(t)
  {
    const vl = Math.abs(b.length) / duration;
    let vmax = vl;
    const ts = [];
    const vs = [];
    for (let i = 0; i < b.speed.length; i += S.Stride) {
      ts.push(b.speed[i + S.T]);
      vs.push(b.speed[i + S.V]);
      vmax = Math.max(vmax, b.speed[i + S.V]);
    }
    const f = frameOf(rect, 0, duration, 0, vmax > 0 ? vmax * 1.15 : 1);
    panels.push((ox) =>
      plotSvg(
        ox,
        'v(t)',
        f,
        [
          line(f, ts, vs, C.curve),
          line(f, [0, duration], [vl, vl], C.linear, { width: 1, dash: '4 3' }),
          dots(f, b.linear.t, new Float64Array(b.linear.t.length).fill(vl), C.linear, 1.6),
          dots(f, b.velocity.t, b.velocity.v, C.velocity, 2),
        ],
        [
          ['● linear: L / duration', C.linear],
          ['● velocity v(tₙ)', C.velocity],
        ],
      ),
    );
  }
  // Δs per frame
  {
    let m = 0;
    for (const c of [b.velocity.chord, b.linear.chord]) for (const x of c) m = Math.max(m, x);
    const f = frameOf(rect, 0, duration, 0, m > 0 ? m * 1.2 : 1);
    const t = b.velocity.t;
    panels.push((ox) =>
      plotSvg(
        ox,
        'Δs per frame',
        f,
        [
          line(f, t, b.linear.chord, C.linear, { steps: true }),
          line(f, t, b.velocity.chord, C.velocity, { steps: true }),
        ],
        [
          ['— linear', C.linear],
          ['— velocity', C.velocity],
        ],
      ),
    );
  }
  // log10 error vs exact
  const fe = b.frameErrors;
  if (fe && fe.length) {
    const E = layout.errors;
    const n = fe.length / E.Stride;
    const errP = [];
    const errS = [];
    for (let i = 0; i < n; i++) {
      errP.push(fe[i * E.Stride + E.Position]);
      errS.push(fe[i * E.Stride + E.Timing]);
    }
    let lo = Infinity;
    let hi = -Infinity;
    for (const x of [...errP, ...errS])
      if (x > 0) [lo, hi] = [Math.min(lo, Math.log10(x)), Math.max(hi, Math.log10(x))];
    if (!(hi >= lo)) [lo, hi] = [-16, -15];
    lo = Math.floor(Math.max(lo, hi - 14));
    hi = Math.ceil(hi + 0.1);
    const f = frameOf(rect, 0, duration, lo, hi);
    const log = (a) => a.map((x) => (x > 0 ? Math.max(Math.log10(x), lo) : lo));
    const t = Array.from(b.velocity.t.subarray(0, n));
    panels.push((ox) =>
      plotSvg(
        ox,
        `log₁₀ error vs exact (${b.methodLabel ?? b.method})`,
        f,
        [line(f, t, log(errP), C.velocity), line(f, t, log(errS), C.curve)],
        [
          ['— position', C.velocity],
          ['— timing', C.curve],
        ],
      ),
    );
  }
  const width = W * panels.length;
  const g = escXml(b.scene.surfaces.g);
  const q = escXml(b.scene.surfaces.q);
  return (
    `<?xml version="1.0" encoding="UTF-8"?>\n` +
    `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${H}" viewBox="0 0 ${width} ${H}" ` +
    `font-family="system-ui, Helvetica, Arial, sans-serif">\n` +
    `<title>velocurve plots: g = ${g}, q = ${q}, ${escXml(b.methodLabel ?? b.method)}, ${b.scene.fps} fps</title>\n` +
    panels.map((p, i) => p(i * W)).join('\n') +
    '\n</svg>\n'
  );
}

/** The plots as an SVG download. Resolves the SVG text. */
export async function exportSvg(app) {
  const b = app.current();
  if (!b) return '';
  const svg = plotsSvg(b);
  download('velocurve-plots.svg', svg, 'image/svg+xml');
  return svg;
}
