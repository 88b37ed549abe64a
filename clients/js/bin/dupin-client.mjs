#!/usr/bin/env node
// dupin-client CLI: remesh IN -o OUT.obj [--hex-size 0.15 ...] | remesh-3dm IN.3dm -o OUT.3dm | info | health
import { readFile, writeFile } from 'node:fs/promises';
import { Client, DupinError } from '../src/index.js';
import { remeshFile, writeObjFile } from '../src/node.js';

const USAGE = `usage: dupin-client [--server URL] [--timeout S] [--retries N] COMMAND
  remesh IN.obj -o OUT.obj [--report R.json] [--NAME VALUE ...]   any server parameter, e.g.
                                                                  --hex-size 0.15 --method tpi; a hex size
                                                                  above 20 % of the model's diagonal is
                                                                  refused unless --force
  remesh-3dm IN.3dm -o OUT.3dm [--NAME VALUE ...]                 every mesh in a Rhino file, each on its own
                                                                  (exit 1 when some failed: the others are
                                                                  written); the flatness tolerance defaults
                                                                  to the file's absolute one
  fabrication: --include fabrication (panels, nodes, beams, panel types in --report; their outlines, ids
  and types on their own layers in remesh-3dm's file), --cut-sheets FILE.svg|FILE.dxf (remesh)
  info                                                            GET /v1/info (every parameter)
  health                                                          /livez and /readyz (exit 0 when ready)
flatness: --planarity-tolerance T (model units: the largest distance of a face's vertex from its
  plane, Rhino's IsPlanar(T)) or --planarity-tolerance-relative R (of each face's diameter, default
  1e-4); --exact-planes true; --planarize-solver guided_projection|local_global
server: --server or $DUPIN_SERVER (default http://localhost:8080)`;

// Largest hex_size sent without --force, as a fraction of the model's bounding-box diagonal:
// above it a mesh gets a handful of faces, most of them clipped boundary cells.
const HEX_SIZE_LIMIT = 0.2;

/** Bounding-box diagonal of an OBJ or ASCII OFF file's vertices; null for other formats. */
async function diagonal(path) {
  const ext = path.split('.').pop().toLowerCase();
  if (ext !== 'obj' && ext !== 'off') return null;
  const text = await readFile(path, 'utf8');
  let points = [];
  if (ext === 'obj') {
    for (const line of text.split('\n')) {
      const p = line.trim().split(/\s+/);
      if (p[0] === 'v' && p.length >= 4) points.push([Number(p[1]), Number(p[2]), Number(p[3])]);
    }
  } else {
    const t = text.replace(/#.*$/gm, ' ').trim().split(/\s+/);
    if (t[0].toUpperCase() !== 'OFF') return null;
    const n = Number(t[1]);
    for (let i = 0; i < n; i++) points.push([Number(t[4 + 3 * i]), Number(t[5 + 3 * i]), Number(t[6 + 3 * i])]);
  }
  if (!points.length) return null;
  let d2 = 0;
  for (let k = 0; k < 3; k++) {
    const c = points.map((p) => p[k]);
    d2 += (Math.max(...c) - Math.min(...c)) ** 2;
  }
  return Math.sqrt(d2);
}

async function hexSizeRefusal(path, hexSize) {
  const h = Number(hexSize);
  if (!(h > 0)) return null;
  const d = await diagonal(path);
  if (!d || h <= HEX_SIZE_LIMIT * d) return null;
  return `hex_size ${h} is ${Math.round((100 * h) / d)} % of the model's diagonal (${d.toPrecision(4)}): the result ` +
    `would have only a few faces, most of them boundary cells. Try --hex-size ${(d / 20).toPrecision(3)} or smaller, or pass --force.`;
}

function parse(argv) {
  const a = { server: process.env.DUPIN_SERVER || 'http://localhost:8080', timeout: 600, retries: 4, params: {}, pos: [] };
  for (let i = 0; i < argv.length; i++) {
    const t = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(`${t} needs a value`);
      return argv[++i];
    };
    if (t === '-h' || t === '--help') a.help = true;
    else if (t === '--server') a.server = next();
    else if (t === '--timeout') a.timeout = Number(next());
    else if (t === '--retries') a.retries = Number(next());
    else if (t === '-o' || t === '--output') a.output = next();
    else if (t === '--report') a.report = next();
    else if (t === '--force') a.force = true;
    else if (t === '--cut-sheets') a.cutSheets = next();
    else if (t.startsWith('--')) {
      const [k, inline] = t.slice(2).split('=', 2);
      a.params[k.replace(/-/g, '_')] = inline ?? next();  // the server coerces strings to types
    } else a.pos.push(t);
  }
  return a;
}

