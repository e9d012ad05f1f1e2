// Browser tests of issue 31 (the page as a lesson): the first screen, the layer switches, the
// bugs a class hits, and the drag latency on real cities (measured and reported, not asserted).
//   node tests/browser/lesson.mjs        (scripts/test-browser.sh runs it after run.mjs)
// Screenshots go to $SCREENSHOT_DIR (default /tmp): bppt-lesson-*.png.
import { chromium } from 'playwright-core';
import { readFile, writeFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { crc32, deflateSync } from 'node:zlib';
import { startServer, WWW } from './server.mjs';
import { CHROMIUM, ARGS, SHOTS, results, problems, check, test, openPage, settled, screenAt } from './harness.mjs';

const WIDE = { width: 1440, height: 900 };

async function pickMap(page, file, name) {
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.selectOption('#map-select', file);
  await page.waitForFunction((n) => new RegExp(n).test(document.getElementById('map-name').textContent), name);
  return settled(page);
}

/** Resolves after the page has drawn two more frames (a switch or a seek asks for one). */
const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

/** Pixels of `canvasId` within a few levels of `rgb` (once the frames asked for are drawn). */
async function colourCount(page, rgb, canvasId = 'map-canvas') {
  await frames(page);
  return page.evaluate(([[r, g, b], id]) => {
    const c = document.getElementById(id);
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i + 3] > 200 && Math.abs(d[i] - r) + Math.abs(d[i + 1] - g) + Math.abs(d[i + 2] - b) < 16) n++;
    return n;
  }, [rgb, canvasId]);
}

const hex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));

/** WCAG contrast ratio of two `rgb(...)` colours. */
function contrast(a, b) {
  const lum = (c) => {
    const [r, g, bl] = c.match(/\d+(\.\d+)?/g).slice(0, 3).map(Number).map((v) => {
      const s = v / 255;
      return s <= 0.03928 ? s / 12.92 : ((s + 0.055) / 1.055) ** 2.4;
    });
    return 0.2126 * r + 0.7152 * g + 0.0722 * bl;
  };
  const [x, y] = [lum(a), lum(b)].sort((p, q) => q - p);
  return (x + 0.05) / (y + 0.05);
}

/** A greyscale PNG `w` x `h`: black blocks (occupied) on white, 8 bits a pixel. */
function blocksPng(w, h) {
  const raw = Buffer.alloc((w + 1) * h, 255);
  for (let y = 0; y < h; y++) {
    raw[y * (w + 1)] = 0;
    for (let x = 0; x < w; x++) {
      const bx = Math.floor(x / 40), by = Math.floor(y / 40);
      if ((bx * 7 + by * 13) % 5 === 0 && x % 40 > 6 && y % 40 > 6) raw[y * (w + 1) + 1 + x] = 0;
    }
  }
  const chunk = (kind, data) => {
    const body = Buffer.concat([Buffer.from(kind, 'ascii'), data]);
    const len = Buffer.alloc(4); len.writeUInt32BE(data.length);
    const crc = Buffer.alloc(4); crc.writeUInt32BE(crc32(body));
    return Buffer.concat([len, body, crc]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(w, 0); ihdr.writeUInt32BE(h, 4); ihdr[8] = 8; ihdr[9] = 0;
  return Buffer.concat([Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk('IHDR', ihdr), chunk('IDAT', deflateSync(raw)), chunk('IEND', Buffer.alloc(0))]);
}

const quantile = (xs, q) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))];
};

/**
 * Drags building `k` of the shown map east by `moves` mouse moves, one every 16 ms as a hand
 * would, and times each move to the first frame that draws a current curve for that place of
 * the building or a later one (the page fires `bppt-drawn` with the drawn run's map).
 */
