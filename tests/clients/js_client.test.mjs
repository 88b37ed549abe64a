// clients/js against a real dupin-server: remesh from lists and OBJ, OBJ answers, errors, gzip,
// 503 retry with Retry-After, timeouts, the CLI, and .3dm round trips through rhino3dm.
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { REPO, heightField, startServer } from './dupin_test_server.mjs';
import { Client, DupinError, featureCurves, objText, parseObj, retryAfterSeconds, triangulateFace } from '../../clients/js/src/index.js';

const run = promisify(execFile);
const CLI = join(REPO, 'clients', 'js', 'bin', 'dupin-client.mjs');

function checkMesh(r) {
  assert.ok(r.vertices.length > 0 && r.faces.length > 0);
  for (const f of r.faces) {
    assert.ok(f.length >= 3);
    assert.equal(new Set(f).size, f.length);
    for (const i of f) assert.ok(i >= 0 && i < r.vertices.length, `index ${i}`);
  }
  assert.equal(r.planarity.length, r.faces.length);
  assert.equal(r.faceTypes.length, r.faces.length);
}

describe('against a server', () => {
  let srv, client, tmp;
  before(async () => {
    srv = await startServer({ workers: 2, queue: 8 });
    client = new Client(srv.url, { timeout: 120, retries: 2 });
    tmp = mkdtempSync(join(tmpdir(), 'dupin-js-'));
  });
  after(async () => {
    await srv?.stop();
    if (tmp) rmSync(tmp, { recursive: true, force: true });
  });

  test('health and info', async () => {
    assert.deepEqual(await client.health(), { live: true, ready: true });
    const info = await client.info();
    const table = info.options ?? info.params;
    for (const k of ['method', 'hex_size', 'target_faces', 'a', 'lambda', 'reshape']) assert.ok(k in table, k);
  });

  test('remesh lists with tpi', async () => {
    const { vertices, faces } = heightField(10, 10, 'saddle');
    const r = await client.remesh(vertices, faces, { method: 'tpi' });
    checkMesh(r);
    const hexes = r.faces.filter((f) => f.length === 6).length;
    assert.ok(hexes >= 0.5 * r.faces.length, `${hexes} of ${r.faces.length} hexagons`);
    assert.ok(r.faces.length <= vertices.length);
    assert.ok('total' in r.times);
    assert.ok(r.maxPlanarity < 1, `tpi faces are planar by construction, got ${r.maxPlanarity}`);
  });

  test('remesh with the default method (the full pipeline)', async () => {
    const { vertices, faces } = heightField(12, 10, 'dome');
    const r = await client.remesh(vertices, faces, { planarityTarget: 1 });
    checkMesh(r);
    assert.ok(r.faceTypes.some((t) => t.startsWith('hex_')), JSON.stringify(r.faceTypeCounts()));
    // One rule: the per-face types, counted, are the structure's counts (zeros left out).
    const byType = Object.fromEntries(Object.entries(r.statistics.structure.face_types).filter(([, n]) => n));
    assert.deepEqual(r.faceTypeCounts(), byType);
    for (const p of r.planarity) assert.ok(p >= 0 && p < 100, String(p));
    assert.ok('structure' in r.statistics);
    assert.equal(r.distance.length, r.faces.length);
    assert.ok(Math.abs(Math.max(...r.distance) - r.statistics.distance.max_out_to_in) < 1e-9);
  });

  test('layout alternatives: variants lists each with its seed, the first is the answer', async () => {
    const { vertices, faces } = heightField(10, 10, 'roof');  // two planar halves: nothing guides the rows
    const r = await client.remesh(vertices, faces, { variants: 2, variantSeed: 3 });
    assert.deepEqual(r.variants.map((v) => v.seed), [3, 4]);
    assert.deepEqual(r.variants[0].faces, r.faces);
    for (const v of r.variants) {
      checkMesh(v);
      assert.equal(v.flatness.faces_above_tolerance, 0);
    }
    assert.notDeepEqual(r.variants[1].vertices, r.variants[0].vertices);
    assert.deepEqual((await client.remesh(vertices, faces, { method: 'tpi' })).variants, []);
  });

  test('camelCase params, OBJ in, JSON and OBJ out', async () => {
    const { vertices, faces } = heightField(9, 10, 'dome');
    const text = objText(vertices, faces);
    const r = await client.remeshObj(text, { method: 'tpi', planarityTarget: 0.5 });
    checkMesh(r);
    const obj = await client.remeshObj(text, { method: 'tpi' }, { accept: 'obj' });
    const back = parseObj(obj);
    assert.equal(back.faces.length, r.faces.length);
    assert.deepEqual(parseObj(r.toObj()).faces, r.faces);
  });

  test('list params in a query string: numbers at full precision, nested lists and objects as JSON', async () => {
    const { vertices, faces } = heightField(12, 10, 'dome');
    const params = {
      orientation: [1, 0.5, 0],
      attractors: [{ points: [[1.5, -0.5, 0]], radius: 4, factor: 0.5 }],
      guideCurves: [[[-4, -4, -1], [4, 4, -1]]],
    };
    const viaQuery = await client.remeshObj(objText(vertices, faces), params);  // mesh body, params in the URL
    const viaBody = await client.remesh(vertices, faces, params);  // the same params as JSON
    checkMesh(viaQuery);
    assert.deepEqual(viaQuery.faces, viaBody.faces);
    const plain = await client.remesh(vertices, faces, {});
    assert.notDeepEqual(viaQuery.faces, plain.faces, 'the guidance changed the layout');
  });

  test('gzip body gives the same answer', async () => {
    const { vertices, faces } = heightField(10);
    const gz = new Client(srv.url, { gzipMinBytes: 1 });
    const plain = new Client(srv.url, { gzipMinBytes: null });
    const [a, b] = await Promise.all([gz.remesh(vertices, faces, { method: 'tpi' }), plain.remesh(vertices, faces, { method: 'tpi' })]);
    assert.deepEqual(a.faces, b.faces);
  });

  test('errors carry code, field, status', async () => {
    const { vertices, faces } = heightField(4);
    await assert.rejects(client.remesh(vertices, faces, { method: 'tpi', a: -3 }),
      (e) => e instanceof DupinError && e.status === 400 && e.code === 'invalid_input' && e.field === 'params.a');
    await assert.rejects(client.remesh(vertices, [...faces, [0, 1, 999]], { method: 'tpi' }),
      (e) => e instanceof DupinError && [400, 422].includes(e.status) && /faces/.test(e.field) && /999/.test(e.message));
    await assert.rejects(client.request('POST', '/v1/remesh', { body: 'x', contentType: 'image/png' }),
      (e) => e.status === 415);
    const dead = new Client('http://127.0.0.1:9', { retries: 2, backoff: 0.001 });
    await assert.rejects(dead.info(), (e) => e.code === 'connection');
    assert.equal(dead.lastAttempts, 3);
  });

  test('CLI remesh, error exit code, health', async () => {
    const { vertices, faces } = heightField(8);
    const src = join(tmp, 'in.obj'), dst = join(tmp, 'out.obj'), rep = join(tmp, 'rep.json');
    writeFileSync(src, objText(vertices, faces));
    const { stdout } = await run('node', [CLI, '--server', srv.url, 'remesh', src, '-o', dst, '--method', 'tpi', '--report', rep]);
    assert.match(stdout, /faces/);
    const report = JSON.parse(readFileSync(rep, 'utf8'));
    assert.equal(parseObj(readFileSync(dst, 'utf8')).faces.length, report.faces.length);
    // The summary's face types are the server's structure counts; every distance says its unit.
    for (const [t, n] of Object.entries(report.statistics.structure.face_types)) {
      if (n) assert.match(stdout, new RegExp(`\\b${n} ${t}\\b`), stdout);
    }
    assert.ok(report.statistics.structure.face_types.boundary_cell > 0, 'an open height field has boundary cells');
    assert.match(stdout, /max plane distance \S+ model units/);
    for (const line of stdout.split('\n').filter((l) => /distance/.test(l))) {
      assert.match(line, /model units|of its face's diameter|% of/, line);
    }
    await assert.rejects(run('node', [CLI, '--server', srv.url, 'remesh', src, '--a', '-1']),
      (e) => e.code === 3 && /params\.a/.test(e.stderr));
    const h = await run('node', [CLI, '--server', srv.url, 'health']);
    assert.equal(JSON.parse(h.stdout).ready, true);
    // --server after the command; a hex size that is most of the model (2 x 2) is refused
    // before anything is sent unless --force.
    const small = heightField(8, 2);
    const src2 = join(tmp, 'small.obj');
    writeFileSync(src2, objText(small.vertices, small.faces));
    await assert.rejects(run('node', [CLI, 'remesh', src2, '--hex-size', '1.5', '--server', srv.url]),
      (e) => e.code === 2 && /hex_size 1\.5 is \d+ % of the model's diagonal/.test(e.stderr) && /--force/.test(e.stderr));
    const forced = await run('node', [CLI, 'remesh', src2, '--hex-size', '1.5', '--force', '--server', srv.url]);
    assert.match(forced.stdout, /faces/);
  });

  test('.3dm: read meshes, remesh, write a Rhino file, read it back', async () => {
    const { loadRhino, buildMesh, read3dmMeshes } = await import('../../clients/js/src/rhino.js');
    const rh = await loadRhino();
    const doc = new rh.File3dm();
    for (const [name, kind] of [['dome', 'dome'], ['saddle', 'saddle']]) {
      const { vertices, faces } = heightField(8, 10, kind);
      const a = new rh.ObjectAttributes();
      a.name = name;
      doc.objects().add(buildMesh(rh, vertices, faces), a);
    }
    const src = join(tmp, 'in.3dm'), dst = join(tmp, 'out.3dm');
    writeFileSync(src, doc.toByteArray());
    const inMeshes = await read3dmMeshes(src);
    assert.deepEqual(inMeshes.map((m) => [m.name, m.faces.length]), [['dome', 128], ['saddle', 128]]);
    const { stdout } = await run('node', [CLI, '--server', srv.url, 'remesh-3dm', src, '-o', dst, '--method', 'tpi']);
    const counts = [...stdout.matchAll(/: (\d+) faces/g)].map((m) => Number(m[1]));
    assert.equal(counts.length, 2);
    const out = rh.File3dm.fromByteArray(new Uint8Array(readFileSync(dst)));
    const objs = out.objects();
    let meshes = 0, curves = 0;
    for (let i = 0; i < objs.count; i++) {
      const o = objs.get(i);
      const g = o.geometry();
      if (g instanceof rh.Mesh) meshes++;
      if (g instanceof rh.PolylineCurve) {
        curves++;
        assert.ok(g.isClosed);
        assert.ok(Number.isFinite(Number(o.attributes().getUserString('dupin.planarity_percent'))));
        assert.ok(Number.isFinite(Number(o.attributes().getUserString('dupin.distance_percent'))));
      }
    }
    assert.equal(meshes, 2);
    assert.equal(curves, counts[0] + counts[1]);
    const back = await read3dmMeshes(dst);
    assert.deepEqual(back.map((m) => m.name), ['dome PHex', 'saddle PHex']);
  });

  test('feature curves: the roof ridge in model units, feature_angle, on their own .3dm layer', async () => {
    const { vertices, faces } = heightField(12, 10, 'roof');
    const r = await client.remesh(vertices, faces, { featureAngle: 30, alignFeatures: true, stopAfter: 'extract' });
    const curves = r.featureCurves;
    assert.ok(curves.length >= 1, JSON.stringify(r.statistics.features));
    assert.deepEqual(featureCurves(r.raw), curves);
    let length = 0;
    for (const c of curves) {
      for (const p of c) assert.ok(Math.abs(p[1]) < 1e-9 && Math.abs(p[2] - 2.5) < 1e-9, `${p} is not on the ridge`);
      for (let i = 1; i < c.length; i++) length += Math.hypot(...[0, 1, 2].map((k) => c[i][k] - c[i - 1][k]));
    }
    assert.ok(Math.abs(length - 10) < 1e-9, `ridge length ${length}`);
    // 53 degrees is below a feature angle of 60: no crease then.
    assert.deepEqual((await client.remesh(vertices, faces, { feature_angle: 60, stop_after: 'extract' })).featureCurves, []);
    assert.deepEqual(featureCurves({}), []);

    const { loadRhino, write3dm } = await import('../../clients/js/src/rhino.js');
    const rh = await loadRhino();
    const dst = join(tmp, 'features.3dm');
    await write3dm(dst, [{ name: 'roof', result: r }]);
    const doc = rh.File3dm.fromByteArray(new Uint8Array(readFileSync(dst)));
    let layer = -1;
    for (let i = 0; i < doc.layers().count; i++) if (doc.layers().get(i).name === 'dupin feature curves') layer = i;
    assert.ok(layer >= 0, 'no feature curve layer');
    const onLayer = [];
    for (let i = 0; i < doc.objects().count; i++) {
      const o = doc.objects().get(i);
      if (o.attributes().layerIndex === layer) onLayer.push(o.geometry());
    }
    assert.equal(onLayer.length, curves.length);
    for (const [i, g] of onLayer.entries()) {
      assert.ok(g instanceof rh.PolylineCurve);
      assert.equal(g.pointCount, curves[i].length);
    }
  });

  test('.3dm: a mesh that fails does not cost the others; progress per mesh', async () => {
    const { loadRhino, buildMesh, read3dmMeshes } = await import('../../clients/js/src/rhino.js');
    const rh = await loadRhino();
    const doc = new rh.File3dm();
    const add = (name, vertices, faces) => {
      const a = new rh.ObjectAttributes();
      a.name = name;
      doc.objects().add(buildMesh(rh, vertices, faces), a);
    };
    const dome = heightField(8, 10, 'dome');
    add('dome', dome.vertices, dome.faces);
    add('lone triangle', [[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]);  // no interior vertex: 422 with tpi
    const saddle = heightField(8, 10, 'saddle');
    add('saddle', saddle.vertices, saddle.faces);
    const src = join(tmp, 'mixed.3dm'), dst = join(tmp, 'mixed_out.3dm');
    writeFileSync(src, doc.toByteArray());
    const e = await run('node', [CLI, '--server', srv.url, 'remesh-3dm', src, '-o', dst, '--method', 'tpi']).catch((x) => x);
    assert.equal(e.code, 1, e.stderr);
    assert.match(e.stdout, /lone triangle: FAILED .*topology/);
    assert.match(e.stdout, /dome: \d+ faces/);
    assert.match(e.stdout, /saddle: \d+ faces/);
    assert.match(e.stdout, /2 of 3 meshes written/);
    assert.deepEqual([...e.stderr.matchAll(/\[(\d)\/3\] (\w[\w ]*): remeshing/g)].map((m) => `${m[1]} ${m[2]}`),
      ['1 dome', '2 lone triangle', '3 saddle']);
    assert.deepEqual((await read3dmMeshes(dst)).map((m) => m.name), ['dome PHex', 'saddle PHex']);
  });
});

describe('busy server', () => {
  let srv;
  before(async () => { srv = await startServer({ workers: 1, queue: 0, test_hooks: 1, retry_after_s: 1 }); });
  after(async () => { await srv?.stop(); });

  // Occupies the only worker: retries until it gets it, returns once /readyz shows it busy.
  const busy = async () => (await (await fetch(`${srv.url}/readyz`)).json().catch(() => ({}))).workers_busy ?? 0;
  // The worker is freed a little after its answer is sent (much later under the sanitizers).
  async function idle() {
    for (const end = Date.now() + 5000; Date.now() < end && (await busy()) > 0;) await new Promise((res) => setTimeout(res, 20));
  }
  async function hold(ms) {
    const { vertices, faces } = heightField(4);
    await idle();
    const p = new Client(srv.url, { retries: 20, backoff: 0.02, maxBackoff: 0.05 })
      .remesh(vertices, faces, { method: 'tpi', _test_sleep_ms: ms });
    p.catch(() => {});  // awaited by the caller
    const deadline = Date.now() + 5000;
    while (Date.now() < deadline) {
      if ((await busy()) >= 1) return { done: p };  // wrapped: returning p itself would wait for it
      await new Promise((res) => setTimeout(res, 20));
    }
    throw new Error('the held request never took the worker');
  }

  test('503 without retry, then retry honouring Retry-After', async () => {
    const { vertices, faces } = heightField(4);
    let held = await hold(1500);
    await assert.rejects(new Client(srv.url, { retries: 0 }).remesh(vertices, faces, { method: 'tpi' }),
      (e) => e.status === 503 && e.code === 'busy');
    await held.done;
    held = await hold(1500);
    const c = new Client(srv.url, { retries: 6, backoff: 0.05, maxBackoff: 5 });
    const r = await c.remesh(vertices, faces, { method: 'tpi' });
    await held.done;
    checkMesh(r);
    assert.ok(c.lastAttempts >= 2);
    assert.ok(c.lastWaits[0] >= 1, `waited ${c.lastWaits[0]} s, Retry-After was 1`);
  });

  test('timeout', async () => {
    const { vertices, faces } = heightField(4);
    await idle();
    await assert.rejects(new Client(srv.url, { timeout: 0.5, retries: 0 }).remesh(vertices, faces, { method: 'tpi', _test_sleep_ms: 2000 }),
      (e) => e.code === 'timeout');
    await new Promise((r) => setTimeout(r, 2000));
  });
});

test('helpers', () => {
  assert.equal(retryAfterSeconds('3'), 3);
  assert.equal(retryAfterSeconds(null), null);
  assert.equal(retryAfterSeconds('soon'), null);
  const d = retryAfterSeconds(new Date(Date.now() + 60000).toUTCString());
  assert.ok(d > 50 && d <= 61);
  // A concave ("arrow") hexagon: the fan from vertex 0 would leave the polygon; ear clipping not.
  const v = [[0, 0, 0], [2, 0, 0], [2, 2, 0], [1, 1, 0], [0, 2, 0], [-0.5, 1, 0]];
  const tris = triangulateFace(v, [0, 1, 2, 3, 4, 5]);
  assert.equal(tris.length, 4);
  const area = (t) => {
    const [a, b, c] = t.map((i) => v[i]);
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  };
  for (const t of tris) assert.ok(area(t) > 0, `triangle ${t} flipped`);
  assert.ok(Math.abs(tris.reduce((s, t) => s + area(t), 0) - 3.5) < 1e-12);
});
