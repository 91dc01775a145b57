// A screenshot of the viewer at one time, for the docs' figures:
//   node tests/browser/lib/shoot.mjs OUT.png T PRESET(xoz|3d, +fit: framing the shape at T) WIDTHxHEIGHT RUN_DIR...
// (env as for the tests: TENTACLE_CLI, TENTACLE_WEB_DIR)
import fs from 'node:fs';
import { serve, launch, openViewer, afterFrame } from './harness.mjs';

const [out, t, preset, size, ...dirs] = process.argv.slice(2);
const [w, h] = size.split('x').map(Number);
const server = await serve(dirs);
const { browser, page, errors } = await launch();
await page.setViewportSize({ width: w, height: h });
await openViewer(page, server.url);
await afterFrame(page, t => window.tentacle.setTime(t), Number(t));
await afterFrame(page, p => { window.tentacle.preset(p.replace('+fit', ''), p.endsWith('+fit')); }, preset);
await page.screenshot({ path: out });
console.log(`wrote ${out} (${fs.statSync(out).size} bytes)${errors.length ? `; page errors: ${errors.join('; ')}` : ''}`);
await browser.close();
await server.close();
