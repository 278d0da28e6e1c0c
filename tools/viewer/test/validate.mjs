// Validates glTF files with the Khronos glTF validator (npm package gltf-validator) and exits
// non-zero if any file has an error. Warnings and hints are printed, not counted.
//
//   node tools/viewer/test/validate.mjs FILE.glb...
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb...');
  process.exit(2);
}

let failed = 0;
for (const file of files) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // report every issue
    // A .glb carries its buffer inside: an external resource would be a writer bug.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} requested`)),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
  for (const m of messages) {
    const severity = ['error', 'warning', 'info', 'hint'][m.severity] ?? m.severity;
    console.log(`  ${severity} ${m.code} at ${m.pointer ?? m.offset ?? ''}: ${m.message}`);
  }
  if (numErrors > 0) ++failed;
}
console.log(`validated ${files.length} files: ${files.length - failed} without errors, ${failed} with errors`);
process.exit(failed > 0 ? 1 : 0);
