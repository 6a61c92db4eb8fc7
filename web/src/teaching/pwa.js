// Offline use: registers the service worker that vite-plugin-pwa (Workbox) writes at build time
// (sw.js beside index.html; it precaches the whole build: HTML, JS, CSS, wasm, manifest), so
// that after a first visit the page loads and plays with no network. Loaded on demand once the
// page is ready; does nothing in the dev server (no sw.js) or where service workers are missing.
export async function registerServiceWorker() {
  if (!('serviceWorker' in navigator) || !import.meta.env.PROD) return null;
  try {
    return await navigator.serviceWorker.register('./sw.js', { scope: './' });
  } catch (e) {
    console.warn('velocurve: no offline use:', e?.message ?? e);
    return null;
  }
}
