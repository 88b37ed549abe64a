// dupin web viewer: input mesh and PHex result in three.js, faces coloured by planarity, by plane
// distance against the flatness tolerance (or curvature class / face type), legend, singularity
// markers, the feature curves the result follows, statistics, OBJ download; guidance
// (attractors, guide strokes, orientation, panel-size limits) in guidance.js.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { OBJLoader } from 'three/addons/loaders/OBJLoader.js';
import { PLYLoader } from 'three/addons/loaders/PLYLoader.js';
import { STLLoader } from 'three/addons/loaders/STLLoader.js';
import { Client, DupinError, triangulateFace } from '../client/index.js';
import { installPanelHover, installSheetsDownload } from './fabrication.js';
import { MAX_GUIDANCE_QUERY, installGuidance } from './guidance.js';

const $ = (id) => document.getElementById(id);
const server = new URLSearchParams(location.search).get('server') || location.origin;
const client = new Client(server, { retries: 3, timeout: 900 });

const PLANARITY_LIMIT = 1; // percent
// Faces above the flatness tolerance: magenta, off the green→red ramp (whose blue is constant),
// so they stand out in any view.
const ABOVE_TOLERANCE = '#d400d4';
const CLASS_COLORS = { planar: '#bebebe', elliptic: '#dc3c32', parabolic: '#3cb44b', hyperbolic: '#325adc' };
const TYPE_COLORS = {
  hex_convex: '#4e79a7', hex_rectangular: '#59a14f', hex_concave: '#e15759', pentagon: '#f28e2b',
  heptagon: '#b07aa1', polygon: '#9c755f', boundary_cell: '#bab0ac',
};

