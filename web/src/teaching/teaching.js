// The teaching features on the page: the Tour button (tour.js, loaded on first use), Export
// image (PNG) and Export plots (SVG) (figures.js, on first use), Copy embed code, the theme
// (theme.js), embed mode's postMessage API (embed.js) and, once the page is ready, the service
// worker for offline use (pwa.js, loaded then). Each feature gets a port of its own: the parts
// of the page and the functions it uses, nothing else (see the ports below).
import { createEmbed, embedCode } from './embed.js';
import { initTheme } from './theme.js';
import { notice } from '../ui/exports.js';

/** The ports: which of the page's parts (`parts`: app/app.js's) and functions (`hooks`) each
 * feature works through. */
function portsOf(parts, hooks) {
  const { views, objects, overlay, plots, editor, timeline, session } = parts;
  const { events, current, placeMarkers } = hooks;
  const tour = {
    ...{ session, timeline, views, overlay, events, current, display: hooks.display },
    ...{ viewState: hooks.viewState, applyView: hooks.applyView, applyDisplay: hooks.applyDisplay },
    ...{ frameCamera: hooks.frameCamera, persistView: hooks.persistView },
  };
  const figures = { views, objects, overlay, timeline, current, placeMarkers };
  const theme = {
    embed: hooks.embed,
    views,
    objects,
    overlay,
    plots,
    editor,
    session,
    current,
    placeMarkers,
  };
  const embed = { events, current, timeline, session, loadScene: hooks.loadScene };
  return { tour, figures, theme, embed };
}

export function wireTeaching(parts, hooks) {
  const $ = (id) => document.getElementById(id);
  const ports = portsOf(parts, hooks);
  const loaded = { tour: null };
  const openTour = async (step = 1) => {
    loaded.tour ??= await import('./tour.js');
    return loaded.tour.openTour(ports.tour, step);
  };
  ports.embed.openTour = openTour;
  $('btn-tour').addEventListener('click', () => openTour(1));

  const figures = () => import('./figures.js');
  const scale = () => Number($('fig-scale').value) || 2;
  $('btn-png').addEventListener('click', async () => {
    try {
      const { width, height } = await (
        await figures()
      ).exportPng(ports.figures, {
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
      await (await figures()).exportSvg(ports.figures);
    } catch (e) {
      notice(`SVG export failed: ${e.message}`);
    }
  });
  $('btn-embed').addEventListener('click', async () => {
    hooks.persistView();
    const code = embedCode(location.href);
    try {
      await navigator.clipboard.writeText(code);
      notice('Embed code copied to the clipboard (an 800×450 iframe; see the README for its API).');
    } catch {
      notice(`Copy this embed code: ${code}`);
    }
  });

  initTheme(ports.theme);
  if (hooks.embed) createEmbed(ports.embed);
  hooks.events.addEventListener('ready', () => import('./pwa.js').then((m) => m.registerServiceWorker()), {
    once: true,
  });
  return { openTour };
}
