// Issue 10: `beckon play` sends two MSRC-12 recordings over loopback TCP into
// `beckon teach --stream`; the page sees gestures spotted, the turtle act and rewards accepted,
// with no gesture button pressed. Then a hostile peer (garbage, a line cut by the disconnect):
// the page counts the malformed lines and the stream reconnects; the model did not change.
//
//   node teach_stream.test.mjs --beckon build/host/bin/beckon [--artifacts DIR]
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';

import { checker, freePort, launchBrowser, openPage, pageUrl, poseOf, requireFiles, setup, startBeckon } from './harness.mjs';

const { dir, beckon, artifacts, chromium, chromiumPath } = await setup('teach_stream.test', import.meta.url);
const streams = path.join(dir, '../data/streams');
const takes = ['P2_2_3_p05.csv', 'P2_2_11_p05.csv'].map((f) => path.join(streams, f));
requireFiles([['beckon', beckon], ['chromium', chromiumPath], ...takes.map((t) => ['recording', t])], 'teach_stream.test');

const result = checker();
const { check } = result;
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'beckon-teach-stream-'));
const port = await freePort();
const streamPort = await freePort();
const stream = `tcp://127.0.0.1:${streamPort}`;
const server = startBeckon(beckon, port, ['--data', streams, '--seed', '1', '--stream', stream, '--stall-ms', '500']);
const liveCounts = (page) => page.$eval('#live-counts', (p) => ({
  spotted: Number(p.dataset.spotted), accepted: Number(p.dataset.accepted), unknown: Number(p.dataset.unknown) }));
