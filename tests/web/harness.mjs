// Shared harness of the browser tests: arguments, installing playwright-core from npm into the build
// tree (skip, exit 77, only when the registry cannot be reached), launching Debian's chromium, and
// starting / stopping the real processes (hilbench, the pyserial host) in a temporary directory.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import readline from 'node:readline';
import { createRequire } from 'node:module';

export const SKIP = 77;
// 1.66 needs Node 20; Debian 12's own nodejs is 18, for which 1.60 is the last that fits.
const PLAYWRIGHT = Number(process.versions.node.split('.')[0]) >= 20 ? 'playwright-core@1.66.0' : 'playwright-core@1.60.0';
const CHROMIUM = '/usr/bin/chromium';

export function parseArgs(argv) {
  const out = {};
  for (let i = 2; i < argv.length; i += 2) out[argv[i].replace(/^--/, '')] = argv[i + 1];
  for (const k of ['hilbench', 'work', 'python', 'source']) if (!out[k]) throw new Error(`missing --${k}`);
  return out;
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
export function log(...a) { console.log(`[${new Date().toISOString().slice(11, 23)}]`, ...a); }

// Two browser tests may run at once (ctest -j2): one installs, the other waits for it.
async function withLock(dir, fn) {
  const lock = path.join(dir, '.install-lock');
  const t0 = Date.now();
  for (;;) {
    try { fs.mkdirSync(lock); break; } catch (e) {
      if (e.code !== 'EEXIST') throw e;
      if (Date.now() - t0 > 240000) throw new Error(`install lock ${lock} held for 4 minutes (remove it if stale)`);
      await sleep(250);
    }
  }
  try { return await fn(); } finally { fs.rmSync(lock, { recursive: true, force: true }); }
}

const NETWORK_ERRORS = /ENOTFOUND|EAI_AGAIN|ETIMEDOUT|ECONNREFUSED|ECONNRESET|ENETUNREACH|EHOSTUNREACH|network|socket hang up/i;

export async function loadPlaywright(work) {
  const prefix = path.resolve(work, `node-${PLAYWRIGHT.split('@')[1]}`);
  fs.mkdirSync(prefix, { recursive: true });
  const installed = () => fs.existsSync(path.join(prefix, 'node_modules', 'playwright-core', 'package.json'));
  if (!installed()) {
    const failure = await withLock(prefix, async () => {
      if (installed()) return null;
      log(`installing ${PLAYWRIGHT} into ${prefix}`);
      const r = spawnSync('npm', ['install', '--prefix', prefix, '--no-audit', '--no-fund', '--no-save', PLAYWRIGHT],
        { encoding: 'utf8', timeout: 200000, env: { ...process.env, PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD: '1' } });
      if (r.error && r.error.code === 'ENOENT') return { fatal: 'npm is not installed (Debian package npm)' };
      if (r.status === 0 && installed()) return null;
      const text = `${r.stdout || ''}${r.stderr || ''}${r.error ? r.error.message : ''}`;
      return NETWORK_ERRORS.test(text) ? { skip: text } : { fatal: text };
    });
    if (failure && failure.skip) {
      console.log(`SKIP: the npm registry is unreachable, so ${PLAYWRIGHT} cannot be installed:\n${failure.skip.slice(-800)}`);
      process.exit(SKIP);
    }
    if (failure) throw new Error(`npm install ${PLAYWRIGHT} failed:\n${failure.fatal.slice(-2000)}`);
  }
  const require = createRequire(path.join(prefix, 'package.json'));
  return require('playwright-core');
}

export function ensureChromium() {
  if (fs.existsSync(CHROMIUM)) return CHROMIUM;
  if (process.getuid && process.getuid() === 0) {
    log('installing Debian chromium');
    spawnSync('apt-get', ['install', '-y', '--no-install-recommends', 'chromium'], { stdio: 'inherit', env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' } });
  }
  if (!fs.existsSync(CHROMIUM)) throw new Error(`${CHROMIUM} not found: install the Debian package chromium (apt-get install chromium)`);
  return CHROMIUM;
}

export async function launchBrowser(work) {
  const playwright = await loadPlaywright(work);
  const executablePath = ensureChromium();
  return playwright.chromium.launch({ executablePath, args: ['--headless', '--no-sandbox', '--disable-gpu'] });
}

// A page with every console error and uncaught exception collected, for "loads with no console errors".
export async function openPage(browser, url) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`exception: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure() && r.failure().errorText}`));
  await page.goto(url);
  await page.waitForSelector('body[data-connected="true"]', { timeout: 20000 });
  return { page, errors };
}

export function tempDir() { return fs.mkdtempSync(path.join(os.tmpdir(), 'hilbench-web-')); }

// A child whose stdout is read line by line; `ready` resolves with the first line.
export function startProcess(argv, name) {
  const child = spawn(argv[0], argv.slice(1), { stdio: ['pipe', 'pipe', 'pipe'] });
  const lines = [];
  const waiters = [];
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  readline.createInterface({ input: child.stdout }).on('line', (line) => {
    lines.push(line);
    for (const w of waiters.splice(0)) w();
  });
  let exited = null;
  child.on('exit', (code, signal) => { exited = { code, signal }; for (const w of waiters.splice(0)) w(); });
  return {
    child, lines,
    get stderr() { return stderr; },
    get exited() { return exited; },
    async line(predicate, timeoutMs = 20000) {
      const t0 = Date.now();
      let seen = 0;
      for (;;) {
        for (; seen < lines.length; seen++) if (predicate(lines[seen])) return lines[seen];
        if (exited) throw new Error(`${name} exited (${JSON.stringify(exited)}) before the expected line; stderr: ${stderr}`);
        if (Date.now() - t0 > timeoutMs) throw new Error(`${name}: no expected line in ${timeoutMs} ms; stdout: ${lines.join('\n')}; stderr: ${stderr}`);
        await new Promise((r) => { waiters.push(r); setTimeout(r, 100); });
      }
    },
    async stop(signal = 'SIGTERM') {
      if (exited) return exited;
      child.kill(signal);
      const t0 = Date.now();
      while (!exited && Date.now() - t0 < 10000) await sleep(50);
      if (!exited) { child.kill('SIGKILL'); while (!exited) await sleep(50); }
      return exited;
    },
  };
}

export function endpointPort(readyLine, word) {
  const m = readyLine.match(new RegExp(` ${word} [^ :]+:(\\d+)`));
  if (!m) throw new Error(`no ${word} endpoint in: ${readyLine}`);
  return Number(m[1]);
}

// The JSON-lines control channel: the test's view of the true state.
export async function controlClient(port) {
  const socket = net.connect(port, '127.0.0.1');
  await new Promise((resolve, reject) => { socket.once('connect', resolve); socket.once('error', reject); });
  const rl = readline.createInterface({ input: socket });
  const queue = [];
  rl.on('line', (line) => { const r = queue.shift(); if (r) r(JSON.parse(line)); });
  return {
    request(obj) { return new Promise((resolve) => { queue.push(resolve); socket.write(`${JSON.stringify(obj)}\n`); }); },
    close() { socket.destroy(); },
  };
}

export class Checks {
  constructor() { this.failures = []; }
  ok(condition, what) {
    log(`${condition ? 'ok  ' : 'FAIL'} ${what}`);
    if (!condition) this.failures.push(what);
  }
  done() {
    if (this.failures.length) { console.log(`FAILED:\n  ${this.failures.join('\n  ')}`); return 1; }
    console.log('PASS');
    return 0;
  }
}
