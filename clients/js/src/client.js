// HTTP client for the dupin service (fetch; Node >= 20 and browsers). Same surface as the Python
// client: remesh from lists, remesh a mesh file's bytes, info, health; retries 502/503 and refused
// connections with exponential backoff, never waiting less than Retry-After; gzip above a size.
// With onProgress, remeshing reads the server's progress stream (application/x-ndjson): stage
// starts and ends, fractions inside long stages, waits for a worker and before a retry.
import { DupinError } from './errors.js';
import { Result } from './result.js';

export const MEDIA_TYPES = {
  obj: 'model/obj', off: 'model/off', ply: 'model/ply', stl: 'model/stl', drc: 'model/draco', json: 'application/json',
};

/**
 * Remesh parameters, by their wire names (camelCase works too: featureAngle → feature_angle); GET
 * /v1/info lists every one with its range and default. The common ones:
 * @typedef {object} RemeshParams
 * @property {'dupin'|'tpi'} [method] parametrization method (default dupin) or the tangent-plane baseline
 * @property {number} [hex_size] hex diameter in model units where flat; 0 = target_faces
 * @property {number} [target_faces] wanted number of hexagons when hex_size is 0 (0 = automatic)
 * @property {number} [planarity_tolerance] flatness tolerance, model units (0 = planarity_tolerance_relative)
 * @property {boolean} [detect_features] creases sharper than feature_angle are followed (default true)
 * @property {number} [feature_angle] degrees between the faces' normals from which an edge is a crease (default 30)
 * @property {boolean} [align_features] rows of cells run along the feature curves (default false)
 * @property {boolean} [align_boundary] rows of cells run along the boundary of an open mesh (default false)
 * @property {number[][]} [feature_edges] [[i, j], ...] input vertex index pairs followed like creases
 * @property {number[][][]} [feature_polylines] [[[x, y, z], ...], ...] model units, followed like creases
 *   (JSON bodies only: remesh(), not remeshMesh()'s query string)
 * @property {number[][][]} [guide_curves] [[[x, y, z], ...], ...] model units: strokes the rows of cells follow
 * @property {number} [guide_radius] band of a guide curve each side, model units (0 = 1.5 cells)
 * @property {number} [guide_weight] pull of a guide curve on the rows
 * @property {boolean} [guide_hard] guide curves are hard constraints inside their band
 * @property {number[]} [orientation] [x, y, z] direction the rows follow where the surface is planar ([0, 0, 0] = none)
 * @property {{points: number[][], radius: number, factor?: number, falloff?: 'linear'|'smooth'}[]} [attractors]
 *   smaller (or larger) cells near points and polylines, model units
 * @property {'min'|'product'} [attractor_combine] how several attractors' factors combine
 * @property {number} [max_panel_diameter] model units, 0 = off
 * @property {number} [min_panel_diameter] model units, 0 = off
 * @property {'done'|'extract'|'reshape'} [stop_after] stop after this stage
 * @property {string} [include] "fabrication": panels, nodes, beams, cut sheets
 * @property {number} [variants] layout alternatives, 1 to 8 (JSON answers): Result.variants lists them
 * @property {number} [variant_seed] seed of the first layout (0 = the plain one); the others follow it
 */

const RETRY_STATUS = new Set([502, 503]);
export const STREAM_TYPE = 'application/x-ndjson';

/** Retry-After: delta-seconds or an HTTP date; null when absent or unreadable. */
export function retryAfterSeconds(value) {
  if (!value) return null;
  const s = Number(value.trim());
  if (Number.isFinite(s)) return Math.max(0, s);
  const t = Date.parse(value);
  return Number.isNaN(t) ? null : Math.max(0, (t - Date.now()) / 1000);
}

// A flat list of numbers as the comma-separated list every list parameter takes (full precision:
// orientation, size_field, fixed_vertices); nested lists and objects (guide curves, attractors)
// as their JSON text.
function queryValue(v) {
  if (Array.isArray(v) && v.every((x) => typeof x === 'number')) return v.map(String).join(',');
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
}

/** Params with JS-friendly names mapped to the wire's: hexSize → hex_size; undefined/null dropped. */
export function wireParams(params = {}) {
  const out = {};
  for (const [k, v] of Object.entries(params)) {
    if (v === undefined || v === null) continue;
    out[k.replace(/[A-Z]/g, (c) => `_${c.toLowerCase()}`).replace(/-/g, '_')] = v;
  }
  return out;
}

