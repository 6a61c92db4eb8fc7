// The colour theme and motion preferences. The theme is dark or light: prefers-color-scheme,
// unless the user chose one with the theme button (kept in localStorage, velocurve:theme) or an
// embed asks with ?theme=light|dark. It sets <html data-theme> (the CSS in teach.css), the plot
// colours (plotkit's PLOT_COLORS, then the plots are drawn again), the views' clear colour and
// the palettes of view3d/palette.js and view3d/overlay.js. prefers-reduced-motion: the orbit has no inertia
// (teach.css drops the spinner's animation and the tour's transitions; nothing autoplays).
// Printing: the light theme, the views as an image, and the scene as text (print.css rules in
// teach.css), put back after printing.
import { PLOT_COLORS } from '../plots/plotkit.js';

const KEY = 'velocurve:theme';
export const CLEAR = { dark: 0x15171c, light: 0xf6f7f9 };
const PLOTS = {
  dark: { ...PLOT_COLORS, backing: 'rgba(21, 23, 28, 0.85)' },
  light: {
    grid: 'rgba(0,0,0,0.09)',
    axis: 'rgba(0,0,0,0.45)',
    text: '#4a5058',
    curve: '#1b1e24',
    linear: '#0277bd',
    velocity: '#d35400',
    cursor: '#d81b60',
    s: '#2e7d32',
    backing: 'rgba(255, 255, 255, 0.9)',
  },
};

const media = (q) => (typeof matchMedia === 'function' ? matchMedia(q) : null);

export function initTheme(app) {
  const $ = (id) => document.getElementById(id);
  const dark = media('(prefers-color-scheme: dark)');
  const light = media('(prefers-color-scheme: light)');
  const reduced = media('(prefers-reduced-motion: reduce)');
  const asked = new URLSearchParams(location.search).get('theme');
  let chosen = app.embed ? (['light', 'dark'].includes(asked) ? asked : null) : stored();
  let shown = null;

  function stored() {
    try {
      const v = localStorage.getItem(KEY);
      return v === 'light' || v === 'dark' ? v : null;
    } catch {
      return null;
    }
  }
  // Dark unless the system asks for light: the page was designed dark.
  const system = () => (light?.matches && !dark?.matches ? 'light' : 'dark');
  const wanted = () => chosen ?? system();

  /** Show theme `t` ('dark' | 'light') everywhere. */
  function apply(t) {
    if (t === shown) return;
    shown = t;
    document.documentElement.dataset.theme = t;
    Object.assign(PLOT_COLORS, PLOTS[t]);
    app.views.setClearColor(CLEAR[t]);
    app.objects.setPalette(t === 'light');
    app.overlay.setPalette(t === 'light');
    app.placeMarkers();
    const b = app.current();
    if (b) {
      app.plots.setData(b);
      app.editor.setProfile(b.scene.speed, b.scene.duration);
      app.editor.setCurve(b.speed, b.scene.duration);
    }
    const btn = $('btn-theme');
    if (btn) {
      btn.setAttribute('aria-pressed', String(t === 'light'));
      btn.textContent = 'Light theme';
    }
  }

  $('btn-theme')?.addEventListener('click', () => {
    chosen = shown === 'light' ? 'dark' : 'light';
    try {
      localStorage.setItem(KEY, chosen);
    } catch {
      // storage disabled: the choice lasts for this visit
    }
    apply(chosen);
  });
  const follow = () => apply(wanted());
  dark?.addEventListener('change', follow);
  light?.addEventListener('change', follow);
  // Drawn again with the new colours after each scene (the plots read PLOT_COLORS as they draw).
  const motion = () => (app.views.controls.enableDamping = !reduced?.matches);
  reduced?.addEventListener('change', motion);
  motion();
  apply(wanted());

  // Printing: light, the views as an image, the scene as text.
  let before = null;
  window.addEventListener('beforeprint', () => {
    before = shown;
    apply('light');
    try {
      $('print-views').src = app.views.snapshot(1).toDataURL('image/png');
    } catch {
      $('print-views').removeAttribute('src');
    }
    const scene = app.session.valid;
    // One line per key: short enough to read on paper, and still the scene file's JSON.
    const lines = Object.entries(scene ?? {}).map(([k, v]) => `  ${JSON.stringify(k)}: ${JSON.stringify(v)}`);
    $('print-scene').textContent = scene ? `{\n${lines.join(',\n')}\n}` : '';
  });
  window.addEventListener('afterprint', () => before && apply(before));
  return {
    apply,
    get theme() {
      return shown;
    },
  };
}
