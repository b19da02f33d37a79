// validate.mjs: runs the Khronos glTF-Validator on exported files (the npm package has no CLI).
//
// Usage: node validate.mjs FILE.glb|FILE.gltf [...]
// Prints a one-line summary per file and every reported issue (code, severity, pointer, message).
// Exit code: 0 when every file has 0 errors AND 0 warnings, 1 otherwise, 2 on bad usage.
// External resources of a .gltf (its .bin) are read from the file's directory.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const SEVERITY = ['error', 'warning', 'info', 'hint'];

async function validateFile(file) {
  const bytes = new Uint8Array(await readFile(file));
  const dir = path.dirname(file);
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: async (uri) =>
      new Uint8Array(await readFile(path.resolve(dir, decodeURIComponent(uri)))),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
  for (const m of messages)
    console.log(`  [${SEVERITY[m.severity] ?? m.severity}] ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  return numErrors === 0 && numWarnings === 0;
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb|FILE.gltf [...]');
  process.exit(2);
}
let ok = true;
for (const file of files) {
  try {
    if (!(await validateFile(file))) ok = false;
  } catch (err) {
    console.log(`${file}: validator failed: ${err && err.message ? err.message : err}`);
    ok = false;
  }
}
process.exit(ok ? 0 : 1);
