// `hilbench replay` in a real headless browser: a scenario's trace.csv (from a real `hilbench run`)
// replayed into the same page; the live controls are gone, the time slider seeks, the drawn angle is
// the recorded one at the row the page shows, play moves on. Screenshot under WORK/artifacts.
import fs from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { Checks, endpointPort, launchBrowser, log, openPage, parseArgs, sleep, startProcess, tempDir } from './harness.mjs';

const args = parseArgs(process.argv);
const DEG = 180 / Math.PI;
const checks = new Checks();
let dir = null;  // made after the install, which may exit with the skip code
const cleanup = [];

function readCsv(file) {
  const [header, ...rows] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const names = header.split(',');
  return { names, rows: rows.map((r) => r.split(',').map(Number)) };
}

async function main() {
  const artifacts = path.join(args.work, 'artifacts');
  fs.mkdirSync(artifacts, { recursive: true });
  const browser = await launchBrowser(args.work);
  dir = tempDir();
  cleanup.push(() => browser.close());

  const out = path.join(dir, 'run');
  const run = spawnSync(args.hilbench, ['run', path.join(args.source, 'fixtures/scenarios/aeroshield-pid-tap.json'), '--out', out, '--no-plot'], { encoding: 'utf8' });
  if (run.status !== 0) throw new Error(`hilbench run failed: ${run.stdout}${run.stderr}`);
  const trace = readCsv(path.join(out, 'trace.csv'));
  const theta = trace.names.indexOf('theta_rad');

  const replay = startProcess([args.hilbench, 'replay', path.join(out, 'trace.csv'), '--http', '127.0.0.1:0', '--paused'], 'hilbench replay');
  cleanup.push(() => replay.stop());
  const ready = await replay.line((l) => l.startsWith('ready replay'));
  log(ready);
  const { page, errors } = await openPage(browser, `http://127.0.0.1:${endpointPort(ready, 'http')}/`);
  checks.ok(await page.isHidden('#live-controls') && await page.isVisible('#replay-controls'), 'a replay shows playback controls, not the live ones');
  checks.ok(await page.isDisabled('#tap-plus'), 'tap is disabled');

  // Seek with the mouse to the middle of the recording; paused, the page must show exactly that row.
  const box = await page.locator('#seek').boundingBox();
  await page.mouse.click(box.x + box.width * 0.5, box.y + box.height / 2);
  await sleep(700);
  const row = Number(await page.getAttribute('#position', 'data-row'));
  const shown = Number(await page.getAttribute('#angle', 'data-deg'));
  const recorded = trace.rows[row][theta] * DEG;
  const duration = trace.rows[trace.rows.length - 1][0] - trace.rows[0][0];
  const at = trace.rows[row][0] - trace.rows[0][0];
  log(`seeked to row ${row} (t ${at.toFixed(2)} of ${duration.toFixed(2)} s): page ${shown} deg, trace ${recorded} deg`);
  checks.ok(Math.abs(at - duration / 2) < duration * 0.1, 'the slider seeked to the middle');
  checks.ok(Math.abs(shown - recorded) < 1e-6, 'the drawn angle is the recorded one at that row');

  await page.click('#play');
  await sleep(1500);
  const later = Number(await page.getAttribute('#position', 'data-row'));
  checks.ok(later > row, `play moves on (row ${row} -> ${later})`);
  checks.ok((await page.textContent('#play')) === 'pause', 'the button now offers pause');

  const shot = path.join(artifacts, 'replay.png');
  await page.screenshot({ path: shot, fullPage: true });
  log(`screenshot ${shot}`);
  checks.ok(errors.length === 0, `no console errors${errors.length ? `: ${errors.join('; ')}` : ''}`);
}

let code = 1;
try {
  await main();
  code = checks.done();
} catch (e) {
  console.log(`ERROR: ${e.stack || e}`);
  code = 1;
} finally {
  for (const f of cleanup.reverse()) { try { await f(); } catch (e) { log(`cleanup: ${e}`); } }
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
}
process.exit(code);
