#!/usr/bin/env node
// Runs the Khronos glTF-Validator (npm package gltf-validator, pinned in tools/package.json and
// installed into tools/node_modules by tools/setup.sh) over glTF/GLB files.
//
//   node tools/gltf_validate.mjs <file-or-folder>...
//
// Folders are searched recursively for *.gltf and *.glb. Every message of every file is printed
// (errors, warnings, infos, hints). Exit status: 0 when every file has no errors and no
// warnings; 1 when any file has an error or a warning; 2 when no file was found, an argument
// does not exist, or the validator is not installed.

import { readFile, readdir, stat } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const SEVERITY = ['error', 'warning', 'info', 'hint'];

function die(message) {
  console.error(`gltf_validate: ${message}`);
  process.exit(2);
}

let validator;
try {
  validator = createRequire(path.join(here, 'package.json'))('gltf-validator');
} catch (e) {
  die(`cannot load the npm package gltf-validator from ${path.join(here, 'node_modules')} ` +
      `(${e.code ?? e.message}); run tools/setup.sh or 'cd tools && npm install'`);
}

async function collect(target, out) {
  let info;
  try {
    info = await stat(target);
  } catch {
    die(`${target}: no such file or folder`);
  }
  if (info.isDirectory()) {
    const entries = (await readdir(target)).sort();
    for (const entry of entries) await collect(path.join(target, entry), out);
  } else if (/\.(gltf|glb)$/i.test(target)) {
    out.push(target);
  }
}

async function validate(file) {
  const bytes = await readFile(file);
  return validator.validateBytes(new Uint8Array(bytes), {
    uri: path.basename(file),
    maxIssues: 0,  // report every issue
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)))
        .then((data) => new Uint8Array(data)),
  });
}

const args = process.argv.slice(2);
if (args.length === 0) die('usage: node tools/gltf_validate.mjs <file-or-folder>...');
const files = [];
for (const arg of args) await collect(arg, files);
if (files.length === 0) die(`no .gltf or .glb files under ${args.join(', ')}`);

let failed = 0;
for (const file of files) {
  let report;
  try {
    report = await validate(file);
  } catch (e) {
    console.log(`FAIL ${file}: the validator could not read it: ${e}`);
    ++failed;
    continue;
  }
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  const bad = numErrors > 0 || numWarnings > 0;
  if (bad) ++failed;
  console.log(`${bad ? 'FAIL' : 'ok  '} ${file}: ${numErrors} errors, ${numWarnings} warnings, ` +
              `${numInfos} infos, ${numHints} hints (generator: ${report.info?.generator ?? '?'})`);
  for (const m of messages)
    console.log(`       ${SEVERITY[m.severity] ?? m.severity} ${m.code} at ${m.pointer ?? '?'}` +
                `${m.offset !== undefined ? ` (byte ${m.offset})` : ''}: ${m.message}`);
}
console.log(`gltf_validate: ${files.length} files, ${failed} with errors or warnings ` +
            `(glTF-Validator ${validator.version()})`);
process.exit(failed > 0 ? 1 : 0);
