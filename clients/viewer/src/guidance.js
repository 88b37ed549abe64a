// The viewer's guidance panel (docs/guidance.md): attractors placed by clicking the input mesh,
// guide strokes and feature curves drawn on it (press and drag, or successive clicks), a global
// orientation and the panel-size limits. They are drawn over the meshes and sent with the remesh
// request: guide strokes as guide_curves (rows follow them), feature curves as
// feature_polylines (the output's edges follow them, like a crease).
import * as THREE from 'three';

const $ = (id) => document.getElementById(id);

export const ATTRACTOR_COLOR = '#ff7800';
export const STROKE_COLOR = '#00e5ff';
export const FEATURE_STROKE_COLOR = '#2020ff';
const MAX_STROKE_POINTS = 32;  // per stroke, resampled: the band follows a stroke, not its jitter
const CLICK_PX = 4;            // a press that moves less than this is a click, not a drag
// The query string carries the guidance, and the server reads a request line of at most 8 KiB.
export const MAX_GUIDANCE_QUERY = 6000;

/** `x` to 1e-5 of `scale` (the mesh's size): enough for a guide or an attractor, and the query
 *  string stays short. */
export function round(x, scale = 1) {
  const digits = Math.min(20, Math.max(0, 5 - Math.floor(Math.log10(scale || 1))));
  return Number(x.toFixed(digits));
}

/** `points` ([x, y, z] each) resampled to at most `n`, evenly along their length, ends kept. */
export function resample(points, n = MAX_STROKE_POINTS) {
  if (points.length <= n) return points.map((p) => [...p]);
  const cum = [0];
  for (let i = 1; i < points.length; i++) cum.push(cum[i - 1] + Math.hypot(...points[i].map((c, k) => c - points[i - 1][k])));
  const out = [];
  for (let j = 0, i = 1; j < n; j++) {
    const s = (cum[cum.length - 1] * j) / (n - 1);
    while (i < points.length - 1 && cum[i] < s) i++;
    const t = cum[i] > cum[i - 1] ? Math.min(1, Math.max(0, (s - cum[i - 1]) / (cum[i] - cum[i - 1]))) : 0;
    out.push(points[i - 1].map((c, k) => c + t * (points[i][k] - c)));
  }
  return out;
}

/** The guidance as remesh params, coordinates rounded to 1e-5 of `g.scale`. Lists go as JSON text,
 *  the form a query string carries them in; only what is set is sent (the server's defaults hold
 *  for the rest). */
export function guidanceParams(g) {
  const p = {};
  const pt = (q) => q.map((c) => round(c, g.scale));
  if (g.attractors.length) {
    p.attractors = JSON.stringify(g.attractors.map((a) => ({
      points: a.points.map(pt), radius: a.radius, factor: a.factor, falloff: a.falloff })));
    if (g.combine && g.combine !== 'min') p.attractor_combine = g.combine;
  }
  const drawn = (kind) => g.strokes.filter((s) => s.kind === kind && s.points.length >= 2).map((s) => resample(s.points).map(pt));
  const features = drawn('feature');
  if (features.length) p.feature_polylines = JSON.stringify(features);
  const strokes = drawn('guide');
  if (strokes.length) {
    p.guide_curves = JSON.stringify(strokes);
    if (g.guideRadius > 0) p.guide_radius = g.guideRadius;
    if (g.guideWeight > 0) p.guide_weight = g.guideWeight;
    if (g.guideHard) p.guide_hard = true;
  }
  // The direction wins; without one, the angle in plan (one number, degrees from +X towards +Y).
  if (g.orientation.some((c) => c !== 0)) p.orientation = JSON.stringify(g.orientation);
  else if (Number.isFinite(g.orientationAngle)) p.orientation = String(g.orientationAngle);
  if (g.maxDiameter > 0) p.max_panel_diameter = g.maxDiameter;
  if (g.minDiameter > 0) p.min_panel_diameter = g.minDiameter;
  return p;
}

const num = (id, fallback = 0) => {
  const v = Number($(id).value.trim());
  return $(id).value.trim() !== '' && Number.isFinite(v) ? v : fallback;
};

