#!/usr/bin/env node
// dupin-client CLI: remesh IN -o OUT.obj [--hex-size 1.5 ...] | remesh-3dm IN.3dm -o OUT.3dm | info | health
import { writeFile } from 'node:fs/promises';
import { Client, DupinError } from '../src/index.js';
import { remeshFile, writeObjFile } from '../src/node.js';

const USAGE = `usage: dupin-client [--server URL] [--timeout S] [--retries N] COMMAND
  remesh IN.obj -o OUT.obj [--report R.json] [--NAME VALUE ...]   any server parameter, e.g.
                                                                  --hex-size 1.5 --method tpi
  remesh-3dm IN.3dm -o OUT.3dm [--NAME VALUE ...]                 every mesh in a Rhino file; the flatness
                                                                  tolerance defaults to the file's absolute one
  info                                                            GET /v1/info (every parameter)
  health                                                          /livez and /readyz (exit 0 when ready)
flatness: --planarity-tolerance T (model units: the largest distance of a face's vertex from its
  plane, Rhino's IsPlanar(T)) or --planarity-tolerance-relative R (of each face's diameter, default
  1e-4); --exact-planes true; --planarize-solver guided_projection|local_global
server: --server or $DUPIN_SERVER (default http://localhost:8080)`;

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
    if (cmd === 'remesh-3dm') {
      if (!a.output) throw new Error('remesh-3dm needs -o OUT.3dm');
      const { remesh3dm } = await import('../src/rhino.js');
      const items = await remesh3dm(client, input, a.output, a.params);
      for (const { name, result } of items) {
        console.log(`${name}: ${result.numFaces} faces, max planarity ${result.maxPlanarity.toPrecision(4)} %`);
        console.log(`  ${result.flatnessSummary()}`);
        for (const w of result.warnings) console.log(`  warning: ${w}`);
      }
      return 0;
    }
    if (cmd !== 'remesh') {
      console.error(`dupin-client: unknown command ${cmd}\n${USAGE}`);
      return 2;
    }
    const result = await remeshFile(client, input, a.params);
    if (a.output) await writeObjFile(result, a.output);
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
