// Browser tests of issue 28's page: the side view under the map (h(s) over the cut of the
// buildings the path passes, the band, the roof clearance, the flight's marker, the hover
// readout), buildings' heights edited in the editor and the vehicle's band in the UAV panel.
//   node tests/browser/side.mjs        (scripts/test-browser.sh runs it)
// Screenshots go to $SCREENSHOT_DIR (default /tmp): bppt-side-*.png.
import { chromium } from 'playwright-core';
import { writeFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { startServer } from './server.mjs';
import { CHROMIUM, ARGS, SHOTS, results, problems, check, test, openPage, settled, screenAt } from './harness.mjs';

const DESKTOP = { width: 1280, height: 800 };
const PHONE = { width: 390, height: 844 };

/** One 40 m block, 60 m deep along the line and 260 m across it, on a 300 m map flown at
 *  20 m: the multirotor (band 10 to 120 m, 5 m above roofs, margin 2 m) climbs over it, so
 *  its roof plus clearance, 45 m, is met over s in [100 - 2, 160 + 2] of the straight line. */
const OVER = {
  version: 1, name: 'Fixture: one block across the line', width: 300, height: 300, start: [20, 150], goal: [280, 150], altitude: 20,
  obstacles: [{ x: 120, y: 20, w: 60, h: 260, height: 40 }],
};

/** The side view's figure: its data attributes, caption and readout. */
const side = (page) => page.evaluate(async () => {
  const f = document.getElementById('side-fig');
  // The side view takes a new plan two frames after the map (sideview.js, update).
  while (f.dataset.pending) await new Promise((r) => requestAnimationFrame(r));
  return { hidden: f.hidden, ...f.dataset, caption: document.getElementById('side-caption').textContent, readout: document.getElementById('side-readout').textContent };
});

/** The screen point of arc length `s` (m) and height `h` (m) on the side view (its layout:
 *  44 px left and 12 px right of the plot, inside a 1 px border). */
async function sideAt(page, s) {
  const box = await page.locator('#side-canvas').boundingBox();
  const { length } = await side(page);
  return [box.x + 1 + 44 + (s / Number(length)) * (box.width - 2 - 56), box.y + box.height / 2];
}

/** Hovers the side view at arc length `s` and returns the readout's s, h and text. */
async function readAt(page, s) {
  const [x, y] = await sideAt(page, s);
  await page.mouse.move(x, y);
  const text = await page.textContent('#side-readout');
  const m = /^s ([0-9.]+) m · h ([0-9.]+) m · (?:flown ([0-9.]+) m · )?(.*)$/.exec(text);
  check(m, `the readout does not say s and h: ${text}`);
  return { s: Number(m[1]), h: Number(m[2]), flown: m[3] == null ? null : Number(m[3]), text: m[4] };
}

/** The map as saved (localStorage, a quarter second after each edit). */
const savedMap = (page) => page.evaluate(async () => {
  await new Promise((r) => setTimeout(r, 400));
  return JSON.parse(localStorage.getItem('bppt.scenario.v1')).map;
});

/** Selects building 1 of the map by clicking the middle of its footprint. */
async function selectBlock(page) {
  const [x, y] = await screenAt(page, 150, 150);
  await page.mouse.click(x, y);
  await page.waitForSelector('#sel-panel:not([hidden])');
}

/** Types `value` into the building height field and commits it (Enter: the form's change). */
async function setHeight(page, value, field = 'o-height') {
  await page.fill(`#${field}`, '');
  await page.locator(`#${field}`).pressSequentially(value);
  await page.locator(`#${field}`).press('Enter');
  await page.locator(`#${field}`).dispatchEvent('change');
}

/** Waits for a settled plan whose side view is flat (`flat` true) or climbs. */
async function waitFlat(page, flat) {
  try {
    await page.waitForFunction((f) => !document.getElementById('side-fig').dataset.pending && document.getElementById('side-fig').dataset.flat === String(f) && !/Replanning/.test(document.getElementById('status').textContent), flat, { timeout: 20000 });
  } catch {
    throw new Error(`the side view is not ${flat ? 'flat' : 'a climb'}: ${JSON.stringify(await side(page))}, status "${await page.textContent('#status')}"`);
  }
  return settled(page);
}

async function main() {
  const tmp = await mkdtemp(join(tmpdir(), 'bppt-side-'));
  await writeFile(join(tmp, 'over.json'), JSON.stringify(OVER));
  const server = await startServer({ mounts: { '/fixtures/': tmp }, manifestExtra: [{ file: '../fixtures/over.json', name: OVER.name }] });
  const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
  const context = await browser.newContext({ viewport: DESKTOP });
  const page = await openPage(context, server.url, 'side');
  await settled(page);
  await page.selectOption('#p-mode', 'certified');
  // The multirotor at 2 m/s (the lesson's speed): climbing over the block is the quicker.
  await page.fill('#p-speed', '2');
  await page.selectOption('#map-select', '../fixtures/over.json');
  await page.waitForFunction((n) => document.getElementById('status').dataset.map === n, OVER.name);

  await test('h(s) is the clamped B-spline of its control values: constant and linear (Greville) profiles come back exactly', async () => {
    const worst = await page.evaluate(async () => {
      const { heightAt } = await import('./js/sideview.js');
      const knots = [0, 0, 0, 0, 30, 75, 90, 200, 200, 200, 200];
      const greville = Array.from({ length: knots.length - 4 }, (_, i) => (knots[i + 1] + knots[i + 2] + knots[i + 3]) / 3);
      let err = 0;
      for (let s = -5; s <= 205; s += 0.7) {
        err = Math.max(err, Math.abs(heightAt({ degree: 3, knots, control_values: greville.map(() => 37.5) }, s) - 37.5));
        // Linear precision: control values at the Greville abscissae give h(s) = s (clamped).
        err = Math.max(err, Math.abs(heightAt({ degree: 3, knots, control_values: greville }, s) - Math.min(Math.max(s, 0), 200)));
      }
      return err;
    });
    check(worst < 1e-9, `h(s) is off by ${worst} m`);
  });

  await test('the side view of a plan over one block: the climb, the roof, its clearance, the band, in the DOM and on the canvas', async () => {
    check(await waitFlat(page, false) === 'found', 'no plan over the block');
    const d = await side(page);
    check(!d.hidden, 'the side view is hidden');
    check(d.overflown === '0', `the block is not marked flown over: ${d.overflown}`);
    check(Math.abs(Number(d.length) - 260) < 1, `the straight line over the block is ${d.length} m, not 260 m`);
    check(Number(d.cruise) === 20 && Number(d.top) >= 45 - 1e-9, `cruise ${d.cruise} m, top ${d.top} m (the roof + clearance is 45 m)`);
    check(/Climbs from 20 m to at most [0-9.]+ m over 1 building, at least [0-9.]+ m above its roof \(proven\), within the band 10–120 m/.test(d.caption), `caption: ${d.caption}`);
    // The cut against the closed form: over the straight line (s = x - 20) the block spans
    // s in [100, 160]; the band grown by the 2 m margin meets it over [98, 162].
    const cut = await page.evaluate(async () => {
      const wasm = await import('./pkg/bppt.js');
      await wasm.default();
      const { sideCut } = await import('./js/sideview.js');
      const { requestFrom, DEFAULT_PARAMS } = await import('./js/methods.js');
      const map = await (await fetch('fixtures/over.json')).json();
      const request = requestFrom({ ...DEFAULT_PARAMS, mode: 'certified' }, false);
      const result = wasm.plan(map, request);
      const c = sideCut(wasm, result, request, map);
      return { b: c.buildings, step: c.s[1] - c.s[0], roofMargin: result.height?.roof_margin, h: Array.from(c.h), s: Array.from(c.s) };
    });
    check(cut.b.length === 1 && cut.b[0].overflown, `the cut holds ${JSON.stringify(cut.b)}`);
    const [[a, e]] = cut.b[0].over;
    check(Math.abs(a - 98) <= cut.step && Math.abs(e - 162) <= cut.step, `the flown band meets the block over [${a}, ${e}], not [98, 162]`);
    const [[pa, pe]] = cut.b[0].passes;
    check(Math.abs(pa - 98) <= cut.step && Math.abs(pe - 162) <= cut.step, `the block is drawn over [${pa}, ${pe}], not [98, 162]`);
    // Every point of h over that stretch is at least the roof plus the 5 m clearance.
    const least = Math.min(...cut.s.map((s, i) => (s >= 98 && s <= 162 ? cut.h[i] : Infinity)));
    check(least >= 45 - 1e-6, `h falls to ${least} m over the block (roof 40 m + 5 m)`);
    check(cut.roofMargin >= 5 - 1e-9 && least - 40 >= cut.roofMargin - 1e-6, `the proven roof margin ${cut.roofMargin} m against the drawn ${least - 40} m`);
    await page.locator('#side-fig').scrollIntoViewIfNeeded();
    // The readout over the block's middle and near the start.
    const mid = await readAt(page, 130);
    check(Math.abs(mid.s - 130) < 2, `the readout is at s = ${mid.s} m, the cursor at 130 m`);
    check(mid.h >= 45 - 0.05, `h over the block reads ${mid.h} m`);
    check(mid.flown != null && Math.abs(mid.flown - mid.h) <= 1, `the flight's own height over the block reads ${mid.flown} m against h ${mid.h} m`);
    check(/^Building 1 \(roof 40 m\), climbed over: [0-9.]+ m above its roof$/.test(mid.text), `readout over the block: ${mid.text}`);
    check(Math.abs(Number(/([0-9.]+) m above/.exec(mid.text)[1]) - (mid.h - 40)) < 0.051, `the height above the roof does not match h: ${mid.text}`);
    // The map rings the point pointed at: the path's point at s = 130 m is (150, 150).
    const ring = await page.evaluate(async ([x, y]) => {
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const c = document.getElementById('map-canvas');
      const b = c.getBoundingClientRect(), k = c.width / b.width;
      const g = c.getContext('2d').getImageData(Math.round((x - b.left - 20) * k), Math.round((y - b.top - 20) * k), Math.round(40 * k), Math.round(40 * k)).data;
      let n = 0;
      for (let i = 0; i < g.length; i += 4) if (Math.abs(g[i] - 0x1f) + Math.abs(g[i + 1] - 0x5f) + Math.abs(g[i + 2] - 0xbf) < 12) n++;
      return n;
    }, await screenAt(page, 150, 150));
    check(ring > 50, `no ring on the map where the side view points (${ring} ring pixels)`);
    const start = await readAt(page, 3);
    check(Math.abs(start.h - 20) < 0.05 && /no building beside the path here/.test(start.text), `near the start: h ${start.h} m, ${start.text}`);
    // On the canvas: the block's colour (--c-obst) under the roof and the curve's above it.
    const px = await page.evaluate(() => {
      const c = document.getElementById('side-canvas');
      const g = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let obst = 0, curve = 0;
      for (let i = 0; i < g.length; i += 4) {
        if (Math.abs(g[i] - 0x4a) + Math.abs(g[i + 1] - 0x55) + Math.abs(g[i + 2] - 0x68) < 10) obst++;
        if (Math.abs(g[i] - 0xff) + Math.abs(g[i + 1] - 0x7a) + Math.abs(g[i + 2] - 0x00) < 20) curve++;
      }
      return { obst, curve, area: c.width * c.height };
    });
    check(px.obst > px.area * 0.05 && px.curve > 300, `the canvas shows ${px.obst} block pixels and ${px.curve} curve pixels`);
    await page.mouse.move(5, 5);
    await page.locator('#side-fig').screenshot({ path: join(SHOTS, 'bppt-side-over.png') });
  });

  await test('the flight marker moves along the side view in step with the map\'s, and eq. (8)\'s flown height is drawn within 1 m of h(s)', async () => {
    await page.selectOption('#p-model', 'eq8');
    await waitFlat(page, false);
    await page.locator('#speed').fill('1');
    await page.click('#steps li[data-step="fly"] button');
    const seen = [];
    for (let i = 0; i < 6; i++) {
      await page.waitForTimeout(700);
      const d = await side(page);
      if (d.marker == null) continue;
      const [mx, my] = d.markerXy.split(',').map(Number), [ux, uy] = d.uavXy.split(',').map(Number);
      seen.push({ s: Number(d.marker), gap: Math.hypot(mx - ux, my - uy) });
    }
    check(seen.length >= 4, `the side view's marker showed in ${seen.length} of 6 looks during the flight`);
    check(seen.every((v, i) => i === 0 || v.s >= seen[i - 1].s), `the marker went back: ${seen.map((v) => v.s.toFixed(1)).join(', ')}`);
    check(seen[seen.length - 1].s > seen[0].s + 5, `the marker did not move: ${seen.map((v) => v.s.toFixed(1)).join(', ')}`);
    // The UAV on the map flies eq. (10) after the curve: within a metre of the path's point at s.
    const worst = Math.max(...seen.map((v) => v.gap));
    check(worst < 1, `the side view's marker is ${worst.toFixed(2)} m from the map's UAV`);
    // The flight's own height against h(s), placed by the side view at its nearest point of
    // the path: within the issue's 1 m, and as the core's report of the flight says.
    const d = await side(page);
    const core = await page.evaluate(async () => {
      const wasm = await import('./pkg/bppt.js');
      await wasm.default();
      const { requestFrom, DEFAULT_PARAMS } = await import('./js/methods.js');
      const map = await (await fetch('fixtures/over.json')).json();
      const request = requestFrom({ ...DEFAULT_PARAMS, mode: 'certified', speed: 2 }, false);
      const r = wasm.plan(map, request);
      return wasm.fly(r.spline, map, { speed: 2, max_turn_rate: 1, model: 'eq8' }).vertical;
    });
    check(d.flownGap != null && Number(d.flownGap) <= 1, `the flown height strays ${d.flownGap} m from h(s)`);
    check(Math.abs(Number(d.flownGap) - core.max_height_error) <= 0.05, `the side view's flown gap ${d.flownGap} m, the core's ${core.max_height_error} m`);
    await page.locator('#side-fig').screenshot({ path: join(SHOTS, 'bppt-side-flight.png') });
    console.log(`     (eq. 8 flown height: side view ${Number(d.flownGap).toFixed(3)} m from h(s), the core ${core.max_height_error.toFixed(3)} m)`);
    await page.click('#btn-play');
    await page.locator('#speed').fill('0');
    await page.selectOption('#p-model', 'eq10');
  });

  await test('editing the block\'s height replans: above the ceiling it goes round, cleared it is a wall, back at 40 m it climbs', async () => {
    await page.locator('#map-canvas').scrollIntoViewIfNeeded();
    await selectBlock(page);
    // Under the map, beside the building just clicked.
    check(await page.isVisible('#q-height') && /Building 1/.test(await page.textContent('#quick-height')), 'no height field under the map for the selected building');
    check(await page.inputValue('#q-height') === '40', `the field under the map says ${await page.inputValue('#q-height')} m`);
    await setHeight(page, '130', 'q-height');
    check(await waitFlat(page, true) === 'found', 'no plan round the 130 m block');
    let d = await side(page);
    check(d.passed === '0' && d.overflown === '', `the 130 m block (130 + 5 > 120) is not gone round: ${JSON.stringify(d)}`);
    check(Number(d.length) > 300, `the plan round a 260 m wide block is ${d.length} m long`);
    check(/^One altitude, 20 m, from start to goal\. It passes 1 building .*gone round/.test(d.caption), `caption: ${d.caption}`);
    check((await savedMap(page)).obstacles[0].height === 130, 'the map does not hold the 130 m height');
    await page.click('#btn-height-clear');
    check(await waitFlat(page, true) === 'found', 'no plan round the block of no height');
    check(!('height' in (await savedMap(page)).obstacles[0]), 'Clear left a height on the block');
    check(await page.inputValue('#o-height') === '' && await page.inputValue('#q-height') === '', 'the height fields are not empty after Clear');
    await setHeight(page, '40');
    check(await waitFlat(page, false) === 'found', 'no climb over the block at 40 m again');
    d = await side(page);
    check(d.overflown === '0' && Number(d.top) >= 45 - 1e-9, `back at 40 m: ${JSON.stringify(d)}`);
    await page.screenshot({ path: join(SHOTS, 'bppt-side-desktop.png') });
    await page.screenshot({ path: join(SHOTS, 'bppt-side-desktop-full.png'), fullPage: true });
  });

  await test('a bad height is refused with a message naming it, and the map and the plan stay as they were', async () => {
    const before = await savedMap(page);
    const plan = (await side(page)).top;
    for (const [typed, want, field] of [['-5', /between 0 and 1000 m, got -5 m/, 'o-height'], ['5000', /between 0 and 1000 m, got 5000 m/, 'q-height'], ['1e', /not a number/, 'o-height'], ['1e', /not a number/, 'q-height']]) {
      await setHeight(page, typed, field);
      const msg = await page.textContent(field === 'o-height' ? '#sel-err' : '#q-err');
      check(want.test(msg) && /building height/.test(msg), `typing ${typed} in ${field}: the message is "${msg}"`);
      check(await page.getAttribute(`#${field}`, 'aria-invalid') === 'true', `typing ${typed}: the field is not marked`);
      check(JSON.stringify(await savedMap(page)) === JSON.stringify(before), `typing ${typed} changed the map`);
      check(/Fix the map value/.test(await page.textContent('#status')), `typing ${typed}: the status says ${await page.textContent('#status')}`);
    }
    await page.locator('#canvas-wrap').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(SHOTS, 'bppt-side-refused.png') });
    await setHeight(page, '40');
    check(await page.textContent('#sel-err') === '', 'the message stays after a good height');
    check(await waitFlat(page, false) === 'found' && (await side(page)).top === plan, 'the plan over the block did not come back');
  });

  await test('the vehicle\'s band is sent with the request: a 40 m ceiling goes round, a bad one is refused at the field', async () => {
    await page.fill('#p-ceiling', '40');
    check(await waitFlat(page, true) === 'found', 'a 40 m ceiling still climbs over a 40 m block');
    await page.fill('#p-ceiling', '5');
    await page.waitForFunction(() => document.getElementById('p-ceiling').getAttribute('aria-invalid') === 'true', null, { timeout: 10000 });
    const msg = await page.textContent('#p-ceiling-err');
    check(/10/.test(msg) && msg.length > 10, `a ceiling under the 10 m floor: "${msg}"`);
    check(await page.isDisabled('#btn-plan'), 'Plan is on with a ceiling under the floor');
    await page.fill('#p-ceiling', '120');
    await page.fill('#p-roof', '10');
    await page.waitForFunction(() => Number(document.getElementById('side-fig').dataset.top) >= 50 - 1e-9, null, { timeout: 20000 }).catch(() => {});
    check(await waitFlat(page, false) === 'found', 'no climb with 10 m above roofs');
    const d = await side(page);
    check(Number(d.top) >= 50 - 1e-9, `10 m above a 40 m roof, the top is ${d.top} m`);
    await page.locator('#side-fig').scrollIntoViewIfNeeded();
    const mid = await readAt(page, 130);
    check(mid.h >= 50 - 0.05, `h over the block reads ${mid.h} m with 10 m above roofs`);
    await page.fill('#p-roof', '5');
    await page.selectOption('#p-vehicle', 'fixed-wing');
    check(await page.inputValue('#p-floor') === '30' && await page.inputValue('#p-roof') === '10', 'the fixed wing does not fill its band (30 m floor, 10 m above roofs)');
    await settled(page);
    const fw = await side(page);
    check(Number(fw.cruise) === 30, `the fixed wing flies at ${fw.cruise} m, its floor is 30 m`);
    await page.selectOption('#p-vehicle', 'multirotor');
    await settled(page);
  });

  await test('dragging the goal updates the side view while the drag goes on', async () => {
    await page.locator('#map-canvas').scrollIntoViewIfNeeded();
    await waitFlat(page, false);
    const before = Number((await side(page)).length);
    const a = await screenAt(page, 280, 150), b = await screenAt(page, 250, 150);
    await page.mouse.move(...a);
    await page.mouse.down();
    await page.mouse.move((a[0] + b[0]) / 2, a[1], { steps: 3 });
    await page.mouse.move(...b, { steps: 3 });
    // The plan of the goal where the hand holds it is shown, the side view with it.
    await page.waitForFunction((l) => {
      const st = document.getElementById('status');
      return !/Replanning/.test(st.textContent) && Number(document.getElementById('side-fig').dataset.length) !== l;
    }, before, { timeout: 10000 }).catch(() => {});
    const during = Number((await side(page)).length);
    const shown = Number(/· ([0-9.]+) m/.exec(await page.textContent('#status'))?.[1]);
    await page.mouse.up();
    check(during !== before, `the side view did not change during the drag (${before} m)`);
    check(Math.abs(during - shown) < 0.051, `during the drag the side view is ${during} m long, the plan shown ${shown} m`);
    await page.keyboard.press('Control+z');
    await settled(page);
  });

  await test('the side view on Helsinki and at a phone\'s width', async () => {
    await page.selectOption('#map-select', 'helsinki.json');
    await page.waitForFunction(() => /Helsinki/.test(document.getElementById('status').dataset.map || ''));
    check(await settled(page) === 'found', 'no plan on Helsinki');
    const d = await side(page);
    check(!d.hidden && (d.passed.split(',').length + (d.overflown ? d.overflown.split(',').length : 0)) > 10, `Helsinki's cut: ${d.passed}`);
    await page.locator('#side-fig').screenshot({ path: join(SHOTS, 'bppt-side-helsinki.png') });
    // The flight's positions placed along the path near the last one's place, against the
    // nearest point of the whole path for each (an independent brute force).
    const worst = await page.evaluate(async () => {
      const wasm = await import('./pkg/bppt.js');
      await wasm.default();
      const { sideCut, alongPath } = await import('./js/sideview.js');
      const { requestFrom, DEFAULT_PARAMS } = await import('./js/methods.js');
      const map = await (await fetch('maps/helsinki.json')).json();
      const request = requestFrom({ ...DEFAULT_PARAMS, seed: 5 }, false);
      const r = wasm.plan(map, request);
      const f = wasm.fly(r.spline, map, { speed: 5, max_turn_rate: 1, model: 'eq8' });
      const rows = f.trajectory.length / f.columns;
      const xy = new Float64Array(2 * rows);
      for (let i = 0; i < rows; i++) { xy[2 * i] = f.trajectory[i * f.columns + 1]; xy[2 * i + 1] = f.trajectory[i * f.columns + 2]; }
      const cut = sideCut(wasm, r, request, map);
      const s = alongPath(cut, xy);
      let most = 0;
      for (let i = 0; i < rows; i += 7) {
        let best = Infinity, at = 0;
        for (let j = 0; j + 1 < cut.s.length; j++) {
          const [ax, ay, bx, by] = [cut.xy[2 * j], cut.xy[2 * j + 1], cut.xy[2 * j + 2], cut.xy[2 * j + 3]];
          const len2 = (bx - ax) ** 2 + (by - ay) ** 2;
          const u = len2 > 0 ? Math.min(1, Math.max(0, ((xy[2 * i] - ax) * (bx - ax) + (xy[2 * i + 1] - ay) * (by - ay)) / len2)) : 0;
          const d = Math.hypot(ax + u * (bx - ax) - xy[2 * i], ay + u * (by - ay) - xy[2 * i + 1]);
          if (d < best) { best = d; at = cut.s[j] + u * (cut.s[j + 1] - cut.s[j]); }
        }
        most = Math.max(most, Math.abs(at - s[i]));
      }
      return { most, rows, overflown: r.height?.overflown.length ?? 0 };
    });
    check(worst.most < 1e-6, `the flight's ${worst.rows} positions are placed up to ${worst.most} m from their nearest point of the path`);
    // Seed 5 with the defaults climbs over buildings of the city (the core's measurement).
    await page.selectOption('#p-degree', '3');
    await page.fill('#p-seed', '5');
    await page.waitForFunction(() => document.getElementById('status').dataset.seed === '5', null, { timeout: 20000 });
    check(await settled(page) === 'found', 'no plan on Helsinki, seed 5');
    const over = await side(page);
    check(over.flat === 'false' && over.overflown.split(',').length === worst.overflown, `Helsinki seed 5 climbs over ${over.overflown || 'nothing'} on the page, ${worst.overflown} buildings by the core`);
    await page.locator('#side-fig').screenshot({ path: join(SHOTS, 'bppt-side-helsinki-over.png') });
    const pc = await browser.newContext({ viewport: PHONE, isMobile: true, hasTouch: true });
    const p = await openPage(pc, `${server.url}`, 'side-phone');
    await settled(p);
    await p.selectOption('#p-mode', 'certified');
    await p.selectOption('#map-select', '../fixtures/over.json');
    await p.waitForFunction((n) => document.getElementById('status').dataset.map === n, OVER.name);
    await waitFlat(p, false);
    const box = await p.locator('#side-canvas').boundingBox();
    check(box.width >= 300, `the side view is ${box.width} px wide on a 390 px phone`);
    const overflow = await p.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    check(overflow <= 0, `the page is ${overflow} px wider than the phone`);
    await p.locator('#side-fig').screenshot({ path: join(SHOTS, 'bppt-side-phone.png') });
    await pc.close();
  });

  await browser.close();
  await server.close();
  for (const pr of problems) console.log(`FAIL ${pr}`);
  const failed = results.filter((r) => !r.ok).length + problems.length;
  console.log(`${results.length - results.filter((r) => !r.ok).length}/${results.length} side-view tests passed${problems.length ? `, ${problems.length} page errors` : ''}`);
  process.exit(failed ? 1 : 0);
}

main().catch((e) => { console.error(e); process.exit(1); });
