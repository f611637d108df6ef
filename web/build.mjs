// Bundles the page (src/main.js with three.js and its loaders) into dist/,
// which the fkin binary embeds when it is built.
import { build } from 'esbuild';
import { copyFileSync, mkdirSync } from 'node:fs';

mkdirSync('dist', { recursive: true });
await build({
  entryPoints: ['src/main.js'],
  bundle: true,
  minify: true,
  format: 'esm',
  target: 'es2020',
  outfile: 'dist/app.js',
  legalComments: 'eof',
  logLevel: 'info',
});
copyFileSync('index.html', 'dist/index.html');
