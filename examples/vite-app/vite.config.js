// Plain object (no import of 'vite'), so the config loads wherever vite runs from.
export default {
  // Relative asset URLs: the build can be served from any folder.
  base: './',
  // Tuft loads its worker and wasm by URL next to its modules; esbuild's dev pre-bundling would move them.
  optimizeDeps: { exclude: ['tuft'] },
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 2000,
    rollupOptions: { input: { index: 'index.html', parent: 'parent.html', embed: 'embed.html' } },
  },
  worker: { format: 'es' },
};
