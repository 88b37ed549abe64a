// The web viewer's fabrication view in headless Debian Chromium (playwright-core), served by a
// real dupin-server at /viewer/: with "panel schedule" on, hovering a face shows its panel's id
// and numbers as the server computed them; without it, the face's own; "Download cut sheets
// (SVG)" saves the server's sheets, one polygon per face.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { heightField } from './dupin_test_server.mjs';
import { Client, objText } from '../../clients/js/src/index.js';
import { viewerSuite } from './viewer_test_util.mjs';

// The hover box's number format (4 significant digits, small values as exponents).
const num = (x) => (x !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : String(Number(x.toPrecision(4))));

const suite = viewerSuite('fab');

// Moves the pointer over the canvas, centre first, until the hover box shows; its rows by key.
async function hoverAFace(page) {
  const box = await page.locator('#view').boundingBox();
  for (const [fx, fy] of [[0.5, 0.5], [0.45, 0.5], [0.55, 0.45], [0.5, 0.6], [0.4, 0.4]]) {
    await page.mouse.move(box.x + fx * box.width, box.y + fy * box.height);
    await page.waitForTimeout(100);
    if (await page.isVisible('#panel_info')) break;
  }
  assert.ok(await page.isVisible('#panel_info'), 'no hover box over the result');
  return page.evaluate(() => {
    const el = document.getElementById('panel_info');
    const rows = {};
    for (const r of el.children) rows[r.dataset.key] = r.querySelector('b').textContent;
    return { face: Number(el.dataset.face), rows };
  });
}

test('viewer: panel hover and cut-sheet download', async () => {
  const { vertices, faces } = heightField(10, 10, 'dome');
  const obj = join(suite.tmp, 'dome.obj');
  writeFileSync(obj, objText(vertices, faces));
  const expected = await new Client(suite.srv.url).remeshObj(readFileSync(obj, 'utf8'), { method: 'tpi', include: 'fabrication' });
  assert.equal(expected.panels.length, expected.numFaces);

  const page = await suite.browser.newPage({ viewport: { width: 1200, height: 800 } });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  await page.goto(`${suite.srv.url}/viewer/`);
  await page.setInputFiles('#file', obj);
  await page.waitForFunction(() => !document.getElementById('remesh').disabled);
  await page.selectOption('#method', 'tpi');
  await page.uncheck('#show_input');  // the hover reads the result, not the input drawn over it
  assert.ok(await page.isDisabled('#download_svg'), 'sheets offered before a result');
  await page.check('#fabrication');
  await page.click('#remesh');
  await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
  await page.waitForTimeout(300);

  const { face, rows } = await hoverAFace(page);
  const p = expected.panels[face];
  assert.equal(rows.panel, String(p.id));
  assert.equal(rows['panel type'], `T${p.type}`);
  assert.equal(rows.area, num(p.area));
  assert.equal(rows.perimeter, num(p.perimeter));
  assert.equal(rows['max plane distance'], num(p.max_plane_distance));
  assert.equal(rows.corners, String(p.vertices.length));
  // leaving the canvas hides it
  await page.mouse.move(5, 5);
  await page.waitForTimeout(100);
  assert.ok(!(await page.isVisible('#panel_info')));

  assert.ok(!(await page.isDisabled('#download_svg')));
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download_svg')]);
  assert.equal(download.suggestedFilename(), 'dome_sheets.svg');
  const saved = join(suite.tmp, 'sheets.svg');
  await download.saveAs(saved);
  const svg = readFileSync(saved, 'utf8');
  assert.ok(svg.startsWith('<?xml'));
  assert.equal((svg.match(/<polygon /g) ?? []).length, expected.numFaces);
  assert.ok(svg.includes(`id="panel-${p.id}"`));

  // Without the schedule the hover shows the face's own numbers.
  await page.uncheck('#fabrication');
  await page.evaluate(() => { document.getElementById('stats').tBodies[0].replaceChildren(); });
  await page.click('#remesh');
  await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
  await page.waitForTimeout(300);
  const plain = await hoverAFace(page);
  assert.equal(plain.rows.face, String(plain.face));
  assert.equal(plain.rows.panel, undefined);
  assert.deepEqual(pageErrors, []);
});
