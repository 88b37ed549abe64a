// End-to-end test of the web viewer (clients/viewer/dist) in headless Debian Chromium driven by
// playwright-core: the page is served at /viewer/ on the same origin as a real dupin-server
// (a small Node proxy stands in for the route until the server serves /viewer itself); it loads
// a generated OBJ through the file picker, remeshes with method=tpi, and checks the statistics
// table and the face-type legend against the server's own answer (one count per type, a unit on
// every distance row), that the canvas is not blank, the colour modes (plane
// distance: tolerance and max in the legend, faces above the tolerance drawn in the colour that
// stands out), that a server error is shown in words (and the old result cleared), that a server
// on another origin works with DUPIN_CORS_ORIGINS and is named as a CORS refusal without, that
// a creased mesh's feature curves are drawn (and hidden by their checkbox) with the feature
// angle and alignment options sent along; it saves a screenshot
// ($DUPIN_VIEWER_SCREENSHOT or ./viewer-e2e.png).
import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, normalize } from 'node:path';
import { REPO, freePort, heightField, launchChromium, startServer } from './dupin_test_server.mjs';
import { Client, objText } from '../../clients/js/src/index.js';
import { canvasPixels, viewerPageWithMesh } from './viewer_test_util.mjs';

const DIST = join(REPO, 'clients', 'viewer', 'dist');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const SHOT = process.env.DUPIN_VIEWER_SCREENSHOT || join(process.cwd(), 'viewer-e2e.png');
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css' };
// The viewer's number format in the legend (3 significant digits, small values as exponents).
const num = (x) => (x !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : String(Number(x.toPrecision(3))));

let srv, front, browser, tmp, frontUrl;

function serveFront(upstream) {
  return http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    if (url.pathname === '/viewer') { res.writeHead(301, { Location: '/viewer/' }); return res.end(); }
    if (url.pathname.startsWith('/viewer/')) {
      const rel = normalize(url.pathname.slice('/viewer/'.length) || 'index.html');
      const file = join(DIST, rel);
      if (rel.startsWith('..') || !existsSync(file)) { res.writeHead(404); return res.end(); }
      res.writeHead(200, { 'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream' });
      return res.end(readFileSync(file));
    }
    const up = new URL(upstream);
    const p = http.request({ host: up.hostname, port: up.port, path: req.url, method: req.method, headers: req.headers }, (r) => {
      res.writeHead(r.statusCode, r.headers);
      r.pipe(res);
    });
    p.on('error', () => { res.writeHead(502); res.end(); });
    req.pipe(p);
  });
}

before(async () => {
  assert.ok(existsSync(join(DIST, 'index.html')), `viewer not built: ${DIST}/index.html missing (npm run build in clients/viewer)`);
  assert.ok(existsSync(CHROMIUM), `Chromium not found at ${CHROMIUM} (Debian package chromium)`);
  srv = await startServer({ workers: 2, queue: 4 });
  const port = await freePort();
  front = serveFront(srv.url);
  await new Promise((r) => front.listen(port, '127.0.0.1', r));
  frontUrl = `http://127.0.0.1:${port}`;
  tmp = mkdtempSync(join(tmpdir(), 'dupin-viewer-'));
  browser = await launchChromium();
});

after(async () => {
  await browser?.close();
  await new Promise((r) => (front ? front.close(r) : r()));
  await srv?.stop();
  if (tmp) rmSync(tmp, { recursive: true, force: true });
});

async function aboveTolerancePixels(page) {
  const { n, total } = await canvasPixels(page, 'above');
  return n / total;
}

// Fraction of canvas pixels that differ from the background colour.
async function canvasInk(page) {
  const { n, total } = await canvasPixels(page, 'ink');
  return n / total;
}

