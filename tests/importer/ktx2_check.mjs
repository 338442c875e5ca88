// Usage: node ktx2_check.mjs FILE.ktx2 — reads the file with the independent npm `ktx-parse` reader and
// prints one line: vkFormat typeSize width height levelCount transferFunction colorModel samples writer,
// then per level (level 0 first) its byte length and FNV-1a 32-bit hash. Exits 1 if ktx-parse throws.
import fs from 'fs';
import path from 'path';
import { fileURLToPath } from 'url';
const here = path.dirname(fileURLToPath(import.meta.url));
const { read } = await import(path.join(here, '..', 'node_modules', 'ktx-parse', 'dist', 'index.mjs'));
function fnv1a(bytes) {
  let h = 0x811c9dc5;
  for (const b of bytes) { h ^= b; h = Math.imul(h, 0x01000193) >>> 0; }
  return h >>> 0;
}
try {
  const k = read(new Uint8Array(fs.readFileSync(process.argv[2])));
  const dfd = k.dataFormatDescriptor[0];
  const writer = (k.keyValue.KTXwriter || '').toString().replace(/\0+$/, '');
  const parts = [k.vkFormat, k.typeSize, k.pixelWidth, k.pixelHeight, k.levels.length, dfd.transferFunction,
                 dfd.colorModel, dfd.samples.length, writer];
  for (const l of k.levels) parts.push(l.levelData.byteLength, fnv1a(l.levelData));
  console.log(parts.join(' '));
} catch (e) {
  console.error('ktx-parse failed: ' + e);
  process.exit(1);
}
