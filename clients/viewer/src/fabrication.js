// The viewer's fabrication view (docs/fabrication.md): hovering a PHex face shows its panel's id
// and numbers (with include=fabrication, else the face's own), and the cut sheets download as SVG.
import * as THREE from 'three';
import { triangulateFace } from '../client/index.js';

const $ = (id) => document.getElementById(id);

function num(x) {
  if (x == null || !Number.isFinite(x)) return String(x);
  return x !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : String(Number(x.toPrecision(4)));
}

/** The hover box's rows for face i of `result` (a Result): [label, value] pairs. */
export function panelRows(result, i) {
  const p = result.panels[i];
  if (!p) {
    return [['face', String(i)], ['type', result.faceTypes[i] ?? ''], ['planarity %', num(result.planarity[i])],
      ['plane distance', num(result.planeDistance[i])]];
  }
  return [['panel', String(p.id)], ['panel type', `T${p.type}`], ['face type', p.face_type ?? ''],
    ['corners', String(p.vertices.length)], ['area', num(p.area)], ['perimeter', num(p.perimeter)],
    ['diameter', num(p.diameter)], ['max plane distance', num(p.max_plane_distance)],
    ['planarity %', num(p.planarity)], ['inner angles °', p.inner_angles.map((a) => a.toFixed(1)).join(' ')],
    ['sheet', String(p.sheet ?? '')]];
}

/** Hover over the result mesh: `getResult()` the current Result, `getMesh()` its three.js mesh
 *  (triangles in face order, as triangulateFace makes them). */
export function installPanelHover({ canvas, camera, getResult, getMesh }) {
  const box = $('panel_info');
  const ray = new THREE.Raycaster();
  let faceOfTriangle = [], forResult = null;
  const hide = () => { box.style.display = 'none'; box.removeAttribute('data-face'); };
  canvas.addEventListener('pointerleave', hide);
  canvas.addEventListener('pointermove', (e) => {
    const result = getResult(), mesh = getMesh();
    if (!result || !mesh || !mesh.visible || !mesh.parent?.visible) return hide();
    if (forResult !== result) {
      faceOfTriangle = [];
      result.faces.forEach((f, i) => { for (let k = triangulateFace(result.vertices, f).length; k > 0; k--) faceOfTriangle.push(i); });
      forResult = result;
    }
    const r = canvas.getBoundingClientRect();
    ray.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), camera);
    const hit = ray.intersectObject(mesh, false)[0];
    if (!hit) return hide();
    const i = faceOfTriangle[hit.faceIndex];
    box.replaceChildren(...panelRows(result, i).map(([k, v]) => {
      const row = document.createElement('div');
      row.dataset.key = k;
      row.append(`${k}: `, Object.assign(document.createElement('b'), { textContent: v }));
      return row;
    }));
    box.dataset.face = String(i);
    box.style.left = `${e.clientX - r.left + 14}px`;
    box.style.top = `${e.clientY - r.top + 14}px`;
    box.style.display = 'block';
  });
}

/** "Download cut sheets (SVG)": the server lays the panels of this remesh out and draws them. */
export function installSheetsDownload({ client, getInput, getParams, setStatus, showError }) {
  $('download_svg').addEventListener('click', async () => {
    const input = getInput();
    if (!input) return;
    const params = { ...getParams() };
    delete params.include;
    setStatus('drawing cut sheets…');
    try {
      const svg = await client.cutSheets({ data: input.bytes, format: input.format }, params, { format: 'svg' });
      const url = URL.createObjectURL(new Blob([svg], { type: 'image/svg+xml' }));
      const a = document.createElement('a');
      a.href = url;
      a.download = (input.name ?? 'mesh').replace(/\.[^.]+$/, '') + '_sheets.svg';
      a.click();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
      setStatus('cut sheets saved');
    } catch (e) {
      setStatus('');
      showError(e);
    }
  });
}
