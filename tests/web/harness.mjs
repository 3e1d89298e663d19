// Shared by the browser tests: a beckon teach server on a free port, Debian's chromium headless
// through playwright-core, and what the page shows of the turtle.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import process from 'node:process';

export function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.unref();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

/// The page as the tests open it: the turtle's motion plays PLAYBACK times faster than
/// turtlesim's real time (teach.js ?playback=N; a person's page plays it 1.6 times faster): the
/// same path and end pose, in a short animation.
export const PLAYBACK = 40;
export const pageUrl = (port) => `http://127.0.0.1:${port}/?playback=${PLAYBACK}`;

/// Starts `beckon teach --port PORT ARGS...`; `ready` resolves once it serves.
export function startBeckon(beckon, port, extra) {
  const child = spawn(beckon, ['teach', '--port', String(port), ...extra], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  let err = '';
  child.stdout.on('data', (d) => { out += d; });
  child.stderr.on('data', (d) => { err += d; });
  const ready = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`beckon teach did not start within 180 s\n${out}\n${err}`)), 180000);
    child.stdout.on('data', () => {
      if (out.includes('serving http://')) {
        clearTimeout(timer);
        resolve();
      }
    });
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`beckon teach exited with ${code} before serving\n${out}\n${err}`));
    });
  });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  return { child, ready, exited, output: () => out, errors: () => err };
}

export async function launchBrowser(chromium, chromiumPath, profile) {
  return chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: { width: 1480, height: 1000 },
  });
}

/// The page a context from launchBrowser opened (or a new one).
export async function firstPage(context) {
  return context.pages()[0] || context.newPage();
}

/// The context's page, gone to `url`.
export async function openPage(context, url) {
  const page = await firstPage(context);
  await page.goto(url);
  return page;
}

/// The turtle as the page shows it (#pose).
export async function poseOf(page) {
  return page.$eval('#pose', (p) => ({
    x: Number(p.dataset.x), y: Number(p.dataset.y), theta: Number(p.dataset.theta),
    seq: Number(p.dataset.seq), animating: p.dataset.animating === 'true',
  }));
}

/// Waits until the page shows performance `seq` at rest.
export async function settled(page, seq) {
  await page.waitForFunction((s) => {
    const p = document.getElementById('pose');
    return Number(p.dataset.seq) === s && p.dataset.animating === 'false';
  }, seq, { timeout: 20000 });
  return poseOf(page);
}

export function checker() {
  const c = { failures: 0 };
  c.check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) c.failures += 1;
  };
  return c;
}

export function requireFiles(pairs, name) {
  for (const [what, file] of pairs) {
    if (!fs.existsSync(file)) {
      console.error(`${name}: ${what} not found at ${file}`);
      process.exit(1);
    }
  }
}

export const here = (url) => path.dirname(new URL(url).pathname);

/// What every browser test starts with: --beckon and --artifacts from the command line (the
/// defaults beside the host build), Debian's chromium ($CHROMIUM) and playwright-core.
export async function setup(name, url) {
  const dir = here(url);
  const args = process.argv.slice(2);
  const arg = (flag, fallback) => {
    const i = args.indexOf(flag);
    return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
  };
  const beckon = path.resolve(arg('--beckon', process.env.BECKON_BIN || path.join(dir, '../../build/host/bin/beckon')));
  const artifacts = path.resolve(arg('--artifacts', process.env.BECKON_ARTIFACTS || path.join(path.dirname(beckon), '../artifacts')));
  const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch (e) {
    // A missing dependency is a missing tool: skipped with the reason (ctest's
    // SKIP_REGULAR_EXPRESSION), not a failure; tools/test runs `npm ci` first.
    console.log(`SKIPPED: ${name}: playwright-core is not installed: run \`npm ci\` in ${dir}`);
    process.exit(0);
  }
  return { dir, beckon, artifacts, chromium, chromiumPath, arg };
}
