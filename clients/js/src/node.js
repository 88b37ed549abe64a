// Node-only helpers: remesh a mesh file from disk, write a result as OBJ.
import { readFile, writeFile } from 'node:fs/promises';
import { extname } from 'node:path';
import { parseObj } from './obj.js';
import { DupinError } from './errors.js';

/** Remeshes a mesh file (OBJ/OFF/PLY/STL/DRC sent as-is, JSON {vertices, faces} wrapped). */
export async function remeshFile(client, path, params = {}, { accept = 'json' } = {}) {
  const format = extname(path).slice(1).toLowerCase();
  const data = await readFile(path);
  if (format === 'json') {
    const mesh = JSON.parse(data.toString('utf8'));
    return client.remesh(mesh.vertices, mesh.faces, params);
  }
  if (!['obj', 'off', 'ply', 'stl', 'drc'].includes(format)) {
    throw new DupinError('unsupported_media_type', `unknown mesh file extension '.${format}'`, 'path');
  }
  return client.remeshMesh(new Uint8Array(data), params, { format, accept });
}

export async function writeObjFile(result, path) {
  await writeFile(path, result.toObj());
  return path;
}

export async function readObjFile(path) {
  return parseObj(await readFile(path, 'utf8'));
}
