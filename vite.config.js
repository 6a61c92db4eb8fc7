import { defineConfig } from 'vite';

// The Vite root is web/; the wasm package is built into web/pkg by scripts/setup.sh.
// base './' gives relative asset paths, so web/dist works from any static server or sub-folder.
export default defineConfig({
  root: 'web',
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 1024 },
  server: { host: '127.0.0.1', port: 5173, strictPort: false },
  preview: { host: '127.0.0.1' },
});
