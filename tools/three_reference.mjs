#!/usr/bin/env node
// An independent reading of glTF files: three.js's GLTFLoader (npm package three, pinned in
// tools/package.json and installed into tools/node_modules by tools/setup.sh --tests), for the
// tests to compare subdivkit's reader with.
//
//   node tools/three_reference.mjs [--scene N] <file.gltf>...
//
// Prints one JSON object per file on its own line:
//   {"file": ..., "triangles": T, "vertices": V, "min": [x, y, z], "max": [x, y, z]}
// T counts the triangles of every THREE.Mesh in the scene (strips and fans converted by the
// loader; points and lines are not meshes), V their vertices; min/max bound every vertex
// position after morph targets (mesh.getVertexPosition applies the default weights) and the
// node transforms (matrixWorld). Skins are not applied (bind pose, as subdivkit reads them).
// Textures and images are dropped before parsing: Node has no image decoder, and they do not
// change the geometry. Exit status 2 when a file cannot be read.

import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, 'package.json'));

// The loader's FileLoader (used for data URIs, through fetch) reports progress with a browser
// class that Node does not have.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

let THREE, GLTFLoader;
try {
  const threeDir = path.dirname(path.dirname(require.resolve('three')));  // …/three/build/three.cjs
  THREE = await import(pathToFileURL(path.join(threeDir, 'build', 'three.module.js')).href);
  ({ GLTFLoader } = await import(pathToFileURL(path.join(threeDir, 'examples', 'jsm', 'loaders', 'GLTFLoader.js')).href));
} catch (e) {
  console.error(`three_reference: cannot load the npm package three from ${path.join(here, 'node_modules')} ` +
                `(${e.code ?? e.message}); run tools/setup.sh --tests or 'cd tools && npm install'`);
  process.exit(2);
}

function withoutTextures(doc) {
  delete doc.textures;
  delete doc.images;
  delete doc.samplers;
  for (const m of doc.materials ?? []) {
    for (const key of Object.keys(m)) if (key.endsWith('Texture')) delete m[key];
    const pbr = m.pbrMetallicRoughness ?? {};
    for (const key of Object.keys(pbr)) if (key.endsWith('Texture')) delete pbr[key];
    delete m.extensions;
  }
  return doc;
}

async function read(file, sceneIndex) {
  const doc = withoutTextures(JSON.parse(await readFile(file, 'utf8')));
  if (sceneIndex !== undefined) doc.scene = sceneIndex;
  const loader = new GLTFLoader();
  const gltf = await new Promise((resolve, reject) =>
    loader.parse(JSON.stringify(doc), path.dirname(path.resolve(file)) + '/', resolve, reject));
  const scene = gltf.scene;
  scene.updateMatrixWorld(true);
  let triangles = 0, vertices = 0;
  const box = new THREE.Box3();
  const p = new THREE.Vector3();
  scene.traverse((o) => {
    if (!o.isMesh) return;
    const g = o.geometry;
    const n = g.attributes.position.count;
    triangles += (g.index ? g.index.count : n) / 3;
    vertices += n;
    for (let i = 0; i < n; ++i) {
      // Morph targets with the mesh's default influences, no skinning: Mesh.prototype, not
      // SkinnedMesh's override.
      THREE.Mesh.prototype.getVertexPosition.call(o, i, p);
      p.applyMatrix4(o.matrixWorld);
      box.expandByPoint(p);
    }
  });
  const v = (x) => [x.x, x.y, x.z];
  return { file, triangles, vertices, min: v(box.min), max: v(box.max) };
}

const args = process.argv.slice(2);
let sceneIndex;
if (args[0] === '--scene') {
  sceneIndex = Number(args[1]);
  args.splice(0, 2);
}
if (args.length === 0) {
  console.error('usage: node tools/three_reference.mjs [--scene N] <file.gltf>...');
  process.exit(2);
}
for (const file of args) {
  try {
    console.log(JSON.stringify(await read(file, sceneIndex)));
  } catch (e) {
    console.error(`three_reference: ${file}: ${e?.message ?? e}`);
    process.exit(2);
  }
}
