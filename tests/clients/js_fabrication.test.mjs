// clients/js and the fabrication stage, against a real dupin-server: include 'fabrication' in a
// Result, cut sheets as SVG (every outline checked against the panel schedule) and DXF, the CLI's
// --cut-sheets, and a .3dm whose panels' outlines, ids and types are on their own layers.
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { REPO, heightField, startServer } from './dupin_test_server.mjs';
import { Client, DupinError, objText } from '../../clients/js/src/index.js';

const run = promisify(execFile);
const CLI = join(REPO, 'clients', 'js', 'bin', 'dupin-client.mjs');

// <polygon data-panel="id" points="x,y ..."> per part, and which <g id="sheet-k"> holds it.
function svgParts(svg) {
  const parts = new Map();
  let sheet = -1;
  for (const m of svg.matchAll(/<g id="sheet-(\d+)"|<polygon [^>]*data-panel="(\d+)" points="([^"]*)"/g)) {
    if (m[1] !== undefined) sheet = Number(m[1]);
    else parts.set(Number(m[2]), { sheet, points: m[3].split(' ').map((xy) => xy.split(',').map(Number)) });
  }
  return parts;
}

describe('fabrication against a server', () => {
  let srv, client, tmp;
  const { vertices, faces } = heightField(8, 10, 'dome');
  before(async () => {
    srv = await startServer({ workers: 1, queue: 4 });
    client = new Client(srv.url, { timeout: 120, retries: 1 });
    tmp = mkdtempSync(join(tmpdir(), 'dupin-js-fab-'));
  });
  after(async () => {
    await srv?.stop();
    if (tmp) rmSync(tmp, { recursive: true, force: true });
  });

  test('include fabrication, and SVG outlines that are the panels moved onto their sheets', async () => {
    const r = await client.remesh(vertices, faces, { method: 'tpi', include: 'fabrication' });
    assert.equal(r.panels.length, r.numFaces);
    assert.equal(r.nodes.length, r.vertices.length);
    assert.equal(r.fabrication.statistics.panel_types, r.panelTypes.length);
    const plain = await client.remesh(vertices, faces, { method: 'tpi' });
    assert.deepEqual(plain.panels, []);
    const svg = await client.cutSheets({ vertices, faces }, { method: 'tpi' });
    assert.ok(svg.startsWith('<?xml'));
    const parts = svgParts(svg);
    assert.equal(parts.size, r.panels.length);
    for (const p of r.panels) {
      const part = parts.get(p.id);
      assert.equal(part.sheet, p.sheet);
      assert.equal(part.points.length, p.outline.length);
      part.points.forEach(([x, y], i) => {
        assert.ok(Math.abs(x - p.outline[i][0] - p.sheet_offset[0]) < 1e-9);
        assert.ok(Math.abs(y - p.outline[i][1] - p.sheet_offset[1]) < 1e-9);
      });
    }
  });

  test('DXF from a mesh file, and a bad format', async () => {
    const dxf = await client.cutSheets({ data: objText(vertices, faces), format: 'obj' }, { method: 'tpi' }, { format: 'dxf' });
    assert.match(dxf, /AC1009/);
    assert.equal((dxf.match(/\nTEXT\n/g) ?? []).length, (await client.remesh(vertices, faces, { method: 'tpi' })).numFaces);
    await assert.rejects(client.cutSheets({ vertices, faces }, {}, { format: 'pdf' }), DupinError);
  });

  test('CLI --cut-sheets', async () => {
    const src = join(tmp, 'in.obj'), sheets = join(tmp, 'sheets.svg');
    writeFileSync(src, objText(vertices, faces));
    await run('node', [CLI, '--server', srv.url, 'remesh', src, '--method', 'tpi', '--cut-sheets', sheets]);
    assert.ok(svgParts(readFileSync(sheets, 'utf8')).size > 0);
    const bad = await run('node', [CLI, '--server', srv.url, 'remesh', src, '--cut-sheets', join(tmp, 'x.pdf')]).catch((e) => e);
    assert.equal(bad.code, 2);
    assert.match(bad.stderr, /\.svg or \.dxf/);
  });

  test('.3dm: panel outlines, ids and types on their own layers', async () => {
    const { loadRhino, buildMesh, remesh3dm } = await import('../../clients/js/src/rhino.js');
    const rh = await loadRhino();
    const doc = new rh.File3dm();
    const a = new rh.ObjectAttributes();
    a.name = 'dome';
    doc.objects().add(buildMesh(rh, vertices, faces), a);
    const src = join(tmp, 'in.3dm'), dst = join(tmp, 'out.3dm');
    writeFileSync(src, doc.toByteArray());
    const [item] = await remesh3dm(client, src, dst, { method: 'tpi', include: 'fabrication' });
    const panels = item.result.panels;
    const out = rh.File3dm.fromByteArray(new Uint8Array(readFileSync(dst)));
    const layerName = [];
    for (let i = 0; i < out.layers().count; i++) layerName.push(out.layers().get(i).name);
    const byLayer = {};
    const objs = out.objects();
    for (let i = 0; i < objs.count; i++) {
      const o = objs.get(i);
      const name = layerName[o.attributes().layerIndex];
      (byLayer[name] ??= []).push(o);
    }
    assert.equal(byLayer['dupin panel outlines'].length, panels.length);
    assert.equal(byLayer['dupin panel ids'].length, panels.length);
    assert.equal(byLayer['dupin panel types'].length, panels.length);
    const outline = byLayer['dupin panel outlines'][0];
    assert.ok(outline.geometry().isClosed);
    assert.equal(outline.attributes().getUserString('dupin.panel.id'), String(panels[0].id));
    assert.equal(outline.attributes().getUserString('dupin.panel.type'), String(panels[0].type));
    const dots = byLayer['dupin panel ids'].map((o) => o.geometry().text);
    assert.deepEqual(dots, panels.map((p) => String(p.id)));
    assert.deepEqual(byLayer['dupin panel types'].map((o) => o.geometry().text), panels.map((p) => `T${p.type}`));
  });
});
