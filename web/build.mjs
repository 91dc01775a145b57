// Bundles the viewer (web/src) into OUTDIR: index.html, viewer.js (one classic script, an IIFE: it also runs
// inlined in an exported page opened from file://), viewer.css. Usage: node web/build.mjs [OUTDIR]
// (default build/web, relative to the current directory). Writes only when the content changed.
import * as esbuild from 'esbuild';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const outdir = path.resolve(process.argv[2] || 'build/web');
fs.mkdirSync(outdir, { recursive: true });

function writeIfChanged(file, content) {
  const target = path.join(outdir, file);
  if (fs.existsSync(target) && fs.readFileSync(target).equals(Buffer.from(content))) return;
  fs.writeFileSync(target, content);
}

const result = await esbuild.build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  target: ['es2020'],
  legalComments: 'none',
  write: false,
  outdir,
  entryNames: 'viewer',
  loader: { '.css': 'css' },
  logLevel: 'warning',
});
for (const f of result.outputFiles) {
  const name = path.basename(f.path);
  if (name === 'viewer.js' || name === 'viewer.css') writeIfChanged(name, f.contents);
}
if (!result.outputFiles.some(f => f.path.endsWith('viewer.css'))) writeIfChanged('viewer.css', '');
writeIfChanged('index.html', fs.readFileSync(path.join(here, 'src', 'index.html')));
console.log(`web/build.mjs: wrote ${outdir}/{index.html,viewer.js,viewer.css}`);
