// The page of `shapeprint serve` in headless Chromium (run by run-browser-tests.sh, which starts
// the server): search by upload, the 3-D view, the map, the duplicates view, a bad upload.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { mkdtempSync } from 'node:fs';
import { join } from 'node:path';

import { differingShare } from './png_pixels.mjs';

const require = createRequire(join(process.env.NODE_PATH, 'playwright-core', 'package.json'));
const { chromium } = require('playwright-core');

const url = process.env.SERVE_URL;
let context, page;
const pageErrors = [];

before(async () => {
  const profile = mkdtempSync(join(process.env.USER_DATA_ROOT, 'chromium-'));
  context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1100, height: 860 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader',
           '--use-angle=swiftshader'],
  });
  page = context.pages()[0] || await context.newPage();
  page.on('pageerror', (e) => pageErrors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });
  await page.goto(url);
  await page.waitForFunction(() => /shapes in the collection/.test(document.querySelector('#store-summary').textContent));
});

after(async () => { if (context) await context.close(); });

test('an uploaded shared mesh finds itself first', async () => {
  await page.setInputFiles('#file-input', process.env.UPLOAD);
  await page.waitForSelector('#results .card');
  const names = await page.$$eval('#results .card', (cards) => cards.map((c) => c.dataset.name));
  assert.equal(names[0], 'airplane_061');
  const first = await page.textContent('#results .card .scores');
  assert.match(first, /resemblance 1\.000 · verified 1\.000/);
  // Every card's thumbnail loaded as an image.
  await page.waitForFunction(() => [...document.querySelectorAll('#results img')].every((i) => i.complete));
  const widths = await page.$$eval('#results img', (imgs) => imgs.map((i) => i.naturalWidth));
  assert.ok(widths.length > 1 && widths.every((w) => w === 240), `thumbnail widths ${widths}`);
});

test('a result opens a 3-D view whose canvas is not blank', async () => {
  // The planted moved copy finds its original, in the pose the matched shingles verify.
  await page.setInputFiles('#file-input', process.env.PLANTED_B_FILE);
  await page.waitForFunction((n) => document.querySelector('#query-summary').textContent.startsWith(n),
                             process.env.PLANTED_B);
  const card = page.locator(`#results .card[data-name="${process.env.PLANTED_A}"]`);
  assert.match(await card.textContent(), /verified (0\.9|1\.0)/);
  await card.click();
  await page.waitForSelector('#viewer-canvas[data-ready="true"] canvas', { timeout: 20000 });
  const share = differingShare(await page.locator('#viewer-canvas canvas').screenshot());
  assert.ok(share > 0.01, `only ${(100 * share).toFixed(2)} % of the canvas is drawn`);
  await page.screenshot({ path: process.env.SCREENSHOT });
  await page.keyboard.press('Escape');
  assert.equal(await page.isHidden('#viewer'), true);
});

test('the results work from the keyboard', async () => {
  // Tab reaches the cards; Enter opens the 3-D view with the focus on its close button; Escape
  // closes it and gives the focus back to the card.
  await page.focus('#results li:nth-child(1) .card');
  await page.keyboard.press('Tab');
  const second = await page.evaluate(() => document.activeElement.dataset.name);
  assert.ok(second, 'Tab from the first card reaches no card');
  await page.keyboard.press('Enter');
  await page.waitForSelector('#viewer:not([hidden])');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'viewer-close');
  await page.keyboard.press('Escape');
  assert.equal(await page.isHidden('#viewer'), true);
  assert.equal(await page.evaluate(() => document.activeElement.dataset.name), second);
});

test('the map shows every shape', async () => {
  await page.click('#tab-map');
  await page.waitForSelector('#map-plot circle');
  const names = await page.$$eval('#map-plot circle', (cs) => cs.map((c) => c.dataset.name));
  assert.equal(names.length, Number(process.env.SHAPES));
  assert.equal(new Set(names).size, names.length);
  // A point is a button: Enter on it searches with that shape, which comes first.
  await page.focus(`#map-plot circle[data-name="${process.env.PLANTED_A}"]`);
  await page.keyboard.press('Enter');
  await page.waitForFunction((n) => document.querySelector('#results .card')?.dataset.name === n,
                             process.env.PLANTED_A);
  assert.equal(await page.isVisible('#search-view'), true);
});

test('the duplicates view lists the planted pair', async () => {
  await page.click('#tab-duplicates');
  await page.waitForSelector('#duplicate-groups li.group');
  const groups = await page.$$eval('#duplicate-groups li.group', (gs) => gs.map((g) => g.textContent));
  const planted = groups.find((g) => g.includes(process.env.PLANTED_B));
  assert.ok(planted, `no group holds ${process.env.PLANTED_B}: ${groups.join(' | ')}`);
  assert.ok(planted.includes(process.env.PLANTED_A));
  assert.match(planted, /copy/);
});

test('a bad upload shows its error on the page', async () => {
  await page.click('#tab-search');
  await page.setInputFiles('#file-input', process.env.BAD_UPLOAD);
  await page.waitForSelector('#error:not([hidden])');
  const message = await page.textContent('#error');
  assert.match(message, /^broken\.ply: /);
  assert.equal(await page.$$eval('#results .card', (c) => c.length), 0);
});

test('the page works at phone width', async () => {
  await page.setViewportSize({ width: 375, height: 740 });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 0, `the page is ${overflow} px wider than the phone`);
  await page.setViewportSize({ width: 1100, height: 860 });
});

test('no script errors', () => {
  // The bad upload's 400 is logged by Chromium as a failed resource; nothing else may be.
  const unexpected = pageErrors.filter((e) => !/status of 400/.test(e));
  assert.deepEqual(unexpected, []);
});