// ---- scene ---------------------------------------------------------------------------------
const canvas = $('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color('#f4f5f7');
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
const controls = new OrbitControls(camera, canvas);
scene.add(new THREE.HemisphereLight('#ffffff', '#8899aa', 2.2));
const sun = new THREE.DirectionalLight('#ffffff', 1.2);
sun.position.set(1, 2, 3);
scene.add(sun);
const inputGroup = new THREE.Group();
const resultGroup = new THREE.Group();
const singGroup = new THREE.Group();
const featureGroup = new THREE.Group();
const guidanceGroup = new THREE.Group();
scene.add(inputGroup, resultGroup, singGroup, featureGroup, guidanceGroup);
const FEATURE_COLOR = '#0a84ff';

function resize() {
  const r = canvas.parentElement.getBoundingClientRect();
  renderer.setSize(r.width, r.height, false);
  camera.aspect = r.width / Math.max(1, r.height);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();
renderer.setAnimationLoop(() => { controls.update(); renderer.render(scene, camera); });

function clear(group) {
  for (const c of [...group.children]) {
    group.remove(c);
    c.geometry?.dispose();
    c.material?.dispose();
  }
}

function frame(object) {
  const box = new THREE.Box3().setFromObject(object);
  if (box.isEmpty()) return;
  const c = box.getCenter(new THREE.Vector3());
  const d = box.getSize(new THREE.Vector3()).length() || 1;
  controls.target.copy(c);
  camera.position.copy(c).add(new THREE.Vector3(0.6, -0.9, 0.8).multiplyScalar(d));
  camera.near = d / 1000;
  camera.far = d * 100;
  camera.up.set(0, 0, 1);
  camera.updateProjectionMatrix();
}

// ---- input ---------------------------------------------------------------------------------
let input = null; // { name, format, bytes, geometry }

// OFF (ASCII): "OFF", counts, vertices, then faces as "n i0 … i(n-1)" (fan-triangulated to draw;
// the server gets the original bytes). Comments (#) and blank lines are skipped.
function parseOff(text) {
  const tokens = text.replace(/#.*$/gm, ' ').trim().split(/\s+/);
  let k = 0;
  const head = tokens[k++] ?? '';
  if (!/^OFF$/i.test(head)) throw new Error('not an ASCII OFF file (it must start with OFF)');
  const nv = Number(tokens[k++]), nf = Number(tokens[k++]);
  k++;  // edge count, unused
  if (!(nv >= 0 && nf >= 0)) throw new Error('bad OFF header counts');
  const pos = new Float32Array(3 * nv);
  for (let i = 0; i < 3 * nv; i++) pos[i] = Number(tokens[k++]);
  const index = [];
  for (let f = 0; f < nf; f++) {
    const n = Number(tokens[k++]);
    const ids = tokens.slice(k, k + n).map(Number);
    k += n;
    if (ids.length !== n || ids.some((i) => !(i >= 0 && i < nv))) throw new Error(`OFF face ${f}: bad vertex index`);
    for (let j = 1; j + 1 < n; j++) index.push(ids[0], ids[j], ids[j + 1]);
  }
  if (!index.length) throw new Error('no faces in the OFF file');
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setIndex(index);
  return g.toNonIndexed();
}

function loadGeometry(format, bytes) {
  if (format === 'off') return parseOff(new TextDecoder().decode(bytes));
  if (format === 'stl') return new STLLoader().parse(bytes.buffer);
  if (format === 'ply') return new PLYLoader().parse(bytes.buffer);
  const obj = new OBJLoader().parse(new TextDecoder().decode(bytes));
  const geoms = [];
  obj.traverse((o) => { if (o.isMesh) geoms.push(o.geometry); });
  if (!geoms.length) throw new Error('no faces in the OBJ file');
  return geoms[0];
}

async function setFile(file) {
  showError(null);
  const format = file.name.split('.').pop().toLowerCase();
  if (!['obj', 'off', 'ply', 'stl'].includes(format)) return showError(`unsupported file type .${format} (OBJ, OFF, PLY or STL)`);
  const bytes = new Uint8Array(await file.arrayBuffer());
  let geometry;
  try {
    geometry = loadGeometry(format, bytes);
  } catch (e) {
    return showError(`cannot read ${file.name}: ${e.message}`);
  }
  input = { name: file.name, format, bytes, geometry };
  clear(inputGroup); clear(resultGroup); clear(singGroup); clear(featureGroup);
  result = null;
  geometry.computeVertexNormals();
  inputGroup.add(new THREE.Mesh(geometry, new THREE.MeshStandardMaterial({
    color: '#c8ccd2', transparent: true, opacity: 0.45, side: THREE.DoubleSide, depthWrite: false })));
  inputGroup.add(new THREE.LineSegments(new THREE.WireframeGeometry(geometry),
    new THREE.LineBasicMaterial({ color: '#8a9099', transparent: true, opacity: 0.35 })));
  frame(inputGroup);
  geometry.computeBoundingBox();
  guidance.reset(geometry.boundingBox.getSize(new THREE.Vector3()).length());
  $('filename').textContent = `${file.name} (${(bytes.length / 1024).toFixed(1)} kB, ${geometry.attributes.position.count / (geometry.index ? 1 : 3) | 0} triangles)`;
  $('remesh').disabled = false;
  $('download').disabled = true;
  $('stats').tBodies[0].replaceChildren();
  setStatus('');
  updateLegend();
}

const drop = $('drop');
drop.addEventListener('click', () => $('file').click());
drop.addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === ' ') $('file').click(); });
$('file').addEventListener('change', (e) => e.target.files[0] && setFile(e.target.files[0]));
drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('over'); });
drop.addEventListener('dragleave', () => drop.classList.remove('over'));
drop.addEventListener('drop', (e) => {
  e.preventDefault();
  drop.classList.remove('over');
  if (e.dataTransfer.files[0]) setFile(e.dataTransfer.files[0]);
});

// ---- remesh --------------------------------------------------------------------------------
let result = null;

function params() {
  const p = { method: $('method').value, reshape: $('reshape').checked, planarize_solver: $('planarize_solver').value };
  for (const k of ['hex_size', 'target_faces', 'a', 'planarity_target', 'planarity_tolerance']) {
    const v = $(k).value.trim();
    if (v !== '') p[k] = Number(v);
  }
  if (!p.hex_size) delete p.hex_size;
  if (!p.target_faces) delete p.target_faces;
  if (!p.planarity_tolerance) delete p.planarity_tolerance;  // the server's relative default
  const angle = $('feature_angle').value.trim();
  if (angle !== '') p.feature_angle = Number(angle);
  p.align_features = $('align_features').checked;
  p.align_boundary = $('align_boundary').checked;
  if ($('fabrication').checked) p.include = 'fabrication';
  if (p.method === 'dupin') Object.assign(p, guidance.params());  // tpi has no lattice to steer
  return p;
}

