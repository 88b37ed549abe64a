// Result of a remesh: the PHex mesh plus per-face measures and the server's report.
import { objText } from './obj.js';

// Three significant digits; tolerances and plane distances are often 1e-4 or less, so those
// print in exponent form rather than as a row of zeros.
function fmt(x) {
  if (x == null || !Number.isFinite(x)) return String(x);
  if (x !== 0 && Math.abs(x) < 1e-3) return x.toExponential(2);
  return String(Number(x.toPrecision(3)));
}

/**
 * The feature curves the output follows (detected creases and the given feature edges and
 * polylines): polylines [[[x, y, z], ...], ...] of points of the input, model units; a closed one
 * repeats its first point. [] when there are none or the server sent none. `result`: a Result or
 * the response's JSON.
 * @param {Result|object} result
 * @returns {number[][][]}
 */
export function featureCurves(result) {
  const data = result instanceof Result ? result.raw : result;
  return data?.features?.curves ?? [];
}

export class Result {
  constructor(data) {
    this.raw = data;
    const mesh = data.mesh ?? {};
    this.vertices = mesh.vertices ?? [];
    this.faces = mesh.faces ?? [];
    const perFace = data.faces ?? [];
    this.planarity = perFace.map((f) => f.planarity ?? 0);          // percent, paper measure
    this.planarityBefore = perFace.map((f) => f.planarity_before ?? 0);
    this.distance = perFace.map((f) => f.distance ?? null);         // to the input, % of its diagonal
    // Largest distance of a face's vertex from the face's plane (what Rhino's IsPlanar(tol)
    // tests), in model units and over the face's diameter; null when the server did not measure.
    this.planeDistance = perFace.map((f) => f.plane_distance ?? null);
    this.planeDistanceRelative = perFace.map((f) => f.plane_distance_relative ?? null);
    this.withinTolerance = perFace.map((f) => f.within_tolerance ?? null);  // against the requested tolerance
    this.faceTypes = perFace.map((f) => f.type);                    // "hex_convex", ...
    this.curvature = perFace.map((f) => f.curvature);               // per-face curvature class
    this.statistics = data.statistics ?? {};
    this.validation = data.validation ?? {};
    this.times = data.times ?? {};
    this.warnings = data.warnings ?? [];
  }

  get numFaces() { return this.faces.length; }

  /** featureCurves(this): polylines of the feature curves the output follows, model units. */
  get featureCurves() { return featureCurves(this); }

  get maxPlanarity() { return this.planarity.length ? Math.max(...this.planarity) : 0; }

  /** statistics.flatness: {tolerance (model units, 0 = relative), tolerance_relative, max, mean,
   *  max_relative, mean_relative, faces_above_tolerance, fraction_within_tolerance, ...}. */
  get flatness() { return this.statistics.flatness ?? {}; }

  /** The largest vertex-to-plane distance over all faces, model units. */
  get maxPlaneDistance() {
    let m = 0;
    for (const d of this.planeDistance) if (d != null && d > m) m = d;
    return m;
  }

  /** Indices of the faces the server reports above the flatness tolerance. */
  facesAboveTolerance() {
    const out = [];
    this.withinTolerance.forEach((ok, i) => { if (ok === false) out.push(i); });
    return out;
  }

  /** One line: the tolerance asked for against the largest plane distance, and the faces above it. */
  flatnessSummary() {
    const fl = this.flatness;
    if (fl.max === undefined) return 'flatness: not reported by the server';
    const tol = fl.tolerance > 0 ? `${fmt(fl.tolerance)} model units` : `${fmt(fl.tolerance_relative)} of each face's diameter`;
    const above = fl.faces_above_tolerance ?? this.facesAboveTolerance().length;
    return `flatness: max plane distance ${fmt(fl.max)} model units (${fmt(fl.max_relative)} of its face's diameter), `
      + `tolerance ${tol}; ${above} of ${this.numFaces} faces above tolerance`;
  }

  /** Faces per type ("hex_convex", ..., "boundary_cell"), counted from the per-face types: the
   *  same numbers as statistics.structure.face_types (one rule on the server). */
  faceTypeCounts() {
    const c = {};
    for (const t of this.faceTypes) c[t] = (c[t] ?? 0) + 1;
    return c;
  }

  // Fabrication (with include: 'fabrication'; empty otherwise), docs/fabrication.md.
  /** Per face: id, vertices, normal, offset, origin, x_axis, y_axis, outline (2D in the panel's
   *  frame), area, perimeter, diameter, max_plane_distance, planarity, type, face_type,
   *  inner_angles, outer_angles, sheet, sheet_offset. */
  get panels() { return this.raw.panels ?? []; }
  get nodes() { return this.raw.nodes ?? []; }
  get beams() { return this.raw.beams ?? []; }
  get panelTypes() { return this.raw.panel_types ?? []; }
  /** {statistics, largest_types, sheets}, or {} without include: 'fabrication'. */
  get fabrication() { return this.raw.fabrication ?? {}; }

  /** With params.variants above 1: one Result per layout alternative, in seed order (the first is
   *  this answer's layout), each with its `seed`, mesh, per-face values, statistics and warnings;
   *  [] otherwise. */
  get variants() {
    return (this.raw.variants ?? []).map((v) => Object.assign(new Result(v), { seed: v.seed }));
  }

  toObj() {
    return objText(this.vertices, this.faces,
      `dupin PHex mesh: ${this.numFaces} faces, max planarity ${this.maxPlanarity.toPrecision(4)} %, max plane distance ${fmt(this.maxPlaneDistance)} model units`);
  }
}
