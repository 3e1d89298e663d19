// The teaching page's statuses are true at every moment (issue 23, item 1): the reward buttons
// wait until the answer has been shown (and prefers-reduced-motion shows it at once), no
// stored/reached warning before the first reward, the decision card and the model note after a
// gesture is taught, and the status after the automatic teacher ends by itself.
//
//   node teach_status.test.mjs --beckon build/host/bin/beckon
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';

import { checker, freePort, launchBrowser, openPage, requireFiles, settled, setup, startBeckon } from './harness.mjs';

const { beckon, chromium, chromiumPath } = await setup('teach_status.test', import.meta.url);
requireFiles([['beckon', beckon], ['chromium', chromiumPath]], 'teach_status.test');
const c = checker();

const stateOf = (page) => page.evaluate(async () => (await fetch('/api/state')).json());

/// Presses a gesture button and records, from the moment the new performance starts playing
/// until it rests, whether a reward button was ever enabled while the turtle moved.
async function performWatching(page, gesture) {
  const seq = (await stateOf(page)).last?.seq ?? 0;
  await page.evaluate(() => {
    const pose = document.getElementById('pose');
    window.watch = { moving: 0, enabledWhileMoving: 0 };
    window.watcher = new MutationObserver(() => {
      if (pose.dataset.animating === 'true') {
        window.watch.moving += 1;
        if (!document.getElementById('r-good').disabled || !document.getElementById('r-done').disabled) window.watch.enabledWhileMoving += 1;
      }
    });
    window.watcher.observe(pose, { attributes: true });
    window.watcher.observe(document.getElementById('r-good'), { attributes: true });
  });
  await page.click(`#g-${gesture}`);
  await settled(page, seq + 1);
  const w = await page.evaluate(() => { window.watcher.disconnect(); return window.watch; });
  return { ...w, seq: seq + 1 };
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'beckon-teach-status-'));
const port = await freePort();
const server = startBeckon(beckon, port, ['--data', 'ideal', '--seed', '1']);
let context = null;
try {
  await server.ready;
  const url = `http://127.0.0.1:${port}/`;
  context = await launchBrowser(chromium, chromiumPath, path.join(work, 'profile'));
  const page = await openPage(context, url);
  await page.waitForFunction(() => document.getElementById('s-dataset').textContent.startsWith('ideal'));

  // 1. The reward buttons wait for the answer.
  let w = await performWatching(page, 'come_closer');
  c.check(w.moving > 0, `the turtle was seen moving (${w.moving} frames observed)`);
  c.check(w.enabledWhileMoving === 0, `no reward button is enabled while the turtle moves (${w.enabledWhileMoving} times)`);
  c.check(!(await page.isDisabled('#r-good')) && !(await page.isDisabled('#r-done')), 'once it rests, good and done are enabled');
  c.check((await page.textContent('#prompt')).includes('Was that what you meant'), 'the prompt asks once the answer is shown');

  // 2. No stored/reached warning before the first reward (the trial is not stored yet).
  const state = await stateOf(page);
  c.check(state.pending === true && state.history.length === 0, 'the first decision is pending, nothing rewarded');
  c.check(!(await page.$eval('#d-stored', (e) => e.classList.contains('warn'))) && !(await page.textContent('#d-stored')).includes('not where'),
    `no stored/reached warning before the first reward ("${await page.textContent('#d-stored')}")`);

  // 3. Bad, undo (the note says so), then done: the decision card and the note tell the gesture is taught.
  await page.keyboard.press('b');
  await page.waitForFunction(() => !document.getElementById('r-undo').disabled);
  await page.keyboard.press('u');
  await page.waitForFunction(() => document.getElementById('model-note').textContent.includes('took back'));
  await page.waitForFunction(() => !document.getElementById('r-done').disabled);
  await page.keyboard.press('d');
  await page.waitForFunction(() => document.querySelector('#learned tr:first-child .badge')?.textContent === 'trained');
  const note = await page.textContent('#model-note');
  c.check(!note.includes('took back') && note.includes('taught'), `after "done" the model note says it is taught ("${note}")`);
  const rule = await page.textContent('#d-branch');
  c.check(rule.includes('taught'), `after "done" the decision card says the gesture is taught ("${rule}")`);
  c.check((await page.textContent('#prompt')).startsWith('Done'), 'the prompt says done');

  // 4. The automatic teacher ends by itself: the status says so, not "is on".
  await page.$eval('#rate', (r) => { r.value = '12'; r.dispatchEvent(new Event('input')); r.dispatchEvent(new Event('change')); });
  await page.keyboard.press('a');
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('is on'));
  await page.waitForFunction(() => !document.getElementById('auto').checked, null, { timeout: 240000 });
  const ended = await stateOf(page);
  const text = await page.textContent('#status');
  c.check(ended.auto.finished === true, `the automatic teacher finished by itself (${ended.auto.episodes} episodes)`);
  c.check(!text.includes('is on') && text.includes('finished'), `the status after it ends: "${text}"`);

  // 5. prefers-reduced-motion: the answer is shown at once (no motion), and can be judged.
  await page.emulateMedia({ reducedMotion: 'reduce' });
  await page.reload();
  await page.waitForFunction(() => document.getElementById('s-dataset').textContent.startsWith('ideal'));
  w = await performWatching(page, 'go_away');
  c.check(w.moving === 0, `with prefers-reduced-motion the turtle jumps to its answer (${w.moving} moving frames)`);
  c.check(!(await page.isDisabled('#r-good')), 'and good is enabled at once');
} catch (e) {
  c.check(false, `the status test ran to the end: ${e.stack || e}`);
} finally {
  if (context) await context.close();
  server.child.kill('SIGTERM');
  await server.exited;
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(c.failures === 0 ? 'teach_status: all checks passed' : `teach_status: ${c.failures} check(s) failed`);
process.exit(c.failures === 0 ? 0 : 1);