async function gzip(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new CompressionStream('gzip'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

const sleep = (s) => new Promise((r) => setTimeout(r, s * 1000));

/**
 * Reads a progress stream (one JSON object a line): every event but the last goes to onProgress;
 * the last is the result (returned without its "event" member) or an error (thrown).
 */
export async function readProgressStream(res, onProgress) {
  const reader = res.body.getReader();
  const decoder = new TextDecoder();
  let buffered = '';
  for (;;) {
    const { value, done } = await reader.read();
    buffered += decoder.decode(value ?? new Uint8Array(), { stream: !done });
    let nl;
    while ((nl = buffered.indexOf('\n')) >= 0) {
      const line = buffered.slice(0, nl).trim();
      buffered = buffered.slice(nl + 1);
      if (!line) continue;
      let event;
      try {
        event = JSON.parse(line);
      } catch (e) {
        throw new DupinError('bad_response', `server sent an invalid progress line: ${e.message}`, null, res.status);
      }
      if (event.event === 'result') {
        reader.cancel().catch(() => {});
        delete event.event;
        return event;
      }
      if (event.event === 'error') {
        const e = event.error ?? {};
        throw new DupinError(e.code ?? 'error', e.message ?? '', e.field ?? null, event.status ?? 500);
      }
      onProgress(event);
    }
    if (done) throw new DupinError('connection', 'the progress stream ended without a result');
  }
}

export class Client {
  /**
   * @param {string} server base URL (default http://localhost:8080)
   * @param {object} o timeout (s per attempt), retries, backoff (s, doubles), maxBackoff (s),
   *   gzipMinBytes (request bodies at least this large are gzipped; null = never)
   */
  constructor(server = 'http://localhost:8080', o = {}) {
    this.server = server.replace(/\/+$/, '');
    this.timeout = o.timeout ?? 600;
    this.retries = o.retries ?? 4;
    this.backoff = o.backoff ?? 0.5;
    this.maxBackoff = o.maxBackoff ?? 30;
    this.gzipMinBytes = o.gzipMinBytes === undefined ? 1 << 20 : o.gzipMinBytes;
    this.sleep = o.sleep ?? sleep;
    this.lastAttempts = 0;
    this.lastWaits = [];
  }

  url(path, query) {
    let u = this.server + path;
    if (query && Object.keys(query).length) {
      u += '?' + new URLSearchParams(Object.entries(query).map(([k, v]) => [k, queryValue(v)])).toString();
    }
    return u;
  }

  /**
   * One logical request with retries; resolves to the fetch Response (2xx) or throws DupinError.
   * signal: an AbortSignal that cancels the request (DupinError code "cancelled"); onProgress
   * hears {event: "retry", status, wait, attempt} before each retry.
   */
  async request(method, path, { body, contentType, accept = 'application/json', query, retry = true, signal, onProgress } = {}) {
    const headers = { Accept: accept };
    if (body !== undefined && body !== null) {
      if (typeof body === 'string') body = new TextEncoder().encode(body);
      headers['Content-Type'] = contentType ?? 'application/octet-stream';
      if (this.gzipMinBytes !== null && body.byteLength >= this.gzipMinBytes) {
        body = await gzip(body);
        headers['Content-Encoding'] = 'gzip';
      }
    }
    const url = this.url(path, query);
    const attempts = 1 + (retry ? this.retries : 0);
    this.lastAttempts = 0;
    this.lastWaits = [];
    for (let attempt = 0; attempt < attempts; attempt++) {
      this.lastAttempts = attempt + 1;
      let res;
      try {
        res = await fetch(url, { method, headers, body, signal: this.signal(signal) });
      } catch (e) {
        const known = this.fetchError(e, signal);
        if (known) throw known;
        if (attempt + 1 < attempts) {
          await this.wait(attempt, null, onProgress, 0, signal);
          continue;
        }
        throw new DupinError('connection', `cannot reach ${this.server}: ${e.cause?.code ?? e.message}`);
      }
      if (res.ok) return res;
      if (RETRY_STATUS.has(res.status) && attempt + 1 < attempts) {
        await res.arrayBuffer().catch(() => {});
        await this.wait(attempt, retryAfterSeconds(res.headers.get('Retry-After')), onProgress, res.status, signal);
        continue;
      }
      throw await Client.error(res);
    }
    throw new DupinError('connection', 'no attempt made');
  }

  /** One attempt's signal: its timeout, and the caller's when given. */
  signal(user) {
    const timeout = AbortSignal.timeout(this.timeout * 1000);
    return user ? AbortSignal.any([timeout, user]) : timeout;
  }

  /** A failed fetch or body read as a DupinError; null for a refused connection (worth a retry). */
  fetchError(e, user) {
    if (user?.aborted) return new DupinError('cancelled', 'request cancelled by the caller');
    if (e.name === 'TimeoutError' || e.name === 'AbortError') {
      return new DupinError('timeout', `no answer from ${this.server} within ${this.timeout} s`);
    }
    return e instanceof DupinError ? e : null;
  }

  async wait(attempt, retryAfter, onProgress, status = 0, signal = undefined) {
    let delay = Math.min(this.maxBackoff, this.backoff * 2 ** attempt) * (0.5 + Math.random() / 2);
    if (retryAfter !== null) delay = Math.max(delay, Math.min(retryAfter, this.maxBackoff));
    this.lastWaits.push(delay);
    onProgress?.({ event: 'retry', status, wait: delay, attempt: attempt + 1 });
    await this.sleep(delay);
    if (signal?.aborted) throw new DupinError('cancelled', 'request cancelled by the caller');
  }

  static async error(res) {
    const text = await res.text().catch(() => '');
    try {
      const e = JSON.parse(text).error;
      if (e && typeof e === 'object') return new DupinError(e.code ?? 'error', e.message ?? '', e.field ?? null, res.status);
    } catch { /* not JSON */ }
    return new DupinError('http_error', text.trim().slice(0, 300) || `HTTP ${res.status}`, null, res.status);
  }

  async json(method, path, opts = {}) {
    const { onProgress, signal } = opts;
    if (onProgress) opts = { ...opts, accept: `${STREAM_TYPE}, ${opts.accept ?? 'application/json'}` };
    const res = await this.request(method, path, opts);
    if (onProgress && (res.headers.get('Content-Type') ?? '').startsWith(STREAM_TYPE)) {
      try {
        return await readProgressStream(res, onProgress);
      } catch (e) {
        throw this.fetchError(e, signal) ?? new DupinError('connection', `progress stream broken: ${e.message}`);
      }
    }
    const text = await res.text();
    try {
      return JSON.parse(text);
    } catch (e) {
      throw new DupinError('bad_response', `server answered invalid JSON: ${e.message}`, null, res.status);
    }
  }

  /** GET /v1/info: version, limits and the parameter table. */
  info() { return this.json('GET', '/v1/info'); }

  /** {live, ready} from /livez and /readyz (no retries). */
  async health() {
    const out = {};
    for (const [key, path] of [['live', '/livez'], ['ready', '/readyz']]) {
      try {
        await (await this.request('GET', path, { accept: '*/*', retry: false })).arrayBuffer();
        out[key] = true;
      } catch (e) {
        out[key] = false;
        out[`${key}Error`] = String(e);
      }
    }
    return out;
  }

  /**
   * Remeshes vertex/face lists (0-based). params: hex_size / hexSize, method, ... → Result.
   * @param {number[][]} vertices
   * @param {number[][]} faces
   * @param {RemeshParams} [params]
   * @returns {Promise<Result>}
   * opts.onProgress(event): the server's progress events while it works ({event: "stage", stage,
   * status: "start"|"done", seconds}, {event: "progress", stage, fraction}, {event: "queued"},
   * {event: "retry", ...}); opts.signal: an AbortSignal that cancels the request (and the job).
   */
  async remesh(vertices, faces, params = {}, { onProgress, signal } = {}) {
    const body = JSON.stringify({ mesh: { vertices, faces }, params: wireParams(params) });
    return new Result(await this.json('POST', '/v1/remesh', { body, contentType: 'application/json', onProgress, signal }));
  }

  /**
   * Remeshes a mesh file's contents (string or bytes), sent as-is with params in the query string.
   * format: "obj" | "off" | "ply" | "stl" | "drc". accept: "json" → Result, "obj" → OBJ text.
   * onProgress, signal: as for remesh (onProgress with JSON answers only).
   * @param {string|Uint8Array} data
   * @param {RemeshParams} [params]
   */
  async remeshMesh(data, params = {}, { format = 'obj', accept = 'json', onProgress, signal } = {}) {
    const contentType = MEDIA_TYPES[format];
    if (!contentType) throw new DupinError('unsupported_media_type', `unknown mesh format '${format}'`, 'format');
    const query = wireParams(params);
    if (accept === 'obj') {
      const res = await this.request('POST', '/v1/remesh', { body: data, contentType, accept: 'model/obj', query, signal, onProgress });
      return res.text();
    }
    return new Result(await this.json('POST', '/v1/remesh', { body: data, contentType, query, onProgress, signal }));
  }

  /** Same as remeshMesh for OBJ text. */
  remeshObj(text, params = {}, opts = {}) { return this.remeshMesh(text, params, { ...opts, format: 'obj' }); }

  /**
   * The fabrication stage's cut sheets for a remesh: every panel's flat outline with its id, as SVG
   * or DXF R12 text. mesh: {vertices, faces} lists, or {data, format} for a mesh file's contents
   * sent as-is. format: "svg" | "dxf". params as for remesh (sheet_width, joint_width, ...).
   */
  async cutSheets(mesh, params = {}, { format = 'svg' } = {}) {
    const accept = { svg: 'image/svg+xml', dxf: 'application/dxf' }[format];
    if (!accept) throw new DupinError('invalid_option', `cut sheets are svg or dxf (got '${format}')`, 'format');
    if (mesh.data !== undefined) {
      const contentType = MEDIA_TYPES[mesh.format ?? 'obj'];
      if (!contentType) throw new DupinError('unsupported_media_type', `unknown mesh format '${mesh.format}'`, 'format');
      return (await this.request('POST', '/v1/remesh', { body: mesh.data, contentType, accept, query: wireParams(params) })).text();
    }
    const body = JSON.stringify({ mesh: { vertices: mesh.vertices, faces: mesh.faces }, params: wireParams(params) });
    return (await this.request('POST', '/v1/remesh', { body, contentType: 'application/json', accept })).text();
  }
}
