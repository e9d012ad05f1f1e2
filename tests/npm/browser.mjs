// The npm package in headless Chromium: a plain page (tests/npm/page.html) imports it by an
// import map from the consumer folder's node_modules, as a site without a bundler would, and
// plans; the plan must be the native CLI's (same-plan.mjs).
//   BPPT_REPO=... BPPT_BIN=.../bppt node browser.mjs CONSUMER_DIR
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { startServer } from '../browser/server.mjs';
import { assertSamePlan } from './same-plan.mjs';

const [dir] = process.argv.slice(2);
const REPO = process.env.BPPT_REPO;
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const ARGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'];

const server = await startServer({ root: dir });
const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: ARGS });
let failed = 0;
let passed = 0;
try {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  await page.goto(`${server.url}page.html`);
  await page.waitForFunction(() => document.getElementById('out').textContent !== 'loading', null, { timeout: 60000 });
  const cases = [
    ['paper-area-1.json', { mode: 'paper', samples: 200, step: 5, seed: 7 }, ['--mode', 'paper', '--samples', '200', '--step', '5', '--seed', '7']],
    ['helsinki.json', { seed: 3 }, ['--seed', '3']],
    ['paper-area-2.json', { seed: 1, speed: 12, max_turn_rate: 0.6, min_speed: 9, max_accel: 1.5, max_lateral_accel: 5.66 },
      ['--seed', '1', '--speed', '12', '--max-turn-rate', '0.6', '--min-speed', '9', '--max-accel', '1.5', '--max-lateral-accel', '5.66']],
  ];
  for (const [name, request, args] of cases) {
    try {
      const map = readFileSync(join(REPO, 'maps', name), 'utf8');
      const r = await page.evaluate(([m, q]) => window.bpptPlan(m, q), [map, request]);
      const native = JSON.parse(execFileSync(process.env.BPPT_BIN, ['plan', join(REPO, 'maps', name), '--json', ...args], { encoding: 'utf8', maxBuffer: 1 << 28 }));
      assertSamePlan(r, native);
      passed++;
      console.log(`ok   chromium: ${name} plans as the native CLI (${r.status}, ${r.stats.length.toFixed(2)} m, ${r.stats.plan_ms.toFixed(1)} ms)`);
    } catch (e) {
      failed++;
      console.log(`FAIL chromium: ${name}: ${e.message.split('\n')[0]}`);
    }
  }
  if (errors.length) {
    failed++;
    console.log(`FAIL chromium: page errors: ${errors.join(' | ')}`);
  }
} finally {
  await browser.close();
  await server.close();
}
console.log(`npm package in Chromium: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
