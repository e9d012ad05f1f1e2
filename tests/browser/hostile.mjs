// Browser tests of issue 30 through the page's Import: small files that cause huge work (a
// checkerboard PNG of a few kB and its Moving AI grid, a long label over many polygons, a map of
// more obstacles than the limit) each give a message, keep the current map, and never
// freeze the tab (the worst gap between frames while importing is measured and asserted).
//   node tests/browser/hostile.mjs        (scripts/test-browser.sh runs it)
import { chromium } from 'playwright-core';
import { writeFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { crc32, deflateSync } from 'node:zlib';
import { startServer } from './server.mjs';
import { CHROMIUM, ARGS, TIMEOUT_MS, results, problems, check, test } from './harness.mjs';

/** The longest the page may go without a frame while a file is imported, ms. */
const FROZEN_MS = 500;

/** A `side` x `side` greyscale checkerboard PNG (8 bits a pixel): one building per dark cell. */
function checkerPng(side) {
  const raw = Buffer.alloc((side + 1) * side, 255);
  for (let y = 0; y < side; y++) {
    raw[y * (side + 1)] = 0;
    for (let x = 0; x < side; x++) if ((x + y) % 2) raw[y * (side + 1) + 1 + x] = 0;
  }
  const chunk = (kind, data) => {
    const body = Buffer.concat([Buffer.from(kind, 'ascii'), data]);
    const len = Buffer.alloc(4); len.writeUInt32BE(data.length);
    const crc = Buffer.alloc(4); crc.writeUInt32BE(crc32(body));
    return Buffer.concat([len, body, crc]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(side, 0); ihdr.writeUInt32BE(side, 4); ihdr[8] = 8; ihdr[9] = 0;
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk('IHDR', ihdr), chunk('IDAT', deflateSync(raw, { level: 9 })), chunk('IEND', Buffer.alloc(0))]);
}

/** Squares as GeoJSON polygon rings, `n` of them on a grid of `across` columns. */
function squares(n, across, size, gap) {
  return Array.from({ length: n }, (_, i) => {
    const x = 24.94 + (i % across) * gap, y = 60.17 + Math.floor(i / across) * gap;
    return [[[x, y], [x + size, y], [x + size, y + size], [x, y + size], [x, y]]];
  });
}

/** The hostile files: name, contents, and what the message must say. */
function hostileFiles() {
  const label = JSON.stringify({ type: 'Feature', properties: { name: 'x'.repeat(200000) }, geometry: { type: 'MultiPolygon', coordinates: squares(400, 20, 5e-5, 1e-4) } });
  const side = 1500;
  const rows = Array.from({ length: side }, (_, r) => Array.from({ length: side }, (_, c) => ((r + c) % 2 ? '@' : '.')).join('')).join('\n');
  const grid = `type octile\nheight ${side}\nwidth ${side}\nmap\n${rows}\n`;
  const one = '{"x":5,"y":5,"w":1,"h":1}';
  const many = `{"version":1,"width":1000,"height":1000,"start":[1,1],"goal":[999,999],"obstacles":[${Array(1000001).fill(one).join(',')}]}`;
  return [
    ['checker.png', checkerPng(1500), /more than 1,?000,?000 rectangles/],
    ['label.geojson', Buffer.from(label), /labels' bytes/],
    ['checker.map', Buffer.from(grid), /more than 1,?000,?000 rectangles/],
    ['many.json', Buffer.from(many), /more than 1,?000,?000 obstacles/],
  ];
}

async function main() {
  const tmp = await mkdtemp(join(tmpdir(), 'bppt-hostile-'));
  const server = await startServer();
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 } });
  const page = await context.newPage();
  page.setDefaultTimeout(TIMEOUT_MS);
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.goto(server.url);
  await page.waitForFunction(() => document.body.dataset.ready);
  const before = await page.textContent('#map-name');

  for (const [name, bytes, says] of hostileFiles()) {
    await test(`${name} (${bytes.length} bytes) through Import: a message, the map kept, the page live`, async () => {
      const path = join(tmp, name);
      await writeFile(path, bytes);
      await page.evaluate(() => {
        window.__gap = { worst: 0, last: performance.now(), on: true };
        const tick = () => {
          const now = performance.now();
          window.__gap.worst = Math.max(window.__gap.worst, now - window.__gap.last);
          window.__gap.last = now;
          if (window.__gap.on) requestAnimationFrame(tick);
        };
        requestAnimationFrame(tick);
      });
      await page.setInputFiles('#file-import', path);
      await page.waitForFunction((n) => document.getElementById('notice').textContent.includes(`import ${n}`), name);
      const gap = await page.evaluate(() => { window.__gap.on = false; return window.__gap.worst; });
      const text = await page.textContent('#notice');
      check(/Could not import/.test(text) && says.test(text) && /The map was not changed/.test(text), `message: ${text.slice(0, 300)}`);
      check(await page.textContent('#map-name') === before, `the map changed to ${await page.textContent('#map-name')}`);
      console.log(`     (worst frame gap on the page while importing ${gap.toFixed(0)} ms)`);
      check(gap < FROZEN_MS, `the page froze for ${gap.toFixed(0)} ms`);
    });
  }
  await test('after the hostile files, the page still plans', async () => {
    await page.click('#btn-plan').catch(() => {});
    await page.waitForFunction(() => document.getElementById('status').dataset.status && !/Replanning/.test(document.getElementById('status').textContent));
    const status = await page.evaluate(() => document.getElementById('status').dataset.status);
    check(status === 'found', `status ${status}`);
  });

  await browser.close();
  await server.close();
  for (const p of problems) console.log(`PROBLEM ${p}`);
  const failed = results.filter((r) => !r.ok).length;
  console.log(`\n${results.length - failed} passed, ${failed} failed${problems.length ? `, ${problems.length} console problems` : ''}`);
  process.exit(failed || problems.length ? 1 : 0);
}

main().catch((e) => { console.error(e); process.exit(1); });
