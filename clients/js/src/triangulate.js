// Ear-clipping triangulation of one planar-ish polygon face (convex or concave hexagons), in the
// plane of its Newell normal; used where a viewer or file format has no n-gons.

function newellNormal(pts) {
  let nx = 0, ny = 0, nz = 0;
  for (let i = 0; i < pts.length; i++) {
    const a = pts[i], b = pts[(i + 1) % pts.length];
    nx += (a[1] - b[1]) * (a[2] + b[2]);
    ny += (a[2] - b[2]) * (a[0] + b[0]);
    nz += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return [nx, ny, nz];
}

/** Triangles [[i,j,k]...] (vertex indices of `face`) covering the polygon, same orientation. */
export function triangulateFace(vertices, face) {
  if (face.length < 3) return [];
  if (face.length === 3) return [[face[0], face[1], face[2]]];
  const pts = face.map((i) => vertices[i]);
  const n = newellNormal(pts);
  // Drop the dominant normal axis: a 2D projection that keeps the orientation (sign flip below).
  const ax = [Math.abs(n[0]), Math.abs(n[1]), Math.abs(n[2])];
  const k = ax[0] > ax[1] ? (ax[0] > ax[2] ? 0 : 2) : (ax[1] > ax[2] ? 1 : 2);
  const u = (k + 1) % 3, v = (k + 2) % 3;
  const s = n[k] >= 0 ? 1 : -1;
  const p2 = pts.map((p) => [p[u], s * p[v]]);
  const cross = (a, b, c) => (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  const inside = (p, a, b, c) => cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
  const idx = face.map((_, i) => i);
  const tris = [];
  let guard = 0;
  while (idx.length > 3 && guard++ < 10 * face.length) {
    let clipped = false;
    for (let j = 0; j < idx.length; j++) {
      const i0 = idx[(j + idx.length - 1) % idx.length], i1 = idx[j], i2 = idx[(j + 1) % idx.length];
      const a = p2[i0], b = p2[i1], c = p2[i2];
      if (cross(a, b, c) <= 0) continue;  // reflex or degenerate corner
      let empty = true;
      for (const m of idx) {
        if (m === i0 || m === i1 || m === i2) continue;
        if (inside(p2[m], a, b, c)) { empty = false; break; }
      }
      if (!empty) continue;
      tris.push([face[i0], face[i1], face[i2]]);
      idx.splice(j, 1);
      clipped = true;
      break;
    }
    if (!clipped) break;  // numerically degenerate: fall back to a fan on what is left
  }
  for (let j = 1; j + 1 < idx.length; j++) tris.push([face[idx[0]], face[idx[j]], face[idx[j + 1]]]);
  return tris;
}
