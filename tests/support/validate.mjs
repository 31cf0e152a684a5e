// Validates a glTF/GLB file with the Khronos glTF-Validator and prints its report as JSON.
// Usage: NODE_PATH="$(npm root -g)" node tests/support/validate.mjs FILE
// Exit status: 0 with the report printed, 3 when the gltf-validator package is not installed.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.log(JSON.stringify({ unavailable: String(e) }));
  process.exit(3);
}
const file = process.argv[2];
const bytes = new Uint8Array(readFileSync(file));
const report = await validator.validateBytes(bytes, {
  uri: path.basename(file),
  maxIssues: 1000,
  externalResourceFunction: (uri) =>
    Promise.resolve(new Uint8Array(readFileSync(path.join(path.dirname(file), decodeURIComponent(uri))))),
});
console.log(JSON.stringify(report));
