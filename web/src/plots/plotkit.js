// Small 2D-canvas helpers shared by the speed editor and the plots: a HiDPI canvas with its
// cursor lines as elements over it, nice axis ticks, axes with labels, and value↔pixel mapping.
// PLOT_COLORS is the theme's (theme.js sets it); figures.js writes the same plots as SVG with
// ticks/frameOf.
import { formatTick } from '../base/format.js';
import { legendLayout, ITEM_GAP } from './legendLayout.js';

/** The fonts of a plot's title and of its labels and legend. */
export const TITLE_FONT = '600 10.5px system-ui, sans-serif';
export const TEXT_FONT = '10px system-ui, sans-serif';
/** The height of one legend line below the title. */
const LEGEND_LINE = 12;

export const PLOT_COLORS = {
  grid: 'rgba(255,255,255,0.08)',
  axis: 'rgba(255,255,255,0.35)',
  text: '#9aa0a6',
  curve: '#e6e6e6',
  linear: '#4fc3f7',
  velocity: '#ffb74d',
  cursor: '#ff4081',
  s: '#81c784',
  backing: 'rgba(21, 23, 28, 0.85)',
};

/** A canvas sized to its CSS box times devicePixelRatio. `draw(ctx, w, h)` paints what changes
 * only with the data; `overlay(place, w, h)` the cursor lines (drawCursor), which are elements
 * over the canvas rather than pixels in it: moving them redraws nothing (copying each plot's
 * static layer back to its canvas on every frame of playback costs a software-rendered browser
 * a large part of the frame; docs/rendering-without-gpu.md). Sized by a ResizeObserver, whose
 * first call comes with the page's first layout, and first painted then: sized and painted at
 * once, each plot would read the layout of a page still being built, a layout of the whole page
 * each, before the first 3D frame. Later repaints are at once (a heavy scene's plots are
 * painted in tasks of their own, plots.js). */
export function createLayeredCanvas(canvas, draw) {
  // Drawn by the CPU (willReadFrequently asks Chromium for a canvas not rasterised on the GPU):
  // without a GPU, the GPU canvas is drawn by SwiftShader in the same process and thread as the
  // views and the page's compositing, and a slider drag recomputes fewer scenes a second. With
  // a GPU the plots are small enough for the CPU either way.
  const ctx = canvas.getContext('2d', { willReadFrequently: true });
  const host = canvas.parentElement;
  host.classList.add('plot-host');
  const state = {
    w: 1,
    h: 1,
    dpr: 1,
    sized: false, // by the ResizeObserver's first call
    at: { x: 0, y: 0 }, // the canvas's offset in its host, read when its size or data change
    overlay: null,
  };
  function resize() {
    state.dpr = Math.min(window.devicePixelRatio || 1, 2);
    state.w = Math.max(canvas.clientWidth, 1);
    state.h = Math.max(canvas.clientHeight, 1);
    canvas.width = Math.round(state.w * state.dpr);
    canvas.height = Math.round(state.h * state.dpr);
    state.sized = true;
    paint();
  }
  /** Repaint the canvas, then the cursors (call when the data changes); before the canvas is
   * sized, its first sizing paints it. */
  function redraw() {
    if (state.sized) paint();
  }
  function paint() {
    state.at = { x: canvas.offsetLeft, y: canvas.offsetTop };
    ctx.setTransform(state.dpr, 0, 0, state.dpr, 0, 0);
    ctx.clearRect(0, 0, state.w, state.h);
    draw(ctx, state.w, state.h);
    present();
  }
  const cursors = createCursors(host, state);
  /** Place the cursors where the overlay says (the canvas is not touched). */
  function present() {
    cursors.begin();
    if (state.overlay) state.overlay(cursors.place, state.w, state.h);
    cursors.end();
  }
  new ResizeObserver(resize).observe(canvas);
  return {
    redraw,
    present,
    set overlay(f) {
      state.overlay = f;
    },
    /** The canvas's size in CSS px (measured now if the ResizeObserver has not yet). */
    get size() {
      if (!state.sized) resize();
      return { w: state.w, h: state.h };
    },
  };
}

