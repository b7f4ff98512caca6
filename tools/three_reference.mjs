#!/usr/bin/env node
// An independent reading of glTF files: three.js's GLTFLoader (npm package three, pinned in
// tools/package.json and installed into tools/node_modules by tools/setup.sh --tests), for the
// tests to compare subdivkit's reader with.
//
//   node tools/three_reference.mjs [--scene N] <file.gltf|file.glb>...
//
// Prints one JSON object per file on its own line:
//   {"file": ..., "triangles": T, "vertices": V, "min": [x, y, z], "max": [x, y, z],
//    "colored_vertices": C, "color_min": [r, g, b], "color_max": [r, g, b], "unlit_meshes": U}
// T counts the triangles of every THREE.Mesh in the scene (strips and fans converted by the
// loader; points and lines are not meshes), V their vertices; min/max bound every vertex
// position after morph targets (mesh.getVertexPosition applies the default weights) and the
// node transforms (matrixWorld). Skins are not applied (bind pose, as subdivkit reads them).
// C counts the vertices of meshes with a vertex colour attribute (COLOR_0, as three.js reads
// it: linear RGB), color_min/max bound those colours (null without any), U counts the meshes
// whose material three.js made a MeshBasicMaterial, as it does for KHR_materials_unlit.
// A .glb's JSON chunk is edited the same way and the file re-packed with its BIN chunk.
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
    // Extensions of materials name textures; KHR_materials_unlit has none and is kept.
    const unlit = m.extensions?.KHR_materials_unlit;
    delete m.extensions;
    if (unlit) m.extensions = { KHR_materials_unlit: unlit };
  }
  return doc;
}

// GLB (glTF 2.0 §4.4): a 12-byte header ('glTF', version 2, length), a JSON chunk, then an
// optional BIN chunk; each chunk is its length, its type and its data, padded to 4 bytes.
const GLB_MAGIC = 0x46546c67, CHUNK_JSON = 0x4e4f534a, CHUNK_BIN = 0x004e4942;

function unpackGlb(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.byteLength < 20 || view.getUint32(0, true) !== GLB_MAGIC) throw new Error('not a GLB file');
  if (view.getUint32(4, true) !== 2) throw new Error(`GLB version ${view.getUint32(4, true)}, not 2`);
  let json, bin;
  for (let at = 12; at + 8 <= bytes.byteLength;) {
    const length = view.getUint32(at, true), type = view.getUint32(at + 4, true);
    const data = bytes.subarray(at + 8, at + 8 + length);
    if (data.byteLength !== length) throw new Error('GLB chunk runs past the end of the file');
    if (type === CHUNK_JSON && json === undefined) json = JSON.parse(new TextDecoder().decode(data));
    else if (type === CHUNK_BIN && bin === undefined) bin = data;
    at += 8 + length;
  }
  if (json === undefined) throw new Error('GLB file without a JSON chunk');
  return { json, bin };
}

function packGlb(json, bin) {
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = (text.byteLength + 3) & ~3, binLength = bin ? (bin.byteLength + 3) & ~3 : 0;
  const total = 12 + 8 + jsonLength + (bin ? 8 + binLength : 0);
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, GLB_MAGIC, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonLength, true);
  view.setUint32(16, CHUNK_JSON, true);
  out.fill(0x20, 20, 20 + jsonLength);  // JSON padding is spaces
  out.set(text, 20);
  if (bin) {
    view.setUint32(20 + jsonLength, binLength, true);
    view.setUint32(24 + jsonLength, CHUNK_BIN, true);
    out.set(bin, 28 + jsonLength);
  }
  return out.buffer;
}

async function read(file, sceneIndex) {
  const bytes = await readFile(file);
  const glb = /\.glb$/i.test(file);
  const packed = glb ? unpackGlb(bytes) : { json: JSON.parse(bytes.toString('utf8')) };
  const doc = withoutTextures(packed.json);
  if (sceneIndex !== undefined) doc.scene = sceneIndex;
  const data = glb ? packGlb(doc, packed.bin) : JSON.stringify(doc);
  const loader = new GLTFLoader();
  const gltf = await new Promise((resolve, reject) =>
    loader.parse(data, path.dirname(path.resolve(file)) + '/', resolve, reject));
  const scene = gltf.scene;
  scene.updateMatrixWorld(true);
  let triangles = 0, vertices = 0, coloredVertices = 0, unlitMeshes = 0;
  const box = new THREE.Box3(), colors = new THREE.Box3();
  const p = new THREE.Vector3();
  scene.traverse((o) => {
    if (!o.isMesh) return;
    const g = o.geometry;
    const n = g.attributes.position.count;
    triangles += (g.index ? g.index.count : n) / 3;
    vertices += n;
    if (o.material?.isMeshBasicMaterial) ++unlitMeshes;
    const c = g.attributes.color;
    if (c) {
      coloredVertices += c.count;
      for (let i = 0; i < c.count; ++i)
        colors.expandByPoint(new THREE.Vector3(c.getX(i), c.getY(i), c.getZ(i)));
    }
    for (let i = 0; i < n; ++i) {
      // Morph targets with the mesh's default influences, no skinning: Mesh.prototype, not
      // SkinnedMesh's override.
      THREE.Mesh.prototype.getVertexPosition.call(o, i, p);
      p.applyMatrix4(o.matrixWorld);
      box.expandByPoint(p);
    }
  });
  const v = (x) => [x.x, x.y, x.z];
  return {
    file, triangles, vertices, min: v(box.min), max: v(box.max),
    colored_vertices: coloredVertices, color_min: coloredVertices ? v(colors.min) : null,
    color_max: coloredVertices ? v(colors.max) : null, unlit_meshes: unlitMeshes,
  };
}

const args = process.argv.slice(2);
let sceneIndex;
if (args[0] === '--scene') {
  sceneIndex = Number(args[1]);
  args.splice(0, 2);
}
if (args.length === 0) {
  console.error('usage: node tools/three_reference.mjs [--scene N] <file.gltf|file.glb>...');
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