// The guidance travels in the query string: refuse what the server's request line cannot hold.
function guidanceTooLong(p) {
  const text = new URLSearchParams(['attractors', 'guide_curves', 'orientation'].filter((k) => p[k]).map((k) => [k, p[k]])).toString();
  return text.length > MAX_GUIDANCE_QUERY;
}

function setStatus(t) { $('status').textContent = t; }

// ---- progress: the server's stream of stage events, as a bar over all stages ---------------
const STAGES = {
  dupin: ['validate', 'features', 'curvature', 'metric', 'curvature_shape', 'field', 'param', 'extract', 'reshape', 'planarize', 'measure'],
  tpi: ['validate', 'tpi', 'measure'],
};
let running = null;  // the AbortController of the remesh in progress

/** Overall fraction done when `stage` is `fraction` done (stages in the method's order). */
export function overallFraction(method, stage, fraction) {
  const stages = STAGES[method] ?? STAGES.dupin;
  const i = stages.indexOf(stage);
  return i < 0 ? null : (i + Math.min(1, Math.max(0, fraction))) / stages.length;
}

function showProgress(method, e) {
  const bar = $('progress_bar'), label = $('progress_stage');
  if (e.event === 'queued') label.textContent = 'waiting for a worker…';
  else if (e.event === 'retry') label.textContent = `server busy, retry in ${e.wait.toFixed(1)} s`;
  if (e.event !== 'stage' && e.event !== 'progress') return;
  const f = e.event === 'progress' ? e.fraction : e.status === 'done' ? 1 : 0;
  const overall = overallFraction(method, e.stage, f);
  if (overall !== null && overall >= bar.value) bar.value = overall;
  label.textContent = `${e.stage} ${Math.round(100 * f)} %`;
  label.dataset.stage = e.stage;
}

$('cancel').addEventListener('click', () => running?.abort());

// A browser hides why a cross-origin call failed. A no-cors probe (an opaque answer, readable by
// no one) tells "the server is not there" from "it answers, but not to pages from this origin".
async function connectionFailureCause() {
  const target = new URL(server, location.href);
  if (target.origin === location.origin) return null;
  try {
    await fetch(new URL('/livez', target), { mode: 'no-cors', cache: 'no-store' });
  } catch {
    return null;
  }
  return `The server at ${target.origin} answers, but does not allow requests from this page's origin ` +
    `(CORS). Start it with DUPIN_CORS_ORIGINS=${location.origin} (a comma-separated list of allowed origins).`;
}

function showError(e) {
  const box = $('error');
  if (!e) { box.style.display = 'none'; box.textContent = ''; return; }
  let text;
  if (e instanceof DupinError) {
    const what = {
      400: 'The request was not accepted', 413: 'The mesh is too large for this server',
      415: 'The server cannot read this file type', 422: 'This mesh cannot be remeshed',
      503: 'The server is busy; try again in a moment', 504: 'The server ran out of time for this mesh',
    }[e.status] ?? (e.status ? `The server failed (HTTP ${e.status})` : 'The server could not be reached');
    text = `${what}: ${e.message}${e.field ? `\n(at ${e.field})` : ''}`;
  } else {
    text = String(e.message ?? e);
  }
  box.textContent = text;
  box.style.display = 'block';
}