/** The cursor lines of a layered canvas: elements in `host`, reused from one present to the
 * next; `canvas.at` is the canvas's offset in the host. */
function createCursors(host, canvas) {
  const cursors = [];
  const written = []; // per cursor, the style values last written to it
  const state = { used: 0 };
  const place = {
    /** A vertical cursor line at x (in f's units) across f's plot rectangle. */
    line(f, x) {
      let el = cursors[state.used];
      if (!el) {
        el = document.createElement('div');
        el.className = 'plot-cursor';
        el.setAttribute('aria-hidden', 'true');
        host.append(el);
        cursors.push(el);
        written.push({});
      }
      const last = written[state.used];
      state.used++;
      const px = Math.round(f.px(x));
      // Only what changed is written: a cursor moves in every frame of playback.
      const set = (key, value) => {
        if (last[key] !== value) el.style[key] = last[key] = value;
      };
      set('transform', `translate(${canvas.at.x + px}px, ${canvas.at.y + f.rect.y}px)`);
      set('height', `${f.rect.h}px`);
      set('background', PLOT_COLORS.cursor);
      const hide = !(px >= f.rect.x - 1 && px <= f.rect.x + f.rect.w + 1);
      if (el.hidden !== hide) el.hidden = hide;
    },
  };
  return {
    place,
    begin: () => (state.used = 0),
    /** Hide the cursors this present did not place. */
    end() {
      for (let i = state.used; i < cursors.length; i++) cursors[i].hidden = true;
    },
  };
}

/** About `count` round tick values covering [lo, hi]. */
export function ticks(lo, hi, count = 5) {
  const span = hi - lo;
  if (!(span > 0) || !Number.isFinite(span)) return [lo];
  const raw = span / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? 10 * mag;
  const out = [];
  for (let x = Math.ceil(lo / step) * step; x <= hi + step * 1e-9; x += step)
    out.push(Math.abs(x) < step * 1e-9 ? 0 : x);
  return out;
}

/** A plot rectangle with data ranges: maps values to pixels and back. */
export function frameOf(rect, x0, x1, y0, y1) {
  const sx = rect.w / (x1 - x0 || 1);
  const sy = rect.h / (y1 - y0 || 1);
  return {
    rect,
    x0,
    x1,
    y0,
    y1,
    px: (x) => rect.x + (x - x0) * sx,
    py: (y) => rect.y + rect.h - (y - y0) * sy,
    vx: (px) => x0 + (px - rect.x) / sx,
    vy: (py) => y0 + (rect.y + rect.h - py) / sy,
  };
}

/** A plot frame (frameOf) in `rect` whose header holds `title` and the legend `items`
 * ([[label, color], ...], drawn by drawLegend): when the legend does not fit beside the title,
 * its lines go between the title and the plot, which starts that much lower (legendLayout).
 * Nothing of the legend then lies over the plot. */
export function legendFrame(ctx, rect, title, items, x0, x1, y0, y1) {
  ctx.save();
  ctx.font = TITLE_FONT;
  const titleWidth = ctx.measureText(title).width;
  ctx.font = TEXT_FONT;
  const widths = items.map(([label]) => ctx.measureText(label).width);
  ctx.restore();
  const layout = legendLayout(titleWidth, widths, rect.w);
  const below = layout.beside ? 0 : layout.rows.length * LEGEND_LINE;
  const top = rect.y;
  const f = frameOf({ ...rect, y: rect.y + below, h: rect.h - below }, x0, x1, y0, y1);
  f.titleY = top; // the title's baseline is 2 px above this
  f.legend = { items, widths, layout, top };
  return f;
}