// Opens the viewer at `url` in a new page, loads `file` through the file picker, picks `method`
// (when given), presses Remesh and waits for the statistics table, or with `expect: 'error'` for
// the error box. Returns the page, the page errors seen and the file line shown after loading.
async function openAndRemesh(url, file, { viewport, method, expect = 'stats' } = {}) {
  const page = await browser.newPage(viewport ? { viewport } : {});
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.setInputFiles('#file', file);
  await page.waitForFunction(() => !document.getElementById('remesh').disabled);
  const filename = await page.textContent('#filename');
  if (method) await page.selectOption('#method', method);
  await page.click('#remesh');
  if (expect === 'error') await page.waitForSelector('#error', { state: 'visible', timeout: 30000 });
  else await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
  return { page, errors, filename };
}

test('viewer: load, remesh, statistics, canvas, errors, screenshot', async () => {
  const { vertices, faces } = heightField(12, 10, 'saddle');
  const obj = join(tmp, 'saddle.obj');
  writeFileSync(obj, objText(vertices, faces));
  const expected = await new Client(srv.url).remeshObj(readFileSync(obj, 'utf8'), { method: 'tpi' });

  const { page, errors: consoleErrors, filename } = await openAndRemesh(`${frontUrl}/viewer`, obj,
    { viewport: { width: 1200, height: 800 }, method: 'tpi' });
  assert.match(filename, /saddle\.obj.*288 triangles/);
  const cell = async (key) => page.textContent(`#stats tr[data-key="${key}"] td:last-child`);
  assert.equal(Number(await cell('faces')), expected.numFaces);
  assert.equal(Number(await cell('vertices')), expected.vertices.length);
  assert.equal(Number(await cell('structure.num_non_hex')), expected.statistics.structure.num_non_hex);
  for (const [t, n] of Object.entries(expected.faceTypeCounts())) assert.equal(Number(await cell(`faces: ${t}`)), n);
  // One count per face type: the table's "faces: <type>" rows and the legend are the JSON's
  // structure.face_types, the older structure.*_hex rows the same hexagon counts.
  const byType = expected.statistics.structure.face_types;
  assert.ok(byType.boundary_cell > 0, 'an open saddle has boundary cells');
  for (const [t, n] of Object.entries(byType)) {
    if (n) assert.equal(Number(await cell(`faces: ${t}`)), n, t);
    else assert.equal(await page.$(`#stats tr[data-key="faces: ${t}"]`), null, t);
  }
  for (const [old, t] of [['convex_hex', 'hex_convex'], ['rectangular_hex', 'hex_rectangular'], ['concave_hex', 'hex_concave']]) {
    assert.equal(Number(await cell(`structure.${old}`)), byType[t], old);
  }
  // Every distance row names its unit (model units, % of the bbox diagonal, or × a length).
  const labels = await page.$$eval('#stats tbody tr', (rows) => rows.map((r) => [r.dataset.key, r.cells[0].textContent]));
  const distanceRows = labels.filter(([k]) => /distance|^flatness\.(tolerance|max|mean)/.test(k));
  assert.ok(distanceRows.length >= 8, JSON.stringify(distanceRows));
  for (const [k, label] of distanceRows) assert.match(label, /\((model units|% of bbox diagonal|× face diameter|× mean edge length)\)$/, k);
  assert.equal(labels.find(([k]) => k === 'distance.max')[1], 'distance.max (% of bbox diagonal)');
  assert.match(await page.textContent('#legend'), /planarity/);
  await page.waitForTimeout(300);  // a few animation frames
  const inkResult = await canvasInk(page);
  assert.ok(inkResult > 0.05, `canvas looks blank (${(100 * inkResult).toFixed(2)} % drawn)`);
  await page.screenshot({ path: SHOT });
  console.log(`viewer screenshot: ${SHOT} (${(100 * inkResult).toFixed(1)} % of the canvas drawn)`);

  // Toggles: hiding both meshes leaves the canvas (nearly) empty; colour modes swap the legend.
  await page.uncheck('#show_input');
  await page.uncheck('#show_result');
  await page.waitForTimeout(200);
  assert.ok((await canvasInk(page)) < inkResult / 4, 'hiding input and result did not clear the view');
  await page.check('#show_result');
  await page.selectOption('#color_by', 'curvature');
  assert.match(await page.textContent('#legend'), /curvature class.*planar.*elliptic/s);
  await page.selectOption('#color_by', 'type');
  assert.match(await page.textContent('#legend'), /hex_convex/);
  for (const [t, n] of Object.entries(byType)) {
    assert.equal(Number(await page.textContent(`#legend .row[data-key="${t}"] .n`)), n, `legend ${t}`);
  }
  await page.selectOption('#color_by', 'plane_distance');
  const fl = expected.flatness;
  const legend = async () => page.textContent('#legend');
  assert.match(await legend(), /plane distance/);
  assert.match(await legend(), new RegExp(`tolerance: ${num(fl.tolerance_relative)} × face diameter`));
  assert.match(await legend(), new RegExp(`max: ${num(fl.max)} model units `));
  assert.match(await legend(), new RegExp(`above tolerance: ${fl.faces_above_tolerance} of ${expected.numFaces} faces`));
  await page.check('#show_sing');

  // Download gives the OBJ of the result.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
  const saved = join(tmp, 'dl.obj');
  await download.saveAs(saved);
  const lines = readFileSync(saved, 'utf8').split('\n');
  assert.equal(lines.filter((l) => l.startsWith('f ')).length, expected.numFaces);

  // Plane distance against an absolute tolerance: the soft solver at the median plane distance
  // leaves about half the faces above it, drawn magenta; guided projection meets it: none.
  await page.uncheck('#show_sing');
  const text = readFileSync(obj, 'utf8');
  const soft = { planarize_solver: 'local_global' };
  const pd = [...(await new Client(srv.url).remeshObj(text, soft)).planeDistance].sort((a, b) => a - b);
  const tol = Number(pd[pd.length >> 1].toPrecision(3));
  const want = await new Client(srv.url).remeshObj(text, { ...soft, planarity_tolerance: tol });
  const above = want.facesAboveTolerance().length;
  assert.ok(above > 0 && above < want.numFaces, `${above} of ${want.numFaces} above ${tol}`);
  await page.selectOption('#method', 'dupin');
  await page.selectOption('#planarize_solver', 'local_global');
  await page.fill('#planarity_tolerance', String(tol));
  const remeshAndWait = async () => {
    await page.evaluate(() => { document.getElementById('stats').tBodies[0].replaceChildren(); });
    await page.click('#remesh');
    await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
    await page.waitForTimeout(300);
  };
  await remeshAndWait();
  assert.match(await legend(), new RegExp(`tolerance: ${num(tol)} model units`));
  assert.match(await legend(), new RegExp(`max: ${num(want.flatness.max)} `));
  assert.match(await legend(), new RegExp(`above tolerance: ${above} of ${want.numFaces} faces`));
  assert.equal(Number(await cell('faces above tolerance')), above);
  const magentaSoft = await aboveTolerancePixels(page);
  assert.ok(magentaSoft > 0.005, `faces above the tolerance do not stand out (${(100 * magentaSoft).toFixed(2)} % magenta)`);
  await page.selectOption('#planarize_solver', 'guided_projection');
  await remeshAndWait();
  assert.match(await legend(), new RegExp(`above tolerance: 0 of \\d+ faces`));
  const magentaHard = await aboveTolerancePixels(page);
  assert.ok(magentaHard < magentaSoft / 20, `no face is above the tolerance, yet ${(100 * magentaHard).toFixed(2)} % magenta`);
  // The other modes do not use the magenta.
  await page.selectOption('#planarize_solver', 'local_global');
  await remeshAndWait();
  await page.selectOption('#color_by', 'planarity');
  await page.waitForTimeout(200);
  assert.ok((await aboveTolerancePixels(page)) < magentaSoft / 20, 'planarity mode drew magenta');
  await page.selectOption('#color_by', 'plane_distance');
  await page.waitForTimeout(200);
  await page.screenshot({ path: SHOT.replace(/\.png$/, '-plane-distance.png') });

  // A server error is shown in words, with the field.
  await page.fill('#a', '1000');
  await page.click('#remesh');
  await page.waitForSelector('#error', { state: 'visible', timeout: 30000 });
  const err = await page.textContent('#error');
  assert.match(err, /not accepted.*a must be in/s);
  assert.match(err, /params\.a/);
  // ... and the result of the earlier parameters is gone, not left on screen as if current.
  assert.equal(await page.$$eval('#stats tbody tr', (rows) => rows.length), 0);
  assert.ok(await page.isDisabled('#download'));
  assert.deepEqual(consoleErrors, []);
  await page.close();
});

