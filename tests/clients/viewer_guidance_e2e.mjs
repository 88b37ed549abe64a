// The web viewer's guidance panel in headless Debian Chromium (playwright-core), served by a real
// dupin-server at /viewer/: a click on the input mesh places an attractor (listed, removable), a
// press-drag and successive clicks draw guide strokes on the surface, a press-drag in the other
// drawing mode a feature curve, the orientation and a panel-size limit are typed in; all are
// drawn over the mesh, sent with the remesh request (its query string, read here as the page
// sent it) and the result is the server's answer to them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { Client } from '../../clients/js/src/index.js';
import { canvasPixels, viewerPageWithMesh, viewerSuite } from './viewer_test_util.mjs';

// heightField's saddle (size 10): a point the page placed must lie on it.
const saddleZ = (x, y) => 0.15 * (x * x - y * y) / 10;

const suite = viewerSuite('guidance');

function assertOnSaddle(p, what) {
  assert.equal(p.length, 3, what);
  assert.ok(Math.abs(p[2] - saddleZ(p[0], p[1])) < 0.02, `${what} ${JSON.stringify(p)} is not on the surface`);
}

test('viewer: attractors and guide strokes placed on the mesh, sent with the remesh, result drawn', async () => {
  const { obj, page, errors, sent } = await viewerPageWithMesh(suite.browser, suite.tmp, 'saddle');
  const data = (key) => page.getAttribute('#guidance', `data-${key}`);
  const pixels = async (kind) => { await page.waitForTimeout(250); return (await canvasPixels(page, kind)).n; };
  try {
    await page.goto(`${suite.srv.url}/viewer/`);
    await page.setInputFiles('#file', obj);
    await page.waitForFunction(() => !document.getElementById('remesh').disabled);
    const box = await page.locator('#view').boundingBox();
    const at = (fx, fy) => [box.x + fx * box.width, box.y + fy * box.height];
    // A press-drag in `mode` from one point of the view to another (fractions of its size).
    const drag = async (mode, from, to) => {
      await page.selectOption('#guide_mode', mode);
      await page.mouse.move(...at(...from));
      await page.mouse.down();
      await page.mouse.move(...at(...to), { steps: 40 });
      await page.mouse.up();
    };
    assert.equal(await pixels('attractor'), 0);
    assert.equal(await pixels('stroke'), 0);
    assert.equal(await pixels('featureStroke'), 0);

    // Attractors: a click places one where the mesh is under the pointer; a drag orbits instead.
    await page.selectOption('#guide_mode', 'attractor');
    await page.fill('#attractor_factor', '0.4');
    await page.selectOption('#attractor_falloff', 'smooth');
    await page.mouse.click(...at(0.5, 0.5));
    await page.mouse.click(...at(0.6, 0.55));
    assert.equal(await data('attractors'), '2');
    await page.mouse.move(...at(0.3, 0.3));
    await page.mouse.down();
    await page.mouse.move(...at(0.35, 0.3), { steps: 5 });
    await page.mouse.up();
    assert.equal(await data('attractors'), '2', 'a drag placed an attractor');
    assert.equal(await page.locator('#attractor_list li').count(), 2);
    await page.click('#attractor_list li[data-index="1"] button.remove');
    assert.equal(await data('attractors'), '1');
    const radius = Number(await page.inputValue('#attractor_radius'));
    assert.ok(radius > 0, 'no default attractor radius');

    // Guide strokes: a press-drag across the mesh, then one clicked point by point.
    await drag('stroke', [0.35, 0.5], [0.65, 0.5]);
    assert.equal(await data('strokes'), '1');
    for (const fy of [0.35, 0.4, 0.45]) await page.mouse.click(...at(0.45, fy));
    await page.click('#finish_stroke');
    assert.equal(await data('strokes'), '2');
    assert.ok((await pixels('attractor')) > 20, 'the attractor is not drawn');
    assert.ok((await pixels('stroke')) > 50, 'the strokes are not drawn');

    // A feature curve: drawn like a stroke, in its own colour, sent as a feature polyline.
    await drag('feature', [0.5, 0.3], [0.5, 0.7]);
    assert.equal(await data('features'), '1');
    assert.equal(await data('strokes'), '2', 'the feature curve counted as a guide stroke');
    assert.ok((await pixels('featureStroke')) > 50, 'the feature curve is not drawn');

    await page.fill('#orient_x', '1');
    await page.fill('#max_panel_diameter', '1.2');
    await page.click('#remesh');
    await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
    assert.equal(sent.length, 1);
    const q = sent[0];
    const attractors = JSON.parse(q.get('attractors'));
    assert.equal(attractors.length, 1);
    assert.deepEqual([attractors[0].radius, attractors[0].factor, attractors[0].falloff], [radius, 0.4, 'smooth']);
    assertOnSaddle(attractors[0].points[0], 'the attractor');
    assert.ok(Math.hypot(attractors[0].points[0][0], attractors[0].points[0][1]) < 2, 'the centre click landed far from the centre');
    const strokes = JSON.parse(q.get('guide_curves'));
    assert.equal(strokes.length, 2);
    assert.ok(strokes[0].length >= 3 && strokes[0].length <= 32, `${strokes[0].length} points in the drawn stroke`);
    assert.equal(strokes[1].length, 3);
    strokes.flat().forEach((p, i) => assertOnSaddle(p, `stroke point ${i}`));
    const features = JSON.parse(q.get('feature_polylines'));
    assert.equal(features.length, 1);
    assert.ok(features[0].length >= 3 && features[0].length <= 32, `${features[0].length} points in the feature curve`);
    features[0].forEach((p, i) => assertOnSaddle(p, `feature point ${i}`));
    assert.equal(q.get('orientation'), '[1,0,0]');
    assert.equal(q.get('max_panel_diameter'), '1.2');

    // The result on screen is the server's answer to these parameters.
    const cell = async (key) => page.textContent(`#stats tr[data-key="${key}"] td:last-child`);
    const expected = await new Client(suite.srv.url).remeshObj(readFileSync(obj, 'utf8'), Object.fromEntries(q));
    assert.equal(Number(await cell('faces')), expected.numFaces);
    assert.equal(expected.statistics.features.given_polylines, 1, 'the server did not take the feature curve');
    const ps = expected.statistics.panel_size;
    assert.ok(ps.size_multiplier.min < 1, 'the attractor made no cell smaller');
    assert.equal(Number(await cell('panel_size.size_multiplier.min')), Number(ps.size_multiplier.min.toPrecision(4)));
    assert.equal(Number(await cell('panel_size.faces_above_max')), ps.faces_above_max);
    assert.equal(await page.$('#stats tr[data-key="panel_size.above_max"]'), null, 'the index list fills the table');
    await page.uncheck('#show_input');
    assert.ok((await pixels('ink')) > 0.05 * box.width * box.height, 'the result is not drawn');
    assert.ok(!(await page.isDisabled('#download')));

    // Cleared, nothing is drawn or sent; a new mesh starts without guidance.
    await page.selectOption('#guide_mode', 'view');
    await page.click('#clear_attractors');
    await page.click('#clear_strokes');
    assert.equal(await pixels('attractor'), 0);
    assert.equal(await pixels('stroke'), 0);
    assert.equal(await pixels('featureStroke'), 0);
    await page.fill('#orient_x', '0');
    await page.fill('#max_panel_diameter', '0');
    await page.evaluate(() => { document.getElementById('stats').tBodies[0].replaceChildren(); });
    await page.click('#remesh');
    await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
    for (const k of ['attractors', 'guide_curves', 'feature_polylines', 'orientation', 'max_panel_diameter']) assert.equal(sent[1].get(k), null, k);

    // Without a direction, the angle in plan is sent as the orientation (one number), and taken.
    await page.fill('#orient_angle', '30');
    await page.evaluate(() => { document.getElementById('stats').tBodies[0].replaceChildren(); });
    await page.click('#remesh');
    await page.waitForSelector('#stats tr[data-key="faces"]', { timeout: 60000 });
    assert.equal(sent[2].get('orientation'), '30');
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});