$('remesh').addEventListener('click', async () => {
  if (!input) return;
  showError(null);
  $('remesh').disabled = true;
  setStatus('remeshing…');
  const t0 = performance.now();
  const p = params();
  if (guidanceTooLong(p)) {
    $('remesh').disabled = false;
    setStatus('');
    return showError(new Error('The guide strokes and attractors are too many for one request: clear some strokes (or draw shorter ones) and remesh.'));
  }
  running = new AbortController();
  $('progress_bar').value = 0;
  $('progress_stage').textContent = 'sending…';
  delete $('progress_stage').dataset.stage;
  $('progress').hidden = false;
  try {
    result = await client.remeshMesh(input.bytes, p, {
      format: input.format, signal: running.signal, onProgress: (e) => showProgress(p.method, e),
    });
    setStatus(`done in ${((performance.now() - t0) / 1000).toFixed(2)} s`);
    showResult();
    $('download').disabled = false;
  } catch (e) {
    const cancelled = e instanceof DupinError && e.code === 'cancelled';
    setStatus(cancelled ? 'cancelled' : '');
    // The previous result belongs to other parameters: it must not stay on screen as if current.
    result = null;
    showResult();
    $('stats').tBodies[0].replaceChildren();
    $('download').disabled = true;
    const cors = e instanceof DupinError && e.code === 'connection' ? await connectionFailureCause() : null;
    if (!cancelled) showError(cors ? new Error(cors) : e);
  } finally {
    running = null;
    $('progress').hidden = true;
    $('remesh').disabled = false;
  }
});

$('download').addEventListener('click', () => {
  if (!result) return;
  const url = URL.createObjectURL(new Blob([result.toObj()], { type: 'model/obj' }));
  const a = document.createElement('a');
  a.href = url;
  a.download = (input?.name ?? 'mesh').replace(/\.[^.]+$/, '') + '_phex.obj';
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
});

// ---- result display ------------------------------------------------------------------------
export function planarityColor(p, limit = PLANARITY_LIMIT) {
  const t = Math.max(0, Math.min(1, p / limit));
  // Same ramp as the Grasshopper component (sRGB): green → yellow → red at the limit.
  const [r, g] = t < 0.5 ? [2 * t, 0.78] : [1, 0.78 * (2 - 2 * t)];
  return new THREE.Color().setRGB(r, g, 0.24, THREE.SRGBColorSpace);
}

/** Per face: its plane distance over the tolerance it is held to (1 = at the tolerance). The
 *  tolerance is absolute, or relative times the face's diameter (plane_distance over
 *  plane_distance_relative, as the server measured it). null where the server sent no value. */
export function toleranceRatios(r) {
  const fl = r.flatness;
  return r.faces.map((f, i) => {
    const d = r.planeDistance[i];
    if (d == null) return null;
    if (fl.tolerance > 0) return d / fl.tolerance;
    const dr = r.planeDistanceRelative[i];
    return dr == null || !(fl.tolerance_relative > 0) ? null : dr / fl.tolerance_relative;
  });
}

let ratios = [];

function faceColor(i) {
  const by = $('color_by').value;
  if (by === 'curvature') return new THREE.Color(CLASS_COLORS[result.curvature[i]] ?? '#777');
  if (by === 'type') return new THREE.Color(TYPE_COLORS[result.faceTypes[i]] ?? '#777');
  if (by === 'plane_distance') {
    const t = ratios[i];
    if (t == null) return new THREE.Color('#777');
    if (result.withinTolerance[i] === false || t > 1) return new THREE.Color(ABOVE_TOLERANCE);
    return planarityColor(t, 1);
  }
  return planarityColor(result.planarity[i] ?? 0);
}

/** The feature curves' polylines as line-segment endpoints [x0, y0, z0, x1, ...] (6 numbers a segment). */
export function featureSegments(curves) {
  const out = [];
  for (const c of curves) for (let i = 1; i < c.length; i++) out.push(...c[i - 1], ...c[i]);
  return out;
}

// Drawn over the faces (no depth test): a crease lies on the result's edges and would flicker.
function showFeatureCurves() {
  clear(featureGroup);
  const seg = result ? featureSegments(result.featureCurves) : [];
  $('show_features').dataset.segments = String(seg.length / 6);
  if (!seg.length) return;
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(seg, 3));
  const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: FEATURE_COLOR, depthTest: false }));
  lines.renderOrder = 1;
  featureGroup.add(lines);
}

