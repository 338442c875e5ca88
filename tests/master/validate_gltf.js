// Usage: node validate_gltf.js FILE.glb — prints the Khronos glTF-Validator's issue counts and the
// first messages; exits 1 if it reports any error.
const fs = require('fs');
const path = require('path');
const validator = require(path.join(process.env.VITRINE_NODE_MODULES || path.join(__dirname, '..', 'node_modules'), 'gltf-validator'));
const file = process.argv[2];
validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { uri: path.basename(file), maxIssues: 50 })
  .then((r) => {
    const i = r.issues;
    console.log(`errors ${i.numErrors} warnings ${i.numWarnings} infos ${i.numInfos} hints ${i.numHints}`);
    for (const m of i.messages.slice(0, 10)) console.log(`${m.severity} ${m.code} ${m.pointer || ''}: ${m.message}`);
    process.exit(i.numErrors > 0 ? 1 : 0);
  })
  .catch((e) => { console.error('validator failed: ' + e); process.exit(2); });
