// Minimal Wavefront OBJ reading and writing (v and f records; polygons of any degree; 0-based faces).

/** Parses OBJ text into {vertices: [[x,y,z]...], faces: [[i,j,k,...]...]}. */
export function parseObj(text) {
  const vertices = [];
  const faces = [];
  const lines = text.split(/\r?\n/);
  for (let n = 0; n < lines.length; n++) {
    const parts = lines[n].trim().split(/\s+/);
    if (parts[0] === 'v') {
      if (parts.length < 4) throw new Error(`OBJ line ${n + 1}: vertex needs 3 coordinates`);
      vertices.push([Number(parts[1]), Number(parts[2]), Number(parts[3])]);
    } else if (parts[0] === 'f') {
      faces.push(parts.slice(1).map((p) => {
        const i = parseInt(p.split('/')[0], 10);
        return i > 0 ? i - 1 : vertices.length + i;
      }));
    }
  }
  return { vertices, faces };
}

/** OBJ text for a polygon mesh (0-based faces in, 1-based out). */
export function objText(vertices, faces, comment = '') {
  const out = [];
  for (const c of String(comment).split('\n')) if (c) out.push(`# ${c}`);
  for (const v of vertices) out.push(`v ${v[0]} ${v[1]} ${v[2]}`);
  for (const f of faces) out.push(`f ${f.map((i) => i + 1).join(' ')}`);
  return out.join('\n') + '\n';
}
