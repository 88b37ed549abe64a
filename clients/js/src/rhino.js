// .3dm support through the npm package rhino3dm (Node): read the meshes of a Rhino file, remesh
// each, write a new Rhino file with the PHex meshes and their faces as closed polylines.
// rhino3dm's Mesh has no n-gon API, so each PHex face is stored triangulated (ear clipping in its
// best-fit plane, concave hexagons included) and, exactly, as a closed polyline on its own layer.
import { readFile, writeFile } from 'node:fs/promises';
import { triangulateFace } from './triangulate.js';
import { wireParams } from './client.js';
import { featureCurves } from './result.js';

let rhinoPromise = null;
export async function loadRhino() {
  if (!rhinoPromise) rhinoPromise = import('rhino3dm').then((m) => m.default());
  return rhinoPromise;
}

function meshToLists(rh, mesh) {
  const vs = mesh.vertices();
  const fs = mesh.faces();
  const vertices = [];
  const faces = [];
  for (let i = 0; i < vs.count; i++) vertices.push(vs.get(i).slice(0, 3));
  for (let i = 0; i < fs.count; i++) {
    const [a, b, c, d] = fs.get(i);
    faces.push(c === d ? [a, b, c] : [a, b, c, d]);
  }
  return { vertices, faces };
}

/** Reads a .3dm file: {meshes: [{name, vertices, faces}], settings: {absoluteTolerance, unitSystem}}
 *  (the model's absolute tolerance and unit system, so the output can keep them). */
export async function read3dm(path) {
  const rh = await loadRhino();
  const doc = rh.File3dm.fromByteArray(new Uint8Array(await readFile(path)));
  if (!doc) throw new Error(`${path}: not a readable .3dm file`);
  const meshes = [];
  const objs = doc.objects();
  for (let i = 0; i < objs.count; i++) {
    const o = objs.get(i);
    const g = o.geometry();
    if (g instanceof rh.Mesh) meshes.push({ name: o.attributes().name || `mesh ${i}`, ...meshToLists(rh, g) });
  }
  const s = doc.settings();
  return { meshes, settings: { absoluteTolerance: s.modelAbsoluteTolerance, unitSystem: s.modelUnitSystem } };
}

/** Reads every mesh object of a .3dm file: [{name, vertices, faces}]. */
export async function read3dmMeshes(path) {
  return (await read3dm(path)).meshes;
}

/** Builds a rhino3dm Mesh from a polygon mesh (faces triangulated; quads kept). */
export function buildMesh(rh, vertices, faces) {
  const m = new rh.Mesh();
  for (const v of vertices) m.vertices().add(v[0], v[1], v[2]);
  for (const f of faces) {
    if (f.length === 4 && triangulateFace(vertices, f).length === 2) m.faces().addQuadFace(f[0], f[1], f[2], f[3]);
    else for (const [a, b, c] of triangulateFace(vertices, f)) m.faces().addTriFace(a, b, c);
  }
  m.normals().computeNormals?.();
  m.compact();
  return m;
}

const TOLERANCE_KEYS = ['planarity_tolerance', 'planarity_tolerance_relative'];

/** True when params (wire or camelCase names) already say which flatness tolerance to use. */
export function hasTolerance(params = {}) {
  return Object.keys(wireParams(params)).some((k) => TOLERANCE_KEYS.includes(k));
}

/** Writes [{name, result}] (Result objects) as a new .3dm: per result a mesh on layer "dupin PHex"
 *  and one closed polyline per face on "dupin PHex faces" with its planarity, distance, plane
 *  distance and within-tolerance flag as user text; faces above the flatness tolerance go on
 *  "dupin PHex faces above tolerance" (red) instead, so they can be found and fixed in Rhino.
 *  The feature curves the result follows go as polylines on "dupin feature curves" (orange).
 *  A result with panels (include: 'fabrication') also gets the layers of addPanels.
 *  settings {absoluteTolerance, unitSystem} (from read3dm) carry over the input's model units. */