const api = (page, route) => page.evaluate(async (r) => (await (await fetch(r)).json()), route);
let context = null;
try {
  await server.ready;
  context = await launchBrowser(chromium, chromiumPath, path.join(work, 'profile'));
  const page = await openPage(context, pageUrl(port));
  await page.waitForSelector('#live:not([hidden])', { timeout: 20000 });
  check((await page.textContent('#live-source')).includes(String(streamPort)), 'the page names the stream it listens on');

  // 46 s of recording at SPEED times real time, as a sensor sends it (the spotter reads the
  // frames' own timestamps). The page's short animation (pageUrl) is at rest again long before
  // the next spot; with the full-length one, 2x was already too fast for that.
  const SPEED = 4;
  const play = spawn(beckon, ['play', ...takes, '--to', stream, '--speed', String(SPEED)], { stdio: ['ignore', 'ignore', 'pipe'] });
  let playErr = '';
  play.stderr.on('data', (d) => { playErr += d; });
  const played = new Promise((resolve) => play.on('exit', (code) => resolve(code)));

  const spawnPose = await poseOf(page);
  let rewarded = 0;
  let notLive = 0;
  let moved = 0;
  let seq = spawnPose.seq;
  const trailSeen = [];
  for (;;) {
    // The next performance the page shows, or the end: the page shows the server's note of the
    // player's disconnect. The server spots each frame as it reads it, so a state with that
    // note holds every spot (and its performance) there will be.
    const next = await page.waitForFunction((n) => {
      if (Number(document.getElementById('pose').dataset.seq) > n) return 'performance';
      return document.getElementById('live-stream').textContent.includes('disconnected') ? 'end' : false;
    }, seq, { timeout: 180000 });
    const what = await next.jsonValue();
    trailSeen.push(await page.$eval('#live-stream', (p) => Number(p.dataset.frames)));
    if (what === 'end') break;
    const s = await poseOf(page);
    // Spots can come faster than the turtle plays: judge the newest one at rest.
    await page.waitForFunction((n) => {
      const p = document.getElementById('pose');
      return Number(p.dataset.seq) >= n && p.dataset.animating === 'false';
    }, s.seq, { timeout: 20000 });
    const at = await poseOf(page);
    seq = at.seq;
    if (Math.hypot(at.x - spawnPose.x, at.y - spawnPose.y) > 1e-3 || at.theta !== spawnPose.theta) moved += 1;
    const shown = await api(page, '/api/state');
    if (shown.last.by !== 'live') notLive += 1;
    const before = shown.history.length;
    if (shown.pending && shown.last.seq === seq) {
      await page.click('#r-good');
      await page.waitForFunction(() => document.getElementById('r-good').disabled, null, { timeout: 10000 });
      const after = (await api(page, '/api/state')).history.length;
      if (after === before + 1) rewarded += 1;
    }
  }
  const playCode = await played;
  check(playCode === 0, `beckon play sent both recordings (exit ${playCode}) ${playErr.trim()}`);
  const counts = await liveCounts(page);
  const state = await api(page, '/api/state');
  console.log(`spotted ${counts.spotted} (accepted ${counts.accepted}, unknown ${counts.unknown}), turtle moved ${moved}, rewards ${rewarded}`);
  check(state.live.stream.frames >= 1000, `the stream's frames arrived (${state.live.stream.frames} of 1407)`);
  check(Math.max(...trailSeen) > 0 && state.live.trail.length > 10, `the page shows the hand's trail (${state.live.trail.length} points)`);
  check(counts.spotted >= 10, `gestures were spotted (${counts.spotted}; the recordings hold 20 tagged repetitions)`);
  check(await page.$$eval('#live-spots li', (l) => l.length) > 0, 'the spotted gestures are listed');
  check(counts.accepted >= 3 && moved >= 3, `the turtle acted on accepted spots (${counts.accepted} accepted, moved ${moved} times)`);
  check(rewarded >= 3, `accepted spots were rewarded through the page (${rewarded} of ${counts.accepted})`);
  check(notLive === 0, 'no gesture button was pressed (every performance came from the stream)');
  check(state.live.stream.malformed === 0, 'beckon play sent no malformed line');
  await page.screenshot({ path: path.join(artifacts, 'teach_stream.png'), fullPage: true });

  // A hostile peer: a header, garbage, NaN, then a line cut by the disconnect.
  const imageBefore = await page.evaluate(async () => Array.from(new Uint8Array(await (await fetch('/api/model')).arrayBuffer())).join(','));
  await new Promise((resolve, reject) => {
    const sock = net.connect(streamPort, '127.0.0.1', () => {
      // The last line has no end: the close cuts it (end() sends it all, then closes).
      sock.end('timestamp_us,HAND_RIGHT_x,HAND_RIGHT_y,HAND_RIGHT_z\nnot,a,frame\n1000,nan,0,1\n2000,0.1,0.');
    });
    sock.on('close', resolve);
    sock.on('error', reject);
  });
  await page.waitForFunction(() => Number(document.getElementById('live-stream').dataset.malformed) >= 2, null, { timeout: 10000 });
  const hostile = (await api(page, '/api/state')).live.stream;
  check(hostile.malformed >= 2 && hostile.errors.length >= 2, `the hostile lines are counted and shown (${hostile.malformed}: ${hostile.errors.join(' | ')})`);
  const imageAfter = await page.evaluate(async () => Array.from(new Uint8Array(await (await fetch('/api/model')).arrayBuffer())).join(','));
  check(imageAfter === imageBefore, 'the hostile peer did not change the model');
  // ... and the stream takes the next peer.
  const again = spawn(beckon, ['play', takes[0], '--to', stream, '--speed', '8'], { stdio: 'ignore' });
  const code = await new Promise((resolve) => again.on('exit', resolve));
  await page.waitForFunction((n) => Number(document.getElementById('live-stream').dataset.frames) > n, hostile.frames, { timeout: 10000 });
  check(code === 0, 'a new peer reconnects after the disconnect');
} catch (e) {
  check(false, `unexpected: ${e.stack || e}`);
} finally {
  if (context) await context.close();
  server.child.kill('SIGTERM');
  await server.exited;
  fs.rmSync(work, { recursive: true, force: true });
}
console.log(result.failures === 0 ? 'teach_stream: all checks passed' : `teach_stream: ${result.failures} check(s) failed`);
process.exit(result.failures === 0 ? 0 : 1);
