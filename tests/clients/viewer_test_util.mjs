// Shared by the viewer's end-to-end tests: the suite's server, browser and scratch directory, a
// page opened on a generated mesh, and canvas pixels of one colour class, counted in the page.
import { after, before } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { REPO, heightField, launchChromium, startServer } from './dupin_test_server.mjs';
import { objText } from '../../clients/js/src/index.js';

export const DIST = join(REPO, 'clients', 'viewer', 'dist');
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

// A dupin-server serving the built viewer, a headless Chromium and a scratch directory, started
// before the file's tests and stopped after them: the returned object's srv, browser and tmp are
// set once `before` has run.
export function viewerSuite(label) {
  const suite = {};
  before(async () => {
    assert.ok(existsSync(join(DIST, 'index.html')), `viewer not built: ${DIST}/index.html missing (npm run build in clients/viewer)`);
    assert.ok(existsSync(CHROMIUM), `Chromium not found at ${CHROMIUM} (Debian package chromium)`);
    suite.srv = await startServer({ workers: 1, queue: 4, viewer_dir: DIST });
    suite.tmp = mkdtempSync(join(tmpdir(), `dupin-viewer-${label}-`));
    suite.browser = await launchChromium();
  });
  after(async () => {
    await suite.browser?.close();
    await suite.srv?.stop();
    if (suite.tmp) rmSync(suite.tmp, { recursive: true, force: true });
  });
  return suite;
}

// A height field of `kind` written as OBJ into `dir`, and a new page of the viewer's size that
// collects its errors and the query strings of its remesh requests.
export async function viewerPageWithMesh(browser, dir, kind) {
  const { vertices, faces } = heightField(12, 10, kind);
  const obj = join(dir, `${kind}.obj`);
  writeFileSync(obj, objText(vertices, faces));
  const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  const sent = [];
  page.on('request', (r) => { if (r.method() === 'POST' && r.url().includes('/v1/remesh')) sent.push(new URL(r.url()).searchParams); });
  return { obj, page, errors, sent };
}

// Classes: 'above' the above-tolerance magenta (blue far above green; the planarity ramp's blue is
// a constant 0.24, the background and input mesh are grey); 'feature' the feature curves' #0a84ff,
// a blue no face colour, grey or background has; 'attractor' the attractor markers' #ff7800
// (no blue, which every lit face colour has); 'stroke' the guide strokes' #00e5ff (no red, green
// and blue both high: no face colour, grey or feature blue); 'featureStroke' the drawn feature
// curves' #2020ff (deep blue: the feature curves' blue has more green, no face colour has it);
// 'ink' anything off the background
// (#f4f5f7).
export async function canvasPixels(page, kind) {
  return page.evaluate((which) => {
    const classes = {
      above: (r, g, b) => b > 100 && b - g > 80 && r - g > 60,
      feature: (r, g, b) => b > 200 && r < 90 && g > 90 && g < 180,
      attractor: (r, g, b) => r > 200 && g > 80 && g < 170 && b < 20,
      stroke: (r, g, b) => r < 60 && g > 200 && b > 200,
      featureStroke: (r, g, b) => r < 80 && g < 80 && b > 180,
      ink: (r, g, b) => Math.abs(r - 244) + Math.abs(g - 245) + Math.abs(b - 247) > 30,
    };
    const match = classes[which];
    const c = document.getElementById('view');
    const t = document.createElement('canvas');
    t.width = c.width; t.height = c.height;
    const g = t.getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, t.width, t.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (match(d[i], d[i + 1], d[i + 2])) n++;
    return { n, total: d.length / 4 };
  }, kind);
}
