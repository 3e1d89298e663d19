// The teaching page on any screen (issue 23, item 1): at seven viewports from a phone to a
// 2560 px desktop, after a gesture, the page is no wider than the viewport, no two cards
// overlap, no card's content is wider than the card, every button is whole; axe-core finds no
// serious or critical violation; the goal labels on the canvas pass WCAG AA contrast.
//
//   node teach_layout.test.mjs --beckon build/host/bin/beckon [--artifacts build/host/artifacts]
//
// Needs chromium, node >= 20 and `npm ci` in this folder (playwright-core, axe-core).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import process from 'node:process';
import { createRequire } from 'node:module';

import { checker, freePort, launchBrowser, openPage, requireFiles, settled, setup, startBeckon } from './harness.mjs';

const { beckon, artifacts, chromium, chromiumPath } = await setup('teach_layout.test', import.meta.url);
requireFiles([['beckon', beckon], ['chromium', chromiumPath]], 'teach_layout.test');
let axeSource;
try {
  axeSource = fs.readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
} catch (e) {
  console.log('SKIPPED: teach_layout.test: axe-core is not installed: run `npm ci` in tests/web');
  process.exit(0);
}

const c = checker();

const kViewports = [[360, 780], [390, 844], [768, 1024], [1280, 720], [1480, 1000], [1920, 1080], [2560, 1440]];

/// What the page looks like as boxes: its width, every card's box and the widest content in it,
/// and every button that is cut (by its card, or by itself).
async function measure(page) {
  return page.evaluate(() => {
    const box = (e) => { const r = e.getBoundingClientRect(); return { x: r.left, y: r.top + window.scrollY, w: r.width, h: r.height }; };
    const visible = (e) => { const r = e.getBoundingClientRect(); return r.width > 0 && r.height > 0 && getComputedStyle(e).visibility !== 'hidden'; };
    const cards = [...document.querySelectorAll('.card')].filter(visible).map((e) => ({
      id: e.id || e.getAttribute('aria-labelledby') || e.className, ...box(e), scroll: e.scrollWidth, client: e.clientWidth,
    }));
    const cut = [];
    // The words of an element that the browser split over two lines (a label squeezed thinner
    // than its longest word).
    const broken = (root) => {
      const out = [];
      const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
      for (let t = walker.nextNode(); t; t = walker.nextNode()) {
        const re = /\S+/g;
        for (let m = re.exec(t.data); m; m = re.exec(t.data)) {
          const range = document.createRange();
          range.setStart(t, m.index);
          range.setEnd(t, m.index + m[0].length);
          const tops = new Set([...range.getClientRects()].filter((q) => q.width > 0).map((q) => Math.round(q.top)));
          if (tops.size > 1) out.push(m[0]);
        }
      }
      return out;
    };
    for (const b of document.querySelectorAll('button')) {
      if (!visible(b)) continue;
      const r = b.getBoundingClientRect();
      const card = b.closest('.card');
      const name = (b.id || b.textContent.trim().replace(/\s+/g, ' ')).slice(0, 40);
      if (b.scrollWidth > b.clientWidth + 1) cut.push(`${name}: its text is wider than the button (${b.scrollWidth} > ${b.clientWidth})`);
      if (card) {
        const k = card.getBoundingClientRect();
        if (r.left < k.left - 0.5 || r.right > k.right + 0.5) cut.push(`${name}: sticks out of its card (${Math.round(r.left)}..${Math.round(r.right)} in ${Math.round(k.left)}..${Math.round(k.right)})`);
      }
      if (r.left < -0.5 || r.right > document.documentElement.clientWidth + 0.5) cut.push(`${name}: outside the viewport`);
      broken(b).forEach((w) => cut.push(`${name}: the word "${w}" is broken over two lines`));
    }
    for (const e of document.querySelectorAll('.card h2, .facts dt, .learned th')) {
      if (visible(e)) broken(e).forEach((w) => cut.push(`${e.id || e.tagName}: the word "${w}" is broken over two lines`));
    }
    return { width: document.documentElement.scrollWidth, viewport: window.innerWidth, cards, cut };
  });
}

function overlaps(a, b) {
  const e = 0.5;  // sub-pixel rounding
  return a.x < b.x + b.w - e && b.x < a.x + a.w - e && a.y < b.y + b.h - e && b.y < a.y + a.h - e;
}

// WCAG 2 relative luminance and contrast ratio.
function luminance([r, g, b]) {
  const f = (v) => { const s = v / 255; return s <= 0.03928 ? s / 12.92 : ((s + 0.055) / 1.055) ** 2.4; };
  return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
}
function contrast(a, b) {
  const [l1, l2] = [luminance(a), luminance(b)].sort((x, y) => y - x);
  return (l1 + 0.05) / (l2 + 0.05);
}

