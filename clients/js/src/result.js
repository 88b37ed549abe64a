// Result of a remesh: the PHex mesh plus per-face measures and the server's report.
import { objText } from './obj.js';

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
    this.faceTypes = perFace.map((f) => f.type);                    // "hex_convex", ...
    this.curvature = perFace.map((f) => f.curvature);               // per-face curvature class
    this.statistics = data.statistics ?? {};
    this.validation = data.validation ?? {};
    this.times = data.times ?? {};
    this.warnings = data.warnings ?? [];
  }

  get numFaces() { return this.faces.length; }

  get maxPlanarity() { return this.planarity.length ? Math.max(...this.planarity) : 0; }

  faceTypeCounts() {
    const c = {};
    for (const t of this.faceTypes) c[t] = (c[t] ?? 0) + 1;
    return c;
  }

  toObj() {
    return objText(this.vertices, this.faces,
      `dupin PHex mesh: ${this.numFaces} faces, max planarity ${this.maxPlanarity.toPrecision(4)} %`);
  }
}
