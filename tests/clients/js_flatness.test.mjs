// clients/js flatness against a real dupin-server: the per-face plane distances and the flatness
// summary of a Result, and .3dm files whose every face polyline is checked with rhino3dm's own
// Curve.isPlanar(tolerance) at the tolerance that was asked for (explicitly, or the file's).
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { REPO, heightField, startServer } from './dupin_test_server.mjs';
import { Client } from '../../clients/js/src/index.js';
import { buildMesh, loadRhino } from '../../clients/js/src/rhino.js';

const run = promisify(execFile);
const CLI = join(REPO, 'clients', 'js', 'bin', 'dupin-client.mjs');
const FACE_LAYERS = ['dupin PHex faces', 'dupin PHex faces above tolerance'];

/** Rhino's planarity test of the closed polyline through points (what Boundary Surfaces relies on). */
function rhinoPlanar(rh, points, tol) {
  const pl = new rh.Polyline(points.length + 1);
  for (const p of points) pl.add(...p);
  pl.add(...points[0]);
  return pl.toPolylineCurve().isPlanar(tol);
}

/** A .3dm with one mesh per [name, {vertices, faces}], in the given units and absolute tolerance. */
function write3dmInput(rh, path, meshes, { unitSystem, absoluteTolerance }) {
  const doc = new rh.File3dm();
  doc.settings().modelUnitSystem = unitSystem;
  doc.settings().modelAbsoluteTolerance = absoluteTolerance;
  for (const [name, m] of meshes) {
    const a = new rh.ObjectAttributes();
    a.name = name;
    doc.objects().add(buildMesh(rh, m.vertices, m.faces), a);
  }
  writeFileSync(path, doc.toByteArray());
}

/** Reads a remesh-3dm output: its settings, mesh objects' user strings and face polylines. */
function read3dmOutput(rh, path) {
  const doc = rh.File3dm.fromByteArray(new Uint8Array(readFileSync(path)));
  const layerNames = [];
  for (let i = 0; i < doc.layers().count; i++) layerNames.push(doc.layers().get(i).name);
  const meshes = [], faces = [];
  const objs = doc.objects();
  for (let i = 0; i < objs.count; i++) {
    const o = objs.get(i);
    const g = o.geometry(), at = o.attributes();
    const strings = Object.fromEntries(at.getUserStrings());
    if (g instanceof rh.Mesh) meshes.push({ name: at.name, strings });
    if (g instanceof rh.PolylineCurve) {
      const points = [];
      for (let k = 0; k < g.pointCount; k++) points.push(g.point(k));
      faces.push({ name: at.name, layer: layerNames[at.layerIndex], curve: g, points, strings });
    }
  }
  const s = doc.settings();
  return { settings: { unitSystem: s.modelUnitSystem, absoluteTolerance: s.modelAbsoluteTolerance }, meshes, faces };
}

const scaled = (m, s) => ({ vertices: m.vertices.map((v) => v.map((x) => x * s)), faces: m.faces });