/**
 * The guidance panel on `canvas`: `getTarget()` is the input mesh to place on (null: none),
 * `overlay` the group its markers and strokes are drawn in, `onChange()` hears every edit.
 * Returns {params() → the request's guidance params, reset(diagonal) for a new input}.
 */
export function installGuidance({ canvas, camera, controls, overlay, getTarget, onChange }) {
  // strokes: {kind: 'guide' | 'feature', points}; open: the index of the stroke clicks extend
  const state = { attractors: [], strokes: [], open: null };
  let scale = 1;  // the input's bounding-box diagonal
  const ray = new THREE.Raycaster();

  function hit(e) {
    const target = getTarget();
    if (!target) return null;
    const r = canvas.getBoundingClientRect();
    ray.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), camera);
    const h = ray.intersectObject(target, false)[0];
    return h ? h.point.toArray() : null;
  }

  const defaultRadius = () => Number((0.15 * scale).toPrecision(3));

  function draw() {
    for (const c of [...overlay.children]) { overlay.remove(c); c.geometry?.dispose(); c.material?.dispose(); }
    for (const a of state.attractors) {
      // Transparent (at full opacity) to be drawn after the translucent input mesh, not under it.
      const marker = new THREE.Mesh(new THREE.SphereGeometry(scale / 70, 16, 10),
        new THREE.MeshBasicMaterial({ color: ATTRACTOR_COLOR, transparent: true, depthTest: false }));
      marker.position.fromArray(a.points[0]);
      marker.renderOrder = 3;
      const reach = new THREE.Mesh(new THREE.SphereGeometry(a.radius, 24, 16),
        new THREE.MeshBasicMaterial({ color: ATTRACTOR_COLOR, transparent: true, opacity: 0.12, depthWrite: false }));
      reach.position.copy(marker.position);
      reach.renderOrder = 1;
      overlay.add(reach, marker);
    }
    for (const { kind, points: s } of state.strokes) {
      if (s.length < 2) continue;
      // A tube, not a line: WebGL draws lines one pixel wide, too thin to see over the mesh.
      const path = new THREE.CurvePath();
      for (let i = 1; i < s.length; i++) path.add(new THREE.LineCurve3(new THREE.Vector3(...s[i - 1]), new THREE.Vector3(...s[i])));
      const color = kind === 'feature' ? FEATURE_STROKE_COLOR : STROKE_COLOR;
      const tube = new THREE.Mesh(new THREE.TubeGeometry(path, 2 * s.length, scale / 400, 6, false),
        new THREE.MeshBasicMaterial({ color, transparent: true, depthTest: false }));
      tube.renderOrder = 2;
      overlay.add(tube);
    }
    const list = $('attractor_list');
    list.replaceChildren(...state.attractors.map((a, i) => {
      const li = document.createElement('li');
      li.dataset.index = String(i);
      li.textContent = `(${a.points[0].map((c) => round(c, 100 * scale)).join(', ')}) r ${a.radius} × ${a.factor} ${a.falloff} `;
      const rm = Object.assign(document.createElement('button'), { textContent: '×', title: 'remove this attractor', className: 'remove' });
      rm.addEventListener('click', () => { state.attractors.splice(i, 1); changed(); });
      li.append(rm);
      return li;
    }));
    const count = (kind) => state.strokes.filter((s) => s.kind === kind && s.points.length >= 2).length;
    const strokes = count('guide'), features = count('feature');
    $('stroke_count').textContent = `${strokes} stroke${strokes === 1 ? '' : 's'}, ${features} feature curve${features === 1 ? '' : 's'}` +
      `${state.open !== null ? ' (clicking: Finish to end it)' : ''}`;
    const panel = $('guidance');
    panel.dataset.attractors = String(state.attractors.length);
    panel.dataset.strokes = String(strokes);
    panel.dataset.features = String(features);
  }

  function changed() { draw(); onChange(); }

  function addAttractor(point) {
    state.attractors.push({
      points: [point], radius: num('attractor_radius') || defaultRadius(),
      factor: num('attractor_factor', 0.5) || 0.5, falloff: $('attractor_falloff').value,
    });
    changed();
  }

  function finishStroke() {
    if (state.open !== null && state.strokes[state.open].points.length < 2) state.strokes.splice(state.open, 1);
    state.open = null;
  }

  // A press on the mesh in a drawing mode draws instead of orbiting: it turns the orbit off first
  // (a capture listener runs before the controls' own on the canvas).
  const KIND_OF_MODE = { stroke: 'guide', feature: 'feature' };
  let press = null;
  canvas.addEventListener('pointerdown', (e) => {
    const mode = $('guide_mode').value;
    if (mode === 'view' || e.button !== 0) return;
    const p = hit(e);
    press = { x: e.clientX, y: e.clientY, mode, points: p ? [p] : [], moved: false };
    if (KIND_OF_MODE[mode] && p) {
      controls.enabled = false;
      canvas.setPointerCapture(e.pointerId);
    }
  }, { capture: true });
  canvas.addEventListener('pointermove', (e) => {
    if (!press || !KIND_OF_MODE[press.mode] || controls.enabled) return;
    if (Math.hypot(e.clientX - press.x, e.clientY - press.y) >= CLICK_PX) press.moved = true;
    const p = hit(e);
    const last = press.points[press.points.length - 1];
    if (p && (!last || Math.hypot(...p.map((c, k) => c - last[k])) > scale / 400)) press.points.push(p);
    if (press.moved && press.points.length >= 2) {
      if (press.index === undefined) {
        finishStroke();
        press.index = state.strokes.push({ kind: KIND_OF_MODE[press.mode], points: press.points }) - 1;
      }
      draw();
    }
  });
  const release = (e) => {
    if (!press) return;
    const p = press;
    press = null;
    controls.enabled = true;
    const click = Math.hypot(e.clientX - p.x, e.clientY - p.y) < CLICK_PX && !p.moved;
    if (p.mode === 'attractor' && click && p.points.length) return addAttractor(p.points[0]);
    const kind = KIND_OF_MODE[p.mode];
    if (!kind) return;
    if (p.index !== undefined) return changed();  // a drawn stroke: done
    if (click && p.points.length) {  // a click: the next point of the open stroke (of this kind)
      if (state.open !== null && state.strokes[state.open].kind !== kind) finishStroke();
      if (state.open === null) state.open = state.strokes.push({ kind, points: [] }) - 1;
      state.strokes[state.open].points.push(p.points[0]);
      changed();
    }
  };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);

  $('finish_stroke').addEventListener('click', () => { finishStroke(); changed(); });
  $('clear_strokes').addEventListener('click', () => { state.strokes = []; state.open = null; changed(); });
  $('clear_attractors').addEventListener('click', () => { state.attractors = []; changed(); });
  $('guide_mode').addEventListener('change', () => {
    if (!KIND_OF_MODE[$('guide_mode').value]) finishStroke();
    canvas.style.cursor = $('guide_mode').value === 'view' ? '' : 'crosshair';
    draw();
  });
  $('attractor_radius').addEventListener('input', () => { $('attractor_radius').dataset.typed = '1'; });
  for (const id of ['orient_x', 'orient_y', 'orient_z', 'orient_angle', 'max_panel_diameter', 'min_panel_diameter', 'guide_radius',
    'guide_weight', 'guide_hard', 'attractor_combine']) $(id).addEventListener('change', onChange);
  draw();

  return {
    params: () => guidanceParams({
      scale, attractors: state.attractors, strokes: state.strokes, combine: $('attractor_combine').value,
      guideRadius: num('guide_radius'), guideWeight: num('guide_weight'), guideHard: $('guide_hard').checked,
      orientation: ['orient_x', 'orient_y', 'orient_z'].map((id) => num(id)),
      orientationAngle: num('orient_angle', NaN),
      maxDiameter: num('max_panel_diameter'), minDiameter: num('min_panel_diameter'),
    }),
    reset(diagonal) {
      scale = diagonal || 1;
      state.attractors = [];
      state.strokes = [];
      state.open = null;
      // A radius that suits this mesh, unless the user typed one.
      if (!$('attractor_radius').dataset.typed) $('attractor_radius').value = String(defaultRadius());
      draw();
    },
  };
}
