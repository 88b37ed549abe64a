// Builds the static viewer into dist/ (npm run build): the page, its script, the JS client
// (clients/js/src) and the three.js files it imports, resolved with an import map. No bundler.
import { cpSync, mkdirSync, rmSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const dist = join(here, 'dist');
const three = join(here, 'node_modules', 'three');
rmSync(dist, { recursive: true, force: true });
mkdirSync(join(dist, 'client'), { recursive: true });
cpSync(join(here, 'index.html'), join(dist, 'index.html'));
cpSync(join(here, 'src'), join(dist, 'src'), { recursive: true });
for (const f of readdirSync(join(here, '..', 'js', 'src'))) {
  if (!['node.js', 'rhino.js'].includes(f)) cpSync(join(here, '..', 'js', 'src', f), join(dist, 'client', f));
}
for (const f of ['build/three.module.js', 'examples/jsm/controls/OrbitControls.js', 'examples/jsm/loaders/OBJLoader.js',
  'examples/jsm/loaders/PLYLoader.js', 'examples/jsm/loaders/STLLoader.js', 'LICENSE']) {
  mkdirSync(dirname(join(dist, 'vendor', 'three', f)), { recursive: true });
  cpSync(join(three, f), join(dist, 'vendor', 'three', f));
}
console.log(`viewer built into ${dist}`);