describe('flatness against a server', () => {
  let srv, client, tmp, rh;
  before(async () => {
    srv = await startServer({ workers: 2, queue: 8 });
    client = new Client(srv.url, { timeout: 120, retries: 2 });
    tmp = mkdtempSync(join(tmpdir(), 'dupin-js-flat-'));
    rh = await loadRhino();
  });
  after(async () => {
    await srv?.stop();
    if (tmp) rmSync(tmp, { recursive: true, force: true });
  });

  test('rhino3dm\'s planarity check rejects a bent polygon and accepts a flat one', () => {
    // The checker itself: if it passed everything, the .3dm tests below would prove nothing.
    const h = 0.01;
    const bent = [[0, 0, 0], [1, 0, 0], [1.5, 0.8, h], [1, 1.6, 0], [0, 1.6, 0], [-0.5, 0.8, 0]];
    assert.equal(rhinoPlanar(rh, bent, h / 10), false);
    assert.equal(rhinoPlanar(rh, bent, 10 * h), true);
    // A flat hexagon in a tilted plane, far from the origin, passes at a tight tolerance.
    const e1 = [0.6, 0.8, 0], e2 = [-0.48, 0.36, 0.8], o = [1000, -200, 50];
    const flat = bent.map(([x, y]) => o.map((c, k) => c + x * e1[k] + y * e2[k]));
    assert.equal(rhinoPlanar(rh, flat, 1e-9), true);
  });

  test('Result: per-face plane distance and within-tolerance agree with statistics.flatness', async () => {
    const tol = 2e-5;
    const { vertices, faces } = heightField(12, 10, 'dome');
    const r = await client.remesh(vertices, faces, { planarityTolerance: tol });
    const fl = r.flatness;
    assert.equal(fl.tolerance, tol);
    for (const a of [r.planeDistance, r.planeDistanceRelative, r.withinTolerance]) assert.equal(a.length, r.numFaces);
    assert.ok(Math.abs(r.maxPlaneDistance - fl.max) <= 1e-12 * Math.max(1, fl.max), `${r.maxPlaneDistance} vs ${fl.max}`);
    assert.equal(r.facesAboveTolerance().length, fl.faces_above_tolerance);
    r.planeDistance.forEach((d, i) => assert.equal(r.withinTolerance[i], d <= tol, `face ${i}: ${d} vs ${tol}`));
    assert.match(r.flatnessSummary(), new RegExp(`${fl.faces_above_tolerance} of ${r.numFaces} faces above tolerance`));

    // The soft solver at a tight tolerance leaves faces above it: they must be flagged, not hidden.
    const soft = await client.remesh(vertices, faces, { planarizeSolver: 'local_global', planarityTolerance: tol });
    assert.ok(soft.facesAboveTolerance().length > 0, soft.flatnessSummary());
    for (const i of soft.facesAboveTolerance()) assert.ok(soft.planeDistance[i] > tol);
  });

  for (const [label, scale, unit] of [['metres', 1, 'Meters'], ['millimetres', 1000, 'Millimeters']]) {
    test(`remesh-3dm with --planarity-tolerance (${label}): every face polyline passes rhino3dm isPlanar(tol)`, async () => {
      const tol = 1e-5 * scale;  // 0.01 mm: tighter than the default relative tolerance on ~1 m panels
      const src = join(tmp, `in-${label}.3dm`), dst = join(tmp, `out-${label}.3dm`);
      const meshes = [['dome', scaled(heightField(12, 10, 'dome'), scale)], ['saddle', scaled(heightField(10, 10, 'saddle'), scale)]];
      // The file's own tolerance is looser: the explicit option must win over it.
      write3dmInput(rh, src, meshes, { unitSystem: rh.UnitSystem[unit], absoluteTolerance: 1000 * tol });
      const { stdout } = await run('node', [CLI, '--server', srv.url, 'remesh-3dm', src, '-o', dst, '--planarity-tolerance', String(tol)]);
      const above = [...stdout.matchAll(/(\d+) of (\d+) faces above tolerance/g)].map((m) => [Number(m[1]), Number(m[2])]);
      assert.equal(above.length, 2, stdout);

      const out = read3dmOutput(rh, dst);
      assert.equal(out.settings.unitSystem, rh.UnitSystem[unit]);
      assert.equal(out.meshes.length, 2);
      let expected = 0;
      for (const m of out.meshes) {
        assert.equal(Number(m.strings['dupin.planarity_tolerance']), tol);
        expected += Number(m.strings['dupin.faces']);
      }
      assert.equal(out.faces.length, expected);
      assert.equal(expected, above[0][1] + above[1][1]);
      const failing = [];
      for (const f of out.faces) {
        assert.ok(f.curve.isClosed, f.name);
        assert.ok(f.points.length >= 4, f.name);
        if (!f.curve.isPlanar(tol)) failing.push(`${f.name} (server: ${f.strings['dupin.plane_distance']})`);
        assert.equal(f.strings['dupin.within_tolerance'], 'true', f.name);
        assert.ok(Number(f.strings['dupin.plane_distance']) <= tol, f.name);
        assert.ok(Number.isFinite(Number(f.strings['dupin.plane_distance_relative'])), f.name);
        assert.equal(f.layer, FACE_LAYERS[0], f.name);
      }
      assert.deepEqual(failing, [], `${failing.length} of ${out.faces.length} faces not planar at ${tol} for rhino3dm`);
      assert.deepEqual(above.map((a) => a[0]), [0, 0]);
    });
  }

  test('remesh-3dm without a tolerance uses the file\'s absolute tolerance; the soft solver fails it visibly', async () => {
    const fileTol = 1e-5;
    const src = join(tmp, 'in-doc-tol.3dm'), dst = join(tmp, 'out-doc-tol.3dm'), soft = join(tmp, 'out-soft.3dm');
    write3dmInput(rh, src, [['dome', heightField(12, 10, 'dome')]], { unitSystem: rh.UnitSystem.Meters, absoluteTolerance: fileTol });
    await run('node', [CLI, '--server', srv.url, 'remesh-3dm', src, '-o', dst]);
    const out = read3dmOutput(rh, dst);
    assert.equal(out.settings.absoluteTolerance, fileTol);
    assert.equal(Number(out.meshes[0].strings['dupin.planarity_tolerance']), fileTol);
    const failing = out.faces.filter((f) => !f.curve.isPlanar(fileTol)).map((f) => f.name);
    assert.deepEqual(failing, []);

    // local_global stops at the paper measure, far above 0.01 mm: rhino3dm must see non-planar
    // faces in that file, and the client must have put the flagged ones on the red layer.
    await run('node', [CLI, '--server', srv.url, 'remesh-3dm', src, '-o', soft, '--planarize-solver', 'local_global']);
    const s = read3dmOutput(rh, soft);
    const rhinoFails = s.faces.filter((f) => !f.curve.isPlanar(fileTol));
    assert.ok(rhinoFails.length > 0, 'the soft solver\'s faces all passed isPlanar(1e-5): the check is not discriminating');
    const flagged = s.faces.filter((f) => f.strings['dupin.within_tolerance'] === 'false');
    assert.equal(flagged.length, Number(s.meshes[0].strings['dupin.faces_above_tolerance']));
    assert.ok(flagged.length > 0);
    for (const f of s.faces) {
      const isAbove = f.strings['dupin.within_tolerance'] === 'false';
      assert.equal(f.layer, FACE_LAYERS[isAbove ? 1 : 0], f.name);
      assert.equal(isAbove, Number(f.strings['dupin.plane_distance']) > fileTol, f.name);
    }
  });
});