async function main() {
  let a;
  try {
    a = parse(process.argv.slice(2));
  } catch (e) {
    console.error(`dupin-client: ${e.message}\n${USAGE}`);
    return 2;
  }
  const [cmd, input] = a.pos;
  if (a.help || !cmd) {
    console.log(USAGE);
    return a.help ? 0 : 2;
  }
  const client = new Client(a.server, { timeout: a.timeout, retries: a.retries });
  try {
    if (cmd === 'info') {
      console.log(JSON.stringify(await client.info(), null, 2));
      return 0;
    }
    if (cmd === 'health') {
      const h = await client.health();
      console.log(JSON.stringify(h));
      return h.live && h.ready ? 0 : 1;
    }
    if (!input) {
      console.error(`dupin-client: ${cmd} needs an input file\n${USAGE}`);
      return 2;
    }
    const refusal = a.force || cmd !== 'remesh' ? null : await hexSizeRefusal(input, a.params.hex_size);
    if (refusal) {
      console.error(`dupin-client: ${refusal}`);
      return 2;
    }
    if (cmd === 'remesh-3dm') {
      if (!a.output) throw new Error('remesh-3dm needs -o OUT.3dm');
      const { remesh3dm } = await import('../src/rhino.js');
      // Progress on stderr, the per-mesh report on stdout.
      const onProgress = ({ index, count, name, status }) => {
        if (status === 'running') console.error(`[${index + 1}/${count}] ${name}: remeshing…`);
      };
      const items = await remesh3dm(client, input, a.output, a.params, { onProgress });
      for (const { name, status, result, error } of items) {
        if (status === 'failed') {
          console.log(`${name}: FAILED ${error instanceof DupinError ? error.toString() : error.message}`);
          continue;
        }
        console.log(`${name}: ${result.numFaces} faces, max planarity ${result.maxPlanarity.toPrecision(4)} %`);
        console.log(`  ${result.flatnessSummary()}`);
        for (const w of result.warnings) console.log(`  warning: ${w}`);
      }
      const failed = items.filter((i) => i.status === 'failed').length;
      console.log(`${items.length - failed} of ${items.length} meshes written to ${a.output}`);
      return failed ? 1 : 0;
    }
    if (cmd !== 'remesh') {
      console.error(`dupin-client: unknown command ${cmd}\n${USAGE}`);
      return 2;
    }
    const sheetsFormat = a.cutSheets ? a.cutSheets.split('.').pop().toLowerCase() : null;
    if (sheetsFormat && !['svg', 'dxf'].includes(sheetsFormat)) throw new Error(`--cut-sheets ${a.cutSheets}: the file must end in .svg or .dxf`);
    const result = await remeshFile(client, input, a.params);
    if (a.output) await writeObjFile(result, a.output);
    if (sheetsFormat) {
      // the same request answered as sheets (deterministic: the same panels)
      const format = input.split('.').pop().toLowerCase();
      const mesh = format === 'json' ? JSON.parse(await readFile(input, 'utf8')) : { data: new Uint8Array(await readFile(input)), format };
      await writeFile(a.cutSheets, await client.cutSheets(mesh, a.params, { format: sheetsFormat }));
    }
    if (a.report) {
      const { mesh, ...report } = result.raw;
      await writeFile(a.report, JSON.stringify(report, null, 1));
    }
    const counts = Object.entries(result.faceTypeCounts()).sort().map(([t, n]) => `${n} ${t}`).join(', ');
    console.log(`${result.numFaces} faces (${counts}), max planarity ${result.maxPlanarity.toPrecision(4)} %, ${(result.times.total ?? 0).toFixed(2)} s`);
    console.log(result.flatnessSummary());
    for (const w of result.warnings) console.log(`warning: ${w}`);
    return 0;
  } catch (e) {
    if (e instanceof DupinError) {
      console.error(`dupin-client: ${e}`);
      return e.status >= 400 && e.status < 500 ? 3 : 4;
    }
    console.error(`dupin-client: ${e.message}`);
    return 2;
  }
}

// Exit once stdout is flushed: fetch keeps idle sockets open for seconds otherwise.
const code = await main();
process.stdout.write("", () => process.exit(code));