async function dragLatency(page, k, ob, moves = 40) {
  const from = await screenAt(page, ob.x + ob.w / 2, ob.y + ob.h / 2);
  await page.evaluate(() => {
    const c = document.getElementById('map-canvas');
    const stop = new AbortController();
    window.__lat = { moves: [], draws: [], stop, handler: [], long: [] };
    // The page's own work per move: from the first listener (window, capturing) to the last (the
    // canvas's, added after the editor's), and the main thread's long tasks meanwhile.
    let began = 0;
    window.addEventListener('pointermove', () => { began = performance.now(); }, { capture: true, signal: stop.signal });
    c.addEventListener('pointermove', (e) => {
      const x = Number(document.getElementById('o-x').value);
      if (e.buttons) { window.__lat.moves.push({ t: e.timeStamp, x }); window.__lat.handler.push(performance.now() - began); }
    }, { signal: stop.signal });
    const obs = new PerformanceObserver((list) => { for (const en of list.getEntries()) window.__lat.long.push(en.duration); });
    obs.observe({ type: 'longtask', buffered: false });
    stop.signal.addEventListener('abort', () => obs.disconnect());
    c.addEventListener('bppt-drawn', (e) => { window.__lat.draws.push({ t: performance.now(), ...e.detail }); }, { signal: stop.signal });
  });
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  for (let i = 1; i <= moves; i++) {
    await page.mouse.move(from[0] + 2 * i, from[1]);
    await page.waitForTimeout(16);
  }
  await page.waitForTimeout(1500);
  await page.mouse.up();
  const lat = await page.evaluate((i) => {
    const { moves: ms, draws, stop } = window.__lat;
    stop.abort();
    const out = [];
    for (const m of ms) {
      const d = draws.find((dr) => dr.t >= m.t && dr.map.obstacles[i].x >= m.x - 1e-9);
      if (d) out.push(d.t - m.t);
    }
    // Each plan once: the worker's time, and the page's from the reply to the frame drawn.
    const firsts = draws.filter((d, j) => j === 0 || d.shownAt !== draws[j - 1].shownAt);
    return { lat: out, moves: ms.length, draws: firsts.length, planMs: firsts.map((d) => d.planMs), pageMs: firsts.map((d) => d.t - d.shownAt), handler: window.__lat.handler, long: window.__lat.long };
  }, k);
  await settled(page);
  return lat;
}