function showResult() {
  clear(resultGroup);
  clear(singGroup);
  showFeatureCurves();
  if (!result) return;
  const V = result.vertices;
  ratios = toleranceRatios(result);
  const pos = [], col = [], edges = [];
  result.faces.forEach((f, i) => {
    const c = faceColor(i);
    for (const tri of triangulateFace(V, f)) {
      for (const vi of tri) { pos.push(...V[vi]); col.push(c.r, c.g, c.b); }
    }
    for (let k = 0; k < f.length; k++) edges.push(...V[f[k]], ...V[f[(k + 1) % f.length]]);
  });
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
  g.computeVertexNormals();
  resultGroup.add(new THREE.Mesh(g, new THREE.MeshStandardMaterial({
    vertexColors: true, side: THREE.DoubleSide, flatShading: true, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 })));
  const eg = new THREE.BufferGeometry();
  eg.setAttribute('position', new THREE.Float32BufferAttribute(edges, 3));
  resultGroup.add(new THREE.LineSegments(eg, new THREE.LineBasicMaterial({ color: '#1d232b' })));
  // Singularities: the non-hexagonal interior cells (paper's #Sing), marked at their centroids.
  const box = new THREE.Box3().setFromBufferAttribute(g.attributes.position);
  const r = box.getSize(new THREE.Vector3()).length() / 120;
  result.faces.forEach((f, i) => {
    const t = result.faceTypes[i];
    if (t !== 'pentagon' && t !== 'heptagon') return;
    const c = new THREE.Vector3();
    for (const vi of f) c.add(new THREE.Vector3(...V[vi]));
    c.divideScalar(f.length);
    const m = new THREE.Mesh(new THREE.SphereGeometry(r, 12, 8), new THREE.MeshBasicMaterial({ color: t === 'pentagon' ? '#f28e2b' : '#7a3ea1' }));
    m.position.copy(c);
    singGroup.add(m);
  });
  applyVisibility();
  if (!inputGroup.children.length) frame(resultGroup);
  updateLegend();
  fillStats();
}

function applyVisibility() {
  inputGroup.visible = $('show_input').checked;
  resultGroup.visible = $('show_result').checked;
  singGroup.visible = $('show_sing').checked;
  featureGroup.visible = $('show_features').checked;
}
for (const id of ['show_input', 'show_result', 'show_sing', 'show_features']) $(id).addEventListener('change', applyVisibility);
$('color_by').addEventListener('change', showResult);

function updateLegend() {
  const el = $('legend');
  const by = $('color_by').value;
  const stops = (limit) => [0, 0.25, 0.5, 0.75, 1].map((t) => `#${planarityColor(t * limit, limit).getHexString()} ${t * 100}%`).join(',');
  if (by === 'planarity') {
    el.innerHTML = `<b>planarity</b> (percent)<div class="bar" style="background:linear-gradient(to right, ${stops(PLANARITY_LIMIT)})"></div>`
      + `<div class="row" style="justify-content:space-between"><span>0</span><span>${PLANARITY_LIMIT / 2}</span><span>≥ ${PLANARITY_LIMIT}</span></div>`;
  } else if (by === 'plane_distance') {
    el.innerHTML = planeDistanceLegend(stops(1));
  } else if (by === 'curvature') {
    el.innerHTML = '<b>curvature class</b>'
      + Object.entries(CLASS_COLORS).map(([k, c]) => `<div class="row"><span class="sw" style="background:${c}"></span>${k}</div>`).join('');
  } else {
    // With a result, each type's count: the same faceTypeCounts the statistics table shows.
    const counts = result ? result.faceTypeCounts() : null;
    el.innerHTML = '<b>face type</b>' + Object.entries(TYPE_COLORS).map(([k, c]) => `<div class="row" data-key="${k}">`
      + `<span class="sw" style="background:${c}"></span>${k}${counts ? ` <span class="n">${counts[k] ?? 0}</span>` : ''}</div>`).join('');
  }
}
updateLegend();

// Plane distance legend: the tolerance the faces were held to, the ramp up to it, the largest
// value, and how many faces are above (their swatch is the colour that stands out).
function planeDistanceLegend(ramp) {
  const fl = result?.flatness ?? {};
  const head = '<b>plane distance</b> (largest vertex distance from the face\'s plane)';
  if (fl.max === undefined) return `${head}<div>remesh to see it against the flatness tolerance</div>`;
  const abs = fl.tolerance > 0;
  const tol = abs ? `${num(fl.tolerance)} model units` : `${num(fl.tolerance_relative)} × face diameter`;
  const half = abs ? num(fl.tolerance / 2) : `${num(fl.tolerance_relative / 2)} ×`;
  const above = fl.faces_above_tolerance ?? result.facesAboveTolerance().length;
  return `${head}<div class="row" data-key="tolerance">tolerance: ${tol}</div>`
    + `<div class="bar" style="background:linear-gradient(to right, ${ramp})"></div>`
    + `<div class="row" style="justify-content:space-between"><span>0</span><span>${half}</span><span>${abs ? num(fl.tolerance) : 'tol'}</span></div>`
    + `<div class="row" data-key="max">max: ${num(fl.max)} model units (${num(fl.max_relative)} of its face's diameter)</div>`
    + `<div class="row" data-key="above"><span class="sw" style="background:${ABOVE_TOLERANCE}"></span>above tolerance: ${above} of ${result.numFaces} faces</div>`;
}

