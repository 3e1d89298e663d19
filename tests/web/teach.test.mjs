// The teaching page in a real browser: starts `beckon teach --data ideal` on a free port, drives
// Debian's chromium headless with playwright-core, and checks what a person would see.
//
//   node teach.test.mjs --beckon build/host/bin/beckon [--artifacts build/host/artifacts]
//
// Needs: chromium (/usr/bin/chromium, or $CHROMIUM), node >= 20 and `npm ci` in this folder.
// Writes <artifacts>/teach.png (the page after teaching) and teach-initial.png.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';

import { firstPage, freePort, launchBrowser, pageUrl, poseOf, requireFiles, settled, setup, startBeckon as start } from './harness.mjs';

const { beckon, artifacts, chromium, chromiumPath } = await setup('teach.test', import.meta.url);
requireFiles([['beckon', beckon], ['chromium', chromiumPath]], 'teach.test');

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

function startBeckon(port, modelPath) {
  return start(beckon, port, ['--data', 'ideal', '--seed', '1', '--model', modelPath]);
}

async function stateOf(page) {
  return page.evaluate(async () => (await fetch('/api/state')).json());
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'beckon-teach-web-'));
const modelPath = path.join(work, 'model.bkmi');
const port = await freePort();
const server = startBeckon(port, modelPath);
let context = null;
try {
  await server.ready;
  const url = `http://127.0.0.1:${port}/`;
  console.log(`beckon teach is serving ${url}`);
  fs.mkdirSync(artifacts, { recursive: true });

  context = await launchBrowser(chromium, chromiumPath, path.join(work, 'profile'));
  const page = await firstPage(context);
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  const foreign = [];
  page.on('request', (r) => { if (!r.url().startsWith(url) && !r.url().startsWith('data:')) foreign.push(r.url()); });

  await page.goto(pageUrl(port));
  await page.waitForFunction(() => document.getElementById('s-dataset').textContent.startsWith('ideal'));
  const loaded = await stateOf(page);
  check((await page.textContent('#s-dataset')) === `${loaded.session.dataset} (${loaded.session.samples})` && loaded.session.samples > 0,
    `the page loads and shows the server's session (${loaded.session.dataset}, ${loaded.session.samples} samples)`);
  const start = await poseOf(page);
  check(Math.abs(start.x - 5.5444) < 1e-3 && Math.abs(start.y - 5.5444) < 1e-3, `the turtle starts at the spawn pose (${start.x}, ${start.y})`);
  check(await page.isDisabled('#r-good'), 'Good is disabled before any gesture');
  // The page's fixed facts are the server's (GET /api/constants), not copies of its own.
  const constants = await page.evaluate(async () => (await fetch('/api/constants')).json());
  check(Math.abs(start.x - constants.world.spawn.x) < 1e-4 && Math.abs(start.y - constants.world.spawn.y) < 1e-4,
    `the page's start pose is the server's spawn (${constants.world.spawn.x}, ${constants.world.spawn.y})`);
  const labels = await page.$$eval('.gestures .gesture', (bs) => bs.map((b) => [b.dataset.gesture, b.querySelector('.label').textContent]));
  check(JSON.stringify(labels) === JSON.stringify(constants.gestures.map((g) => [g.key, g.title])),
    `the gesture buttons are the server's gestures, in key order (${labels.map((l) => l[1]).join(', ')})`);
  check((await page.textContent('#spawn')) === `${constants.world.spawn.x.toFixed(3)}, ${constants.world.spawn.y.toFixed(3)}, 0`,
    'the page names the server\'s start pose');
  const background = await page.$eval('#world', (c) => Array.from(c.getContext('2d').getImageData(3, 3, 1, 1).data).slice(0, 3));
  check(background.join(',') === '69,86,255', `the world's background is turtlesim blue (${background})`);
  await page.screenshot({ path: path.join(artifacts, 'teach-initial.png'), fullPage: true });

  // Perform "come closer" with its key; the turtle moves.
  await page.keyboard.press('1');
  const p1 = await settled(page, 1);
  check(Math.hypot(p1.x - start.x, p1.y - start.y) > 0.05, `performing "come closer" moves the turtle (to ${p1.x.toFixed(3)}, ${p1.y.toFixed(3)})`);
  let state = await stateOf(page);
  check(Math.abs(state.robot.pose.x - p1.x) < 1e-3 && Math.abs(state.robot.pose.y - p1.y) < 1e-3, 'the page shows the server\'s pose');
  check(state.pending === true && !(await page.isDisabled('#r-good')), 'the decision waits for a reward');
  // Good (click), then the same gesture again: the action is extended by one step.
  await page.click('#r-good');
  await page.waitForFunction(() => document.querySelectorAll('#history li.r1').length === 1);
  state = await stateOf(page);
  check(state.history.length === 1 && state.history[0].reward === 1 && state.pending === false,
    'Good is recorded in the reward history (the server has one +1, nothing pending)');
  await page.keyboard.press('1');
  const p2 = await settled(page, 2);
  const q1 = Math.hypot(p1.x - 5.544445, p1.y - 5.544445);
  const q2 = Math.hypot(p2.x - 5.544445, p2.y - 5.544445);
  check(q2 > q1 + 0.05, `the next "come closer" shows what was learned: it goes further (${q1.toFixed(3)} -> ${q2.toFixed(3)})`);

  // Done (key): the node is trained; the table says so.
  await page.keyboard.press('d');
  await page.waitForFunction(() => {
    const badge = document.querySelector('#learned tr:first-child .badge');
    return badge && badge.textContent === 'trained';
  });
  state = await stateOf(page);
  check(state.gestures[0].trained === true && state.reference.trained === true, 'Done trains the reference node of "come closer"');
  await page.keyboard.press('1');
  const p3 = await settled(page, 3);
  check(Math.abs(p3.x - p2.x) < 2e-3 && Math.abs(p3.y - p2.y) < 2e-3, 'a trained gesture repeats its action');
  check((await page.textContent('#d-branch')).startsWith('trained'), 'the decision card says the node is trained');
  // teach's preset retrains a trained node that is told "bad" (the page says so first); Undo
  // takes that back, and the node is trained again.
  check((await page.getAttribute('#r-bad', 'title')).includes('learns again'), 'Bad on a trained node says it will learn again');
  await page.keyboard.press('b');
  await page.waitForFunction(() => document.querySelectorAll('#history li').length === 3);
  state = await stateOf(page);
  check(state.reference.trained === false, 'Bad made the trained node learn again');
  await page.waitForFunction(() => !document.getElementById('r-undo').disabled);
  await page.keyboard.press('u');
  await page.waitForFunction(() => document.querySelectorAll('#history li').length === 2);
  state = await stateOf(page);
  check(state.reference.trained === true && state.pending === true, 'Undo takes the bad back: trained again, the decision pending');
  await page.waitForFunction(() => !document.getElementById('r-good').disabled);
  await page.keyboard.press('g');  // good keeps the trained action
  await page.waitForFunction(() => document.querySelectorAll('#history li').length === 3);

  // Other gestures, and the GNG picture highlights the reference node.
  await page.click('#g-go_away');
  await settled(page, 4);
  await page.keyboard.press('g');
  await page.waitForFunction(() => document.querySelectorAll('#history li').length === 4);

  // Reload: the session lives in the server.
  const before = await stateOf(page);
  await page.reload();
  await page.waitForFunction(() => document.getElementById('s-dataset').textContent.startsWith('ideal'));
  await page.waitForFunction(() => document.querySelectorAll('#history li').length === 4);
  const after = await stateOf(page);
  const reloaded = await poseOf(page);
  check(after.history.length === before.history.length && after.gestures[0].trained === true,
    'after a reload the history and the trained node are still there');
  check(Math.abs(reloaded.x - before.robot.pose.x) < 1e-3 && Math.abs(reloaded.y - before.robot.pose.y) < 1e-3,
    'after a reload the turtle is where it was');
  check((await page.textContent('#learned tr:first-child .badge')) === 'trained', 'after a reload the table shows "trained"');

  // The automatic teacher: watch it learn until it has performed ten episodes (its note on the
  // page counts them, running or finished).
  // One done tolerance: the page shows the learner's, the one the automatic teacher uses.
  state = await stateOf(page);
  check(Number(await page.textContent('#tolerance')) === state.world.tolerance && state.auto.tolerance === state.world.tolerance,
    `the page shows the learner's done tolerance (${state.world.tolerance}), the automatic teacher's too`);
  await page.$eval('#rate', (r) => { r.value = '12'; r.dispatchEvent(new Event('input')); r.dispatchEvent(new Event('change')); });
  await page.evaluate(() => document.activeElement && document.activeElement.blur());
  await page.keyboard.press('a');
  await page.waitForFunction(() => document.getElementById('auto').checked);
  check(await page.isDisabled('#g-stop'), 'gestures are disabled while the automatic teacher runs');
  await page.waitForFunction(() => {
    const m = /(\d+) episodes/.exec(document.getElementById('auto-note').textContent);
    return m && Number(m[1]) >= 10;
  }, null, { timeout: 60000 });
  await page.keyboard.press('a');
  // The box must follow the server: it once stayed checked after the server had stopped (the
  // handler put it back whenever the answer was "off"), unless a later poll happened to redraw it.
  await page.waitForFunction(() => !document.getElementById('auto').checked);
  state = await stateOf(page);
  check(state.auto.on === false && state.auto.episodes >= 10, `the automatic teacher ran (${state.auto.episodes} episodes)`);
  await settled(page, state.last.seq);
  // The pen: the middle of the last trial's straight drive is pen coloured. It must be well
  // away from the turtle (which covers the trail's end): a drive too short for that fails,
  // the check would have nothing to look at. (The drive's start is no good either: the start
  // pose's cross and the older, fainter trails meet there.)
  const robot = state.last.robot;
  const end = robot.path[robot.path.length - 1];
  const far = robot.path[Math.floor(((robot.phases.drive ?? 0) + (robot.phases.turn ?? robot.path.length - 1)) / 2)];
  const away = Math.hypot(far[0] - end[0], far[1] - end[1]);
  // The pixel under the point and its eight neighbours: a slanted trail is antialiased, and the
  // pixel the point rounds to may lie on its edge; one of the nine is on the line.
  const pen = await page.$eval('#world', (c, p) => {
    const k = c.width / 500;
    const px = Math.round(p[0] * 45 * k);
    const py = Math.round((11.0889 - p[1]) * 45 * k);
    const d = c.getContext('2d').getImageData(px - 1, py - 1, 3, 3).data;
    for (let i = 0; i < 9; i += 1) {
      if (d[4 * i] === 179 && d[4 * i + 1] === 184 && d[4 * i + 2] === 255) return [179, 184, 255];
    }
    return Array.from(d.slice(16, 19));  // the centre pixel, for the message
  }, far);
  check(away >= 0.6 && pen.join(',') === '179,184,255',
    `the pen trail is drawn in turtlesim's pen colour (${pen} at ${far[0]}, ${far[1]}, ${away.toFixed(2)} from the turtle)`);

  // Save writes the --model file.
  await page.click('#save');
  await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Saved'));
  check(fs.existsSync(modelPath) && fs.statSync(modelPath).size > 1000, `Save writes the model file (${modelPath})`);

  await page.screenshot({ path: path.join(artifacts, 'teach.png'), fullPage: true });
  console.log(`screenshots: ${path.join(artifacts, 'teach.png')}, teach-initial.png`);

  check(problems.length === 0, `no console or page errors${problems.length ? `: ${problems.join('; ')}` : ''}`);
  check(foreign.length === 0, `no request leaves the server${foreign.length ? `: ${foreign.join(', ')}` : ''}`);
} catch (e) {
  console.error(e);
  failures += 1;
} finally {
  if (context) await context.close().catch(() => {});
  // Ctrl-C: the server stops cleanly and saves.
  if (server.child.exitCode === null) server.child.kill('SIGINT');
  const timeout = setTimeout(() => server.child.kill('SIGKILL'), 30000);
  const { code, signal } = await server.exited;
  clearTimeout(timeout);
  check(code === 0, `beckon teach exits 0 on SIGINT (code ${code}, signal ${signal})`);
  check(/saved the model to /.test(server.output()), 'beckon teach saves the model at exit');
  if (code !== 0) console.error(server.errors());
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(failures === 0 ? 'teach.test: all passed' : `teach.test: ${failures} failed`);
process.exit(failures === 0 ? 0 : 1);