export async function write3dm(path, items, { settings } = {}) {
  const rh = await loadRhino();
  const doc = new rh.File3dm();
  if (settings?.unitSystem !== undefined) doc.settings().modelUnitSystem = settings.unitSystem;
  if (settings?.absoluteTolerance > 0) doc.settings().modelAbsoluteTolerance = settings.absoluteTolerance;
  const layers = new Map();
  const layer = (name, rgb) => {
    if (!layers.has(name)) {
      const l = new rh.Layer();
      l.name = name;
      l.color = { r: rgb[0], g: rgb[1], b: rgb[2], a: 255 };
      layers.set(name, doc.layers().add(l));
    }
    return layers.get(name);
  };
  const meshLayer = layer('dupin PHex', [70, 130, 180]);
  const faceLayer = layer('dupin PHex faces', [30, 30, 30]);
  for (const { name, result } of items) {
    const fl = result.flatness;
    const attr = new rh.ObjectAttributes();
    attr.name = `${name} PHex`;
    attr.layerIndex = meshLayer;
    attr.setUserString('dupin.faces', String(result.numFaces));
    attr.setUserString('dupin.max_planarity_percent', String(result.maxPlanarity));
    if (fl.max !== undefined) {
      attr.setUserString('dupin.planarity_tolerance', String(fl.tolerance));
      attr.setUserString('dupin.planarity_tolerance_relative', String(fl.tolerance_relative));
      attr.setUserString('dupin.max_plane_distance', String(fl.max));
      attr.setUserString('dupin.faces_above_tolerance', String(fl.faces_above_tolerance));
    }
    doc.objects().add(buildMesh(rh, result.vertices, result.faces), attr);
    result.faces.forEach((f, i) => {
      const pl = new rh.Polyline(f.length + 1);
      for (const vi of f) pl.add(...result.vertices[vi]);
      pl.add(...result.vertices[f[0]]);
      const fa = new rh.ObjectAttributes();
      fa.name = `${name} face ${i}`;
      const above = result.withinTolerance[i] === false;
      fa.layerIndex = above ? layer('dupin PHex faces above tolerance', [220, 30, 30]) : faceLayer;
      fa.setUserString('dupin.planarity_percent', String(result.planarity[i] ?? 0));
      if (result.distance[i] != null) fa.setUserString('dupin.distance_percent', String(result.distance[i]));
      if (result.planeDistance[i] != null) {
        fa.setUserString('dupin.plane_distance', String(result.planeDistance[i]));
        fa.setUserString('dupin.plane_distance_relative', String(result.planeDistanceRelative[i]));
      }
      if (result.withinTolerance[i] != null) fa.setUserString('dupin.within_tolerance', String(result.withinTolerance[i]));
      fa.setUserString('dupin.type', String(result.faceTypes[i] ?? ''));
      doc.objects().add(pl.toPolylineCurve(), fa);
    });
    featureCurves(result).forEach((c, i) => {
      const pl = new rh.Polyline(c.length);
      for (const p of c) pl.add(p[0], p[1], p[2]);
      const a = new rh.ObjectAttributes();
      a.name = `${name} feature curve ${i}`;
      a.layerIndex = layer('dupin feature curves', [255, 140, 0]);
      doc.objects().add(pl.toPolylineCurve(), a);
    });
    if (result.panels.length) addPanels(rh, doc, layer, name, result);
  }
  await writeFile(path, doc.toByteArray());
  return path;
}

/** The fabrication stage's panels (a result of include: 'fabrication'): each flat outline in its
 *  plane on "dupin panel outlines" (user text: id, type, area, perimeter, max plane distance),
 *  its id and its type as text dots on "dupin panel ids" and "dupin panel types". */
function addPanels(rh, doc, layer, name, result) {
  const outlines = layer('dupin panel outlines', [0, 110, 60]);
  const ids = layer('dupin panel ids', [200, 0, 0]);
  const types = layer('dupin panel types', [120, 60, 180]);
  const at = (p, q) => [0, 1, 2].map((k) => p.origin[k] + q[0] * p.x_axis[k] + q[1] * p.y_axis[k]);
  for (const p of result.panels) {
    if (!p.outline.length) continue;
    const pl = new rh.Polyline(p.outline.length + 1);
    for (const q of p.outline) pl.add(...at(p, q));
    pl.add(...at(p, p.outline[0]));
    const a = new rh.ObjectAttributes();
    a.name = `${name} panel ${p.id}`;
    a.layerIndex = outlines;
    for (const k of ['id', 'type', 'face_type', 'area', 'perimeter', 'diameter', 'max_plane_distance']) {
      if (p[k] !== undefined) a.setUserString(`dupin.panel.${k}`, String(p[k]));
    }
    doc.objects().add(pl.toPolylineCurve(), a);
    for (const [text, index] of [[String(p.id), ids], [`T${p.type}`, types]]) {
      const d = new rh.ObjectAttributes();
      d.name = `${name} panel ${p.id}`;
      d.layerIndex = index;
      doc.objects().add(new rh.TextDot(text, p.origin), d);
    }
  }
}

/** Reads the meshes of `input`, remeshes each on its own, writes the ones that succeeded to
 *  `output`. Returns [{name, status: 'ok' | 'failed', result?, error?}], one per input mesh, in
 *  file order: one bad mesh never costs the others. Throws when no mesh succeeded (nothing is
 *  written then). `onProgress({index, count, name, status, result?, error?})` is called before
 *  each mesh (status 'running') and after it.
 *  Without a tolerance in params the file's model absolute tolerance is the flatness tolerance:
 *  Rhino tests planarity at that tolerance (Boundary Surfaces, IsPlanar), so faces meet it there. */
export async function remesh3dm(client, input, output, params = {}, { onProgress } = {}) {
  const { meshes, settings } = await read3dm(input);
  if (!meshes.length) throw new Error(`${input}: no mesh objects`);
  const p = !hasTolerance(params) && settings.absoluteTolerance > 0
    ? { ...params, planarity_tolerance: settings.absoluteTolerance } : params;
  const items = [];
  for (const [index, m] of meshes.entries()) {
    const count = meshes.length;
    onProgress?.({ index, count, name: m.name, status: 'running' });
    let item;
    try {
      item = { name: m.name, status: 'ok', result: await client.remesh(m.vertices, m.faces, p) };
    } catch (e) {
      item = { name: m.name, status: 'failed', error: e };
    }
    items.push(item);
    onProgress?.({ index, count, ...item });
  }
  const done = items.filter((i) => i.status === 'ok');
  if (!done.length) {
    throw new Error(`${input}: no mesh could be remeshed (${items.map((i) => `${i.name}: ${i.error.message}`).join('; ')})`);
  }
  await write3dm(output, done, { settings });
  return items;
}
