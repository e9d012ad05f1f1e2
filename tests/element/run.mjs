// <bppt-planner> in headless Chromium inside a long course page whose own CSS is hostile
// (tests/element/article.html): three elements at course-page embed widths (640, 800 and
// 360 px), one worker for all, plans equal to the native CLI's (tests/npm/same-plan.mjs),
// the vehicle presets the CLI's, styles kept inside the shadow roots both ways, events,
// attributes, errors; screenshots in SCREENSHOT_DIR (default /tmp).
//   BPPT_BIN=.../bppt node tests/element/run.mjs     (scripts/test-browser.sh runs it)
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import assert from 'node:assert/strict';
import { startServer } from '../browser/server.mjs';
import { assertSamePlan } from '../npm/same-plan.mjs';

const REPO = new URL('../..', import.meta.url).pathname;
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const ARGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const SHOTS = process.env.SCREENSHOT_DIR || '/tmp';
const TIMEOUT_MS = 90000;

let passed = 0;
let failed = 0;
async function test(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    passed++;
    console.log(`ok   element: ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    failed++;
    console.log(`FAIL element: ${name}: ${e.message.split('\n')[0]}`);
  }
}

function native(map, args) {
  const out = execFileSync(process.env.BPPT_BIN, ['plan', join(REPO, 'maps', map), '--json', ...args], { encoding: 'utf8', maxBuffer: 256 * 1024 * 1024 });
  return JSON.parse(out);
}

const server = await startServer({ mounts: { '/fixtures/': join(REPO, 'tests/element') } });
const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  await page.addInitScript(() => {
    window.__workers = 0;
    const Native = window.Worker;
    window.Worker = class extends Native { constructor(...a) { super(...a); window.__workers++; } };
    window.__plans = [];
    window.__errors = [];
    document.addEventListener('bppt-plan', (e) => {
      const { status, reason, stats, spline, profile, request } = e.detail;
      window.__plans.push({ id: e.target.id, status, reason: reason ?? undefined, stats, spline, profile: profile ?? undefined, request });
    });
    document.addEventListener('bppt-error', (e) => window.__errors.push({ id: e.target.id, message: e.detail.message }));
  });
  await page.goto(`${server.url}fixtures/article.html`);
  await page.waitForFunction(() => window.__plans.length >= 3, null, { timeout: TIMEOUT_MS });
  const plans = await page.evaluate(() => window.__plans);
  // What the elements cost the page: the scripts and the wasm fetched, and the time to the
  // last of the three first plans (printed, not asserted: it moves with the machine's load).
  const cost = await page.evaluate(() => {
    const r = performance.getEntriesByType('resource').filter((e) => /\.(js|wasm)$/.test(new URL(e.name).pathname));
    return { files: r.length, bytes: r.reduce((n, e) => n + e.decodedBodySize, 0), ms: performance.now() };
  });
  console.log(`     element: ${cost.files} modules on the page, ${(cost.bytes / 1024).toFixed(0)} KiB uncompressed (the worker fetches its glue and the wasm besides); three plans shown ${cost.ms.toFixed(0)} ms after navigation`);
  const by = Object.fromEntries(plans.map((p) => [p.id, p]));

  await test('three elements plan through one shared worker', async () => {
    assert.deepEqual(plans.map((p) => p.id).sort(), ['city', 'paper', 'phone']);
    assert.equal(await page.evaluate(() => window.__workers), 1);
    for (const p of plans) assert.equal(p.status, 'found', p.id);
  });

  await test('each plan is the native CLI\'s for the same attributes', async () => {
    const cases = [
      ['paper', 'paper-area-1.json', ['--mode', 'paper', '--seed', '7', '--samples', '200', '--step', '5']],
      ['city', 'helsinki.json', ['--seed', '3', '--speed', '4']],
      ['phone', 'paper-area-2.json', ['--seed', '5', '--vehicle', 'fixed-wing']],
    ];
    for (const [id, map, args] of cases) {
      try {
        assertSamePlan(by[id], native(map, args));
      } catch (e) {
        throw new Error(`${id}: ${e.message}`);
      }
    }
    assert.equal(by.city.request.speed, 4);
    assert.ok(by.phone.profile.min_speed >= 9 - 1e-9, `a fixed wing below its stall margin: ${by.phone.profile.min_speed}`);
  });

  await test('the vehicle presets are the CLI\'s --vehicle', async () => {
    const presets = await page.evaluate(async () => (await import('/element/bppt-planner.js')).VEHICLES);
    assert.deepEqual(Object.keys(presets).sort(), ['constant', 'fixed-wing', 'multirotor']);
    for (const [kind, v] of Object.entries(presets)) {
      const { request } = native('paper-area-1.json', ['--vehicle', kind]);
      for (const [k, x] of Object.entries(v)) assert.ok(Math.abs(x - request[k]) <= 1e-12 * Math.abs(request[k]), `${kind}.${k}: ${x} against the CLI's ${request[k]}`);
    }
  });

  await test('the host page\'s CSS does not reach inside, and the element\'s does not leak out', async () => {
    const inside = await page.evaluate(() => [...document.querySelectorAll('bppt-planner')].map((el) => {
      const c = el.shadowRoot.querySelector('canvas');
      const b = el.shadowRoot.querySelector('button');
      const cap = el.shadowRoot.querySelector('.caption');
      return {
        id: el.id, canvas: getComputedStyle(c).display, canvasWidth: c.getBoundingClientRect().width,
        buttonFont: getComputedStyle(b).fontSize, buttonBg: getComputedStyle(b).backgroundColor,
        captionColour: getComputedStyle(cap).color, hostFont: getComputedStyle(el).fontSize,
        spacing: getComputedStyle(cap).letterSpacing, captionFont: getComputedStyle(cap).fontFamily,
      };
    }));
    for (const e of inside) {
      assert.equal(e.canvas, 'block', e.id);
      assert.ok(e.canvasWidth > 100, `${e.id}: canvas ${e.canvasWidth} px`);
      assert.equal(e.buttonFont, '13px', e.id);
      assert.notEqual(e.buttonBg, 'rgb(255, 0, 0)', e.id);
      assert.notEqual(e.captionColour, 'rgb(0, 128, 0)', e.id);
      assert.equal(e.hostFont, '14px', e.id);
      assert.equal(e.spacing, 'normal', `${e.id}: the host page's letter-spacing inherited inside`);
      assert.doesNotMatch(e.captionFont, /Georgia/, e.id);
    }
    const host = await page.evaluate(() => ({
      caption: getComputedStyle(document.getElementById('host-caption')).color,
      status: getComputedStyle(document.getElementById('host-status')).color,
      italic: getComputedStyle(document.getElementById('host-caption')).fontStyle,
    }));
    assert.deepEqual(host, { caption: 'rgb(0, 128, 0)', status: 'rgb(0, 0, 200)', italic: 'italic' });
  });

  await test('each fits its column (640, 800, 360 px) and draws the map and the curve', async () => {
    const sizes = await page.evaluate(() => [...document.querySelectorAll('bppt-planner')].map((el) => {
      const r = el.getBoundingClientRect();
      const col = el.parentElement.getBoundingClientRect();
      const c = el.shadowRoot.querySelector('canvas');
      const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let curve = 0, building = 0;
      for (let i = 0; i < px.length; i += 4) {
        const [r, g, b] = [px[i], px[i + 1], px[i + 2]];
        if (r > 230 && g > 100 && g < 140 && b < 30) curve++;            // the curve, #ff7a00
        if (r < 55 && g > 85 && g < 115 && b > 220) curve++;            // the flown track over it, #2563eb
        if (r < 90 && g < 100 && b < 120 && Math.abs(r - b) < 40) building++;
      }
      return { id: el.id, w: r.width, h: r.height, col: col.width, canvas: c.getBoundingClientRect().width, curve, building };
    }));
    for (const s of sizes) {
      assert.ok(s.w <= s.col + 0.5 && s.w > s.col - 30, `${s.id}: ${s.w} px in a ${s.col} px column`);
      assert.ok(s.canvas <= s.w, `${s.id}: canvas ${s.canvas} px wider than the element`);
      assert.ok(s.h < s.w * 0.75 + 160, `${s.id}: ${s.h} px tall for ${s.w} px`);
      assert.ok(s.building > 500, `${s.id}: ${s.building} building pixels`);
    }
    // The two that are not autoplaying show the final curve, flown.
    for (const id of ['paper', 'city']) assert.ok(sizes.find((s) => s.id === id).curve > 100, `${id}: no curve drawn`);
  });

  // Each element as planned, before the attribute tests change them (look at them).
  for (const id of ['paper', 'city', 'phone']) await page.locator(`#${id}`).screenshot({ path: `${SHOTS}/bppt-element-${id}.png` });

  await test('autoplay plays the steps; embed="map" hides the caption and controls', async () => {
    const read = () => page.evaluate(() => document.getElementById('phone').shadowRoot.querySelector('.caption').textContent);
    const first = await read();
    await page.waitForFunction((f) => document.getElementById('phone').shadowRoot.querySelector('.caption').textContent !== f, first, { timeout: 20000 });
    const shown = await page.evaluate(() => {
      const s = document.getElementById('city').shadowRoot;
      return [getComputedStyle(s.querySelector('.caption')).display, getComputedStyle(s.querySelector('.controls')).display];
    });
    assert.deepEqual(shown, ['none', 'none']);
  });

  await test('a changed attribute plans again; a wrong one says so in an event', async () => {
    await page.evaluate(() => document.getElementById('paper').setAttribute('seed', '8'));
    await page.waitForFunction(() => window.__plans.some((p) => p.id === 'paper' && p.request.seed === 8), null, { timeout: TIMEOUT_MS });
    const p = await page.evaluate(() => window.__plans.findLast((q) => q.id === 'paper'));
    assertSamePlan(p, native('paper-area-1.json', ['--mode', 'paper', '--seed', '8', '--samples', '200', '--step', '5']));
    await page.evaluate(() => document.getElementById('paper').setAttribute('mode', 'astar'));
    await page.waitForFunction(() => window.__errors.length > 0, null, { timeout: 10000 });
    const e = await page.evaluate(() => window.__errors[0]);
    assert.equal(e.id, 'paper');
    assert.match(e.message, /^mode must be one of certified, paper, prm, rrt, rrt_connect, got "astar"$/);
    const status = await page.evaluate(() => document.getElementById('paper').shadowRoot.querySelector('.status').textContent);
    assert.match(status, /mode must be one of/);
    await page.evaluate(() => document.getElementById('paper').setAttribute('mode', 'paper'));
    await page.waitForFunction(() => window.__plans.filter((q) => q.id === 'paper').length >= 3, null, { timeout: TIMEOUT_MS });
    await page.evaluate(() => document.getElementById('city').setAttribute('vehicle', 'glider'));
    await page.waitForFunction(() => window.__errors.length > 1, null, { timeout: 10000 });
    assert.deepEqual(await page.evaluate(() => window.__errors[1]), { id: 'city', message: 'vehicle must be one of multirotor, fixed-wing, constant, got "glider"' });
    await page.evaluate(() => document.getElementById('city').setAttribute('vehicle', 'multirotor'));
    await page.waitForFunction(() => window.__plans.filter((q) => q.id === 'city').length >= 2, null, { timeout: TIMEOUT_MS });
  });

  await test('no page errors', async () => {
    assert.deepEqual(errors, []);
  });

  await page.evaluate(() => document.getElementById('host-caption').scrollIntoView());
  await page.screenshot({ path: `${SHOTS}/bppt-element-article.png` });
  const phone = await browser.newPage({ viewport: { width: 390, height: 844 } });
  await phone.goto(`${server.url}fixtures/article.html`);
  await phone.waitForFunction(() => document.querySelectorAll('bppt-planner').length === 3);
  await phone.evaluate(() => document.getElementById('phone').scrollIntoView());
  await phone.waitForTimeout(3000);
  await phone.screenshot({ path: `${SHOTS}/bppt-element-page-390.png` });
} finally {
  await browser.close();
  await server.close();
}
console.log(`element tests: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
