// An exported page (`tentacle view RUN_DIR --export page.html`) opened from disk (file://): no server, no
// console errors, the runs read from the page itself, the drawn tip on the run's tip.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { CLI, WEB_DIR, makeRun, PDE_SETS, CHAIN_SCENARIO, CHAIN_SETS, tempDir, launch, openViewer } from './lib/harness.mjs';
import { readRun } from './lib/rundir.mjs';
import { checkTipAt } from './lib/checks.mjs';

let pde, chain, file, browser, page, errors;

before(async () => {
  pde = makeRun(null, PDE_SETS, 'export-pde');
  chain = makeRun(CHAIN_SCENARIO, CHAIN_SETS, 'export-chain');
  file = path.join(tempDir('export'), 'page.html');
  const r = spawnSync(CLI, ['view', pde, chain, '--export', file], { encoding: 'utf8', env: { ...process.env, TENTACLE_WEB_DIR: WEB_DIR } });
  assert.equal(r.status, 0, `tentacle view --export: exit ${r.status}: ${r.stderr}`);
  ({ browser, page, errors } = await launch());
  await openViewer(page, pathToFileURL(file).href);
});

after(async () => { if (browser) await browser.close(); });

test('the exported page opens from disk with both runs overlaid', async () => {
  const info = await page.evaluate(() => ({
    runs: window.tentacle.runs.map(m => m.plant), protocol: location.protocol,
    legend: document.getElementById('legend').textContent,
  }));
  assert.equal(info.protocol, 'file:');
  assert.deepEqual(info.runs, ['distributed', 'chain']);
  assert.match(info.legend, /seq1 \(distributed\).*experiment \(chain\)/);
  await checkTipAt(page, readRun(pde), 0.5); // the first run drives the magenta tip
  assert.deepEqual(errors, []);
});
