// The lab's grid in a real headless browser (Debian chromium, playwright-core): a real
// `hilbench lab --seats 3 --http`, one seat driven by the pyserial host loop, the lab's control channel
// as the witness of the true state. Checks: one card per seat; the driven seat shows connected, its
// command bar as wide as its command and a needle that follows the plant; undriven seats show not
// connected; a control tap on s02 moves s02's needle; clicking s01 opens s01's own device page, which
// loads and streams. Saves the grid under WORK/artifacts (and into docs/ with HILBENCH_DOCS_SCREENSHOT=1).
import fs from 'node:fs';
import path from 'node:path';
import {
  Checks, controlClient, endpointPort, launchBrowser, log, openPage, parseArgs, sleep, startProcess, tempDir,
} from './harness.mjs';

const args = parseArgs(process.argv);
const DEG = 180 / Math.PI;
const checks = new Checks();
let dir = null;  // made after the install, which may exit with the skip code
const cleanup = [];

// Polls `probe` until `accept` holds for its value (or the timeout); returns the last value.
async function until(probe, accept, timeoutMs) {
  let value;
  for (const t0 = Date.now(); Date.now() - t0 < timeoutMs;) {
    value = await probe();
    if (accept(value)) return value;
    await sleep(100);
  }
  return value;
}