/** Grid, axes, tick labels and a title for plot frame `f`. */
export function drawAxes(ctx, f, { title = '', xLabel = '' } = {}) {
  const { rect } = f;
  ctx.save();
  ctx.font = '10px system-ui, sans-serif';
  ctx.lineWidth = 1;
  ctx.fillStyle = PLOT_COLORS.text;
  ctx.strokeStyle = PLOT_COLORS.grid;
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const y of ticks(f.y0, f.y1, Math.max(2, Math.floor(rect.h / 28)))) {
    const py = Math.round(f.py(y)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(rect.x, py);
    ctx.lineTo(rect.x + rect.w, py);
    ctx.stroke();
    ctx.fillText(formatTick(y), rect.x - 4, py);
  }
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const x of ticks(f.x0, f.x1, Math.max(2, Math.floor(rect.w / 60)))) {
    const px = Math.round(f.px(x)) + 0.5;
    ctx.beginPath();
    ctx.moveTo(px, rect.y);
    ctx.lineTo(px, rect.y + rect.h);
    ctx.stroke();
    ctx.fillText(formatTick(x), px, rect.y + rect.h + 3);
  }
  ctx.strokeStyle = PLOT_COLORS.axis;
  ctx.strokeRect(rect.x + 0.5, rect.y + 0.5, rect.w, rect.h);
  // Title above the plot, the x label left of the axis' first tick row.
  ctx.textAlign = 'left';
  ctx.textBaseline = 'bottom';
  ctx.fillStyle = PLOT_COLORS.curve;
  ctx.font = TITLE_FONT;
  if (title) ctx.fillText(title, rect.x, (f.titleY ?? rect.y) - 2);
  f.titleRight = rect.x + (title ? ctx.measureText(title).width : 0);
  ctx.font = '10px system-ui, sans-serif';
  ctx.fillStyle = PLOT_COLORS.text;
  if (xLabel) {
    ctx.textAlign = 'right';
    ctx.textBaseline = 'top';
    ctx.fillText(xLabel, rect.x - 4, rect.y + rect.h + 3);
  }
  ctx.restore();
}

/** Add to the current path of `ctx` the polyline of plot frame `f` through the data points
 * (X[xo + i·xs], Y[yo + i·ys]), i < n, x not decreasing. A long series (more than 4 points
 * per pixel column) is drawn as what the eye sees of it, per pixel column its first, lowest,
 * highest and last point, in one pass over the typed arrays: the canvas would otherwise spend
 * seconds stroking a path of hundreds of thousands of vertices (found by the soak, tests/soak,
 * on a scene of 100,000 frames). */
export function polyline(ctx, f, n, X, xo, xs, Y, yo, ys) {
  if (n < 1) return;
  const { rect } = f;
  if (n <= 4 * Math.max(rect.w, 1)) {
    ctx.moveTo(f.px(X[xo]), f.py(Y[yo]));
    for (let i = 1; i < n; i++) ctx.lineTo(f.px(X[xo + i * xs]), f.py(Y[yo + i * ys]));
    return;
  }
  const sx = rect.w / (f.x1 - f.x0 || 1);
  const x0 = f.x0;
  let col = Math.floor((X[xo] - x0) * sx);
  let first = Y[yo];
  let lo = first;
  let hi = first;
  let last = first;
  ctx.moveTo(rect.x + col, f.py(first));
  const flush = () => {
    const px = rect.x + col;
    ctx.lineTo(px, f.py(first));
    ctx.lineTo(px, f.py(lo));
    ctx.lineTo(px, f.py(hi));
    ctx.lineTo(px, f.py(last));
  };
  for (let i = 1; i < n; i++) {
    const c = Math.floor((X[xo + i * xs] - x0) * sx);
    const v = Y[yo + i * ys];
    if (c !== col) {
      flush();
      col = c;
      first = lo = hi = v;
    } else if (v < lo) lo = v;
    else if (v > hi) hi = v;
    last = v;
  }
  flush();
}

/** Stroke a polyline through (xs[i], ys[i]) given as a strided Float64Array. */
export function strokeSeries(ctx, f, data, stride, xi, yi, color, width = 1.5) {
  const n = Math.floor(data.length / stride);
  if (n < 1) return;
  ctx.save();
  ctx.beginPath();
  ctx.rect(f.rect.x, f.rect.y, f.rect.w, f.rect.h);
  ctx.clip();
  ctx.strokeStyle = color;
  ctx.lineWidth = width;
  ctx.beginPath();
  polyline(ctx, f, n, data, xi, stride, data, yi, stride);
  ctx.stroke();
  ctx.restore();
}

