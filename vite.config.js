import { defineConfig } from 'vite';
import { VitePWA } from 'vite-plugin-pwa';

// The Vite root is web/; the wasm package is built into web/pkg by scripts/setup.sh.
// base './' gives relative asset paths, so web/dist works from any static server or sub-folder.
// vite-plugin-pwa writes the web app manifest and a Workbox service worker (sw.js) that
// precaches the whole build, so that the page works offline after a first visit; the page
// registers it itself, on demand (web/src/teaching/pwa.js), hence injectRegister: false.
export default defineConfig({
  root: 'web',
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 1024 },
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  preview: { host: '127.0.0.1' },
  plugins: [
    VitePWA({
      injectRegister: false,
      registerType: 'autoUpdate',
      filename: 'sw.js',
      includeManifestIcons: false, // the glob below has them
      manifest: {
        name: 'velocurve: velocity interpolation along implicit curves',
        short_name: 'velocurve',
        description: 'See and use velocity interpolation along implicit curves g = q = 0.',
        start_url: './',
        scope: './',
        display: 'standalone',
        background_color: '#15171c',
        theme_color: '#15171c',
        icons: [
          { src: 'icon-192.png', sizes: '192x192', type: 'image/png' },
          { src: 'icon-512.png', sizes: '512x512', type: 'image/png' },
          { src: 'icon.svg', sizes: 'any', type: 'image/svg+xml' },
        ],
      },
      workbox: {
        globPatterns: ['**/*.{html,js,css,wasm,png,svg}'],
        navigateFallback: 'index.html',
        cleanupOutdatedCaches: true,
        // A new build takes over at once (a static page has no state the old one must keep).
        skipWaiting: true,
        clientsClaim: true,
      },
    }),
  ],
});