async function main() {
  const artifacts = path.join(args.work, 'artifacts');
  fs.mkdirSync(artifacts, { recursive: true });
  const browser = await launchBrowser(args.work);
  dir = tempDir();
  cleanup.push(() => browser.close());

  const lab = startProcess([args.hilbench, 'lab', '--seats', '3', '--boot-ms', '300', '--link-dir', dir,
    '--http', '127.0.0.1:0', '--control', '127.0.0.1:0', '--no-realtime'], 'hilbench lab');
  cleanup.push(() => lab.stop());
  const ready = await lab.line((l) => l.startsWith('ready lab '));
  log(lab.lines.join('\n'));
  checks.ok(lab.lines.filter((l) => l.startsWith('seat ') && / http 127\.0\.0\.1:\d+/.test(l)).length === 3,
    'every seat line names its own dashboard');
  const control = await controlClient(endpointPort(ready, 'control'));
  cleanup.push(() => control.close());
  const trueDeg = async (seat) => (await control.request({ seat, cmd: 'state' })).plant.states.theta_rad * DEG;

  // s01 gets a host; s02 and s03 get none.
  const host = startProcess([args.python, path.join(args.source, 'tests/web/host_loop.py'), path.join(dir, 's01.tty'), '250000'], 'pyserial host');
  cleanup.push(async () => { host.child.stdin.end('quit\n'); await host.stop(); });
  await host.line((l) => l.includes('"booted"'));

  const { page, errors } = await openPage(browser, `http://127.0.0.1:${endpointPort(ready, 'http')}/`);
  checks.ok(await page.title() === 'hilbench lab', 'GET / on the lab serves the lab page');
  const card = (seat) => page.locator(`.seat[data-seat="${seat}"]`);
  const shownDeg = async (seat) => Number(await card(seat).locator('.needle').getAttribute('data-deg'));
  const connected = async (seat) => (await card(seat).getAttribute('data-connected')) === 'true';
  checks.ok(await page.locator('.seat').count() === 3, 'three seat cards');
  for (const seat of ['s01', 's02', 's03']) {
    const href = await card(seat).getAttribute('href');
    checks.ok(/^http:\/\/127\.0\.0\.1:\d+\/$/.test(href || ''), `${seat} links to its own page (${href})`);
  }

  // The driven seat: connected; its bar is as wide (of the whole bar) as its percent command.
  checks.ok(await until(() => connected('s01'), (v) => v, 5000), 's01 (driven) shows connected');
  const atRest = await shownDeg('s01');
  host.child.stdin.write('u 14\n');
  const fill = await until(async () => {
    const bar = await card('s01').locator('.bar').boundingBox();
    const f = await card('s01').locator('.bar-fill').boundingBox();
    return f.width / bar.width;
  }, (v) => Math.abs(v - 0.14) < 0.01, 5000);
  checks.ok(Math.abs(fill - 0.14) < 0.01, `s01's command bar fills ${(fill * 100).toFixed(1)} % of its length at command 14 %`);
  checks.ok((await card('s01').locator('.command-text').textContent()).trim() === 'control 14.0 %', "the bar's label names the command");
  const risen = await until(() => shownDeg('s01'), (d) => Math.abs(d - atRest) > 5, 8000);
  checks.ok(Math.abs(risen - atRest) > 5, `s01's needle moved with its command (${atRest.toFixed(1)} -> ${risen.toFixed(1)} deg)`);
  // Once the pendulum has settled (a frame every 100 ms is then as good as live), the needle is its angle.
  let still = 0;
  await until(async () => {
    const omega = (await control.request({ seat: 's01', cmd: 'state' })).plant.states.omega_rad_s;
    still = Math.abs(omega) < 0.05 ? still + 1 : 0;
    return still;
  }, (n) => n >= 3, 15000);
  await sleep(300);
  const truth = await trueDeg('s01');
  const shown = await shownDeg('s01');
  checks.ok(Math.abs(shown - truth) < 2, `s01's needle (${shown.toFixed(1)} deg) is its settled true angle (${truth.toFixed(1)} deg)`);
  checks.ok(Number(await card('s01').locator('[data-counter="commands"]').textContent()) > 0, "s01's command counter counts");
  checks.ok(!(await connected('s02')) && !(await connected('s03')), 's02 and s03 (undriven) show not connected');
  checks.ok((await card('s03').locator('.link-state').textContent()) === 'not connected', 's03 says "not connected"');

  // A tap through the lab's control channel swings s02's pendulum: its needle follows.
  const before = await shownDeg('s02');
  const tap = await control.request({ seat: 's02', cmd: 'tap', dtheta: 3 });
  checks.ok(tap.ok === true && tap.seat === 's02', `the control channel tapped s02 (${JSON.stringify(tap)})`);
  let swing = 0;
  for (const t0 = Date.now(); Date.now() - t0 < 2000;) {
    swing = Math.max(swing, Math.abs((await shownDeg('s02')) - before));
    await sleep(50);
  }
  checks.ok(swing > 3, `s02's needle swung by ${swing.toFixed(1)} deg after the tap`);
  checks.ok(Math.abs((await shownDeg('s03')) - (await trueDeg('s03'))) < 2, "s03's needle stays where its pendulum is");

  const shot = path.join(artifacts, 'lab-dashboard.png');
  const grid = await page.locator('#grid').boundingBox();  // the header and the cards, not the empty page below
  await page.screenshot({ path: shot, clip: { x: 0, y: 0, width: 1280, height: Math.ceil(grid.y + grid.height + 16) } });
  checks.ok(await card('s03').locator('[data-counter="errors"]').textContent() === '0', 'an unopened seat counts no errors');
  log(`screenshot ${shot}`);
  if (process.env.HILBENCH_DOCS_SCREENSHOT === '1') {
    fs.copyFileSync(shot, path.join(args.source, 'docs', 'lab-dashboard.png'));
    log('copied to docs/lab-dashboard.png');
  }
  checks.ok(errors.length === 0, `no console errors on the grid${errors.length ? `: ${errors.join('; ')}` : ''}`);

  // Click-through: s01's own device page loads and streams.
  const s01Page = await card('s01').getAttribute('href');
  await Promise.all([page.waitForURL(s01Page, { timeout: 20000 }), card('s01').click()]);
  await page.waitForSelector('body[data-connected="true"]', { timeout: 20000 });
  checks.ok(await page.title() === 'hilbench aeroshield', `clicking s01 opened its device page (${page.url()})`);
  const frames0 = Number(await page.getAttribute('body', 'data-frames'));
  await sleep(1000);
  const frames1 = Number(await page.getAttribute('body', 'data-frames'));
  checks.ok(frames1 - frames0 > 20, `s01's page streams (${frames1 - frames0} frames in 1 s)`);
  const pageDeg = Number(await page.getAttribute('#angle', 'data-deg'));
  const seatDeg = await trueDeg('s01');
  checks.ok(Math.abs(pageDeg - seatDeg) < 8, `s01's page draws s01 (${pageDeg.toFixed(1)} vs ${seatDeg.toFixed(1)} deg)`);
  checks.ok(errors.length === 0, `no console errors on s01's page${errors.length ? `: ${errors.join('; ')}` : ''}`);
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