/** Every how many points a series is drawn as dots on plot frame `f` (n points): at most one
 * dot per 3 px of the plot's width, so that dots on long sequences stay readable. */
export const dotStride = (n, f) => Math.max(1, Math.ceil(n / (f.rect.w / 3)));

/** Dots of radius r at (xs[i], ys[i]), thinned out by dotStride. */
export function drawDots(ctx, f, xs, ys, color, r = 2) {
  ctx.fillStyle = color;
  const n = Math.min(xs.length, ys.length);
  const step = dotStride(n, f);
  for (let i = 0; i < n; i += step) {
    ctx.beginPath();
    ctx.arc(f.px(xs[i]), f.py(ys[i]), r, 0, 2 * Math.PI);
    ctx.fill();
  }
}

/** A vertical cursor line at data x. */
export function drawCursor(ctx, f, x) {
  if (ctx.line) {
    ctx.line(f, x); // an overlay's placer (createLayeredCanvas)
    return;
  }
  const px = Math.round(f.px(x)) + 0.5;
  ctx.strokeStyle = PLOT_COLORS.cursor;
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(px, f.rect.y);
  ctx.lineTo(px, f.rect.y + f.rect.h);
  ctx.stroke();
}

/** The legend of plot frame `f`: [[label, color], ...]. A frame made by legendFrame has it
 * laid out: on the title's line, right-aligned, or on lines of its own between the title and
 * the plot (`f.legendBox` is then the box it covers, for tests). Any other frame: above the
 * plot's right edge, or when that would run into the title, stacked inside the plot's
 * top-right corner on a dark backing. */
export function drawLegend(ctx, f, items) {
  if (f.legend) {
    drawLaidOutLegend(ctx, f);
    return;
  }
  ctx.save();
  ctx.font = TEXT_FONT;
  ctx.textAlign = 'right';
  const widths = items.map(([label]) => ctx.measureText(label).width);
  const total = widths.reduce((a, w) => a + w + 10, -10);
  const right = f.rect.x + f.rect.w;
  if (right - total >= (f.titleRight ?? f.rect.x) + 8) {
    ctx.textBaseline = 'bottom';
    let x = right;
    for (let i = items.length - 1; i >= 0; i--) {
      ctx.fillStyle = items[i][1];
      ctx.fillText(items[i][0], x, f.rect.y - 2);
      x -= widths[i] + 10;
    }
  } else {
    const w = Math.max(...widths) + 8;
    ctx.fillStyle = PLOT_COLORS.backing;
    ctx.fillRect(right - w - 2, f.rect.y + 2, w, 13 * items.length + 4);
    ctx.textBaseline = 'top';
    items.forEach(([label, color], i) => {
      ctx.fillStyle = color;
      ctx.fillText(label, right - 6, f.rect.y + 5 + 13 * i);
    });
  }
  ctx.restore();
}

/** drawLegend for a frame laid out by legendFrame: each line right-aligned at the plot's right
 * edge, its text bottom 2 px above the line below (the title's line: on it). */
function drawLaidOutLegend(ctx, f) {
  const { items, widths, layout, top } = f.legend;
  ctx.save();
  ctx.font = TEXT_FONT;
  ctx.textAlign = 'right';
  ctx.textBaseline = 'bottom';
  const right = f.rect.x + f.rect.w;
  const box = { x: right, y: Infinity, w: 0, h: 0, bottom: -Infinity };
  layout.rows.forEach((row, r) => {
    const base = (layout.beside ? top : top + LEGEND_LINE * (r + 1)) - 2;
    let x = right;
    for (let k = row.length - 1; k >= 0; k--) {
      const i = row[k];
      ctx.fillStyle = items[i][1];
      ctx.fillText(items[i][0], x, base);
      x -= widths[i] + ITEM_GAP;
    }
    box.x = Math.min(box.x, x + ITEM_GAP);
    box.y = Math.min(box.y, base - LEGEND_LINE + 2);
    box.bottom = Math.max(box.bottom, base);
  });
  ctx.restore();
  f.legendBox = { x: box.x, y: box.y, w: right - box.x, h: box.bottom - box.y };
}
