import { defineConfig } from 'vite';

/**
 * The browser app. `base: './'` makes every asset URL relative, so the same `dist/` works at a
 * domain root, under a GitHub Pages project path or from any static host. The simulation worker
 * imports Rapier (ES module with the WASM inlined), so workers are bundled as ES modules.
 * Nothing here needs special response headers: no SharedArrayBuffer, no cross-origin isolation.
 */
export default defineConfig({
  base: './',
  worker: { format: 'es' },
  build: {
    target: 'es2022',
    outDir: 'dist',
    // The worker chunk carries Rapier's WASM inlined as base64 (~4.4 MB, ~1.7 MB gzipped); expected.
    chunkSizeWarningLimit: 5000,
    rollupOptions: {
      onwarn(warning, warn) {
        // zod's sources carry /* @__PURE__ */ comments Rollup cannot place; harmless, and noise in every build.
        if (warning.code === 'INVALID_ANNOTATION' && warning.id?.includes('node_modules')) return;
        warn(warning);
      },
    },
  },
  server: { host: '127.0.0.1', port: 5173 },
  preview: { host: '127.0.0.1', port: 5173 },
});