async function main() {
  const tmp = await mkdtemp(join(tmpdir(), 'bppt-lesson-'));
  const server = await startServer({ mounts: { '/fixtures/': tmp } });
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
  const context = await browser.newContext({ viewport: WIDE, acceptDownloads: true });

  await test('the first screen plays the method on a map where the path bends: Steps 3 to 9 and the flight, once', async () => {
    const page = await openPage(context, server.url, 'first');
    check(/Paper area 1/.test(await page.textContent('#map-name')), `the first map is ${await page.textContent('#map-name')}`);
    check(await page.inputValue('#p-mode') === 'paper', 'the first screen is not the paper method');
    check(await page.getAttribute('#btn-play', 'aria-label') === 'Pause', 'the first screen is not playing');
    const seen = new Set();
    for (let i = 0; i < 200 && await page.getAttribute('#btn-play', 'aria-label') === 'Pause'; i++) {
      const m = /Step (\d)|Flight/.exec(await page.textContent('#caption'));
      if (m) seen.add(m[1] ?? 'fly');
      if (m?.[1] === '5' && !seen.has('shot')) { seen.add('shot'); await page.screenshot({ path: join(SHOTS, 'bppt-lesson-first-step5.png') }); }
      if (m?.[1] === '8' && !seen.has('shot8')) { seen.add('shot8'); await page.screenshot({ path: join(SHOTS, 'bppt-lesson-first-step8.png') }); }
      await page.waitForTimeout(100);
    }
    for (const s of ['3', '4', '5', '6', '7', '8', '9', 'fly']) check(seen.has(s), `the first screen never showed ${s === 'fly' ? 'the flight' : `Step ${s}`} (saw ${[...seen].join(', ')})`);
    check(/Flight/.test(await page.textContent('#caption')), `it stopped at: ${await page.textContent('#caption')}`);
    const stats = await page.textContent('#stats');
    const used = Number(/used by the path\s*([\d,]+)/.exec(stats)?.[1].replace(/,/g, ''));
    check(used > 2, `the path uses ${used} positions: a straight line`);
    check(/Tightest turn of the path\s*radius/.test(stats), `the path does not turn: ${stats}`);
    check(await page.evaluate(() => document.getElementById('status').className) === 'status status-found', `the first screen's result is ${await page.textContent('#status')}`);
    await page.screenshot({ path: join(SHOTS, 'bppt-lesson-first-flight.png') });
    await page.close();
  });

  await test('with reduced motion the first screen opens on the finished curve, still', async () => {
    const calm = await browser.newContext({ viewport: WIDE, reducedMotion: 'reduce' });
    const page = await openPage(calm, server.url, 'calm');
    await page.waitForTimeout(300);
    check(await page.getAttribute('#btn-play', 'aria-label') === 'Play', 'it plays although motion is reduced');
    check(/Step 9/.test(await page.textContent('#caption')), `it shows: ${await page.textContent('#caption')}`);
    await calm.close();
  });

  const page = await openPage(context, server.url, 'lesson');
  await settled(page);

  await test('layer switches: positions, chain, control polygon and removed points go off and on', async () => {
    // Each layer where it is drawn in full: the positions at Step 4, the chain at Step 5, the
    // control polygon and the removed points at Step 8.
    const max = Number(await page.getAttribute('#scrub', 'max'));
    const stageOf = async (step) => {
      for (let i = 0; i <= max; i++) {
        await page.locator('#scrub').fill(String(i));
        if (new RegExp(`Step ${step}`).test(await page.textContent('#caption'))) return i;
      }
      return -1;
    };
    const colours = [['4', 'positions', '#2b7de9'], ['5', 'chain', '#7c3aed'], ['8', 'polygon', '#0f9aa8'], ['8', 'removed', '#e5484d']];
    for (const [step, layer, colour] of colours) {
      check(await stageOf(step) >= 0, `no Step ${step} stage to look at`);
      if (layer === 'polygon') await page.screenshot({ path: join(SHOTS, 'bppt-lesson-layers-on.png') });
      const on = await colourCount(page, hex(colour));
      await page.uncheck(`[data-layer=${layer}]`);
      const off = await colourCount(page, hex(colour));
      if (layer === 'removed') await page.screenshot({ path: join(SHOTS, 'bppt-lesson-layers-removed-off.png') });
      await page.check(`[data-layer=${layer}]`);
      const back = await colourCount(page, hex(colour));
      check(on > 20 && off < on / 4 && back === on, `${layer} at Step ${step}: ${on} pixels on, ${off} off, ${back} back on`);
    }
  });

  await test('the current step chip keeps its label readable under the pointer', async () => {
    await page.hover('#steps li.current button');
    const c = await page.evaluate(() => {
      const li = document.querySelector('#steps li.current');
      return { bg: getComputedStyle(li).backgroundColor, btn: getComputedStyle(li.firstElementChild).backgroundColor, ink: getComputedStyle(li.querySelector('b')).color };
    });
    check(/rgba\(0, 0, 0, 0\)|transparent/.test(c.btn), `the chip's button is painted ${c.btn} under the pointer`);
    const ratio = contrast(c.ink, c.bg);
    check(ratio >= 4.5, `label ${c.ink} on ${c.bg}: contrast ${ratio.toFixed(2)}`);
    await page.mouse.move(0, 0);
  });

  await test('invalid Map-panel values are marked and clear "Path found"; the map value back plans again', async () => {
    const width = await page.inputValue('#m-width');
    await page.fill('#m-width', '-5');
    await page.press('#m-width', 'Tab');
    check(await page.getAttribute('#m-width', 'aria-invalid') === 'true', 'the width field is not marked');
    check(!/Path found/.test(await page.textContent('#status')), `the status still says: ${await page.textContent('#status')}`);
    check(/width must be above 0/.test(await page.textContent('#map-err')), `message: ${await page.textContent('#map-err')}`);
    await page.fill('#m-width', width);
    await page.press('#m-width', 'Tab');
    check(await settled(page) === 'found', 'no plan after the value was put back');
    check(await page.getAttribute('#m-width', 'aria-invalid') === null, 'the field is still marked');
  });

  await test('L = 0 is refused in the default (certified) mode, in words beside the field', async () => {
    await page.selectOption('#p-mode', 'certified');
    await page.fill('#p-samples', '0');
    check(/at least 1/.test(await page.textContent('#p-samples-err')), `message: ${await page.textContent('#p-samples-err')}`);
    check(await page.isDisabled('#btn-plan'), 'Plan is still enabled');
    await page.fill('#p-samples', '200');
    check(await settled(page) === 'found', 'no plan after L was put back');
  });

  await test('the stats speak a student\'s words; the implementation\'s numbers sit behind a toggle', async () => {
    const plain = await page.textContent('#stats > dl');
    for (const word of ['Densification', 'Heading search', 'Sharp corners', 'Iterations', 'curvature']) check(!plain.includes(word), `the first table says "${word}": ${plain}`);
    check(/Random positions drawn/.test(plain) && /Length/.test(plain), `plain table: ${plain}`);
    check(await page.isHidden('#stats details dl'), 'the implementation\'s numbers are open by default');
    await page.click('#stats details summary');
    check(/Roadmap edges tested/.test(await page.textContent('#stats details')), 'no implementation numbers in the toggle');
    await page.click('#stats details summary');
  });

  await test('errors read in plain words: a file that is not JSON, a file that is not a PNG', async () => {
    await page.setInputFiles('#file-import', { name: 'notes.json', mimeType: 'application/json', buffer: Buffer.from('hello, class') });
    await page.waitForFunction(() => /import notes\.json/.test(document.getElementById('notice').textContent));
    let text = await page.textContent('#notice');
    check(!/expected value/.test(text) && /not JSON text/.test(text) && /line 1, column 1/.test(text) && /not changed/.test(text), `message: ${text}`);
    await page.setInputFiles('#file-import', { name: 'grid.png', mimeType: 'image/png', buffer: Buffer.from('this is no picture') });
    await page.waitForFunction(() => /import grid\.png/.test(document.getElementById('notice').textContent));
    text = await page.textContent('#notice');
    check(!/Invalid PNG signature/.test(text) && /not a PNG image/.test(text) && !/\.\./.test(text), `message: ${text}`);
  });

  await test('a large occupancy PNG is imported off the main thread, with progress shown', async () => {
    const png = blocksPng(3000, 3000);
    await writeFile(join(tmp, 'big.png'), png);
    await page.evaluate(() => {
      window.__gap = { worst: 0, last: performance.now(), on: true, progress: false };
      const tick = () => {
        const now = performance.now();
        window.__gap.worst = Math.max(window.__gap.worst, now - window.__gap.last);
        window.__gap.last = now;
        window.__gap.progress ||= Boolean(document.querySelector('#notice progress'));
        if (window.__gap.on) requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    await page.setInputFiles('#file-import', join(tmp, 'big.png'));
    await page.waitForFunction(() => /Imported big\.png|Could not import big\.png/.test(document.getElementById('notice').textContent), null, { timeout: 60000 });
    const g = await page.evaluate(() => { window.__gap.on = false; return window.__gap; });
    const text = await page.textContent('#notice');
    check(/Imported big\.png: [\d,]+ buildings/.test(text), `message: ${text}`);
    check(g.progress, 'no progress was shown while importing');
    console.log(`     (3000 x 3000 PNG, ${png.length} bytes: worst frame gap on the page ${g.worst.toFixed(0)} ms while importing)`);
    check(g.worst < 500, `the page froze for ${g.worst.toFixed(0)} ms`);
    await page.keyboard.press('Control+z');
    await page.waitForFunction(() => /Paper area 1/.test(document.getElementById('map-name').textContent));
  });

  await test('share links name every collection map (Atlanta and Helsinki too), not inline them', async () => {
    let previous = '';
    for (const [file, name] of [['atlanta.json', 'Atlanta'], ['helsinki.json', 'Helsinki'], ['paper-area-2.json', 'Paper area 2']]) {
      await pickMap(page, file, name);
      await page.click('#btn-share');
      // The notice of the map before may still be up: wait for this map's link.
      await page.waitForFunction((p) => {
        const e = document.querySelector('#notice .share-url');
        return e && e.value && e.value !== p;
      }, previous);
      const url = await page.inputValue('#notice .share-url');
      previous = url;
      const scenario = await page.evaluate(async (u) => {
        const { decodeScenario } = await import('./js/storage.js');
        return decodeScenario(new URL(u).hash.replace(/^#s=/, ''));
      }, url);
      check(scenario.mapRef === file && !scenario.map, `${name}: the link carries ${scenario.mapRef ? `mapRef ${scenario.mapRef}` : 'the map inline'}`);
      check(url.length < 600, `${name}: the link is ${url.length} characters`);
    }
  });

  await test('the turn-rate plot of a straight flight is flat (no ±1e-14 noise), its labels inside the plot', async () => {
    // Atlanta's default plan flies a straight line: its turn rate is rounding noise.
    await pickMap(page, 'atlanta.json', 'Atlanta');
    await page.selectOption('#p-mode', 'certified');
    check(await settled(page) === 'found', 'Atlanta did not plan');
    await page.waitForSelector('#plot-turn-fig:not([hidden])');
    const rows = await page.evaluate(() => {
      const c = document.getElementById('plot-turn');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const ys = new Set();
      let edge = 0;
      for (let y = 0; y < c.height; y++) {
        for (let x = 0; x < c.width; x++) {
          const i = 4 * (y * c.width + x);
          if (Math.abs(d[i] - 0x1f) + Math.abs(d[i + 1] - 0x5f) + Math.abs(d[i + 2] - 0xbf) < 40 && d[i + 3] > 200) ys.add(y);
          if ((x === 0 || y === 0) && d[i + 3] > 0) edge++;
        }
      }
      return { lineRows: ys.size, edge, dpr: Math.min(devicePixelRatio, 2) };
    });
    check(rows.lineRows <= 3 * rows.dpr, `the turn-rate line spans ${rows.lineRows} pixel rows: noise drawn as signal`);
    check(rows.edge === 0, `${rows.edge} pixels drawn on the plot's top or left edge (a label cut off)`);
    const labels = await page.evaluate(async () => {
      const { linePlot } = await import('./js/plots.js');
      const c = document.createElement('canvas');
      c.style.cssText = 'width:300px;height:120px;position:absolute;left:0;top:0';
      document.body.append(c);
      linePlot(c, Float64Array.from([0, 50, 100]), Float64Array.from([-1234.5, 0, 98765.4]), { fill: false });
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let edge = 0;
      for (let y = 0; y < c.height; y++) for (const x of [0, c.width - 1]) if (d[4 * (y * c.width + x) + 3] > 0) edge++;
      for (let x = 0; x < c.width; x++) for (const y of [0, c.height - 1]) if (d[4 * (y * c.width + x) + 3] > 0) edge++;
      c.remove();
      return edge;
    });
    check(labels === 0, `a plot of -1234.5 to 98765.4 draws ${labels} pixels on its edges (labels cut off)`);
  });

  await test('a found but flawed result (paper mode on Atlanta) is never plain green', async () => {
    await page.selectOption('#p-mode', 'paper');
    // Eq. (10) as printed, one speed: a paper curve too tight for it is flown wide (a
    // multirotor would slow for the turn instead, and fly it clean).
    await page.selectOption('#p-vehicle', 'constant');
    let flawed = 0;
    for (let seed = 1; seed <= 12; seed++) {
      await page.fill('#p-seed', String(seed));
      if (await settled(page) !== 'found') continue;
      const warned = await page.isVisible('#message');
      const cls = await page.getAttribute('#status', 'class');
      if (warned) {
        flawed++;
        check(!/status-found/.test(cls), `seed ${seed}: "${await page.textContent('#status')}" in green beside: ${await page.textContent('#message')}`);
      } else check(/status-found/.test(cls), `seed ${seed}: a clean result is not green`);
    }
    check(flawed > 0, 'no flawed paper result on Atlanta in seeds 1 to 12 to look at');
    await page.screenshot({ path: join(SHOTS, 'bppt-lesson-flawed.png') });
    await page.selectOption('#p-mode', 'certified');
    await page.selectOption('#p-vehicle', 'multirotor');
    await page.fill('#p-seed', '1');
  });

  await test('Compare: run B is A with B\'s changes, following A as A changes; never blank', async () => {
    await pickMap(page, 'paper-area-1.json', 'Paper area 1');
    check(await page.inputValue('#cmp-seed') === await page.inputValue('#p-seed'), 'B\'s seed is not A\'s before the panel is touched');
    check(await page.inputValue('#cmp-mode') === 'paper', `B's method is ${await page.inputValue('#cmp-mode')}, not the other one`);
    await page.fill('#p-seed', '7');
    check(await page.inputValue('#cmp-seed') === '7', 'B\'s seed did not follow A\'s');
    await page.fill('#cmp-samples', '400');
    await page.fill('#p-seed', '9');
    await page.fill('#p-samples', '300');
    check(await page.inputValue('#cmp-seed') === '9' && await page.inputValue('#cmp-samples') === '400', `B: seed ${await page.inputValue('#cmp-seed')}, L ${await page.inputValue('#cmp-samples')}`);
    await settled(page);
    await page.click('#btn-compare');
    await page.waitForFunction(() => document.getElementById('compare-out').dataset.done);
    const table = await page.textContent('#compare-table');
    check(/Seed\s*9\s*9/.test(table) && /300 · 5 m\s*400 · 5 m/.test(table), `table: ${table}`);
    await page.fill('#p-samples', '200');
    await page.fill('#p-seed', '1');
  });

  await test('buildings under the flight altitude are drawn apart and explained (Helsinki)', async () => {
    await pickMap(page, 'helsinki.json', 'Helsinki');
    const map = JSON.parse(await readFile(join(WWW, 'maps', 'helsinki.json'), 'utf8'));
    const low = map.obstacles.filter((o) => o.height != null && o.height < map.altitude);
    const note = await page.textContent('#map-low');
    check(low.length > 0 && new RegExp(`^${low.length.toLocaleString('en')} of them lower than ${map.altitude} m: the UAV flies over them`).test(note), `note: "${note}" (${low.length} low)`);
    // The middle of the largest low and the largest tall building that nothing else covers
    // (OSM parts overlap: a low wing under a tall block), as drawn.
    const isLow = (o) => o.height != null && o.height < map.altitude;
    const covers = (o, [x, y]) => x >= o.x && x <= o.x + o.w && y >= o.y && y <= o.y + o.h;
    const alone = (o) => map.obstacles.every((q) => q === o || !covers(q, [o.x + o.w / 2, o.y + o.h / 2]));
    const big = (list) => list.filter(alone).reduce((a, o) => (o.w * o.h > a.w * a.h ? o : a));
    const tall = big(map.obstacles.filter((o) => !isLow(o)));
    const px = await page.evaluate(([a, b, W, H]) => {
      const c = document.getElementById('map-canvas');
      const ctx = c.getContext('2d');
      const at = (o) => ctx.getImageData(Math.round(((o.x + o.w / 2) / W) * c.width), Math.round((1 - (o.y + o.h / 2) / H) * c.height), 1, 1).data;
      return [Array.from(at(a)), Array.from(at(b))];
    }, [big(low), tall, map.width, map.height]);
    const l = (p) => 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    check(l(px[0]) - l(px[1]) > 90, `a low building ${px[0]} and a tall one ${px[1]} look alike`);
    await page.screenshot({ path: join(SHOTS, 'bppt-lesson-helsinki.png') });
  });

  await test('B-spline playground: a dragged control point moves only its span; basis, knots and degree live; the curvature bound', async () => {
    // The mathematics against closed forms: partition of unity, local support, eq. (5).
    const math = await page.evaluate(async () => {
      const { clampedKnots, basis, sample, support } = await import('./js/bspline.js');
      const pts = [[6, 30], [18, 50], [30, 12], [42, 48], [54, 14], [66, 50], [78, 12], [90, 46], [102, 16], [114, 30]];
      let unity = 0;
      for (const k of [1, 2, 3, 4, 5]) {
        const knots = clampedKnots(pts.length, k);
        for (let i = 0; i <= 50; i++) {
          let sum = 0;
          for (let j = 0; j < pts.length; j++) sum += basis(j, k, i / 50, knots);
          unity = Math.max(unity, Math.abs(sum - 1));
        }
      }
      // Moving d_5 changes the cubic curve only where B_5 is not zero.
      const k = 3, before = sample(pts, k, 141), moved = pts.map((p) => [...p]);
      moved[5] = [70, 20];
      const after = sample(moved, k, 141);
      const [lo, hi] = support(5, k, before.knots);
      let outside = 0, inside = 0;
      before.ts.forEach((t, i) => {
        const d = Math.hypot(before.points[i][0] - after.points[i][0], before.points[i][1] - after.points[i][1]);
        if (t < lo || t > hi) outside = Math.max(outside, d); else inside = Math.max(inside, d);
      });
      // Eq. (5): the uniform cubic basis on integer knots, (4 - 6t² + 3|t|³) / 6 for |t| ≤ 1, (2 - |t|)³ / 6 for 1 ≤ |t| ≤ 2.
      const uniform = [-4, -3, -2, -1, 0, 1, 2, 3, 4, 5];
      const eq5 = (t) => { const a = Math.abs(t); return a <= 1 ? (4 - 6 * a * a + 3 * a ** 3) / 6 : a <= 2 ? (2 - a) ** 3 / 6 : 0; };
      let eq5err = 0;
      for (let i = 0; i <= 40; i++) { const t = -2 + i / 10; eq5err = Math.max(eq5err, Math.abs(basis(2, 3, t, uniform) - eq5(t))); }
      // A circle's curvature is 1/r: the quadratic rational-free check, a straight line's is 0.
      const line = sample([[0, 0], [10, 0], [20, 0], [30, 0]], 3, 21);
      return { unity, outside, inside, eq5err, lineKappa: Math.max(...line.kappa), knots: clampedKnots(7, 3), lo, hi };
    });
    check(math.unity < 1e-12, `the basis functions do not sum to 1 (off by ${math.unity})`);
    check(math.hi - math.lo < 0.7 && math.outside < 1e-9 && math.inside > 1, `moving d5 moved the curve ${math.outside} m outside its span [${math.lo}, ${math.hi}] and ${math.inside} m inside`);
    check(math.eq5err < 1e-12, `the uniform cubic basis differs from eq. (5) by ${math.eq5err}`);
    check(math.lineKappa < 1e-12, `a straight line has curvature ${math.lineKappa}`);
    check(JSON.stringify(math.knots) === JSON.stringify([0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1]), `knots ${math.knots}`);
    // The panel: drag d3, change the degree, change the speed.
    await page.locator('#playground-panel').scrollIntoViewIfNeeded();
    const box = await page.locator('#pg-curve').boundingBox();
    const at = (x, y) => [box.x + (x / 120) * box.width, box.y + (1 - y / 60) * box.height];
    const hash = () => page.evaluate(() => { const c = document.getElementById('pg-curve'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; let h = 0; for (let i = 0; i < d.length; i += 13) h = (h * 31 + d[i]) | 0; return h; });
    const h0 = await hash();
    const [x0, y0] = at(66, 50), [x1, y1] = at(66, 30);
    await page.mouse.move(x0, y0); await page.mouse.down(); await page.mouse.move(x1, y1, { steps: 5 }); await page.mouse.up();
    check(await page.textContent('#pg-active') === 'd₅', `the active point is ${await page.textContent('#pg-active')}`);
    check(await page.textContent('#pg-span') === '0.29 ≤ t ≤ 0.86', `span: ${await page.textContent('#pg-span')}`);
    check(await hash() !== h0, 'the drag did not redraw the curve');
    await page.selectOption('#pg-degree', '2');
    const knots = (await page.textContent('#pg-knots')).replace(/[[\]]/g, '').split(', ');
    check(knots.length === 10 + 2 + 1, `degree 2 gives ${knots.length} knots: ${knots}`);
    await page.selectOption('#pg-degree', '3');
    await page.fill('#pg-speed', '40');
    check(await page.getAttribute('#pg-bound', 'data-flyable') === 'false', `at 40 m/s: ${await page.textContent('#pg-bound')}`);
    await page.fill('#pg-speed', '1');
    check(await page.getAttribute('#pg-bound', 'data-flyable') === 'true', `at 1 m/s: ${await page.textContent('#pg-bound')}`);
    await page.fill('#pg-speed', '8');
    await page.locator('#playground-panel').screenshot({ path: join(SHOTS, 'bppt-lesson-playground.png') });
    await page.fill('#pg-speed', '5');
    await page.evaluate(() => window.scrollTo(0, 0));
  });

  await test('the explanation opens beside the map at 1440 x 900: both in view together', async () => {
    await pickMap(page, 'paper-area-1.json', 'Paper area 1');
    await page.evaluate(() => { window.scrollTo(0, 0); document.activeElement?.blur(); });
    await page.keyboard.press('e');
    const ex = await page.locator('#explain').boundingBox(), map = await page.locator('#map-canvas').boundingBox();
    check(ex.x >= map.x + map.width, `the explanation (x ${ex.x}) is not beside the map (right edge ${map.x + map.width})`);
    check(map.y >= 0 && ex.y < 300 && map.y + map.height <= WIDE.height, `explanation top ${ex.y}, map from ${map.y} to ${map.y + map.height} of ${WIDE.height}`);
    check(/Step/.test(await page.textContent('#explain')), 'the explanation is empty');
    await page.screenshot({ path: join(SHOTS, 'bppt-lesson-explain-1440.png') });
    await page.keyboard.press('e');
  });

  await test('presenter mode is map-first: the map at least 70 % of the height (1440 x 900 and 1920 x 1080), nothing scrolls', async () => {
    for (const viewport of [WIDE, { width: 1920, height: 1080 }]) {
      const pc = await browser.newContext({ viewport });
      const p = await openPage(pc, server.url, `presenter-${viewport.width}`);
      await p.keyboard.press('p');
      await p.waitForTimeout(400);
      const box = await p.locator('#map-canvas').boundingBox();
      const over = await p.evaluate(() => document.documentElement.scrollHeight - window.innerHeight);
      check(box.height >= 0.7 * viewport.height, `${viewport.width} x ${viewport.height}: the map is ${box.height} px tall`);
      check(over <= 0, `${viewport.width} x ${viewport.height}: presenter mode scrolls by ${over} px`);
      check(await p.isVisible('#btn-play') && await p.isVisible('#status'), 'the player or the result is hidden');
      check(await p.isHidden('#stats details'), 'the implementation numbers are shown to the class');
      await p.click('#btn-explain');
      await p.waitForTimeout(300);
      await p.screenshot({ path: join(SHOTS, `bppt-lesson-presenter-${viewport.width}.png`) });
      await p.keyboard.press('Escape');
      check(await p.evaluate(() => document.getElementById('player').closest('.stage-col') !== null), 'the player did not come back under the map');
      await pc.close();
    }
  });

  await test('the phone page (390 x 844): the map and its controls within two screens, "New here?" before the parameters', async () => {
    const phone = await browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
    const p = await openPage(phone, server.url, 'phone-order');
    const y = (sel) => p.evaluate((s) => document.querySelector(s).getBoundingClientRect().top + window.scrollY, sel);
    const playerEnd = await p.evaluate(() => { const r = document.getElementById('player').getBoundingClientRect(); return r.bottom + window.scrollY; });
    check(playerEnd <= 2 * 844, `the player ends at ${playerEnd} px`);
    check(await y('#first-steps') < await y('.params-panel'), '"New here?" comes after the parameters');
    check(await y('#canvas-wrap') < await y('#player') && await y('#player') < await y('.result-panel'), 'map, player and result are not in that order');
    await p.screenshot({ path: join(SHOTS, 'bppt-lesson-phone.png'), fullPage: true });
    await phone.close();
  });

  await test('zoom and pan: the wheel zooms about the pointer, + and 0 by key, Shift+drag pans', async () => {
    await pickMap(page, 'helsinki.json', 'Helsinki');
    const box = await page.locator('#map-canvas').boundingBox();
    const at = [box.x + box.width * 0.4, box.y + box.height * 0.6];
    const under = async (p) => {
      await page.mouse.move(p[0] + 1, p[1]);
      await page.mouse.move(p[0], p[1]);
      return (await page.textContent('#cursor-pos')).match(/-?[\d.]+/g).map(Number);
    };
    const m0 = await under(at);
    for (let i = 0; i < 4; i++) await page.mouse.wheel(0, -100);
    await frames(page);
    const zoom = Number((await page.textContent('#zoom-level')).replace('×', ''));
    check(zoom > 2, `four wheel notches zoomed to ${zoom}×`);
    const m1 = await under(at);
    // Within 3 pixels of the zoomed map (the pointer lands on whole pixels).
    const px = 3 / (box.width / 1011.17 * zoom);
    check(Math.hypot(m1[0] - m0[0], m1[1] - m0[1]) < px, `the point under the pointer moved from ${m0} to ${m1} m (more than ${px.toFixed(1)} m)`);
    await page.screenshot({ path: join(SHOTS, 'bppt-lesson-zoomed.png') });
    // Shift+drag 100 px east: the map moves with the hand, by 100 px of the zoomed scale.
    const scale = box.width / 1011.17 * zoom;
    await page.keyboard.down('Shift');
    await page.mouse.move(at[0], at[1]); await page.mouse.down(); await page.mouse.move(at[0] + 100, at[1], { steps: 5 }); await page.mouse.up();
    await page.keyboard.up('Shift');
    const m2 = await under(at);
    check(Math.abs((m1[0] - m2[0]) - 100 / scale) < px && Math.abs(m2[1] - m1[1]) < px, `Shift+drag of 100 px moved the map from ${m1} to ${m2} m (expected ${(100 / scale).toFixed(1)} m east)`);
    check(await page.evaluate(() => document.getElementById('status').dataset.status) === 'found' && /5105 buildings/.test(await page.textContent('#map-size')), 'the pan edited the map');
    await page.evaluate(() => document.activeElement?.blur());
    await page.keyboard.press('0');
    check(await page.textContent('#zoom-level') === '', '0 did not show the whole map');
    await page.keyboard.press('+');
    check(/1\.5×/.test(await page.textContent('#zoom-level')), `+ zoomed to ${await page.textContent('#zoom-level')}`);
    await page.click('#btn-zoom-fit');
    check(await page.textContent('#zoom-level') === '', 'Fit did not show the whole map');
  });

  await test('drag latency, mouse move to the new curve drawn (Helsinki and Atlanta; reported, not asserted)', async () => {
    for (const [file, name] of [['helsinki.json', 'Helsinki'], ['atlanta.json', 'Atlanta']]) {
      await pickMap(page, file, name);
      const map = JSON.parse(await readFile(join(WWW, 'maps', file), 'utf8'));
      // The building nearest the middle of start and goal: its moves change the plan.
      const mid = [(map.start[0] + map.goal[0]) / 2, (map.start[1] + map.goal[1]) / 2];
      const dist = (o) => Math.hypot(o.x + o.w / 2 - mid[0], o.y + o.h / 2 - mid[1]);
      const k = map.obstacles.reduce((best, o, i) => (dist(o) < dist(map.obstacles[best]) ? i : best), 0);
      const r = await dragLatency(page, k, map.obstacles[k]);
      check(r.lat.length >= r.moves * 0.9, `${name}: only ${r.lat.length} of ${r.moves} moves reached a drawn curve`);
      const load = (await readFile('/proc/loadavg', 'utf8').catch(() => '')).split(' ')[0];
      console.log(`     ${name}: ${r.moves} moves, ${r.draws} plans drawn; move → curve drawn p50 ${quantile(r.lat, 0.5).toFixed(1)} ms, p95 ${quantile(r.lat, 0.95).toFixed(1)} ms, max ${Math.max(...r.lat).toFixed(1)} ms; plan in the worker p50 ${quantile(r.planMs, 0.5).toFixed(1)} ms; reply → frame drawn p50 ${quantile(r.pageMs, 0.5).toFixed(1)} ms, p95 ${quantile(r.pageMs, 0.95).toFixed(1)} ms; a move's own handling p50 ${quantile(r.handler, 0.5).toFixed(1)} ms; ${r.long.length} long tasks (${r.long.reduce((a, b) => a + b, 0).toFixed(0)} ms)${load ? ` (load average ${load})` : ''}`);
      await page.keyboard.press('Control+z');
    }
  });

  await browser.close();
  await server.close();
  for (const p of problems) console.log(`PROBLEM ${p}`);
  const failed = results.filter((r) => !r.ok).length + (problems.length ? 1 : 0);
  console.log(`\n${results.length - results.filter((r) => !r.ok).length} passed, ${results.filter((r) => !r.ok).length} failed${problems.length ? `, ${problems.length} console problems` : ''}; screenshots in ${SHOTS}/bppt-lesson-*.png`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => { console.error(e); process.exit(1); });
