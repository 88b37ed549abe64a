// Starts a real dupin-server on a free loopback port for the JS tests ($DUPIN_SERVER_BIN or
// <repo>/build/server/dupin-server; a missing binary FAILS the test, it never skips).
import { spawn } from 'node:child_process';
import { accessSync, constants } from 'node:fs';
import { createServer } from 'node:net';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

export function serverBinary() {
  const path = process.env.DUPIN_SERVER_BIN || join(REPO, 'build', 'server', 'dupin-server');
  try {
    accessSync(path, constants.X_OK);
  } catch {
    throw new Error(`dupin-server binary not found at ${path} (build the dupin-server target first, or set DUPIN_SERVER_BIN)`);
  }
  return path;
}

export function freePort() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.once('error', rej);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => res(port));
    });
  });
}

/** env: {WORKERS: 1, QUEUE: 0, ...} → DUPIN_WORKERS=1 ... */
export async function startServer(env = {}) {
  const bin = serverBinary();
  const port = await freePort();
  const e = { ...process.env, DUPIN_HOST: '127.0.0.1', DUPIN_PORT: String(port), DUPIN_LOG_FORMAT: 'text' };
  for (const [k, v] of Object.entries(env)) e[`DUPIN_${k.toUpperCase()}`] = String(v);
  const proc = spawn(bin, [], { env: e, stdio: ['ignore', 'pipe', 'pipe'] });
  // Never outlive the test process, even when it dies before its after() hooks.
  const reap = () => { if (proc.exitCode === null) proc.kill('SIGKILL'); };
  process.once('exit', reap);
  let log = '';
  proc.stdout.on('data', (d) => { log += d; });
  proc.stderr.on('data', (d) => { log += d; });
  const url = `http://127.0.0.1:${port}`;
  const deadline = Date.now() + 30000;
  while (Date.now() < deadline) {
    if (proc.exitCode !== null) throw new Error(`dupin-server exited with ${proc.exitCode} at start:\n${log}`);
    try {
      const r = await fetch(`${url}/livez`);
      if (r.ok) {
        return {
          url,
          log: () => log,
          stop: () => new Promise((res) => {
            if (proc.exitCode !== null) return res();
            proc.once('exit', () => res());
            proc.kill('SIGTERM');
            setTimeout(() => proc.kill('SIGKILL'), 10000).unref();
          }),
        };
      }
    } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }
  proc.kill('SIGKILL');
  throw new Error(`dupin-server did not answer /livez within 30 s:\n${log}`);
}

/** Triangulated (n+1)^2 height field: saddle, dome or roof; {vertices, faces}. */
export function heightField(n = 10, size = 10, kind = 'saddle') {
  const vertices = [];
  const faces = [];
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) {
      const x = size * (i / n - 0.5), y = size * (j / n - 0.5);
      // roof: a gable of slope 0.5 (a 53 degree crease along y = 0, a grid line for even n)
      const z = kind === 'saddle' ? 0.15 * (x * x - y * y) / size
        : kind === 'roof' ? 0.5 * (size / 2 - Math.abs(y))
          : Math.sqrt(Math.max(0, (1.2 * size) ** 2 - x * x - y * y)) - 1.2 * size;
      vertices.push([x, y, z]);
    }
  }
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = a + n + 2;
      faces.push([a, b, d], [a, d, c]);
    }
  }
  return { vertices, faces };
}

/** Headless Debian Chromium through the viewer's playwright-core (the viewer tests' browser). */
export async function launchChromium() {
  const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
  const { chromium } = await import(join(REPO, 'clients', 'viewer', 'node_modules', 'playwright-core', 'index.mjs'));
  return chromium.launch({
    executablePath,
    args: ['--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
}