async function featurePixels(page) {
  return (await canvasPixels(page, 'feature')).n;
}

test('viewer: feature curves of a creased mesh, feature angle and alignment sent', async () => {
  const { obj, page, errors, sent } = await viewerPageWithMesh(browser, tmp, 'roof');
  try {
    await page.goto(`${frontUrl}/viewer/`);
    await page.setInputFiles('#file', obj);
    await page.waitForFunction(() => !document.getElementById('remesh').disabled);
    await page.fill('#feature_angle', '40');
    await page.check('#align_features');
    await page.click('#remesh');
    await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
    assert.equal(sent.length, 1);
    assert.equal(sent[0].get('feature_angle'), '40');
    assert.equal(sent[0].get('align_features'), 'true');
    assert.equal(sent[0].get('align_boundary'), 'false');
    const segments = Number(await page.getAttribute('#show_features', 'data-segments'));
    assert.ok(segments > 0, `no feature curve segments drawn (${segments})`);
    assert.ok(Number(await page.textContent('#stats tr[data-key="feature curves"] td:last-child')) >= 1);
    await page.uncheck('#show_input');
    await page.waitForTimeout(300);
    const shown = await featurePixels(page);
    assert.ok(shown > 20, `the feature curves are not on the canvas (${shown} pixels)`);
    await page.uncheck('#show_features');
    await page.waitForTimeout(200);
    assert.ok((await featurePixels(page)) < shown / 10, 'unchecking "feature curves" did not hide them');
    // The 53-degree ridge is below a feature angle of 60: nothing to draw then.
    await page.check('#show_features');
    await page.fill('#feature_angle', '60');
    await page.evaluate(() => { document.getElementById('stats').tBodies[0].replaceChildren(); });
    await page.click('#remesh');
    await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
    assert.equal(sent[1].get('feature_angle'), '60');
    assert.equal(await page.getAttribute('#show_features', 'data-segments'), '0');
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

// The page on one origin, the server on another (?server=URL): the call works when the server
// allows the page's origin (DUPIN_CORS_ORIGINS), and the error names CORS when it does not.
test('viewer: cross-origin server with and without CORS, OFF input', async () => {
  const { vertices, faces } = heightField(12, 10, 'saddle');
  const off = join(tmp, 'saddle.off');
  writeFileSync(off, `OFF\n${vertices.length} ${faces.length} 0\n${vertices.map((v) => v.join(' ')).join('\n')}\n` +
    `${faces.map((f) => `${f.length} ${f.join(' ')}`).join('\n')}\n`);
  const allowed = await startServer({ workers: 1, queue: 2, cors_origins: frontUrl });
  try {
    const viewer = (server) => `${frontUrl}/viewer/?server=${encodeURIComponent(server)}`;
    const { page, filename } = await openAndRemesh(viewer(allowed.url), off,
      { viewport: { width: 1000, height: 700 }, method: 'tpi' });
    assert.match(filename, /saddle\.off.*288 triangles/);
    assert.ok(Number(await page.textContent('#stats tr[data-key="faces"] td:last-child')) > 0);
    await page.close();

    // no allow-list
    const { page: refused } = await openAndRemesh(viewer(srv.url), off, { method: 'tpi', expect: 'error' });
    const text = await refused.textContent('#error');
    assert.match(text, /CORS/);
    assert.match(text, new RegExp(`DUPIN_CORS_ORIGINS=${frontUrl.replace(/[.]/g, '\\.')}`));
    await refused.close();

    const { page: nobody } = await openAndRemesh(viewer(`http://127.0.0.1:${await freePort()}`), off, { expect: 'error' });
    const gone = await nobody.textContent('#error');
    assert.match(gone, /could not be reached/);
    assert.doesNotMatch(gone, /CORS/);
    await nobody.close();
  } finally {
    await allowed.stop();
  }
});

// -- progress bar and Cancel (a server of its own: one worker, no queue, test hooks) -----------
const STAGE_NAMES = ['validate', 'features', 'curvature', 'metric', 'curvature_shape', 'field', 'param', 'extract',
  'reshape', 'planarize', 'measure'];

async function busyWorkers(url) {
  return (await (await fetch(`${url}/readyz`)).json()).workers_busy;
}

test('viewer: progress bar with stage names, Cancel frees the worker', async () => {
  const own = await startServer({ workers: 1, queue: 0, test_hooks: 1, cors_origins: frontUrl });
  const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  try {
    // Big enough (about 29k triangles, a second's run or more) that the stages' events do not
    // all arrive in one read: a 3k-triangle dome ran in 0.3 s and showed only "measure" on a
    // loaded machine, and so did a 10k one once the pipeline took half a second for it.
    const { vertices, faces } = heightField(120, 10, 'dome');
    const obj = join(tmp, 'dome.obj');
    writeFileSync(obj, objText(vertices, faces));
    // Straight to the server (CORS allowed): closing the request must reach it.
    await page.goto(`${frontUrl}/viewer/?server=${encodeURIComponent(own.url)}`);
    await page.setInputFiles('#file', obj);
    await page.waitForFunction(() => !document.getElementById('remesh').disabled);
    assert.equal(await page.isVisible('#progress'), false);
    await page.evaluate(() => {
      window.seen = [];
      const label = document.getElementById('progress_stage');
      new MutationObserver(() => window.seen.push([label.textContent, document.getElementById('progress_bar').value]))
        .observe(label, { childList: true, characterData: true, subtree: true });
    });
    await page.click('#remesh');
    await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
    const seen = await page.evaluate(() => window.seen);
    // Events that arrive in one read show only the last (on a loaded machine a whole run of
    // quick stages can): at least two stages by name, and a long one with its percentage.
    const shown = new Set(seen.map(([t]) => t.split(' ')[0]).filter((t) => STAGE_NAMES.includes(t)));
    assert.ok(shown.size >= 2, `fewer than two stages shown: ${JSON.stringify(seen)}`);
    assert.ok(seen.some(([t]) => /^(field|param|extract|planarize|measure) ([1-9]\d?) %$/.test(t)), JSON.stringify(seen));
    for (let i = 1; i < seen.length; i++) assert.ok(seen[i][1] >= seen[i - 1][1], 'the bar went back');
    assert.equal(await page.isVisible('#progress'), false, 'the bar stays after the result');

    // Cancel: the job would hold the only worker for a minute.
    await page.route(`${own.url}/v1/remesh*`, (route) => route.continue(
      route.request().method() === 'POST' ? { url: `${route.request().url()}&_test_sleep_ms=60000` } : {}));
    await page.click('#remesh');
    await page.waitForSelector('#progress', { state: 'visible' });
    for (let w = 0; w < 2000 && await busyWorkers(own.url) < 1; w++) await new Promise((r) => setTimeout(r, 10));
    assert.equal(await busyWorkers(own.url), 1);
    await page.click('#cancel');
    await page.waitForFunction(() => document.getElementById('status').textContent === 'cancelled', null, { timeout: 10000 });
    assert.equal(await page.isVisible('#error'), false, 'a cancel is not an error');
    assert.equal(await page.isVisible('#progress'), false);
    let busy = 1;
    for (let w = 0; w < 1000 && busy > 0; w++) {  // at most 10 s of the minute
      busy = await busyWorkers(own.url);
      if (busy > 0) await new Promise((r) => setTimeout(r, 10));
    }
    assert.equal(busy, 0, 'the worker still runs the cancelled job');
  } finally {
    await page.close();
    await own.stop();
  }
});
