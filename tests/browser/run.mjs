// End-to-end tests of the planner page in headless Chromium (Debian's, driven by playwright-core).
// Starts its own static server on a free port; fails on any console error or page error.
//   node tests/browser/run.mjs            (scripts/test-browser.sh builds the wasm first)
// Screenshots go to $SCREENSHOT_DIR (default /tmp): bppt-desktop.png, bppt-phone.png, ...
import { chromium } from 'playwright-core';
import { readFile, writeFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { crc32, deflateRawSync } from 'node:zlib';
import { startServer } from './server.mjs';
import { CHROMIUM, ARGS, SHOTS, results, problems, check, test, openPage, waitReady, settled, screenAt, mapDims } from './harness.mjs';

const DESKTOP = { width: 1280, height: 800 };
const PHONE = { width: 390, height: 844 };
const EMBED = { width: 900, height: 640 };
const PROJECTOR = { width: 1920, height: 1080 };
const AXE = new URL('../../node_modules/axe-core/axe.min.js', import.meta.url).pathname;

async function drag(page, from, to) {
  const a = await screenAt(page, ...from), b = await screenAt(page, ...to);
  await page.mouse.move(a[0], a[1]);
  await page.mouse.down();
  await page.mouse.move((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, { steps: 4 });
  await page.mouse.move(b[0], b[1], { steps: 4 });
  await page.mouse.up();
}

const buildings = async (page) => Number(/(\d+) building/.exec(await page.textContent('#map-size'))[1]);

/** A PNG whose header declares `width x height` 1-bit grey pixels, with a few bytes of body. */
function pngHeaderOnly(width, height) {
  const chunk = (kind, data) => {
    const body = Buffer.concat([Buffer.from(kind, 'ascii'), data]);
    const len = Buffer.alloc(4); len.writeUInt32BE(data.length);
    const crc = Buffer.alloc(4); crc.writeUInt32BE(crc32(body));
    return Buffer.concat([len, body, crc]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0); ihdr.writeUInt32BE(height, 4); ihdr[8] = 1;
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk('IHDR', ihdr),
    chunk('IDAT', Buffer.from([0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01])), chunk('IEND', Buffer.alloc(0))]);
}
const inputValue = (page, id) => page.inputValue(`#${id}`);

/** Resolves after the page has drawn two more frames (a seek or a switch asks for one). */
const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

async function canvasHash(page) {
  await frames(page);
  return page.evaluate(() => {
    const c = document.getElementById('map-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i += 7) h = (h * 31 + d[i]) | 0;
    return h;
  });
}

/** Canvas pixels within a few levels of the colour `rgb` (a ring's colour, drawn nowhere else);
 *  with `atLeast`, waits (up to 5 s) until there are that many. */
async function colourCount(page, rgb, atLeast = 0) {
  const count = ([r, g, b, least]) => {
    const c = document.getElementById('map-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - r) + Math.abs(d[i + 1] - g) + Math.abs(d[i + 2] - b) < 12) n++;
    return n >= least ? n : 0;
  };
  await frames(page);
  if (atLeast > 0) await page.waitForFunction(count, [...rgb, atLeast], { timeout: 5000 }).catch(() => {});
  return page.evaluate(count, [...rgb, 0]);
}

/** The colour of the ring that marks a turn too tight (renderer.js COLOURS.tight, #b45309). */
const TIGHT_RGB = [0xb4, 0x53, 0x09];

async function planAndWait(page) {
  await page.evaluate(() => { delete document.getElementById('status').dataset.status; });
  await page.click('#btn-plan');
  await page.waitForFunction(() => document.getElementById('status').dataset.status);
  return page.evaluate(() => document.getElementById('status').dataset.status);
}

/** Waits until the page shows a settled plan (no replan pending) and returns its status. */

/** Violations of axe-core's WCAG rules that are serious or critical, as "rule (n)" strings. */
async function axeProblems(page) {
  await page.addScriptTag({ path: AXE });
  const r = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }));
  return r.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.id} (${v.nodes.length}: ${v.nodes.slice(0, 3).map((n) => n.target.join(' ')).join(', ')})`);
}

/** A one-finger touch drag from a to b (screen pixels), as real touches: the browser itself
 *  decides whether it scrolls the page or goes to the map. */
async function touchDrag(page, a, b) {
  const cdp = await page.context().newCDPSession(page);
  const at = (p) => [{ x: p[0], y: p[1], id: 1 }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(a) });
  for (let i = 1; i <= 10; i++) {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at([a[0] + ((b[0] - a[0]) * i) / 10, a[1] + ((b[1] - a[1]) * i) / 10]) });
    await page.waitForTimeout(16);
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await cdp.detach();
}

/** A synthetic aerial photo (800 x 500: streets, roofs, a park along the north edge) and a map that uses it. */
async function writePhotoFixtures(page, dir) {
  const dataUrl = await page.evaluate(() => {
    const c = document.createElement('canvas');
    c.width = 800; c.height = 500;
    const g = c.getContext('2d');
    g.fillStyle = '#8d8f86'; g.fillRect(0, 0, 800, 500);
    g.fillStyle = '#5f8f3e'; g.fillRect(0, 0, 800, 70);
    const roofs = ['#b3563f', '#a7a49c', '#6d7076', '#c2b8a3'];
    for (let x = 20; x < 800; x += 130) for (let y = 100; y < 480; y += 120) {
      g.fillStyle = roofs[(x + y) % 4]; g.fillRect(x, y, 95, 85);
      g.fillStyle = 'rgba(0,0,0,0.25)'; g.fillRect(x + 95, y + 6, 6, 85);
    }
    g.strokeStyle = '#d9d6c8'; g.setLineDash([12, 10]); g.lineWidth = 2;
    for (let y = 95; y < 500; y += 120) { g.beginPath(); g.moveTo(0, y - 6); g.lineTo(800, y - 6); g.stroke(); }
    return c.toDataURL('image/png');
  });
  await writeFile(join(dir, 'photo.png'), Buffer.from(dataUrl.split(',')[1], 'base64'));
  const blocks = [];
  for (let x = 20; x < 800; x += 130) for (let y = 100; y < 480; y += 120) {
    blocks.push({ x: x / 4, y: (500 - y - 85) / 4, w: 95 / 4, h: 85 / 4, height: 8 + (blocks.length % 5) * 9 });
  }
  const map = {
    version: 1, name: 'Fixture photo map', width: 200, height: 125, start: [2, 2], goal: [198, 115], altitude: 30,
    obstacles: blocks, background: { image: 'photo.png', x: 0, y: 0, width: 200, height: 125 }, attribution: 'synthetic test image',
  };
  await writeFile(join(dir, 'photo-map.json'), JSON.stringify(map));
}

/** A narrow L corridor (8 m wide, east then north): at 20 m/s and 1 rad/s (turn radius 20 m)
 *  no curve through it is flyable. */
// Arms 4 m wide: at 20 m/s and 1 rad/s (a 21 m turn) no curve turns the corner (an 8 m wide L
// is flown at 20 m/s by an S-bend the heading search finds); at 10 m/s it is flown.
const L_CORRIDOR = {
  version: 1, name: 'Fixture: narrow L corridor', width: 60, height: 60, start: [4, 7], goal: [50, 56],
  obstacles: [{ x: 0, y: 0, w: 60, h: 5 }, { x: 0, y: 9, w: 48, h: 51 }, { x: 52, y: 5, w: 8, h: 55 }],
};

// A goal 1 m east of a block's corner, 1.5 m below a 4 m street, a pocket 12.5 m wide beside
// it: no fillet of the roadmap's corners fits (the turn comes too close to the goal); the
// heading search swings into the pocket (tests/flyable.rs has the same map).
const POCKET = {
  version: 1, name: 'Fixture: goal tucked beside a corner', width: 80, height: 60, start: [5, 58], goal: [49, 54.5],
  obstacles: [{ x: 0, y: 0, w: 48, h: 56 }, { x: 48, y: 0, w: 12.5, h: 35 }, { x: 60.5, y: 0, w: 19.5, h: 56 }],
};

async function main() {
  const tmp = await mkdtemp(join(tmpdir(), 'bppt-browser-'));
  await writeFile(join(tmp, 'l-corridor.json'), JSON.stringify(L_CORRIDOR));
  await writeFile(join(tmp, 'pocket.json'), JSON.stringify(POCKET));
  // A 40 m block across the line at 20 m, geo-referenced: the multirotor climbs over it.
  await writeFile(join(tmp, 'over.json'), JSON.stringify({
    version: 1, name: 'Fixture: a block to fly over', width: 300, height: 300, start: [20, 150], goal: [280, 150], altitude: 20,
    origin: [60.17, 24.94], obstacles: [{ x: 120, y: 20, w: 60, h: 260, height: 40 }],
  }));
  const server = await startServer({
    mounts: { '/fixtures/': tmp },
    manifestExtra: [{ file: '../fixtures/photo-map.json', name: 'Fixture: map with a photo' }, { file: '../fixtures/l-corridor.json', name: L_CORRIDOR.name }, { file: '../fixtures/pocket.json', name: POCKET.name }, { file: '../fixtures/over.json', name: 'Fixture: a block to fly over' }],
  });
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
  const context = await browser.newContext({ viewport: DESKTOP, acceptDownloads: true });
  const page = await openPage(context, server.url, 'desktop');
  await writePhotoFixtures(page, tmp);

  await test('opens on the lesson map (paper area 1, where the path bends), loads the Atlanta photo map, and back', async () => {
    check((await page.textContent('#map-name')).includes('Paper area 1'), `the first map is ${await page.textContent('#map-name')}`);
    check(await buildings(page) === 7, 'paper area 1 should have 7 buildings');
    await page.selectOption('#map-select', 'atlanta.json');
    await page.waitForFunction(() => /Atlanta/.test(document.getElementById('map-name').textContent));
    check(await buildings(page) === 43, 'the Atlanta map should have 43 buildings');
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
  });

  await test('the default method is the flyable certified mode at 5 m/s and 1 rad/s, and its plan is flyable', async () => {
    // The first screen shows the paper's method (maps/index.json); the default method is one choice away.
    await page.selectOption('#p-mode', 'certified');
    const defaults = await page.evaluate(async () => (await import('./js/methods.js')).DEFAULT_PARAMS);
    check(defaults.mode === 'certified' && defaults.speed === 5 && defaults.max_turn_rate === 1, `the defaults are ${JSON.stringify(defaults)}`);
    // The lesson flies at 2 m/s; the page's default vehicle is 5 m/s and 1 rad/s.
    await page.fill('#p-speed', '5');
    const first = await page.evaluate(() => document.getElementById('p-mode').options[0].textContent);
    check(/^Flyable \(default/.test(first), `the first method is "${first}"`);
    check(await page.inputValue('#p-speed') === '5' && await page.inputValue('#p-turn') === '1', 'the vehicle defaults are not 5 m/s and 1 rad/s');
    check(await settled(page) === 'found', 'the default plan is not found');
    check(/Flyable by this vehicle\s*yes/.test(await page.textContent('#stats')), `the default plan is not flyable: ${await page.textContent('#stats')}`);
    check(/radius ≥ 5\.0 m/.test(await page.textContent('#stats')), 'the curvature bound is not shown as a 5 m turn radius');
    check(/Clearance kept\s*[0-9.]+ m from the nearest building/.test(await page.textContent('#stats')), 'the clearance the curve keeps is not shown');
  });

  await test('every collection map is found and flyable with the page defaults (certified, 5 m/s, 1 rad/s)', async () => {
    const out = await page.evaluate(async () => {
      const wasm = await import('./pkg/bppt.js');
      const { DEFAULT_PARAMS, requestFrom } = await import('./js/methods.js');
      const { loadManifest, fetchMap } = await import('./js/maps.js');
      const list = (await loadManifest()).filter((m) => !m.file.startsWith('../'));
      const rows = [];
      for (const m of list) {
        const { map } = await fetchMap(wasm, m.file);
        const r = wasm.plan(map, requestFrom(DEFAULT_PARAMS, false));
        rows.push({ file: m.file, status: r.status, flyable: r.stats.flyable, bound: r.stats.curvature_bound, kappa: r.stats.max_curvature });
      }
      return rows;
    });
    check(out.length >= 4, `only ${out.length} collection maps`);
    const bad = out.filter((r) => r.status !== 'found' || r.flyable !== true || !(r.kappa <= r.bound * 1.001));
    check(bad.length === 0, `not found or not flyable: ${JSON.stringify(bad)}`);
    check(out.every((r) => Math.abs(r.bound - 0.2) < 1e-12), 'the request did not carry 1 rad/s over 5 m/s');
  });

  await test('dragging a building of a 5,105-building city sends the worker only what moved, and plans and flies as the whole map does', async () => {
    const out = await page.evaluate(async () => {
      const wasm = await import('./pkg/bppt.js');
      const { PlannerClient } = await import('./js/planner-client.js');
      const { copyMap } = await import('./js/model.js');
      const { DEFAULT_PARAMS, requestFrom } = await import('./js/methods.js');
      const { fetchMap } = await import('./js/maps.js');
      const { map } = await fetchMap(wasm, 'helsinki.json');
      const sent = [];
      const post = Worker.prototype.postMessage;
      Worker.prototype.postMessage = function (m, t) {
        sent.push(m.map ? 'map' : `edit ${m.edit?.obstacles?.length ?? 0}${m.edit?.start ? ' start' : ''}`);
        return post.call(this, m, t);
      };
      const client = new PlannerClient();
      const request = requestFrom(DEFAULT_PARAMS, false);
      const flight = { speed: 5, max_turn_rate: 1, model: 'eq10' };
      // The building nearest the middle of start and goal.
      const mid = [(map.start[0] + map.goal[0]) / 2, (map.start[1] + map.goal[1]) / 2];
      const dist = (o) => Math.hypot(o.x + o.w / 2 - mid[0], o.y + o.h / 2 - mid[1]);
      const k = map.obstacles.reduce((best, o, i) => (dist(o) < dist(map.obstacles[best]) ? i : best), 0);
      const rows = [];
      const m = copyMap(map);
      const compare = async (what) => {
        const t0 = performance.now();
        const reply = await client.plan(copyMap(m), request, flight);
        const ms = performance.now() - t0;
        const whole = wasm.plan(copyMap(m), request);
        const flown = wasm.fly(whole.spline, copyMap(m), flight);
        rows.push({
          what, ms, status: reply.result.status,
          same: reply.result.stats.length === whole.stats.length && reply.result.stats.roadmap_edges === whole.stats.roadmap_edges,
          sameFlight: reply.trajectory?.max_cross_track === flown.max_cross_track && reply.trajectory?.collision_free === flown.collision_free,
        });
      };
      let refused = '';
      try {
        await compare('first');
        for (let i = 1; i <= 4; i++) { m.obstacles[k].x += 1.5; await compare(`moved ${i}`); }
        m.start = [m.start[0] + 2, m.start[1]];
        await compare('start moved');
        m.obstacles[k].w = -1;
        await client.plan(copyMap(m), request, flight).catch((e) => { refused = e.message; });
        m.obstacles[k].w = map.obstacles[k].w;
        await compare('after the refusal');
      } finally {
        Worker.prototype.postMessage = post;
        client.worker?.terminate();
      }
      return { sent, rows, refused, k };
    });
    check(JSON.stringify(out.sent) === JSON.stringify(['map', 'edit 1', 'edit 1', 'edit 1', 'edit 1', 'edit 0 start', 'edit 1', 'map']),
      `the worker was sent ${JSON.stringify(out.sent)}`);
    const bad = out.rows.filter((r) => r.status !== 'found' || !r.same || !r.sameFlight);
    check(bad.length === 0, `a plan of the edited map is not the whole map's: ${JSON.stringify(bad)}`);
    check(out.refused.includes(`obstacles[${out.k}].w must be > 0`), `the bad edit was refused with "${out.refused}"`);
    console.log(`    Helsinki, plan + flight per drag frame in the worker: ${out.rows.map((r) => `${r.what} ${r.ms.toFixed(1)} ms`).join(', ')}`);
  });

  // The tests below were written for the paper's method: they choose it (the choice persists).
  await test('the paper method is one choice away', async () => {
    await page.selectOption('#p-mode', 'paper');
    check(/greedy chain/.test(await page.textContent('#p-mode-help')), 'the paper method is not explained');
    check(await settled(page) === 'found', 'the paper method did not plan');
    check(!/Roadmap/.test(await page.textContent('#stats')), 'the paper result shows roadmap numbers');
  });

  await test('every control has an accessible name', async () => {
    const unnamed = await page.evaluate(() => [...document.querySelectorAll('button, input, select')]
      .filter((el) => !el.hidden && el.type !== 'file')
      .filter((el) => !(el.getAttribute('aria-label') || el.labels?.length || el.textContent.trim()))
      .map((el) => el.id || el.outerHTML.slice(0, 60)));
    check(unnamed.length === 0, `unnamed controls: ${unnamed.join(', ')}`);
  });

  await test('draws a building by dragging on open ground', async () => {
    const before = await buildings(page);
    await drag(page, [150, 4], [176, 18]);
    check(await buildings(page) === before + 1, `expected ${before + 1} buildings, got ${await buildings(page)}`);
    check(await page.isVisible('#sel-panel'), 'the new building is not selected');
    const w = Number(await inputValue(page, 'o-w'));
    check(Math.abs(w - 26) < 1.5, `the new building should be about 26 m wide, is ${w}`);
  });

  await test('moves a building by dragging it and resizes it by a corner handle', async () => {
    const x0 = Number(await inputValue(page, 'o-x')), y0 = Number(await inputValue(page, 'o-y'));
    await drag(page, [163, 11], [163, 16]);
    const y1 = Number(await inputValue(page, 'o-y'));
    check(Math.abs(y1 - (y0 + 5)) < 1, `dragging the building 5 m north moved it from y ${y0} to ${y1}`);
    check(Math.abs(Number(await inputValue(page, 'o-x')) - x0) < 1, 'dragging north moved the building east or west');
    const w0 = Number(await inputValue(page, 'o-w')), h0 = Number(await inputValue(page, 'o-h'));
    const ne = [x0 + w0, y1 + h0];
    await drag(page, ne, [ne[0] + 4, ne[1] + 3]);
    const w1 = Number(await inputValue(page, 'o-w')), h1 = Number(await inputValue(page, 'o-h'));
    check(Math.abs(w1 - (w0 + 4)) < 1 && Math.abs(h1 - (h0 + 3)) < 1, `the NE handle should grow it to ${w0 + 4} x ${h0 + 3} m, got ${w1} x ${h1}`);
    await page.click('#btn-undo');
    await page.click('#btn-undo');
    check(Number(await inputValue(page, 'o-y')) === y0 && Number(await inputValue(page, 'o-w')) === w0, 'two undos did not restore the place and size');
  });

  await test('moves start and goal by dragging the markers', async () => {
    await drag(page, [8, 8], [5, 70]);
    await drag(page, [192, 142], [190, 74]);
    const s = [Number(await inputValue(page, 'm-sx')), Number(await inputValue(page, 'm-sy'))];
    const g = [Number(await inputValue(page, 'm-gx')), Number(await inputValue(page, 'm-gy'))];
    check(Math.hypot(s[0] - 5, s[1] - 70) < 1.5, `start should be near (5, 70), is (${s})`);
    check(Math.hypot(g[0] - 190, g[1] - 74) < 1.5, `goal should be near (190, 74), is (${g})`);
  });

  let before;
  await test('plans in the worker, shows "found" and draws on the canvas', async () => {
    before = await canvasHash(page);
    const status = await planAndWait(page);
    check(status === 'found', `status is ${status}: ${await page.textContent('#message')}`);
    check((await page.textContent('[data-stat=status]')) === 'found', 'the stats table does not say found');
    check(/Length/.test(await page.textContent('#stats')), 'no length in the stats');
    check(await page.isVisible('#plot-curv'), 'no curvature plot');
    await page.waitForTimeout(600);
    check(await canvasHash(page) !== before, 'the canvas did not change after planning');
  });

  await test('steps the animation forward and back by stage', async () => {
    await page.click('#btn-play');
    await page.locator('#scrub').fill('0');
    const first = await page.textContent('#caption');
    check(/Step 3/.test(first), `the first stage should be Step 3, caption: ${first}`);
    check((await page.getAttribute('#steps li.current', 'data-step')) === '3', 'the timeline does not mark Step 3');
    const h3 = await canvasHash(page);
    await page.click('#btn-next');
    const second = await page.textContent('#caption');
    check(/Step 4/.test(second), `the second stage should be Step 4, caption: ${second}`);
    check(await canvasHash(page) !== h3, 'stepping did not change the canvas');
    await page.click('#btn-next');
    check(/Step 5/.test(await page.textContent('#caption')), 'the third stage should be Step 5');
    await page.click('#btn-prev');
    check(/Step 4/.test(await page.textContent('#caption')), 'stepping back did not return to Step 4');
    await page.click('#steps li[data-step="6"] button');
    check(/Step 6/.test(await page.textContent('#caption')), 'the Step 6 chip did not jump to Step 6');
    const max = Number(await page.getAttribute('#scrub', 'max'));
    await page.locator('#scrub').fill(String(max));
    const last = await page.textContent('#caption');
    check(/Flight/.test(last), `the last stage should be the flight, caption: ${last}`);
    check(/curve at constant speed|eq\. \(10\) trajectory/.test(last), 'the flight stage does not say what it shows');
    await page.locator('#scrub').fill(String(max - 1));
    check(/Step 9/.test(await page.textContent('#caption')), 'the stage before the flight should be Step 9');
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-step9.png') });
    await page.click('#btn-play');
    await page.waitForTimeout(2500);
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop.png') });
    await page.click('#btn-play');
  });

  let exported;
  await test('exports the map as JSON and imports it back', async () => {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#btn-export')]);
    exported = join(tmp, dl.suggestedFilename());
    await dl.saveAs(exported);
    const map = JSON.parse(await readFile(exported, 'utf8'));
    check(map.obstacles.length === 8, `the export has ${map.obstacles.length} buildings, not 8`);
    check(Math.hypot(map.start[0] - 5, map.start[1] - 70) < 1.5, 'the export lost the moved start');
    await page.click('#btn-new');
    check(await buildings(page) === 0, 'New did not clear the map');
    await page.setInputFiles('#file-import', exported);
    await page.waitForFunction(() => /8 buildings/.test(document.getElementById('map-size').textContent));
    check(Number(await inputValue(page, 'm-sx')) === map.start[0], 'the import lost the start');
  });

  await test('refuses a bad map file with a message and changes nothing', async () => {
    const bad = join(tmp, 'bad.json');
    await writeFile(bad, JSON.stringify({ version: 1, width: 100, height: 100, start: [1, 1], goal: [9, 9], obstacles: [{ x: 1, y: 1, w: -2, h: 3 }] }));
    await page.setInputFiles('#file-import', bad);
    await page.waitForSelector('#notice.bad:not([hidden])');
    const text = await page.textContent('#notice');
    check(/the width of building 1 must be > 0/.test(text) && /not changed/.test(text) && !/obstacles\[/.test(text), `unexpected message: ${text}`);
    check(await buildings(page) === 8, 'a bad import changed the map');
    await page.click('#notice button');
  });

  await test('a map file dropped on the map is imported', async () => {
    const text = await readFile(exported, 'utf8');
    const dt = await page.evaluateHandle((t) => {
      const d = new DataTransfer();
      const m = JSON.parse(t);
      m.obstacles = m.obstacles.slice(0, 3);
      d.items.add(new File([JSON.stringify(m)], 'dropped.json', { type: 'application/json' }));
      return d;
    }, text);
    await page.dispatchEvent('#canvas-wrap', 'dragover', { dataTransfer: dt });
    check(await page.isVisible('#drop-hint'), 'no drop hint while dragging a file over the map');
    await page.dispatchEvent('#canvas-wrap', 'drop', { dataTransfer: dt });
    await page.waitForFunction(() => /3 buildings/.test(document.getElementById('map-size').textContent));
    check(!(await page.isVisible('#drop-hint')), 'the drop hint stayed');
    await page.click('#btn-undo');
    check(await buildings(page) === 8, 'undo did not bring back the map from before the drop');
  });

  await test('undo and redo with Ctrl+Z / Ctrl+Y', async () => {
    await page.locator('#map-canvas').focus();
    await page.keyboard.press('Control+z');
    check(await buildings(page) === 0, 'undo did not return to the empty map');
    await page.keyboard.press('Control+y');
    check(await buildings(page) === 8, 'redo did not bring the import back');
  });

  await test('selects and deletes a building with the Delete key, undo brings it back', async () => {
    const [x, y] = await screenAt(page, 40, 40);
    await page.mouse.click(x, y);
    check(await page.isVisible('#sel-panel'), 'clicking a building did not select it');
    check((await inputValue(page, 'o-label')) === 'block A', 'the wrong building was selected');
    await page.keyboard.press('Delete');
    check(await buildings(page) === 7, 'Delete did not remove the building');
    await page.keyboard.press('Control+z');
    check(await buildings(page) === 8, 'undo did not restore the building');
  });

  await test('refuses invalid parameters at the input and disables Plan', async () => {
    await page.fill('#p-samples', '-5');
    check((await page.textContent('#p-samples-err')).length > 0, 'no message for L = -5');
    check(await page.isDisabled('#btn-plan'), 'Plan is enabled with L = -5');
    await page.fill('#p-samples', '200');
    await page.fill('#p-step', '1000');
    const msg = await page.textContent('#p-step-err');
    check(/exceed/.test(msg), `no core message for Δ = 1000: "${msg}"`);
    check(await page.isDisabled('#btn-plan'), 'Plan is enabled with Δ = 1000');
    await page.fill('#p-step', '5');
    check(!(await page.isDisabled('#btn-plan')), 'Plan stays disabled after fixing Δ');
  });

  await test('keeps the map across a reload (localStorage)', async () => {
    await page.waitForTimeout(400);
    await page.reload();
    await waitReady(page);
    check(await buildings(page) === 8, `after reload: ${await buildings(page)} buildings, not 8`);
    check(Math.abs(Number(await inputValue(page, 'm-sx')) - 5) < 1.5, 'after reload the start moved back');
  });

  await test('a start inside a building shows the error in words', async () => {
    await drag(page, [5, 70], [99, 34]);
    const status = await planAndWait(page);
    check(status === 'invalid_start', `status is ${status}`);
    const msg = await page.textContent('#message');
    check(/The start lies inside an obstacle/.test(msg), `message: ${msg}`);
    check(!/obstacles\[/.test(msg), `the message names an internal: ${msg}`);
    check(await page.isVisible('#message'), 'the message is not visible');
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-invalid-start.png') });
    await page.keyboard.press('Control+z');
  });

  await test('no path: the reason and what to try are shown in words', async () => {
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /7 buildings/.test(document.getElementById('map-size').textContent));
    // The method as printed finds a path on most seeds of the rebuilt area: find one that does not.
    let status = '';
    for (let seed = 1; seed <= 300 && status !== 'no_path'; seed++) {
      await page.fill('#p-seed', String(seed));
      status = await planAndWait(page);
    }
    check(status === 'no_path', `no seed in 1..300 gave no_path, the last gave ${status}`);
    const msg = await page.textContent('#message');
    check(/No path found with these settings/.test(msg) && /certified mode/.test(msg), `message: ${msg}`);
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-no-path.png') });
  });

  await test('a paper curve that cuts a corner between check points is flagged with where, and its exports are held back', async () => {
    // The paper's point check misses some corner cuts: find a seed whose found curve has one.
    let msg = '';
    for (let seed = 1; seed <= 60 && !/cuts a building/.test(msg); seed++) {
      await page.fill('#p-seed', String(seed));
      const status = await planAndWait(page);
      msg = status === 'found' ? await page.textContent('#message') : '';
    }
    check(/This curve cuts a building near \(\d+(\.\d+)?, \d+(\.\d+)?\), between two check points/.test(msg), `no seed in 1..60 gave a flagged corner cut; message: ${msg}`);
    check(/cuts a building/.test(await page.textContent('#status')) && /status-bad/.test(await page.getAttribute('#status', 'class')), 'the status line does not say the curve cuts a building, in red');
    check(/Clear between check points\s*no, cuts a building near/.test(await page.textContent('#stats')), 'the stats do not say the curve is not clear');
    const max = Number(await page.getAttribute('#scrub', 'max'));
    await page.locator('#scrub').fill(String(max - 1));
    check(/cuts a building between them/.test(await page.textContent('#caption')), 'the Step 9 caption does not warn');
    // Held back: the path exports for flying are off until "Export anyway"; pictures stay on.
    check(await page.isVisible('#path-export-held'), 'no reason shown for holding the exports back');
    check(/Held back: this curve cuts a building near/.test(await page.textContent('#path-export-held')), 'the held-back reason does not say where');
    check(await page.isDisabled('#path-export button[data-format="geojson"]') && await page.isDisabled('#path-export button[data-format="csv"]'), 'GeoJSON or CSV export is enabled for a curve that cuts a building');
    check(!(await page.isDisabled('#path-export button[data-format="svg"]')), 'the SVG picture is held back too');
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-corner-cut.png') });
    await page.click('#btn-export-anyway');
    check(!(await page.isDisabled('#path-export button[data-format="geojson"]')) && !(await page.isVisible('#path-export-held')), '"Export anyway" did not enable the exports');
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#path-export button[data-format="geojson"]')]);
    check(/-path\.geojson$/.test(dl.suggestedFilename()), `the confirmed export is ${dl.suggestedFilename()}`);
    await page.click('#btn-undo');
    await page.waitForFunction(() => /8 buildings/.test(document.getElementById('map-size').textContent));
  });

  let shared;
  await test('share link carries the scenario; embed mode hides the editing chrome', async () => {
    await page.fill('#p-seed', '42');
    await page.click('#btn-share');
    await page.waitForSelector('.share-url');
    shared = await page.inputValue('.share-url');
    check(/#s=/.test(shared), `not a share link: ${shared}`);
    const other = await browser.newContext({ viewport: DESKTOP });
    const p2 = await openPage(other, shared, 'shared');
    await p2.waitForFunction(() => document.getElementById('status').dataset.status);
    check(await buildings(p2) === 8, 'the shared link did not carry the map');
    check((await p2.inputValue('#p-seed')) === '42', 'the shared link did not carry the seed');
    check((await p2.getAttribute('#status', 'data-status')) === 'found', 'the shared scenario did not plan');
    const embedUrl = shared.replace('#s=', '#embed&s=');
    const p3 = await openPage(other, embedUrl, 'embed');
    await p3.waitForFunction(() => document.getElementById('status').dataset.status);
    check(!(await p3.isVisible('.topbar')) && !(await p3.isVisible('#params')), 'embed mode shows the editing chrome');
    check(await p3.isVisible('#btn-play') && await p3.isVisible('#stats'), 'embed mode lacks the player or the stats');
    await p3.waitForTimeout(2000);
    await p3.screenshot({ path: join(SHOTS, 'bppt-embed.png') });
    const p4 = await openPage(other, `${server.url}?embed=1`, 'embed-query');
    await p4.waitForFunction(() => document.getElementById('status').dataset.status);
    check(!(await p4.isVisible('.topbar')) && await p4.isVisible('#btn-play'), '?embed=1 does not give the embed layout');
    await other.close();
  });

  await test('the plan follows a parameter change by itself, and the share link shows exactly the same', async () => {
    await page.fill('#p-seed', '1');
    await settled(page);
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
    // The result shown must be the new map's, not the one before it (the same map may have
    // been shown before, so wait for the found result itself; a failure times out below).
    await page.waitForFunction(() => {
      const s = document.getElementById('status');
      return s.dataset.map === document.getElementById('map-name').textContent.trim()
        && s.dataset.status === 'found' && !/Replanning/.test(s.textContent);
    }, null, { timeout: 20000 }).catch(() => {});
    const picked = await settled(page);
    // What was shown instead, so that a failure here says which result the page held.
    const held = await page.evaluate(() => {
      const s = document.getElementById('status');
      return `status ${s.dataset.status} for map "${s.dataset.map}": ${s.textContent.trim()}`;
    });
    check(picked === 'found', `picking a map from the collection did not plan it (${held})`);
    const first = await page.textContent('#status');
    await page.fill('#p-seed', '7');
    await page.waitForFunction(() => document.getElementById('status').dataset.seed === '7');
    const shown = await page.textContent('#status');
    await page.selectOption('#p-mode', 'certified');
    await page.waitForFunction(() => /Roadmap edges/.test(document.getElementById('stats').textContent));
    const certified = await page.textContent('#status');
    check(await page.evaluate(() => document.getElementById('status').dataset.seed) === '7', 'the seed of the result changed');
    await page.evaluate(() => { document.getElementById('notice').hidden = true; document.getElementById('notice').innerHTML = ''; });
    await page.click('#btn-share');
    await page.waitForSelector('.share-url');
    const url = await page.inputValue('.share-url');
    check(url.length < 400, `an unedited collection map should travel by name, the link is ${url.length} characters`);
    const other = await browser.newContext({ viewport: DESKTOP });
    const p2 = await openPage(other, url, 'shared-params');
    check(await settled(p2) === (await page.getAttribute('#status', 'data-status')), 'the link planned a different status');
    check((await p2.textContent('#status')) === certified, `the link shows "${await p2.textContent('#status')}", the teacher "${certified}"`);
    check((await p2.inputValue('#p-mode')) === 'certified', 'the link lost the mode');
    await other.close();
    console.log(`     (seed 1: ${first}; seed 7: ${shown}; certified: ${certified})`);
    await page.click('#notice button');
    await page.selectOption('#p-mode', 'paper');
    await page.fill('#p-seed', '1');
    await settled(page);
  });

  await test('an edit of the map replans, and of rapid changes the last one wins', async () => {
    const [x, y] = await screenAt(page, 60, 10);
    await page.mouse.click(x, y);
    await drag(page, [20, 100], [40, 120]);
    check(await settled(page) !== undefined, 'drawing a building did not replan');
    check(!/Not planned/.test(await page.textContent('#status')), 'the edit cleared the plan');
    await page.evaluate(() => {
      const el = document.getElementById('p-seed');
      for (let s = 11; s <= 25; s++) { el.value = String(s); el.dispatchEvent(new Event('input', { bubbles: true })); }
    });
    await page.waitForFunction(() => document.getElementById('status').dataset.seed === '25' && !/Replanning/.test(document.getElementById('status').textContent));
    await page.waitForTimeout(400);
    check(await page.evaluate(() => document.getElementById('status').dataset.seed) === '25', 'an older seed\'s result replaced the newest');
    await page.click('#btn-undo');
    await page.fill('#p-seed', '1');
    await settled(page);
  });

  await test('invalid parameters clear the plan and its exports; New seed is short; the map box walks with the arrows', async () => {
    await page.fill('#p-samples', '-5');
    await page.waitForFunction(() => /Fix the parameter/.test(document.getElementById('status').textContent));
    check(!(await page.isVisible('#path-export')), 'the export buttons stay with no plan');
    await page.fill('#p-samples', '200');
    check(await settled(page) === 'found', 'fixing L did not plan again');
    await page.click('#btn-seed');
    const seed = Number(await page.inputValue('#p-seed'));
    check(Number.isInteger(seed) && seed >= 1 && seed <= 99999, `New seed gave ${seed}`);
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent) && /7 buildings/.test(document.getElementById('map-size').textContent));
    await page.focus('#map-select');
    const before = await page.inputValue('#map-select');
    await page.keyboard.press('ArrowDown');
    await page.waitForFunction((b) => document.getElementById('map-select').value !== b, before);
    await page.waitForFunction(() => /Paper area 2/.test(document.getElementById('map-name').textContent));
    check((await page.inputValue('#map-select')) === 'paper-area-2.json', 'ArrowDown did not move to the next map');
    await page.fill('#p-seed', '1');
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
    await settled(page);
    // Let any late map load of the key presses land before the next test looks at the stages.
    await page.waitForTimeout(600);
    await settled(page);
  });

  await test('no path in the certified mode: the goal walled off is said at once, with how to open it', async () => {
    const wc = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(wc, server.url, 'walled');
    // A first visit opens the lesson (paper method, 2 m/s): this test is of the defaults.
    await p.selectOption('#p-mode', 'certified');
    await p.fill('#p-speed', '5');
    // A courtyard of four walls round the goal: no gap anywhere.
    const walled = join(tmp, 'walled.json');
    await writeFile(walled, JSON.stringify({
      version: 1, name: 'Courtyard', width: 200, height: 120, start: [20, 60], goal: [130, 60],
      obstacles: [{ x: 100, y: 30, w: 60, h: 4 }, { x: 100, y: 86, w: 60, h: 4 }, { x: 100, y: 34, w: 4, h: 52 }, { x: 156, y: 34, w: 4, h: 52 }],
    }));
    await settled(p);
    await p.evaluate(() => { delete document.getElementById('status').dataset.status; });
    await p.setInputFiles('#file-import', walled);
    await p.waitForFunction(() => /4 buildings/.test(document.getElementById('map-size').textContent));
    const t0 = Date.now();
    const status = await settled(p);
    check(status === 'no_path', `status ${status}`);
    const msg = await p.textContent('#message');
    check(/walled off/.test(msg) && /open a gap/.test(msg) && !/double it/.test(msg), `message: ${msg}`);
    console.log(`     (walled off said ${Date.now() - t0} ms after the map was loaded)`);
    await p.screenshot({ path: join(SHOTS, 'bppt-desktop-walled-off.png') });
    await wc.close();
  });

  await test('the flight step plays on its own, and Play replays it', async () => {
    const fc = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(fc, server.url, 'flight-alone');
    await settled(p);
    await p.locator('#speed').fill('2');
    await p.click('#steps li[data-step="fly"] button');
    check(/Flight/.test(await p.textContent('#caption')), 'the Flight chip did not show the flight');
    check((await p.getAttribute('#btn-play', 'aria-label')) === 'Pause', 'the Flight chip did not play it');
    await p.waitForFunction(() => document.getElementById('btn-play').getAttribute('aria-label') === 'Play', null, { timeout: 30000 });
    const end = await p.textContent('#caption');
    check(/Flight/.test(end), `the flight stopped at: ${end}`);
    await p.click('#btn-play');
    await p.waitForTimeout(300);
    check(/Flight/.test(await p.textContent('#caption')), `Play after the flight went to: ${await p.textContent('#caption')}`);
    await fc.close();
  });

  await test('explanations: each step is explained one click from the caption', async () => {
    // The paper's method has every step; a late replan of an earlier test may still land
    // (a stage list that changes under the scrub), so the walk is retried on a settled page.
    await page.selectOption('#p-mode', 'paper');
    let seen = new Set();
    for (let attempt = 0; attempt < 3; attempt++) {
      await page.waitForTimeout(600);
      await settled(page);
      const max = Number(await page.getAttribute('#scrub', 'max'));
      await page.locator('#scrub').fill('0');
      if (!(await page.isVisible('#explain'))) await page.click('#btn-explain');
      check(await page.isVisible('#explain'), 'no explanation');
      const first = await page.textContent('#explain');
      // A late plan may have moved the stage since the seek: the walk is tried again.
      if (!/Step 3: random positions/.test(first)) {
        if (attempt === 2) check(false, `the explanation is not about Step 3: ${first.slice(0, 60)} (caption: ${await page.textContent('#caption')})`);
        continue;
      }
      seen = new Set();
      for (let i = 0; i <= max; i++) {
        await page.locator('#scrub').fill(String(i));
        // The heading and the text in one read: the panel is rendered at once, and a replan
        // landing between two reads would pair one step's heading with another's text.
        const [h, text] = await page.$eval('#explain', (el) => [el.querySelector('h3').textContent, el.textContent]);
        seen.add(h.split(':')[0]);
        if (/Step 5/.test(h)) check(/eq\. \(3\)/.test(text), 'Step 5 lacks eq. (3)');
        if (/Step 6/.test(h)) check(/Clamped B-spline/.test(text), 'Step 6 lacks the clamped B-spline');
      }
      const stable = Number(await page.getAttribute('#scrub', 'max')) === max;
      if (stable && ['Step 3', 'Step 4', 'Step 5', 'Step 6', 'Step 7', 'Step 9', 'Flight'].every((x) => seen.has(x))) break;
    }
    check(['Step 3', 'Step 4', 'Step 5', 'Step 6', 'Step 7', 'Step 9', 'Flight'].every((x) => seen.has(x)), `explained: ${[...seen].join(', ')}`);
    const max = Number(await page.getAttribute('#scrub', 'max'));
    await page.locator('#scrub').fill(String(max - 1));
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-explain.png') });
    await page.click('#btn-explain');
  });

  await test('compare two runs on one map: paper against certified, stats in one table', async () => {
    await page.locator('#compare-panel').scrollIntoViewIfNeeded();
    await page.focus('#cmp-mode');
    check((await page.inputValue('#cmp-mode')) === 'certified', 'B does not start as the other method');
    await page.click('#btn-compare');
    await page.waitForSelector('#compare-out:not([hidden])');
    await page.waitForFunction(() => document.getElementById('compare-out').dataset.done);
    const table = await page.textContent('#compare-table');
    check(/Paper/.test(table) && /Certified/.test(table) && /Length/.test(table), `table: ${table}`);
    await page.locator('#compare-out').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-compare.png') });
    // A baseline is a method like the others: paper against RRT on the same map.
    await page.selectOption('#cmp-mode', 'rrt');
    await page.click('#btn-compare');
    await page.waitForFunction(() => /RRT/.test(document.getElementById('compare-table').textContent) && document.getElementById('compare-out').dataset.done, null, { timeout: 30000 });
    const vs = await page.textContent('#compare-table');
    check(/Paper/.test(vs) && /RRT/.test(vs), `table: ${vs}`);
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-compare-rrt.png') });
    await page.selectOption('#cmp-mode', 'certified');
  });

  await test('run many seeds in a worker: progress, success rate and distributions', async () => {
    // The paper's method: its "found" (clear at the check points) beside found and clear everywhere.
    await page.selectOption('#p-mode', 'paper');
    await settled(page);
    await page.fill('#seeds-n', '40');
    await page.click('#btn-seeds');
    await page.waitForFunction(() => document.getElementById('seeds-out').dataset.done === 'true', null, { timeout: 60000 });
    const sum = await page.textContent('#seeds-summary');
    check(/of 40 found at the check points \([0-9]+ %\), [0-9]+ of 40 found and clear everywhere/.test(sum) && /Corner cuts/.test(sum) && /median/.test(sum), `summary: ${sum}`);
    check(Number(await page.getAttribute('#seeds-progress', 'value')) === 40, 'the progress bar did not reach 40');
    console.log(`     (${sum.slice(0, 120)}…)`);
    await page.locator('#seeds-panel').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-seeds.png') });
    await page.evaluate(() => window.scrollTo(0, 0));
  });

  await test('keyboard-only lesson: skip link, Plan within a few Tabs, keys to step, play, replan, explain, present', async () => {
    const kb = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(kb, server.url, 'keyboard');
    await p.keyboard.press('Tab');
    check(await p.evaluate(() => document.activeElement.className) === 'skip-link', 'the first Tab stop is not the skip link');
    let stops = 1;
    while (stops < 60 && await p.evaluate(() => document.activeElement.id) !== 'btn-plan') { await p.keyboard.press('Tab'); stops++; }
    check(stops <= 20, `Plan is Tab stop ${stops}`);
    await p.keyboard.press('Shift+Tab');
    await p.evaluate(() => document.activeElement.blur());
    await p.keyboard.press('e');
    check(await p.isVisible('#explain'), 'E did not open the explanation');
    // The first screen plays from Step 3: one stage on, then back.
    await p.keyboard.press('.');
    const cap = await p.textContent('#caption');
    await p.keyboard.press(',');
    check((await p.textContent('#caption')) !== cap, ', did not step back');
    await p.keyboard.press('r');
    await p.waitForFunction(() => document.getElementById('btn-play').getAttribute('aria-label') === 'Pause');
    await p.keyboard.press(' ');
    check((await p.getAttribute('#btn-play', 'aria-label')) === 'Play', 'Space did not pause');
    await p.keyboard.press('n');
    await p.waitForFunction(() => document.getElementById('status').dataset.seed !== '1' && document.getElementById('status').dataset.status);
    await p.keyboard.press('p');
    check(await p.evaluate(() => document.body.classList.contains('presenter')), 'P did not start presenter mode');
    await p.keyboard.press('Escape');
    check(!(await p.evaluate(() => document.body.classList.contains('presenter'))), 'Escape did not leave presenter mode');
    const focusRing = await p.evaluate(() => { document.getElementById('btn-share').focus({ focusVisible: true }); return getComputedStyle(document.getElementById('btn-share')).outlineColor; });
    check(/156, 195, 255/.test(focusRing), `the top bar's focus ring is ${focusRing}`);
    await kb.close();
  });

  await test('presenter mode at 1920 x 1080: the map and the animation fill the screen', async () => {
    const pc = await browser.newContext({ viewport: PROJECTOR });
    const p = await openPage(pc, server.url, 'presenter');
    await p.click('#btn-present');
    check(!(await p.isVisible('.topbar')) && !(await p.isVisible('#params')), 'presenter mode shows the editing chrome');
    await p.waitForTimeout(300);
    const box = await p.locator('#map-canvas').boundingBox();
    check(box.height > 650, `the map is only ${box.height} px tall on a 1080 px screen`);
    const over = await p.evaluate(() => document.documentElement.scrollHeight - window.innerHeight);
    check(over <= 0, `presenter mode scrolls by ${over} px`);
    const big = await p.evaluate(() => document.getElementById('btn-play').getBoundingClientRect().height);
    check(big >= 48, `the play button is ${big} px tall`);
    await p.click('#btn-explain');
    await p.click('#btn-play');
    await p.waitForTimeout(2500);
    await p.screenshot({ path: join(SHOTS, 'bppt-presenter.png') });
    await pc.close();
  });

  await test('embed at its documented 900 x 640: map beside the result, nothing scrolls', async () => {
    const em = await browser.newContext({ viewport: EMBED });
    const p = await openPage(em, `${server.url}#embed`, 'embed-900');
    await settled(p);
    await p.waitForTimeout(1500);
    const over = await p.evaluate(() => document.documentElement.scrollHeight - window.innerHeight);
    check(over <= 0, `the embed scrolls by ${over} px inside its frame`);
    const map = await p.locator('#map-canvas').boundingBox(), res = await p.locator('#status').boundingBox();
    check(res.x > map.x + map.width - 1, 'the result is not beside the map');
    check(res.y + res.height <= 640, 'the result is below the fold');
    await p.screenshot({ path: join(SHOTS, 'bppt-embed-900x640.png') });
    await em.close();
  });

  await test('hostile input (issue 10): an unknown key, a huge PNG, an over-limit size in the editor, an inflating link: a message each, the map kept', async () => {
    const before = await buildings(page);
    const dims = await mapDims(page);
    const dismiss = async () => { if (await page.isVisible('#notice button')) await page.click('#notice button'); };
    // A typo'd key would have planned straight through the buildings.
    const typo = join(tmp, 'typo.json');
    await writeFile(typo, JSON.stringify({ version: 1, width: 100, height: 100, start: [1, 1], goal: [9, 9], obstacle: [{ x: 1, y: 1, w: 2, h: 3 }] }));
    await page.setInputFiles('#file-import', typo);
    await page.waitForFunction(() => /obstacle is not a map field/.test(document.getElementById('notice').textContent));
    check(/not changed/.test(await page.textContent('#notice')), `message: ${await page.textContent('#notice')}`);
    check(await buildings(page) === before, 'a map with an unknown key changed the map');
    await dismiss();
    // A key given twice: the last would have won silently.
    const twice = join(tmp, 'twice.json');
    await writeFile(twice, '{"version": 1, "width": 100, "width": 5, "height": 100, "start": [1, 1], "goal": [9, 9]}');
    await page.setInputFiles('#file-import', twice);
    await page.waitForFunction(() => /width is given twice/.test(document.getElementById('notice').textContent));
    check(await buildings(page) === before, 'a map with a key twice changed the map');
    await dismiss();
    // A 60000 x 60000 PNG header in a few bytes: refused before any pixel is allocated.
    const png = join(tmp, 'huge.png');
    await writeFile(png, pngHeaderOnly(60000, 60000));
    await page.setInputFiles('#file-import', png);
    await page.waitForFunction(() => /over the limit of 100000000 pixels/.test(document.getElementById('notice').textContent));
    check(await buildings(page) === before, 'a huge PNG changed the map');
    await dismiss();
    // The area typed as 1e300 m in the Map panel: the core's limit, shown beside the form.
    await page.fill('#m-width', '1e300');
    await page.dispatchEvent('#m-width', 'change');
    await page.waitForFunction(() => /over the limit/.test(document.getElementById('map-err').textContent));
    await page.fill('#m-width', String(dims.width));
    await page.dispatchEvent('#m-width', 'change');
    check((await mapDims(page)).width === dims.width && await buildings(page) === before, 'the editor kept a refused size');
    // A share link whose scenario inflates past the core's input limit.
    const bomb = deflateRawSync(Buffer.alloc(200 * 1024 * 1024, 32), { level: 9 }).toString('base64url');
    const ctx = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(ctx, `${server.url}#s=${bomb}`, 'inflating-link');
    check(/could not be read/.test(await p.textContent('#notice')) && /over the limit/.test(await p.textContent('#notice')), `message: ${await p.textContent('#notice')}`);
    check(await buildings(p) > 0, 'an inflating link lost the map');
    await ctx.close();
  });

  await test('a broken share link says so and keeps the map', async () => {
    const bl = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(bl, `${server.url}#s=not-a-scenario`, 'broken-link');
    check(await p.isVisible('#notice.bad'), 'no message for a broken link');
    check(/could not be read/.test(await p.textContent('#notice')), `message: ${await p.textContent('#notice')}`);
    check(await buildings(p) > 0, 'a broken link lost the map');
    await bl.close();
  });

  await test('axe-core: no serious or critical accessibility violations (desktop, phone, embed)', async () => {
    const found = [];
    const ax = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(ax, server.url, 'axe-desktop');
    found.push(...(await axeProblems(p)).map((v) => `desktop: ${v}`));
    const ph = await browser.newContext({ viewport: PHONE, isMobile: true, hasTouch: true });
    const q = await openPage(ph, server.url, 'axe-phone');
    found.push(...(await axeProblems(q)).map((v) => `phone: ${v}`));
    const r = await openPage(ax, `${server.url}#embed`, 'axe-embed');
    found.push(...(await axeProblems(r)).map((v) => `embed: ${v}`));
    await ax.close();
    await ph.close();
    check(found.length === 0, found.join('; '));
  });

  await test('L = 100000 (Δ = 0.5 m) plans in the worker while the page stays responsive', async () => {
    await page.fill('#p-samples', '100000');
    await page.fill('#p-step', '0.5');
    await page.evaluate(() => { delete document.getElementById('status').dataset.status; });
    await page.click('#btn-plan');
    let worst = 0, polls = 0;
    while (!(await page.evaluate(() => document.getElementById('status').dataset.status))) {
      const t0 = Date.now();
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
      worst = Math.max(worst, Date.now() - t0);
      polls++;
      await page.waitForTimeout(50);
    }
    const status = await page.evaluate(() => document.getElementById('status').dataset.status);
    check(status === 'found', `status ${status}`);
    check(worst < 1000, `the page froze for ${worst} ms while planning`);
    console.log(`     (${polls} responsiveness polls, worst frame wait ${worst} ms; ${(await page.textContent('#stats')).match(/Plan time([\d.]+ ms)/)?.[1] ?? ''})`);
    await page.locator('#scrub').fill('1');
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-100k.png') });
    const memory = await page.evaluate(() => performance.memory?.usedJSHeapSize ?? 0);
    console.log(`     (JS heap after the run: ${(memory / 1e6).toFixed(0)} MB)`);
    const fps = await page.evaluate(() => new Promise((done) => {
      document.getElementById('btn-play').click();
      let frames = 0;
      const t0 = performance.now();
      const count = () => { frames++; if (performance.now() - t0 < 1500) requestAnimationFrame(count); else done(frames / 1.5); };
      requestAnimationFrame(count);
    }));
    console.log(`     (animation: ${fps.toFixed(0)} frames/s while playing the 100000-position stages)`);
    await page.click('#btn-play');
    check(fps > 20, `the animation ran at ${fps.toFixed(0)} frames/s`);
    await page.fill('#p-samples', '200');
    await page.fill('#p-step', '5');
  });

  await test('L = 2000000 (the most allowed) plans without freezing the page', async () => {
    await page.fill('#p-samples', '2000000');
    await page.fill('#p-step', '0.1');
    await page.evaluate(() => { delete document.getElementById('status').dataset.status; });
    const t0 = Date.now();
    await page.click('#btn-plan');
    let worst = 0, polls = 0;
    while (!(await page.evaluate(() => document.getElementById('status').dataset.status))) {
      const t = Date.now();
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
      worst = Math.max(worst, Date.now() - t);
      polls++;
      await page.waitForTimeout(50);
    }
    const status = await page.evaluate(() => document.getElementById('status').dataset.status);
    console.log(`     (${Date.now() - t0} ms to the result, ${polls} polls while planning, worst frame wait ${worst} ms)`);
    check(status === 'found', `status ${status}`);
    check(worst < 1000, `the page froze for ${worst} ms`);
    // Plan and cancel in one task, so that a fast machine cannot finish the plan in between.
    const busyShown = await page.evaluate(() => {
      document.getElementById('btn-plan').click();
      const shown = !document.getElementById('busy').hidden;
      document.getElementById('btn-cancel').click();
      return shown;
    });
    check(busyShown, 'no busy banner while planning');
    await page.waitForFunction(() => /cancelled/.test(document.getElementById('status').textContent));
    check(!(await page.isVisible('#busy')), 'the busy banner stayed after Cancel');
    check(!(await page.isDisabled('#btn-plan')), 'Plan is not available again after Cancel');
    await page.fill('#p-samples', '200');
    await page.fill('#p-step', '5');
  });

  await test('works at phone width (390 px)', async () => {
    const phone = await browser.newContext({ viewport: PHONE, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
    const p = await openPage(phone, server.url, 'phone');
    const status = await planAndWait(p);
    check(status === 'found', `status ${status}`);
    const overflow = await p.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(overflow <= 0, `the page is ${overflow} px wider than the phone`);
    await p.waitForTimeout(3000);
    await p.evaluate(() => window.scrollTo(0, 0));
    await p.screenshot({ path: join(SHOTS, 'bppt-phone.png') });
    await p.screenshot({ path: join(SHOTS, 'bppt-phone-full.png'), fullPage: true });
    const canvas = await p.locator('#map-canvas').boundingBox(), planBtn = await p.locator('#btn-plan').boundingBox();
    check(planBtn.y - (canvas.y + canvas.height) < 260, `Plan is ${Math.round(planBtn.y - canvas.y - canvas.height)} px below the map`);
    await phone.close();
  });

  await test('phone with touch: a swipe on the map scrolls the page and draws nothing; Edit map on, a drag draws', async () => {
    const phone = await browser.newContext({ viewport: PHONE, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
    const p = await openPage(phone, server.url, 'phone-touch');
    const n0 = await buildings(p);
    check((await p.getAttribute('#btn-draw', 'aria-pressed')) === 'false', 'Edit map is on by default on a touch screen');
    const box = await p.locator('#map-canvas').boundingBox();
    // A swipe that drifts sideways, as a thumb does.
    const from = [box.x + box.width * 0.5, box.y + box.height * 0.8];
    await touchDrag(p, from, [from[0] + 60, from[1] - 300]);
    await p.waitForTimeout(400);
    const y = await p.evaluate(() => window.scrollY);
    check(y > 100, `a swipe on the map scrolled the page by ${y} px`);
    check(await buildings(p) === n0, 'the swipe drew a building');
    check(/found/.test(await p.getAttribute('#status', 'data-status') || ''), 'the swipe wiped the plan');
    await p.evaluate(() => window.scrollTo(0, 0));
    await p.click('#btn-draw');
    check((await p.getAttribute('#btn-draw', 'aria-pressed')) === 'true', 'Edit map did not switch on');
    const b = await p.locator('#map-canvas').boundingBox();
    await touchDrag(p, [b.x + b.width * 0.05, b.y + b.height * 0.9], [b.x + b.width * 0.2, b.y + b.height * 0.97]);
    await p.waitForFunction((n) => Number(/(\d+) building/.exec(document.getElementById('map-size').textContent)[1]) === n + 1, n0);
    await p.screenshot({ path: join(SHOTS, 'bppt-phone-edit.png') });
    await phone.close();
  });

  await test('loads a photo of ones own and scales it by the area width', async () => {
    const h0 = await canvasHash(page);
    await page.setInputFiles('#file-photo', join(tmp, 'photo.png'));
    await page.waitForFunction(() => /Photo loaded/.test(document.getElementById('notice').textContent));
    await page.waitForTimeout(300);
    check((await mapDims(page)).height === 125, `an 800 x 500 photo over 200 m should make the area 125 m deep, got ${(await mapDims(page)).height}`);
    check(await canvasHash(page) !== h0, 'the photo did not change the canvas');
    await page.fill('#m-width', '320');
    await page.press('#m-width', 'Enter');
    await page.locator('#m-width').blur();
    await page.waitForFunction(() => Number(document.getElementById('m-height').value) === 200);
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-own-photo.png') });
    await page.click('#btn-undo');
    await page.click('#btn-undo');
    check((await mapDims(page)).width === 200, 'undo did not remove the photo scaling');
  });

  await test('sets the scale with two clicks on a known distance', async () => {
    const w0 = (await mapDims(page)).width;
    await page.click('#btn-measure');
    for (const x of [20, 70]) {
      const [px, py] = await screenAt(page, x, 100);
      await page.mouse.click(px, py);
    }
    await page.waitForSelector('#measure-m');
    const shown = Number(await page.inputValue('#measure-m'));
    check(Math.abs(shown - 50) < 1, `the two clicks should be about 50 m apart, shown ${shown}`);
    await page.fill('#measure-m', String(shown * 2));
    await page.click('#measure-apply');
    const w1 = (await mapDims(page)).width;
    check(Math.abs(w1 - 2 * w0) < 0.5, `the area should double from ${w0} m, is ${w1} m`);
    await page.click('#btn-undo');
    check((await mapDims(page)).width === w0, 'undo did not restore the scale');
  });

  await test('keyboard: ] selects a building, arrows move it, Escape deselects', async () => {
    await page.locator('#map-canvas').focus();
    await page.keyboard.press(']');
    check(await page.isVisible('#sel-panel'), '] did not select a building');
    const x0 = Number(await inputValue(page, 'o-x'));
    await page.locator('#map-canvas').focus();
    await page.keyboard.press('Shift+ArrowRight');
    check(Math.abs(Number(await inputValue(page, 'o-x')) - (x0 + 10)) < 1e-6, 'Shift+→ did not move the building 10 m east');
    await page.keyboard.press('Control+z');
    await page.keyboard.press('Escape');
    check(!(await page.isVisible('#sel-panel')), 'Escape did not deselect');
  });

  await test('a collection map with a photo beside it shows the photo (relative image URL)', async () => {
    await page.selectOption('#map-select', '../fixtures/photo-map.json');
    await page.waitForFunction(() => /Fixture photo map/.test(document.getElementById('map-name').textContent));
    await page.waitForTimeout(400);
    const [r, g] = await page.evaluate(() => {
      const c = document.getElementById('map-canvas');
      return Array.from(c.getContext('2d').getImageData(Math.round(c.width * 0.5), Math.round(c.height * 0.08), 1, 1).data);
    });
    check(g > r + 20, `the photo's green park is not drawn (pixel r=${r}, g=${g})`);
    // The default method (the paper's as printed rarely crosses this block grid).
    await page.selectOption('#p-mode', 'certified');
    const status = await planAndWait(page);
    check(status === 'found', `status ${status}`);
    await page.waitForTimeout(4500);
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-photo-map.png') });
  });

  await test('certified mode with sub-area positions plans and animates its roadmap', async () => {
    await page.selectOption('#map-select', 'paper-area-2.json');
    await page.waitForFunction(() => /Paper area 2/.test(document.getElementById('map-name').textContent));
    await page.selectOption('#p-mode', 'certified');
    await page.fill('#p-subarea', '20');
    const status = await planAndWait(page);
    check(status === 'found', `status ${status}: ${await page.textContent('#message')}`);
    let sawRoadmap = false, sawSub = false;
    const max = Number(await page.getAttribute('#scrub', 'max'));
    for (let i = 0; i <= max; i++) {
      await page.locator('#scrub').fill(String(i));
      const c = await page.textContent('#caption');
      if (/a roadmap over/.test(c)) await page.screenshot({ path: join(SHOTS, 'bppt-desktop-roadmap.png') });
      sawRoadmap ||= /roadmap/.test(c);
      sawSub ||= /sub-area/.test(c);
    }
    check(sawRoadmap && sawSub, `stages lack the roadmap (${sawRoadmap}) or the sub-areas (${sawSub})`);
    await page.locator('#scrub').fill('2');
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-subareas.png') });
    await page.locator('#scrub').fill(String(max - 1));
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-certified.png') });
    await page.selectOption('#p-mode', 'paper');
    await page.fill('#p-subarea', '0');
  });

  await test('the PRM and RRT baselines are methods: they plan and animate their graph growing', async () => {
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
    for (const [mode, words] of [['prm', /PRM, eq\. \(1\)/], ['rrt', /RRT, eq\. \(2\)/], ['rrt_connect', /RRT-Connect, eq\. \(2\)/]]) {
      await page.selectOption('#p-mode', mode);
      check(await page.isHidden('#p-degree'), `${mode}: the degree is shown though the method has none`);
      const status = await planAndWait(page);
      check(status === 'found', `${mode}: status ${status}: ${await page.textContent('#message')}`);
      const max = Number(await page.getAttribute('#scrub', 'max'));
      let grow = -1;
      for (let i = 0; i <= max && grow < 0; i++) {
        await page.locator('#scrub').fill(String(i));
        if (words.test(await page.textContent('#caption'))) grow = i;
      }
      check(grow >= 0, `${mode}: no stage shows the graph growing`);
      await page.locator('#scrub').fill(String(grow + 1));
      await page.screenshot({ path: join(SHOTS, `bppt-desktop-${mode}.png`) });
    }
    await page.selectOption('#p-mode', 'paper');
  });

  await test('a fly() trajectory drives the flight stage (synthetic circle, radius v/u)', async () => {
    const out = await page.evaluate(async () => {
      const { trajectoryFlight } = await import('./js/flight.js');
      const { buildStages } = await import('./js/animation.js');
      const v = 10, u = 0.5, dt = 0.1, rows = 63;
      const tr = new Float64Array(rows * 5);
      for (let i = 0; i < rows; i++) {
        const t = i * dt, psi = u * t;
        tr.set([t, (v / u) * Math.sin(psi), (v / u) * (1 - Math.cos(psi)), psi, u], i * 5);
      }
      const flight = trajectoryFlight({ trajectory: tr, duration_s: (rows - 1) * dt, max_cross_track: 0.25 }, v, u);
      const mid = flight.at(0.5);
      const curve = new Float64Array([0, 0, 10, 0]);
      const trace = { samples: new Float64Array(4), free: new Uint8Array([1, 1]), sample_origin: new Int32Array(0), subareas: new Float64Array(0),
        chain: curve, roadmap_edges: new Float64Array(0), shortcut: new Float64Array(0), fits: [], curve };
      const result = { status: 'found', trace, stats: { free_samples: 2, length: 10, check_points: 3, continuous_clear: true, roadmap_edges: 0 } };
      const stages = buildStages(result, { step: 5, mode: 'paper', degree: 3 }, flight);
      const fly = stages[stages.length - 1];
      const { drawPlots } = await import('./js/results.js');
      drawPlots({ turn: flight.turnRate() }, { t: 3.1 });
      const plotsShown = !document.getElementById('plot-turn-fig').hidden && !document.getElementById('plot-heading-fig').hidden;
      return { plotsShown, radius: Math.hypot(mid.x, mid.y - v / u), t: mid.t, trail: flight.trail(0.5).length, caption: fly.caption, scene: Object.keys(fly.scene(0.5)) };
    });
    check(Math.abs(out.radius - 20) < 0.05, `the interpolated UAV should stay on the r = v/u = 20 m circle, r = ${out.radius}`);
    check(Math.abs(out.t - 3.1) < 1e-9, `halfway through 6.2 s should be t = 3.1 s, got ${out.t}`);
    check(out.trail > 2 && /eq\. \(10\) trajectory/.test(out.caption) && /0\.25 m/.test(out.caption), `caption: ${out.caption}`);
    check(out.scene.includes('uav') && out.scene.includes('trail'), 'the flight scene lacks the UAV or its trail');
    check(out.plotsShown, 'the heading and turn-rate plots are not shown for a trajectory');
  });

  await test('imports GeoJSON footprints and a Moving AI grid; a broken grid changes nothing', async () => {
    const geo = { type: 'FeatureCollection', features: [
      { type: 'Feature', properties: { height: 12 }, geometry: { type: 'Polygon', coordinates: [[[24.9400, 60.1700], [24.9405, 60.1700], [24.9405, 60.1703], [24.9400, 60.1703], [24.9400, 60.1700]]] } },
      { type: 'Feature', properties: { 'building:levels': 4 }, geometry: { type: 'Polygon', coordinates: [[[24.9410, 60.1705], [24.9414, 60.1705], [24.9414, 60.1708], [24.9410, 60.1708], [24.9410, 60.1705]]] } },
    ] };
    const geoFile = join(tmp, 'two-buildings.geojson');
    await writeFile(geoFile, JSON.stringify(geo));
    await page.setInputFiles('#file-import', geoFile);
    await page.waitForFunction(() => /2 buildings/.test(document.getElementById('map-size').textContent));
    const grid = join(tmp, 'tiny.map');
    await writeFile(grid, 'type octile\nheight 4\nwidth 6\nmap\n......\n.@@...\n.@@.@.\n......\n');
    await page.setInputFiles('#file-import', grid);
    await page.waitForFunction(() => /\b[1-3] buildings?\b/.test(document.getElementById('map-size').textContent) && /6 × 4/.test(document.getElementById('map-size').textContent));
    const before = await page.textContent('#map-size');
    const broken = join(tmp, 'broken.map');
    await writeFile(broken, 'type octile\nheight 4\nwidth 6\nmap\n......\n');
    await page.setInputFiles('#file-import', broken);
    await page.waitForFunction(() => /not changed/.test(document.getElementById('notice').textContent));
    check((await page.textContent('#map-size')) === before, 'a broken grid file changed the map');
  });

  await test('a plan that climbs over a building exports a mission and a flight that climb over it', async () => {
    await page.selectOption('#map-select', '../fixtures/over.json');
    await page.waitForFunction(() => /fly over/.test(document.getElementById('map-name').textContent));
    await page.selectOption('#p-mode', 'certified');
    await page.selectOption('#p-vehicle', 'multirotor');
    check(await planAndWait(page) === 'found', 'no plan over the block');
    await page.waitForSelector('#path-export:not([hidden])');
    await page.waitForFunction(() => document.querySelectorAll('#mission-notes li').length > 0);
    const notes = await page.$$eval('#mission-notes li', (li) => li.map((l) => l.textContent));
    check(notes.some((n) => /^Climbs over 1 building/.test(n)), `the mission notes do not say it climbs: ${notes.join(' | ')}`);
    const [download] = await Promise.all([
      page.waitForEvent('download'),
      page.click('#path-export button[data-format="wpl"]'),
    ]);
    const wpl = await readFile(await download.path(), 'utf8');
    const alts = wpl.trim().split('\n').slice(2).map((l) => l.split('\t')).filter((f) => f[3] === '16').map((f) => Number(f[10]));
    check(Math.max(...alts) >= 45, `the mission's waypoints do not climb over the 40 m block: ${alts}`);
    // The CSV flies the height profile the page passed: its h column climbs over the block.
    const [flown] = await Promise.all([
      page.waitForEvent('download'),
      page.click('#path-export button[data-format="csv"]'),
    ]);
    const rows = (await readFile(await flown.path(), 'utf8')).trim().split('\n');
    const col = rows[0].split(',').indexOf('h');
    check(col >= 0, `the CSV has no h column: ${rows[0]}`);
    const hs = rows.slice(1).map((r) => Number(r.split(',')[col]));
    check(Math.max(...hs) >= 45 && Math.abs(hs[0] - 20) < 1e-3, `the CSV's flight does not climb over the block from 20 m: ${Math.min(...hs)} to ${Math.max(...hs)}`);
  });

  await test('exports a found path on the Atlanta map as a QGroundControl mission', async () => {
    await page.selectOption('#map-select', 'atlanta.json');
    await page.waitForFunction(() => /Atlanta/.test(document.getElementById('map-name').textContent));
    await page.selectOption('#p-mode', 'certified');
    await page.fill('#p-seed', '1');
    const status = await planAndWait(page);
    check(status === 'found', `Atlanta planned ${status}`);
    await page.waitForSelector('#path-export:not([hidden])');
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#path-export button[data-format="plan"]')]);
    const file = join(tmp, dl.suggestedFilename());
    await dl.saveAs(file);
    const plan = JSON.parse(await readFile(file, 'utf8'));
    const items = plan.mission?.items ?? [];
    check(plan.fileType === 'Plan' && items.length >= 3, 'not a QGC plan with a mission');
    const [takeoff, speed, last] = [items[0], items[1], items[items.length - 1]];
    check(takeoff.command === 22 && takeoff.frame === 3 && takeoff.params[6] === 30 && Math.abs(takeoff.params[4] - 33.637) < 0.01 && Math.abs(takeoff.params[5] + 84.479) < 0.01, `no takeoff to 30 m at Atlanta: ${JSON.stringify(takeoff.params)}`);
    check(speed.command === 178 && speed.params[1] > 0 && speed.params[1] <= 5 && plan.mission.hoverSpeed === 5, `no DO_CHANGE_SPEED within the page's 5 m/s: ${JSON.stringify(speed.params)}`);
    check(items.filter((it) => it.command === 178).every((it) => it.params[1] > 0 && it.params[1] <= 5), 'a speed change above cruise');
    check(last.command === 21, `the mission does not land: ${last.command}`);
    const fence = plan.geoFence?.polygons ?? [];
    check(fence.length > 0 && fence.reduce((n, p) => n + p.polygon.length, 0) <= 64, 'the fence is missing or over the 64-vertex budget');
    const notes = await page.textContent('#mission-notes');
    check(/Takes off/.test(notes) && /Lands at the goal/.test(notes) && /Geofence/.test(notes), `the panel does not say what the autopilot will do: ${notes}`);
    // The choices reach the mission and the sentences; the mission flies the vehicle planned
    // for (a fixed wing here: its 12 m/s cruise, never below its 9 m/s stall margin).
    await page.selectOption('#p-vehicle', 'fixed-wing');
    check(await page.inputValue('#p-speed') === '12' && await page.inputValue('#p-vmin') === '9', 'the fixed wing preset did not fill its limits');
    check(await settled(page) === 'found', `no fixed-wing plan on Atlanta: ${await page.textContent('#status')}`);
    await page.selectOption('#mission-end', 'loiter');
    await page.selectOption('#mission-yaw', 'heading');
    await page.fill('#mission-fence', '8');
    await page.dispatchEvent('#mission-fence', 'change');
    await page.waitForFunction(() => /Circles the goal/.test(document.getElementById('mission-notes').textContent));
    const said = await page.textContent('#mission-notes');
    check(/airspeed/.test(said) && /cruiseSpeed/.test(said) && /of 8 vertices|fence vertex|No geofence/.test(said), `the sentences do not follow the choices: ${said}`);
    const [dl2] = await Promise.all([page.waitForEvent('download'), page.click('#path-export button[data-format="plan"]')]);
    const file2 = join(tmp, `fw-${dl2.suggestedFilename()}`);
    await dl2.saveAs(file2);
    const fw = JSON.parse(await readFile(file2, 'utf8'));
    const fwItems = fw.mission.items;
    check(fw.mission.vehicleType === 1 && fw.mission.cruiseSpeed === 12 && fwItems[fwItems.length - 1].command === 17, 'the fixed-wing loiter choice is not in the .plan');
    check(fwItems.filter((it) => it.command === 178).every((it) => it.params[0] === 0 && it.params[1] >= 9 && it.params[1] <= 12), 'a fixed-wing speed change off airspeed or outside 9..12 m/s');
    check(fwItems.every((it) => it.frame !== 3 || typeof it.params[3] === 'number'), 'yaw is not the heading everywhere');
    check(fw.geoFence.polygons.reduce((n, p) => n + p.polygon.length, 0) <= 8, 'the fence is over the chosen 8 vertices');
    const [wdl] = await Promise.all([page.waitForEvent('download'), page.click('#path-export button[data-format="wpl"]')]);
    const wfile = join(tmp, wdl.suggestedFilename());
    await wdl.saveAs(wfile);
    const rows = (await readFile(wfile, 'utf8')).trim().split('\n');
    check(rows[0] === 'QGC WPL 110' && rows.length === fwItems.length + 2 && rows[rows.length - 1].split('\t')[3] === '17', 'the WPL does not hold the same items');
    for (const [id, v] of [['#mission-end', 'land'], ['#mission-yaw', 'unchanged']]) await page.selectOption(id, v);
    await page.selectOption('#p-vehicle', 'multirotor');
    check(await settled(page) === 'found', 'no multirotor plan on Atlanta again');
    await page.fill('#mission-fence', '64');
    await page.dispatchEvent('#mission-fence', 'change');
    const [shot] = await Promise.all([page.waitForEvent('download'), page.click('#path-export button[data-format="png"]')]);
    const png = join(tmp, shot.suggestedFilename());
    await shot.saveAs(png);
    const head = (await readFile(png)).subarray(0, 8);
    check(head.equals(Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a])), 'the view export is not a PNG');
    const [svg] = await Promise.all([page.waitForEvent('download'), page.click('#path-export button[data-format="svg"]')]);
    const svgFile = join(tmp, svg.suggestedFilename());
    await svg.saveAs(svgFile);
    check(/<svg[\s\S]*<\/svg>\s*$/.test(await readFile(svgFile, 'utf8')), 'the SVG export is not an SVG document');
  });

  await test('the real eq. (10) flight of a paper curve: too fast is explained with a speed to try; slow enough flies clear', async () => {
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
    // The paper's method knows nothing of the turn limit, so its curve can be too tight to fly.
    await page.selectOption('#p-mode', 'paper');
    // Eq. (10) as printed: one speed, so a tight curve is flown wide (a multirotor would slow).
    await page.selectOption('#p-vehicle', 'constant');
    await page.fill('#p-samples', '200');
    await page.fill('#p-step', '5');
    // The lesson's run (eq. (4), degree 7, seed 121): as printed, Step 5's walk may double
    // back and turn almost in place (seed 6 needs a radius of 16 cm), no speed to advise.
    await page.selectOption('#p-criterion', 'closer_of_two');
    await page.selectOption('#p-degree', '7');
    await page.fill('#p-seed', '121');
    await page.fill('#p-speed', '10');
    await page.fill('#p-turn', '0.5');
    check(await planAndWait(page) === 'found', 'paper plan on paper area 1 not found');
    let msg = await page.textContent('#message');
    check(/too tight for the UAV at 10\.0 m\/s/.test(msg), `no too-tight explanation at 10 m/s: ${msg}`);
    const speed = Number(/at most ([0-9.]+) m\/s/.exec(msg)?.[1]);
    check(speed > 0 && speed < 10, `no speed to try in: ${msg}`);
    await page.fill('#p-speed', String(Math.max(0.1, Math.floor(speed * 10) / 10)));
    check(await planAndWait(page) === 'found', 'replanning at the suggested speed failed');
    const stats = await page.textContent('#stats');
    check(/Curve flyable at this speed\s*yes/.test(stats), `not flyable at the suggested speed: ${stats}`);
    check(/Flown clear of buildings\s*yes/.test(stats), `the flight at the suggested speed hits a building: ${stats}`);
    const max = Number(await page.getAttribute('#scrub', 'max'));
    await page.locator('#scrub').fill(String(max));
    await page.waitForTimeout(300);
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-flight.png') });
    // A curve that doubles back gets no speed to try, but says why.
    await page.selectOption('#p-criterion', 'nearest');
    await page.selectOption('#p-degree', '3');
    // Seed 6: clear between its check points, with a turn of 16 cm radius.
    await page.fill('#p-seed', '6');
    await page.fill('#p-speed', '10');
    check(await planAndWait(page) === 'found', 'paper plan on paper area 1 at seed 6 not found');
    msg = await page.textContent('#message');
    check(/radius of [0-9.e-]+ m: only [0-9.e-]+ m\/s or less/.test(msg) && !/Try a speed/.test(msg), `a turn in place gets a speed to try: ${msg}`);
    await page.fill('#p-speed', '5');
    await page.fill('#p-turn', '1');
    await page.selectOption('#p-vehicle', 'multirotor');
  });

  await test('the paper mode runs the method as printed; the project\'s readings are options its caption names, and a link keeps them', async () => {
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
    await page.selectOption('#p-mode', 'paper');
    await page.selectOption('#p-criterion', 'nearest');
    await page.selectOption('#p-degree', '3');
    await page.fill('#p-samples', '200');
    await page.fill('#p-step', '5');
    await page.fill('#p-seed', '2');
    check(await page.isVisible('#p-readings'), 'the paper mode shows no readings');
    check(await page.inputValue('#p-readings') === 'none', 'the readings are not off by default');
    // The chain Step 5 drew, from its caption.
    const chain = async () => {
      const max = Number(await page.getAttribute('#scrub', 'max'));
      for (let i = 0; i <= max; i++) {
        await page.locator('#scrub').fill(String(i));
        const c = await page.textContent('#caption');
        const m = /Step 5 · a chain of ([0-9,]+) positions?/.exec(c);
        if (m) return { n: Number(m[1].replace(',', '')), caption: c };
      }
      return { n: NaN, caption: '' };
    };
    check(await planAndWait(page) === 'found', 'no plan as printed');
    const printed = await chain();
    check(/as printed: the chain may step away from the goal/.test(printed.caption), `the caption does not say as printed: ${printed.caption}`);
    await page.selectOption('#p-readings', 'progress');
    check(await planAndWait(page) === 'found', 'no plan with the progress reading');
    const progress = await chain();
    check(/progress reading, ours/.test(progress.caption), `the caption does not name the reading: ${progress.caption}`);
    // The CLI: 2 and 3 times shorter chains at Fig. 4's settings; on this seed, shorter at all.
    check(progress.n < printed.n, `the progress reading's chain (${progress.n}) is not shorter than as printed (${printed.n})`);
    await page.evaluate(() => { document.getElementById('notice').hidden = true; document.getElementById('notice').innerHTML = ''; });
    await page.click('#btn-share');
    await page.waitForSelector('.share-url');
    const url = await page.inputValue('.share-url');
    const other = await browser.newContext({ viewport: DESKTOP });
    const p2 = await openPage(other, url, 'shared-readings');
    await settled(p2);
    check(await p2.inputValue('#p-readings') === 'progress', 'the link lost the reading');
    await other.close();
    await page.click('#notice button');
    console.log(`     (seed 2 chain: ${printed.n} positions as printed, ${progress.n} with progress)`);
    await page.selectOption('#p-readings', 'none');
    await page.fill('#p-seed', '1');
  });

  await test('not flyable, shown plainly: a narrow L corridor at 20 m/s says where and how fast, and "fly at" flies it', async () => {
    const fc = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(fc, server.url, 'not-flyable');
    // A first visit opens the lesson (paper method, 2 m/s): this test is of the defaults, for
    // the constant-speed vehicle of eq. (10) (a multirotor slows for the corner instead).
    await p.selectOption('#p-mode', 'certified');
    await p.selectOption('#p-vehicle', 'constant');
    await p.fill('#p-speed', '5');
    await p.selectOption('#map-select', '../fixtures/l-corridor.json');
    await p.waitForFunction(() => /L corridor/.test(document.getElementById('map-name').textContent));
    await settled(p);
    const plain = await canvasHash(p);
    const maxStage = Number(await p.getAttribute('#scrub', 'max'));
    await p.locator('#scrub').fill(String(maxStage));
    check(await colourCount(p, TIGHT_RGB) === 0, 'a tight ring is drawn at the flyable default speed');
    await p.fill('#p-speed', '20');
    await p.waitForFunction(() => document.getElementById('status').dataset.status === 'not_flyable', null, { timeout: 30000 });
    check(await settled(p) === 'not_flyable', 'the settled plan at 20 m/s is not not_flyable');
    const status = await p.textContent('#status');
    check(/Not flyable at 20\.0 m\/s/.test(status), `status line: ${status}`);
    const msg = await p.textContent('#message');
    check(/Not flyable at 20\.0 m\/s with a turn rate of 1\.00 rad\/s: too tight near \(\d+\.\d, \d+\.\d\)/.test(msg), `no where in: ${msg}`);
    check(/turn radius \d+(\.\d)? m/.test(msg), `no how tight in: ${msg}`);
    const stats = await p.textContent('#stats');
    const v = Number(/Highest flyable speed\s*([0-9.]+) m\/s/.exec(stats)?.[1]);
    check(v > 0 && v < 20, `no highest flyable speed in the stats: ${stats}`);
    const button = await p.textContent('#btn-fly-at');
    const offered = Number(/Fly at ([0-9.]+) m\/s/.exec(button)?.[1]);
    check(offered > 0 && offered <= v && v - offered < 0.1 + 1e-9, `the button offers ${offered} m/s for a highest speed of ${v}`);
    // The map shows the slower curve and the ring at stats.tight_at on the final stage.
    const max = Number(await p.getAttribute('#scrub', 'max'));
    await p.locator('#scrub').fill(String(max));
    check(/Not flyable/.test(await p.textContent('#caption')), `the last stage is: ${await p.textContent('#caption')}`);
    const ring = await colourCount(p, TIGHT_RGB, 100);
    await p.screenshot({ path: join(SHOTS, 'bppt-desktop-not-flyable.png') });
    check(ring > 100, `no ring at stats.tight_at (${ring} pixels of its colour; ${await p.textContent('#caption')})`);
    check(await canvasHash(p) !== plain, 'the canvas did not change');
    await p.click('#btn-fly-at');
    check(Number(await p.inputValue('#p-speed')) === offered, '"Fly at" did not set the speed');
    await p.waitForFunction(() => document.getElementById('status').dataset.status && document.getElementById('status').dataset.status !== 'not_flyable' && !/Replanning/.test(document.getElementById('status').textContent), null, { timeout: 30000 });
    check(await settled(p) === 'found', `at ${offered} m/s: ${await p.textContent('#status')}`);
    check(/Flyable at this speed\s*yes/.test(await p.textContent('#stats')), 'the plan at the offered speed is not flyable');
    await fc.close();
  });

  await test('the heading search: a goal tucked beside a corner is flown, and the stats say the heading search found it', async () => {
    const fc = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(fc, server.url, 'heading-search');
    // A first visit opens the lesson (paper method, 2 m/s): this test is of the defaults, for
    // the constant-speed vehicle (a multirotor takes the corner slower, without the search).
    await p.selectOption('#p-mode', 'certified');
    await p.selectOption('#p-vehicle', 'constant');
    await p.fill('#p-speed', '5');
    // The defaults' cubic (the lesson's degree 7 is smooth enough to need no search here).
    await p.selectOption('#p-degree', '3');
    await p.selectOption('#map-select', '../fixtures/pocket.json');
    await p.waitForFunction(() => /tucked/.test(document.getElementById('map-name').textContent));
    check(await settled(p) === 'found', `status: ${await p.textContent('#status')}`);
    const stats = await p.textContent('#stats');
    check(/Heading search\s*[0-9,]+ poses/.test(stats), `no heading search in the stats: ${stats}`);
    check(/Flyable at this speed\s*yes/.test(stats), `not flyable: ${stats}`);
    const max = Number(await p.getAttribute('#scrub', 'max'));
    await p.locator('#scrub').fill(String(max));
    await p.screenshot({ path: join(SHOTS, 'bppt-desktop-heading-search.png') });
    await fc.close();
  });

  await test('eq. (8) in the flight panel: speed and height plotted over time, converging to their commands', async () => {
    await page.selectOption('#map-select', 'paper-area-1.json');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
    await page.selectOption('#p-mode', 'certified');
    // The paper's eq. (8) autopilot holds one commanded speed: the constant-speed vehicle.
    await page.selectOption('#p-vehicle', 'constant');
    await page.fill('#p-speed', '5');
    await page.fill('#p-turn', '1');
    await page.selectOption('#p-model', 'eq8');
    check(await settled(page) === 'found', 'no plan to fly');
    await page.waitForSelector('#plot-speed-fig:not([hidden])');
    check(await page.isVisible('#plot-alt-fig'), 'no height plot');
    const stats = await page.textContent('#stats');
    // 0.8 of 5 m/s and 5 m below paper area 1's 20 m, brought to 5 m/s and 20 m.
    const sp = /Speed start → end\s*4\.00 → ([0-9.]+) m\/s \(commanded 5\.0\)/.exec(stats);
    const ht = /Height start → end\s*15\.0 → ([0-9.]+) m \(commanded 20\.0\)/.exec(stats);
    check(sp && Math.abs(Number(sp[1]) - 5) < 0.05, `speed row: ${stats}`);
    check(ht && Math.abs(Number(ht[1]) - 20) < 0.05, `height row: ${stats}`);
    check(/eq\. \(8\)/.test(stats), 'the flight row does not name eq. (8)');
    const max = Number(await page.getAttribute('#scrub', 'max'));
    await page.locator('#scrub').fill(String(max));
    check(/eq\. \(8\) trajectory/.test(await page.textContent('#caption')), `flight caption: ${await page.textContent('#caption')}`);
    await page.locator('#plot-alt-fig').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(SHOTS, 'bppt-desktop-eq8.png'), fullPage: true });
    await page.selectOption('#p-model', 'eq10');
    await settled(page);
    check(!(await page.isVisible('#plot-speed-fig')), 'the speed plot stays for eq. (10)');
    await page.selectOption('#p-vehicle', 'multirotor');
    await settled(page);
  });

  await test('a multirotor slows where it must: the L corridor at 20 m/s is flown, the speed plot and the flight time show where and how long', async () => {
    const fc = await browser.newContext({ viewport: DESKTOP });
    const p = await openPage(fc, server.url, 'speed-profile');
    await p.selectOption('#p-mode', 'certified');
    await p.selectOption('#p-vehicle', 'multirotor');
    check(await p.inputValue('#p-vmin') === '0' && await p.inputValue('#p-accel') === '3' && await p.inputValue('#p-alat') === '4', 'the multirotor preset did not fill its limits');
    // The page's presets are the core's (the CLI's --vehicle kinds).
    const same = await p.evaluate(async () => {
      const core = (await import('/pkg/bppt.js'));
      await core.default();
      const { VEHICLES } = await import('/js/methods.js');
      const presets = core.vehicles();
      return VEHICLES.every((v) => Object.entries(v.limits).every(([k, x]) => Math.abs(presets[v.id][k] - x) < 1e-12));
    });
    check(same, 'the page\'s vehicle presets differ from the core\'s');
    await p.selectOption('#map-select', '../fixtures/l-corridor.json');
    await p.waitForFunction(() => /L corridor/.test(document.getElementById('map-name').textContent));
    await p.fill('#p-speed', '20');
    check(await settled(p) === 'found', `a multirotor at 20 m/s: ${await p.textContent('#status')}`);
    const stats = await p.textContent('#stats');
    const planned = Number(/Planned flight time\s*([0-9.]+) s at up to 20\.0 m\/s/.exec(stats)?.[1]);
    const length = Number(/Length\s*([0-9.]+) m/.exec(stats)?.[1]);
    // From a hover to a hover, slower at the corner: more than length / v_max, and the ramps
    // alone (v_max² / a_max = 133 m of 20 m/s) are longer than the corridor: it never cruises.
    check(planned > length / 20 && planned > 2 * Math.sqrt(length / 3) * 0.999, `planned ${planned} s for ${length} m`);
    check(/Where it slows\s*\d+ corners?, down to [0-9.]+ m\/s \((turn rate|lateral acceleration)\)/.test(stats), `no where it slows: ${stats}`);
    const flown = Number(/Flown in\s*([0-9.]+) s along the planned speed/.exec(stats)?.[1]);
    check(Math.abs(flown - planned) <= 0.05 * planned + 0.5, `flown in ${flown} s against the planned ${planned} s`);
    check(await p.isVisible('#plot-vprof-fig'), 'no speed plot along the path');
    const max = Number(await p.getAttribute('#scrub', 'max'));
    await p.locator('#scrub').fill(String(max));
    check(/along the planned speed \(up to 20\.0 m\/s, slower where it turns tight\)/.test(await p.textContent('#caption')), `flight caption: ${await p.textContent('#caption')}`);
    await p.locator('#plot-vprof-fig').scrollIntoViewIfNeeded();
    await p.screenshot({ path: join(SHOTS, 'bppt-desktop-speed-profile.png'), fullPage: true });
    // The constant-speed vehicle, one choice away, cannot fly that corner at 20 m/s.
    await p.selectOption('#p-vehicle', 'constant');
    await p.fill('#p-speed', '20');
    check(await settled(p) === 'not_flyable', `eq. (10) at 20 m/s: ${await p.textContent('#status')}`);
    await fc.close();
  });

  await test('no console errors and no page errors', async () => {
    check(problems.length === 0, problems.join('; '));
  });

  await browser.close();
  await server.close();
  const failed = results.filter((r) => !r.ok).length;
  console.log(`\n${results.length - failed} passed, ${failed} failed; screenshots in ${SHOTS}/bppt-*.png`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => { console.error(e); process.exit(1); });
