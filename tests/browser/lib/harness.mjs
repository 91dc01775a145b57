// What the browser tests share: the CLI and the browser from the environment (ctest sets TENTACLE_CLI,
// TENTACLE_SOURCE_DIR, TENTACLE_WEB_DIR), run directories made with `tentacle run`, `tentacle view` started on a
// free port (its URL read from stdout), Chromium through playwright-core, waits on the page's frame counter.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const SOURCE_DIR = process.env.TENTACLE_SOURCE_DIR || path.resolve(here, '../../..');
export const CLI = process.env.TENTACLE_CLI || path.join(SOURCE_DIR, 'build', 'tentacle');
export const WEB_DIR = process.env.TENTACLE_WEB_DIR || path.join(SOURCE_DIR, 'build', 'web');
export const CHROMIUM = process.env.TENTACLE_CHROMIUM || '/usr/bin/chromium';
export const VIEWPORT = { width: 640, height: 400 };

// playwright-core from web/node_modules (installed by scripts/build-web.sh)
async function playwright() {
  const p = path.join(SOURCE_DIR, 'web', 'node_modules', 'playwright-core', 'index.mjs');
  if (!fs.existsSync(p)) throw new Error(`playwright-core is not installed (${p}): run bash scripts/build-web.sh`);
  return import(p);
}

export function tempDir(tag) {
  return fs.mkdtempSync(path.join(os.tmpdir(), `tentacle-browser-${tag}-`));
}

// `tentacle run SCENARIO --out DIR --set ...` (SCENARIO relative to the source tree, or absolute); returns DIR
export function makeRun(scenario, sets, tag, extra = []) {
  if (!fs.existsSync(CLI)) throw new Error(`the tentacle CLI is missing (${CLI}): build it, or set TENTACLE_CLI`);
  const dir = path.join(tempDir(tag), 'run');
  const args = ['run', ...(scenario ? [path.resolve(SOURCE_DIR, scenario)] : []), '--out', dir, '--quiet', ...extra];
  for (const s of sets) args.push('--set', s);
  const r = spawnSync(CLI, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`tentacle ${args.join(' ')}: exit ${r.status}\n${r.stderr}`);
  return dir;
}

export const PDE_SETS = ['phases[0].duration=1', 'output.snapshots=[0]', 'output.snapshot_every=0.02'];
export const CHAIN_SCENARIO = 'scenarios/paper/experiment.yaml';
export const CHAIN_SETS = ['phases[0].duration=0.4', 'phases[1].duration=0.1', 'phases[2].duration=0.4',
  'output.snapshots=[0]', 'output.snapshot_every=0.02'];

// Starts a process and resolves with the first URL it prints ("tentacle view: http://..."), within timeoutMs
export function startPrintingUrl(args, timeoutMs = 30000, env = {}) {
  return new Promise((resolve, reject) => {
    const proc = spawn(CLI, args, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, TENTACLE_WEB_DIR: WEB_DIR, ...env } });
    let out = '', err = '';
    const timer = setTimeout(() => { proc.kill('SIGKILL'); reject(new Error(`tentacle ${args.join(' ')}: no URL within ${timeoutMs} ms\nstdout: ${out}\nstderr: ${err}`)); }, timeoutMs);
    proc.stdout.on('data', d => {
      out += d;
      const m = /(http:\/\/[^\s]+)/.exec(out);
      if (m) { clearTimeout(timer); resolve({ url: m[1], proc, output: () => ({ out, err }) }); }
    });
    proc.stderr.on('data', d => { err += d; });
    proc.on('exit', code => { clearTimeout(timer); reject(new Error(`tentacle ${args.join(' ')}: exited ${code} before printing a URL\nstdout: ${out}\nstderr: ${err}`)); });
  });
}

function requireWeb() {
  if (!fs.existsSync(path.join(WEB_DIR, 'index.html')))
    throw new Error(`the viewer's web bundle is missing (${WEB_DIR}/index.html): run bash scripts/build-web.sh`);
}

export async function serve(runDirs) {
  requireWeb();
  const s = await startPrintingUrl(['view', ...runDirs, '--port', '0']);
  return { url: s.url, close: () => stop(s.proc) };
}

export function stop(proc, signal = 'SIGINT') {
  return new Promise(resolve => {
    if (proc.exitCode !== null || proc.signalCode !== null) return resolve(proc.exitCode);
    const t = setTimeout(() => proc.kill('SIGKILL'), 10000);
    proc.once('exit', code => { clearTimeout(t); resolve(code); });
    proc.kill(signal);
  });
}

// Chromium (the system's; a missing one fails the test: it is a test dependency) and a page that records
// console errors and page errors
export async function launch() {
  if (!fs.existsSync(CHROMIUM))
    throw new Error(`Chromium is missing (${CHROMIUM}): the browser tests need Debian's chromium, installed with the test dependencies (scripts/install-deps.sh); or set TENTACLE_CHROMIUM`);
  const { chromium } = await playwright();
  const browser = await chromium.launch({
    executablePath: CHROMIUM, headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox'],
  });
  const page = await browser.newPage({ viewport: VIEWPORT, acceptDownloads: true });
  const errors = [];
  page.on('console', m => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', e => errors.push(`pageerror: ${e.message}`));
  return { browser, page, errors };
}

export async function openViewer(page, url, timeout = 60000) {
  await page.goto(url);
  await page.waitForFunction(() => window.tentacle && (window.tentacle.ready || window.tentacle.error), null, { timeout });
  const err = await page.evaluate(() => window.tentacle.error);
  if (err) throw new Error(`the viewer failed to load: ${err}`);
}

// runs fn in the page (an action), then waits until at least one more frame has been rendered after it
export async function afterFrame(page, fn, arg, timeout = 60000) {
  const n = await page.evaluate(() => window.tentacle.frameCount);
  await page.evaluate(fn, arg);
  await page.waitForFunction(n => window.tentacle.frameCount > n, n, { timeout });
}

// the projection of a world point (m) through the page's camera, in CSS px of the canvas
export function project(cam, p) {
  const mul = (m, v) => [0, 1, 2, 3].map(r => m[r] * v[0] + m[4 + r] * v[1] + m[8 + r] * v[2] + m[12 + r] * v[3]);
  const c = mul(cam.projectionMatrix, mul(cam.matrixWorldInverse, [p[0], p[1], p[2], 1]));
  return { x: ((c[0] / c[3] + 1) / 2) * cam.width, y: ((1 - c[1] / c[3]) / 2) * cam.height };
}

// a screenshot of the 3-D canvas only (PNG buffer); with path, also written there
export async function canvasShot(page, file) {
  return page.locator('#scene').screenshot(file ? { path: file } : {});
}