/// Each goal label as drawn on the canvas: its background (the commonest colour in its box) and
/// its text (the colour in the box farthest in luminance from that background).
async function goalLabels(page) {
  return page.evaluate(() => {
    const canvas = document.getElementById('world');
    const ctx = canvas.getContext('2d');
    return (window.beckonGoalLabels || []).map((l) => {
      const data = ctx.getImageData(Math.round(l.x), Math.round(l.y), Math.round(l.w), Math.round(l.h)).data;
      const counts = new Map();
      const pixels = [];
      for (let i = 0; i < data.length; i += 4) {
        const p = [data[i], data[i + 1], data[i + 2]];
        pixels.push(p);
        const k = p.join(',');
        counts.set(k, (counts.get(k) || 0) + 1);
      }
      const bg = [...counts.entries()].sort((a, b) => b[1] - a[1])[0][0].split(',').map(Number);
      return { text: l.text, bg, pixels };
    });
  });
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'beckon-teach-layout-'));
const port = await freePort();
const server = startBeckon(beckon, port, ['--data', 'ideal', '--seed', '1']);
let context = null;
const summary = [];
try {
  await server.ready;
  const url = `http://127.0.0.1:${port}/`;
  fs.mkdirSync(artifacts, { recursive: true });
  context = await launchBrowser(chromium, chromiumPath, path.join(work, 'profile'));
  const page = await openPage(context, url);
  await page.waitForFunction(() => document.getElementById('s-dataset').textContent.startsWith('ideal'));
  // A gesture, so every card shows what it shows while teaching (decision, neighbourhood, path).
  const performed = await page.evaluate(async () => (await (await fetch('/api/gesture', {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ gesture: 'come_closer' }),
  })).json()).performance.seq);
  await page.reload();
  await settled(page, performed);

  for (const [w, h] of kViewports) {
    await page.setViewportSize({ width: w, height: h });
    await page.waitForFunction((width) => window.innerWidth === width, w);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const m = await measure(page);
    const at = `${w} x ${h}`;
    c.check(m.width <= m.viewport, `${at}: the page is ${m.width} px wide, no wider than the viewport (${m.viewport})`);
    const pairs = [];
    for (let i = 0; i < m.cards.length; i += 1) {
      for (let j = i + 1; j < m.cards.length; j += 1) {
        if (overlaps(m.cards[i], m.cards[j])) pairs.push(`${m.cards[i].id} / ${m.cards[j].id}`);
      }
    }
    c.check(pairs.length === 0, `${at}: no two of the ${m.cards.length} cards overlap${pairs.length ? `: ${pairs.join(', ')}` : ''}`);
    const wide = m.cards.filter((k) => k.scroll > k.client + 1).map((k) => `${k.id} (${k.scroll} > ${k.client})`);
    c.check(wide.length === 0, `${at}: no card's content is wider than the card${wide.length ? `: ${wide.join(', ')}` : ''}`);
    c.check(m.cut.length === 0, `${at}: every button is whole${m.cut.length ? `: ${m.cut.join('; ')}` : ''}`);
    const columns = new Set(m.cards.map((k) => Math.round(k.x))).size;
    if (w <= 400) c.check(columns === 1, `${at}: one column on a phone (${columns})`);
    summary.push(`${at}: page ${m.width} px, ${columns} column(s)`);

    // Through the DevTools protocol: the page's CSP (script-src 'self') refuses an inline script.
    if (!(await page.evaluate(() => Boolean(window.axe)))) await page.evaluate(axeSource);
    const axe = await page.evaluate(async () => window.axe.run(document, { resultTypes: ['violations'] }));
    const grave = axe.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
    c.check(grave.length === 0, `${at}: axe-core finds no serious or critical violation (${axe.violations.length} in all${
      axe.violations.length ? `: ${axe.violations.map((v) => `${v.id} [${v.impact}] at ${v.nodes.map((n) => n.target.join(' ')).join(', ')}${
        v.nodes[0] && v.nodes[0].any[0] ? ` (${v.nodes[0].any[0].message})` : ''}`).join('; ')}` : ''})`);
    if (w === 1480) await page.screenshot({ path: path.join(artifacts, 'teach-layout-1480.png'), fullPage: true });
    if (w === 360) await page.screenshot({ path: path.join(artifacts, 'teach-layout-360.png'), fullPage: true });
  }

  // The goal labels: WCAG AA (4.5:1) between each label's text and what it is drawn on.
  const labels = await goalLabels(page);
  c.check(labels.length === 3, `the three goals are labelled on the canvas (${labels.length})`);
  for (const l of labels) {
    const best = Math.max(...l.pixels.map((p) => contrast(p, l.bg)));
    c.check(best >= 4.5, `goal label "${l.text}": contrast ${best.toFixed(2)}:1 against its background rgb(${l.bg}) (AA: 4.5)`);
  }
} catch (e) {
  c.check(false, `the layout test ran to the end: ${e.stack || e}`);
} finally {
  if (context) await context.close();
  server.child.kill('SIGTERM');
  await server.exited;
  fs.rmSync(work, { recursive: true, force: true });
}
for (const s of summary) console.log(`     ${s}`);
console.log(c.failures === 0 ? 'teach_layout: all checks passed' : `teach_layout: ${c.failures} check(s) failed`);
process.exit(c.failures === 0 ? 0 : 1);
