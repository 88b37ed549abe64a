// .3dm support through the npm package rhino3dm (Node): read the meshes of a Rhino file, remesh
// each, write a new Rhino file with the PHex meshes and their faces as closed polylines.
// rhino3dm's Mesh has no n-gon API, so each PHex face is stored triangulated (ear clipping in its
// best-fit plane, concave hexagons included) and, exactly, as a closed polyline on its own layer.
import { readFile, writeFile } from 'node:fs/promises';
import { triangulateFace } from './triangulate.js';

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

/** Reads every mesh object of a .3dm file: [{name, id, vertices, faces}]. */
export async function read3dmMeshes(path) {
  const rh = await loadRhino();
  const doc = rh.File3dm.fromByteArray(new Uint8Array(await readFile(path)));
  if (!doc) throw new Error(`${path}: not a readable .3dm file`);
  const out = [];
  const objs = doc.objects();
  for (let i = 0; i < objs.count; i++) {
    const o = objs.get(i);
    const g = o.geometry();
    if (g instanceof rh.Mesh) out.push({ name: o.attributes().name || `mesh ${i}`, ...meshToLists(rh, g) });
  }
  return out;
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

/** Writes [{name, result}] (Result objects) as a new .3dm: per result a mesh on layer "dupin PHex"
 *  and one closed polyline per face on "dupin PHex faces" with its planarity as user text. */
export async function write3dm(path, items) {
  const rh = await loadRhino();
  const doc = new rh.File3dm();
  const layer = (name, rgb) => {
    const l = new rh.Layer();
    l.name = name;
    l.color = { r: rgb[0], g: rgb[1], b: rgb[2], a: 255 };
    return doc.layers().add(l);
  };
  const meshLayer = layer('dupin PHex', [70, 130, 180]);
  const faceLayer = layer('dupin PHex faces', [30, 30, 30]);
  for (const { name, result } of items) {
    const attr = new rh.ObjectAttributes();
    attr.name = `${name} PHex`;
    attr.layerIndex = meshLayer;
    attr.setUserString('dupin.faces', String(result.numFaces));
    attr.setUserString('dupin.max_planarity_percent', String(result.maxPlanarity));
    doc.objects().add(buildMesh(rh, result.vertices, result.faces), attr);
    result.faces.forEach((f, i) => {
      const pl = new rh.Polyline(f.length + 1);
      for (const vi of f) pl.add(...result.vertices[vi]);
      pl.add(...result.vertices[f[0]]);
      const fa = new rh.ObjectAttributes();
      fa.name = `${name} face ${i}`;
      fa.layerIndex = faceLayer;
      fa.setUserString('dupin.planarity_percent', String(result.planarity[i] ?? 0));
      if (result.distance[i] != null) fa.setUserString('dupin.distance_percent', String(result.distance[i]));
      fa.setUserString('dupin.type', String(result.faceTypes[i] ?? ''));
      doc.objects().add(pl.toPolylineCurve(), fa);
    });
  }
  await writeFile(path, doc.toByteArray());
  return path;
}

/** Reads the meshes of `input`, remeshes each, writes `output`. Returns [{name, result}]. */
export async function remesh3dm(client, input, output, params = {}) {
  const meshes = await read3dmMeshes(input);
  if (!meshes.length) throw new Error(`${input}: no mesh objects`);
  const items = [];
  for (const m of meshes) items.push({ name: m.name, result: await client.remesh(m.vertices, m.faces, params) });
  await write3dm(output, items);
  return items;
}
