// The live dashboard in a real headless browser (Debian chromium, playwright-core): a real
// `hilbench serve --http` on a pty, a real pyserial host loop closing nothing but sending commands,
// and the control channel as the witness of the true state. Checks: no console errors; the drawn angle
// follows the plant; "tap" changes the true state; the slider changes the potentiometer the host
// receives; a fault toggle and reset reach the device. Saves a screenshot under WORK/artifacts.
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

async function main() {
  const artifacts = path.join(args.work, 'artifacts');
  fs.mkdirSync(artifacts, { recursive: true });
  const browser = await launchBrowser(args.work);
  dir = tempDir();  // after the install: a skip leaves nothing behind
  cleanup.push(() => browser.close());

  const link = path.join(dir, 'aeroshield.tty');
  const serve = startProcess([args.hilbench, 'serve', '--link', link, '--boot-ms', '100', '--no-realtime',
    '--control', '127.0.0.1:0', '--http', '127.0.0.1:0', '--http-rate', '60'], 'hilbench serve');
  cleanup.push(() => serve.stop());
  const ready = await serve.line((l) => l.startsWith('ready '));
  log(ready);
  const control = await controlClient(endpointPort(ready, 'control'));
  cleanup.push(() => control.close());
  const state = async () => (await control.request({ cmd: 'state' })).plant;

  const host = startProcess([args.python, path.join(args.source, 'tests/web/host_loop.py'), link, '250000'], 'pyserial host');
  cleanup.push(async () => { host.child.stdin.end('quit\n'); await host.stop(); });
  await host.line((l) => l.includes('"booted"'));
  const setCommand = (u) => host.child.stdin.write(`u ${u}\n`);
  const lastPacket = () => JSON.parse([...host.lines].reverse().find((l) => l.includes('"potentiometer"')) || '{}');

  // After a command change: at least 1.5 s, then until the pendulum is nearly still (or 15 s).
  const waitSettled = async () => {
    const t0 = Date.now();
    let still = 0;
    for (;;) {
      await sleep(100);
      const s = await state();
      still = Math.abs(s.states.omega_rad_s) < 0.05 ? still + 1 : 0;
      if ((still >= 3 && Date.now() - t0 > 1500) || Date.now() - t0 > 15000) return s;
    }
  };

  const { page, errors } = await openPage(browser, `http://127.0.0.1:${endpointPort(ready, 'http')}/`);
  checks.ok(await page.title() === 'hilbench aeroshield', 'the page names the plant');

  // The drawn angle against the true angle, read right after each other; the page is at most a frame
  // or two (plus the 5 ms sampling lag) behind, so allow for the angular velocity over 0.1 s.
  const compare = async (label) => {
    let worst = 0;
    for (let i = 0; i < 5; i++) {
      const shown = Number(await page.getAttribute('#angle', 'data-deg'));
      const s = await state();
      const truth = s.states.theta_rad * DEG;
      const allowed = 1.0 + Math.abs(s.states.omega_rad_s * DEG) * 0.1;
      worst = Math.max(worst, Math.abs(shown - truth) - allowed);
      log(`${label}: page ${shown.toFixed(3)} deg, plant ${truth.toFixed(3)} deg (allowed ${allowed.toFixed(2)})`);
      await sleep(150);
    }
    return worst <= 0;
  };

  setCommand(14);
  let s = await waitSettled();
  const high = s.states.theta_rad * DEG;
  checks.ok(await compare('command 14 %'), 'the drawn angle matches the plant at command 14 %');
  setCommand(9);
  s = await waitSettled();
  const low = s.states.theta_rad * DEG;
  checks.ok(Math.abs(high - low) > 5, `the plant moved between the commands (${high.toFixed(1)} -> ${low.toFixed(1)} deg)`);
  checks.ok(await compare('command 9 %'), 'the drawn angle follows it to command 9 %');

  // Tap: the true state, seen through the control channel, swings away from its rest.
  s = await waitSettled();
  const before = s.states.theta_rad * DEG;
  await page.click('#tap-plus');
  let swing = 0;
  for (const t0 = Date.now(); Date.now() - t0 < 1500;) {
    swing = Math.max(swing, Math.abs((await state()).states.theta_rad * DEG - before));
    await sleep(30);
  }
  checks.ok(swing > 3, `clicking "tap" swung the true pendulum by ${swing.toFixed(1)} deg`);
  checks.ok((await page.textContent('#message')).startsWith('tap: velocity'), 'the page shows the tap reply');

  // The slider, dragged with the mouse to 30 % of its length.
  const box = await page.locator('#pot').boundingBox();
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height / 2);
  const slider = Number(await page.inputValue('#pot'));
  let received = NaN;
  for (const t0 = Date.now(); Date.now() - t0 < 5000;) {
    received = lastPacket().potentiometer;
    if (Math.abs(received - slider) < 0.2) break;
    await sleep(100);
  }
  checks.ok(Math.abs(slider - 50) > 5 && Math.abs(received - slider) < 0.2,
    `the slider at ${slider} % reached the host's telemetry as ${received} % (10-bit ADC)`);

  // A fault toggle and the reset button reach the device.
  await page.check('#faults input[data-fault="sensor_offset"]');
  let faults = {};
  for (const t0 = Date.now(); Date.now() - t0 < 3000 && !faults.sensor_offset;) {
    faults = (await control.request({ cmd: 'state' })).counters.faults_active;
    await sleep(100);
  }
  checks.ok('sensor_offset' in faults, 'the sensor_offset toggle activated the fault');
  await page.uncheck('#faults input[data-fault="sensor_offset"]');
  const resetsBefore = (await control.request({ cmd: 'state' })).counters.resets;
  await page.click('#reset');
  await sleep(500);
  checks.ok((await control.request({ cmd: 'state' })).counters.resets === resetsBefore + 1, 'reset reset the MCU');

  // Smoothness: the page's own redraw and stream rates over the last second.
  const fps = Number(await page.getAttribute('#fps', 'data-fps'));
  const hz = Number(await page.getAttribute('#stream-rate', 'data-hz'));
  log(`page redraw ${fps} frames/s, state stream ${hz} frames/s (server rate 60)`);
  checks.ok(hz > 20, `the stream arrives (${hz} frames/s)`);
  checks.ok(fps > 10, `the page redraws (${fps} frames/s)`);

  const shot = path.join(artifacts, 'dashboard.png');
  await page.screenshot({ path: shot, fullPage: true });
  log(`screenshot ${shot}`);
  checks.ok(errors.length === 0, `no console errors${errors.length ? `: ${errors.join('; ')}` : ''}`);
  const stats = (await control.request({ cmd: 'state' })).counters.dashboard;
  log(`dashboard counters ${JSON.stringify(stats)}`);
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
