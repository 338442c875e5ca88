// Usage: node mikktspace_reference.js IN.bin OUT.bin
// IN: uint32 corner count N, then N*3 float32 positions, N*3 normals, N*2 UVs (unindexed triangles).
// OUT: N*4 float32 tangents from the npm `mikktspace` package (a WASM build of the reference
// mikktspace.c via gltf-rs/mikktspace), exactly as it returns them (sign not converted to glTF's).
const fs = require('fs');
const path = require('path');
const { generateTangents } = require(path.join(__dirname, '..', 'node_modules', 'mikktspace'));
const buf = fs.readFileSync(process.argv[2]);
const n = buf.readUInt32LE(0);
const f = new Float32Array(buf.buffer.slice(buf.byteOffset + 4, buf.byteOffset + 4 + n * 8 * 4));
const pos = f.slice(0, n * 3), nrm = f.slice(n * 3, n * 6), uv = f.slice(n * 6, n * 8);
const t = generateTangents(pos, nrm, uv);
if (t.length !== n * 4) { console.error(`expected ${n * 4} floats, got ${t.length}`); process.exit(1); }
fs.writeFileSync(process.argv[3], Buffer.from(t.buffer, t.byteOffset, t.byteLength));
