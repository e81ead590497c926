// Runs the Khronos glTF Validator over .glb files and fails unless every one has 0 errors and
// 0 warnings (infos and hints are printed, not counted: they are advice, e.g. "no material").
// usage: node validate.mjs --modules DIR FILE.glb...   (DIR holds node_modules/gltf-validator)
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';

const args = process.argv.slice(2);
const at = args.indexOf('--modules');
if (at < 0 || at + 1 >= args.length) {
  console.error('validate.mjs: usage: --modules DIR FILE.glb...');
  process.exit(2);
}
const modules = path.resolve(args[at + 1]);
const files = args.filter((_, i) => i !== at && i !== at + 1);
if (files.length === 0) {
  console.error('validate.mjs: no .glb files given');
  process.exit(2);
}
const validator = createRequire(path.join(modules, 'package.json'))('gltf-validator');

const severity = ['error', 'warning', 'info', 'hint'];
let failed = 0;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`${file}: cannot read (${e.message})`);
    failed += 1;
    continue;
  }
  // The asset is one self-contained .glb: an external URI would be a bug, so none is resolved.
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}`)),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  for (const m of messages) {
    console.log(`${file}: ${severity[m.severity] ?? m.severity} ${m.code} at ${m.pointer ?? m.offset ?? '-'}: ${m.message}`);
  }
  const info = report.info ?? {};
  console.log(`${file}: glTF Validator ${report.validatorVersion}: ${numErrors} errors, ` +
              `${numWarnings} warnings, ${numInfos} infos, ${numHints} hints ` +
              `(${info.totalVertexCount ?? '?'} vertices, ${info.totalTriangleCount ?? '?'} triangles)`);
  if (numErrors > 0 || numWarnings > 0) failed += 1;
}
if (failed > 0) {
  console.error(`validate.mjs: ${failed} of ${files.length} files are not valid glTF`);
  process.exit(1);
}
