// The page follows the vocabulary (issue 26, item 1): with the seven MSRC-12 gestures of
// host/data/vocabularies/msrc12-seven.json it shows seven gesture buttons in the file's order,
// each with its key number, seven rows in the table, and key 7 performs the seventh gesture.
//
//   node teach_vocabulary.test.mjs --beckon build/host/bin/beckon [--data DIR,DIR]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';

import { checker, freePort, here, launchBrowser, openPage, requireFiles, settled, setup, startBeckon } from './harness.mjs';

const { beckon, chromium, chromiumPath, arg } = await setup('teach_vocabulary.test', import.meta.url);
requireFiles([['beckon', beckon], ['chromium', chromiumPath]], 'teach_vocabulary.test');
const root = path.resolve(here(import.meta.url), '../..');
const shared = path.resolve(root, '../shared/data');
const data = arg('--data', `${shared}/msrc12,${shared}/msrc12-more`);
const vocabulary = path.join(root, 'host/data/vocabularies/msrc12-seven.json');
for (const d of data.split(',')) {
  if (!fs.existsSync(d)) {
    console.log(`SKIPPED: teach_vocabulary.test: needs ${d} (the recorded data beside the repository)`);
    process.exit(0);
  }
}
const expected = JSON.parse(fs.readFileSync(vocabulary, 'utf8')).gestures;
const c = checker();

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'beckon-teach-vocabulary-'));
const port = await freePort();
// Few pretraining epochs: this test is about what the page shows, not what is learned.
const server = startBeckon(beckon, port, ['--data', data, '--vocabulary', vocabulary, '--seed', '1', '--pretrain-epochs', '2']);
let context = null;
try {
  await server.ready;
  context = await launchBrowser(chromium, chromiumPath, path.join(work, 'profile'));
  const page = await openPage(context, `http://127.0.0.1:${port}/?playback=40`);
  await page.waitForFunction((n) => document.querySelectorAll('.gesture').length === n && document.querySelectorAll('#learned tr').length >= n,
    expected.length, { timeout: 30000 });
  const buttons = await page.$$eval('.gesture', (bs) => bs.map((b) => ({
    key: b.dataset.gesture, title: b.querySelector('.label').textContent, kbd: b.querySelector('kbd').textContent,
  })));
  c.check(buttons.length === 7, `seven gesture buttons (${buttons.length})`);
  c.check(JSON.stringify(buttons.map((b) => b.key)) === JSON.stringify(expected.map((g) => g.key)),
    `in the vocabulary's order: ${buttons.map((b) => b.key).join(', ')}`);
  c.check(buttons.every((b, i) => b.title === expected[i].title && b.kbd === String(i + 1)), 'each with its title and key number');
  const rows = await page.$$eval('#learned tr', (trs) => trs.length);
  c.check(rows === 7, `seven rows in the table of what it has learned (${rows})`);
  await page.keyboard.press('7');
  await settled(page, 1);
  const state = await page.evaluate(async () => (await fetch('/api/state')).json());
  c.check(state.last && state.last.gesture === 'change_weapon', `key 7 performed the seventh gesture (${state.last && state.last.gesture})`);
} catch (e) {
  c.check(false, `the vocabulary test ran to the end: ${e.stack || e}`);
} finally {
  if (context) await context.close();
  server.child.kill('SIGTERM');
  await server.exited;
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(c.failures === 0 ? 'teach_vocabulary: all checks passed' : `teach_vocabulary: ${c.failures} check(s) failed`);
process.exit(c.failures === 0 ? 0 : 1);
