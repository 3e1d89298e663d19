// A person teaches all three gestures through the page, with `beckon teach`'s defaults, the way
// the simulated `visible` teacher would (people/simulated_teacher.h): from what the page shows
// only (where the turtle ends, and the goal markers), good when it ended visibly closer (by more
// than the simulated teacher's margin, one pixel: GET /api/constants person.margin) to the goal
// than the previous time that gesture was performed, bad otherwise, done within 0.5 units (a
// stricter eye than the learner's tolerance of 1); a gesture is taught when as many performances
// in a row as the simulated teacher's streak (person.streak) end within 0.5. Fewer than 100
// presses in total.
// With --after N the person then performs each gesture N times more, answering the same way,
// and at least 9 in 10 of those must end within 0.5: taught stays taught.
//
//   node teach_visible.test.mjs --beckon build/host/bin/beckon [--artifacts DIR]
//        [--data DIR --person ID] [--after N]
//   --data ../shared/data/msrc12 --person p06 --after 10: one MSRC-12 subject at the page, the
//   GNG pretrained on the other nine (teach --person); skipped where DIR is missing.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';

import { checker, freePort, launchBrowser, openPage, pageUrl, requireFiles, settled, setup, startBeckon } from './harness.mjs';

const { beckon, artifacts, chromium, chromiumPath, arg } = await setup('teach_visible.test', import.meta.url);
requireFiles([['beckon', beckon], ['chromium', chromiumPath]], 'teach_visible.test');
const data = arg('--data', 'ideal');
const person = arg('--person', '');
const afterCount = Number(arg('--after', '0'));
if (data !== 'ideal' && !fs.existsSync(data)) {
  console.log(`SKIPPED: teach_visible.test: needs ${data} (the recorded data beside the repository)`);
  process.exit(0);
}
const name = person ? `${path.basename(data)}-${person}` : path.basename(data);

const result = checker();
const { check } = result;
const kTolerance = 0.5;
const kMaxPresses = 100;
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'beckon-teach-visible-'));
const port = await freePort();
// teach's defaults otherwise
const server = startBeckon(beckon, port, ['--data', data, ...(person ? ['--person', person] : []), '--seed', '1']);
let context = null;
try {
  await server.ready;
  context = await launchBrowser(chromium, chromiumPath, path.join(work, 'profile'));
  const page = await openPage(context, pageUrl(port));
  await page.waitForFunction((d) => document.getElementById('s-dataset').textContent.startsWith(d), data);
  const learner = await page.textContent('#s-learner');
  check(learner.includes('few-rewards') && learner.includes('monotone'), `the page shows the preset and its rule (“${learner}”)`);
  // The goal markers the page draws (world coordinates).
  const goals = await page.evaluate(async () => (await (await fetch('/api/state')).json()).world.goals);
  // The world's spawn and the simulated person's eye: the server's (GET /api/constants).
  const constants = await page.evaluate(async () => (await fetch('/api/constants')).json());
  const spawn = { x: constants.world.spawn.x, y: constants.world.spawn.y };
  const kMargin = constants.person.margin;
  const kStreak = constants.person.streak;
  check(kMargin > 0 && kStreak >= 1, `the person's eye: closer by more than ${kMargin}, taught after ${kStreak} in a row`);

  let presses = 0;
  let seq = 0;
  const gestures = constants.gestures.map((g, i) => [String(i + 1), g.key]);
  const previous = {};
  for (const [, gesture] of gestures) previous[gesture] = spawn;
  // One performance and the person's answer to what the page shows: 'd', 'g' or 'b'.
  const perform = async (key, gesture) => {
    const goal = { x: goals[gesture].abs_x, y: goals[gesture].abs_y };
    // As a person: press once the page takes gestures again (the last reward has landed).
    await page.waitForFunction((g) => !document.getElementById(`g-${g}`).disabled, gesture);
    await page.keyboard.press(key);
    seq += 1;
    const p = await settled(page, seq);
    const now = Math.hypot(p.x - goal.x, p.y - goal.y);
    const before = Math.hypot(previous[gesture].x - goal.x, previous[gesture].y - goal.y);
    const answer = now <= kTolerance ? 'd' : now < before - kMargin ? 'g' : 'b';
    previous[gesture] = { x: p.x, y: p.y };
    await page.waitForFunction(() => !document.getElementById('r-good').disabled);
    await page.keyboard.press(answer);
    presses += 1;
    await page.waitForFunction((n) => document.querySelectorAll('#history li').length >= Math.min(n, 30), presses);
    return answer;
  };
  for (const [key, gesture] of gestures) {
    let streak = 0;
    let own = 0;
    while (streak < kStreak && presses < kMaxPresses) {
      streak = (await perform(key, gesture)) === 'd' ? streak + 1 : 0;
      own += 1;
    }
    check(streak === kStreak, `“${gesture}” is taught: ${kStreak} performances in a row end within ${kTolerance} (${own} presses)`);
  }
  check(presses < kMaxPresses, `all three gestures taught through the page in ${presses} presses (< ${kMaxPresses})`);
  const state = await page.evaluate(async () => (await fetch('/api/state')).json());
  check(state.gestures.every((g) => g.trained), 'the page\'s table shows every gesture trained');
  fs.mkdirSync(artifacts, { recursive: true });
  await page.screenshot({ path: path.join(artifacts, `teach-visible-${name}.png`), fullPage: true });
  // Taught stays taught: the next performances of each gesture, answered the same way.
  for (const [key, gesture] of afterCount > 0 ? gestures : []) {
    let within = 0;
    for (let i = 0; i < afterCount; ++i) within += (await perform(key, gesture)) === 'd' ? 1 : 0;
    check(within * 10 >= afterCount * 9, `afterwards ${within} of the next ${afterCount} performances of “${gesture}” end within ${kTolerance} (at least 9 in 10)`);
  }

  // Undo, as a person who pressed the wrong key: take back a "done", the node is untrained
  // again and the same decision waits for a reward.
  await page.waitForFunction(() => !document.getElementById('g-come_closer').disabled);
  await page.keyboard.press('1');
  seq += 1;
  await settled(page, seq);
  await page.waitForFunction(() => !document.getElementById('r-done').disabled);
  await page.keyboard.press('d');
  await page.waitForFunction(() => !document.getElementById('r-undo').disabled);
  const before = await page.evaluate(async () => (await fetch('/api/state')).json());
  await page.keyboard.press('u');
  await page.waitForFunction(() => document.getElementById('status').textContent.startsWith('Took back'));
  const after = await page.evaluate(async () => (await fetch('/api/state')).json());
  check(after.pending === true && !(await page.isDisabled('#r-done')), 'after Undo the decision waits for a reward again');
  check(after.rewards.done === before.rewards.done - 1, `Undo takes the "done" out of the counts (${before.rewards.done} -> ${after.rewards.done})`);
  check((await page.textContent('#button-effects')).includes('trained action'), 'the buttons say what they will do with a trained node');
} catch (e) {
  console.error(e);
  result.failures += 1;
} finally {
  if (context) await context.close().catch(() => {});
  if (server.child.exitCode === null) server.child.kill('SIGINT');
  const timeout = setTimeout(() => server.child.kill('SIGKILL'), 30000);
  await server.exited;
  clearTimeout(timeout);
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(result.failures === 0 ? 'teach_visible.test: all passed' : `teach_visible.test: ${result.failures} failed`);
process.exit(result.failures === 0 ? 0 : 1);
