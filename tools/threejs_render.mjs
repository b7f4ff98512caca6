#!/usr/bin/env node
// Renders a glTF/GLB file with three.js (npm package `three`, pinned in tools/package.json) in
// headless Chromium (Debian's `chromium`, WebGL 2 on SwiftShader), the way a glTF viewer shows
// it: the file's first camera, its KHR_lights_punctual lights, MeshPhysicalMaterial with
// KHR_materials_specular / KHR_materials_ior, no tone mapping, no environment, no shadows.
//
//   node tools/threejs_render.mjs IN.glb OUT.f32 [WIDTH HEIGHT]
//
// OUT.f32: WIDTH × HEIGHT × 4 little-endian float32, linear RGBA, row 0 at the top (alpha 0
// where no surface was drawn), rendered into a float target so nothing is quantized or
// colour-managed. Exit status 0 on success, 2 for bad arguments or a missing dependency,
// 1 when the page fails (the page's error is printed).

import { spawn } from 'node:child_process';
import { createServer } from 'node:http';
import { readFile, writeFile, mkdtemp, rm } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const three = path.join(here, 'node_modules', 'three');

function die(message, code = 2) {
  console.error(`threejs_render: ${message}`);
  process.exit(code);
}

const [input, output, w = '256', h = '256'] = process.argv.slice(2);
if (!input || !output) die('usage: node tools/threejs_render.mjs IN.glb OUT.f32 [WIDTH HEIGHT]');
const width = Number(w), height = Number(h);
if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1 || width > 4096 || height > 4096)
  die(`size ${w}x${h} is not two integers in 1..4096`);
if (!existsSync(input)) die(`${input}: no such file`);
if (!existsSync(path.join(three, 'package.json')))
  die(`three.js is not installed in ${path.join(here, 'node_modules')}; run tools/setup.sh --tests or 'cd tools && npm install'`);
const chromium = ['chromium', 'chromium-browser'].map((c) => `/usr/bin/${c}`).find(existsSync);
if (!chromium) die('Debian package chromium is not installed (tools/setup.sh --tests installs it)');

const page = `<!doctype html><html><body><script type="importmap">
{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}
</script><script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
const W = ${width}, H = ${height};
async function main() {
  const renderer = new THREE.WebGLRenderer({ antialias: false });
  renderer.setSize(W, H, false);
  renderer.toneMapping = THREE.NoToneMapping;
  const gltf = await new GLTFLoader().loadAsync('/model.glb');
  if (!gltf.cameras.length) throw new Error('the file has no camera');
  const camera = gltf.cameras[0];
  camera.aspect = W / H;  // a viewer fits the camera to its canvas
  camera.updateProjectionMatrix();
  const target = new THREE.WebGLRenderTarget(W, H, { type: THREE.FloatType, colorSpace: THREE.LinearSRGBColorSpace });
  renderer.setRenderTarget(target);
  renderer.setClearColor(0x000000, 0);
  renderer.render(gltf.scene, camera);
  const px = new Float32Array(W * H * 4);
  renderer.readRenderTargetPixels(target, 0, 0, W, H, px);
  const flipped = new Float32Array(W * H * 4);  // GL rows run bottom-up
  for (let y = 0; y < H; ++y) flipped.set(px.subarray((H - 1 - y) * W * 4, (H - y) * W * 4), y * W * 4);
  await fetch('/result', { method: 'POST', body: flipped.buffer });
}
main().catch((e) => fetch('/error', { method: 'POST', body: String(e && e.stack || e) }));
</script></body></html>`;

const model = await readFile(input);
let finish;
const done = new Promise((resolve) => { finish = resolve; });
const server = createServer(async (req, res) => {
  const body = [];
  for await (const chunk of req) body.push(chunk);
  const url = new URL(req.url, 'http://localhost');
  if (req.method === 'POST') {
    res.end();
    finish({ ok: url.pathname === '/result', data: Buffer.concat(body) });
    return;
  }
  try {
    if (url.pathname === '/') { res.setHeader('Content-Type', 'text/html'); res.end(page); return; }
    if (url.pathname === '/model.glb') { res.end(model); return; }
    if (url.pathname.startsWith('/three/')) {
      const file = path.join(three, path.normalize(url.pathname.slice('/three/'.length)));
      if (!file.startsWith(three)) throw new Error('outside three');
      res.setHeader('Content-Type', 'text/javascript');
      res.end(await readFile(file));
      return;
    }
  } catch {}
  res.statusCode = 404;
  res.end();
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const profile = await mkdtemp(path.join(os.tmpdir(), 'threejs-render-'));
const browser = spawn(chromium, [
  '--headless=new', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--disable-gpu-sandbox', '--no-first-run', '--disable-extensions', `--user-data-dir=${profile}`,
  `http://127.0.0.1:${server.address().port}/`], { stdio: ['ignore', 'ignore', 'pipe'], detached: true });
const exited = new Promise((resolve) => browser.once('exit', resolve));
let stderr = '';
browser.stderr.on('data', (d) => { stderr += d; });
const timer = setTimeout(() => finish({ ok: false, data: Buffer.from('timed out after 60 s\n' + stderr.slice(-2000)) }), 60000);
browser.on('exit', (code) => finish({ ok: false, data: Buffer.from(`chromium exited (${code}) before the page finished\n` + stderr.slice(-2000)) }));
const result = await done;
clearTimeout(timer);
// Chromium's own process group (its GPU and renderer processes too), then its profile.
if (browser.exitCode === null && browser.signalCode === null) {
  try { process.kill(-browser.pid, 'SIGKILL'); } catch {}
}
await exited;
server.close();
await rm(profile, { recursive: true, force: true, maxRetries: 10, retryDelay: 100 });
if (!result.ok) die(`the page failed: ${result.data.toString()}`, 1);
if (result.data.length !== width * height * 16) die(`got ${result.data.length} bytes, expected ${width * height * 16}`, 1);
await writeFile(output, result.data);
console.log(`threejs_render: wrote ${output} (${width}x${height}, linear RGBA float32, three ${JSON.parse(await readFile(path.join(three, 'package.json'))).version})`);