// Three significant digits, small values (tolerances are often 1e-4 or less) in exponent form.
function num(x) {
  if (x == null || !Number.isFinite(x)) return String(x);
  return x !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : String(Number(x.toPrecision(3)));
}

function flatten(obj, prefix = '', out = []) {
  for (const [k, v] of Object.entries(obj ?? {})) {
    const key = prefix ? `${prefix}.${k}` : k;
    if (v && typeof v === 'object' && !Array.isArray(v)) flatten(v, key, out);
    else out.push([key, v]);
  }
  return out;
}

function fmt(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(4);
  return Array.isArray(v) ? v.join(', ') : String(v);
}

// The unit of a statistics row, by its key (the server's JSON carries bare numbers): distances to
// the input are percent of its bounding-box diagonal, plane distances model units or fractions.
export function statUnit(key) {
  if (/^distance\./.test(key)) return '% of bbox diagonal';
  if (/^flatness\.(tolerance|max|mean)$/.test(key)) return 'model units';
  if (/^flatness\.(tolerance|max|mean)_relative$/.test(key)) return '× face diameter';
  if (key === 'plane_distance_max') return '× mean edge length';
  if (key === 'planarity_mean' || key === 'planarity_max') return '%';
  return null;
}

function fillStats() {
  const rows = [
    ['faces', result.numFaces],
    ['vertices', result.vertices.length],
    ['max planarity %', result.maxPlanarity],
    ['max plane distance', result.maxPlaneDistance, 'model units'],
    ['faces above tolerance', result.facesAboveTolerance().length],
    ['feature curves', result.featureCurves.length],
    ...Object.entries(result.faceTypeCounts()).sort().map(([t, n]) => [`faces: ${t}`, n]),
    // structure.face_types repeats the "faces: <type>" rows above (one count, one rule); the
    // panel-size index lists (up to 1,000 each) have their counts in faces_above_max / below_min
    ...flatten(result.statistics).filter(([k]) => k !== 'structure.num_faces' && !k.startsWith('structure.face_types.')
      && k !== 'panel_size.above_max' && k !== 'panel_size.below_min')
      .map(([k, v]) => [k, v, statUnit(k)]),
    ['time total s', result.times.total ?? 0],
    ...result.warnings.map((w, i) => [`warning ${i + 1}`, w]),
  ];
  $('stats').tBodies[0].replaceChildren(...rows.map(([k, v, unit]) => {
    const tr = document.createElement('tr');
    tr.dataset.key = k;
    tr.innerHTML = '<td></td><td></td>';
    tr.cells[0].textContent = unit ? `${k} (${unit})` : k;
    tr.cells[1].textContent = fmt(v);
    return tr;
  }));
}

// ---- guidance (guidance.js): attractors and strokes on the input, drawn over everything -------
const guidance = installGuidance({
  canvas, camera, controls, overlay: guidanceGroup, getTarget: () => inputGroup.children[0] ?? null,
  onChange: () => { if (result) setStatus('guidance changed: remesh to apply it'); },
});

// ---- fabrication (fabrication.js): panel hover, cut-sheet download ---------------------------
installPanelHover({ canvas, camera, getResult: () => result, getMesh: () => resultGroup.children[0] });
installSheetsDownload({ client, getInput: () => input, getParams: params, setStatus, showError });
// The sheets are of the current result: offered exactly when the OBJ download is.
new MutationObserver(() => { $('download_svg').disabled = $('download').disabled; })
  .observe($('download'), { attributes: true, attributeFilter: ['disabled'] });
