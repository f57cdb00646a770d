import validator from 'gltf-validator';
import { readFileSync } from 'node:fs';
const b = readFileSync(process.argv[2]);
const r = await validator.validateBytes(new Uint8Array(b), { uri: 'x.glb', maxIssues: 50 });
console.log(r.issues.numErrors, r.issues.numWarnings, [...new Set(r.issues.messages.filter((m) => m.severity <= 1).map((m) => m.code))]);
