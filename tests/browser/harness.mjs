// What every browser test file shares: the Chromium to launch and its flags, where screenshots
// go, the pass/fail record of each test, pages that record console errors, and the waits on
// the page's own signals (ready, a plan settled) and its map's screen coordinates.

/** Debian's Chromium (scripts/setup.sh --browser installs it), or $CHROMIUM. */
export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
/** Flags for a headless run on a machine without a GPU or the network. */
export const ARGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];
/** Where screenshots go. */
export const SHOTS = process.env.SCREENSHOT_DIR || '/tmp';
/** The longest any wait on the page may take, ms. */
export const TIMEOUT_MS = 60000;

/** Every test's outcome, `{name, ok}`, in order. */
export const results = [];
/** Console errors and uncaught exceptions of every page opened by `openPage`. */
export const problems = [];

/** Throws `what` unless `cond`. */
export function check(cond, what) {
  if (!cond) throw new Error(what);
}

/** Runs one test, recording and printing its outcome (a failure does not stop the file). */
export async function test(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    results.push({ name, ok: true });
    console.log(`ok   ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    results.push({ name, ok: false });
    console.log(`FAIL ${name}: ${e.message.split('\n')[0]}`);
  }
}

/** How many tests failed so far. */
export const failures = () => results.filter((r) => !r.ok).length;

/** A page that records every console error and uncaught exception into `problems`. */
export async function openPage(context, url, label) {
  const page = await context.newPage();
  page.setDefaultTimeout(TIMEOUT_MS);
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`${label}: console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`${label}: page error: ${e.message}`));
  await page.goto(url);
  await waitReady(page);
  return page;
}

/** Waits for the page to say it started, and checks it started well. */
export async function waitReady(page) {
  await page.waitForFunction(() => document.body.dataset.ready);
  check(await page.evaluate(() => document.body.dataset.ready) === 'true', 'the page did not start');
}

/** Waits until no plan is pending and returns the shown result's status. */
export async function settled(page) {
  await page.waitForFunction(() => document.getElementById('status').dataset.status && !/Replanning/.test(document.getElementById('status').textContent));
  return page.evaluate(() => document.getElementById('status').dataset.status);
}

/** The map's size in metres, from the map panel. */
export async function mapDims(page) {
  return page.evaluate(() => ({ width: Number(document.getElementById('m-width').value), height: Number(document.getElementById('m-height').value) }));
}

/** Screen position of map point (x, y) metres: y points north, the canvas's y down. */
export async function screenAt(page, x, y) {
  const box = await page.locator('#map-canvas').boundingBox();
  const border = await page.evaluate(() => document.getElementById('map-canvas').clientLeft);
  const map = await mapDims(page);
  const w = box.width - 2 * border, h = box.height - 2 * border;
  return [box.x + border + (x / map.width) * w, box.y + border + (1 - y / map.height) * h];
}
