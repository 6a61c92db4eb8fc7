// The teaching features on the page (issue #13): the Tour button (tour.js, loaded on first use),
// Export image (PNG) and Export plots (SVG) (figures.js, on first use), Copy embed code, the
// theme (theme.js), embed mode's postMessage API (embed.js) and, once the page is ready, the
// service worker for offline use (pwa.js, loaded then). `parts` are main.js's modules, `hooks`
// its functions (see main.js); together they are the `app` the features work on.
import { createEmbed, embedCode } from './embed.js';
import { initTheme } from './theme.js';
import { notice } from '../ui/exports.js';

export function wireTeaching(parts, hooks) {
  const $ = (id) => document.getElementById(id);
  const app = { ...parts, ...hooks };
  let tour = null;
  app.openTour = async (step = 1) => {
    tour ??= await import('./tour.js');
    return tour.openTour(app, step);
  };
  $('btn-tour').addEventListener('click', () => app.openTour(1));

  const figures = () => import('./figures.js');
  const scale = () => Number($('fig-scale').value) || 2;
  $('btn-png').addEventListener('click', async () => {
    try {
      const { width, height } = await (
        await figures()
      ).exportPng(app, {
        scale: scale(),
        light: $('fig-light').checked,
      });
      notice(`Saved the views as a ${width}×${height} PNG.`);
    } catch (e) {
      notice(`Image export failed: ${e.message}`);
    }
  });
  $('btn-svg').addEventListener('click', async () => {
    try {
      await (await figures()).exportSvg(app);
    } catch (e) {
      notice(`SVG export failed: ${e.message}`);
    }
  });
  $('btn-embed').addEventListener('click', async () => {
    app.persistView();
    const code = embedCode(location.href);
    try {
      await navigator.clipboard.writeText(code);
      notice('Embed code copied to the clipboard (an 800×450 iframe; see the README for its API).');
    } catch {
      notice(`Copy this embed code: ${code}`);
    }
  });

  initTheme(app);
  if (app.embed) createEmbed(app);
  app.events.addEventListener('ready', () => import('./pwa.js').then((m) => m.registerServiceWorker()), {
    once: true,
  });
  return app;
}
