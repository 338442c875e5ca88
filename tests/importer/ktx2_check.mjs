// Usage: node ktx2_check.mjs FILE.ktx2 [DUMP_DIR] — reads the file with the independent npm `ktx-parse` reader and
// prints one line: vkFormat typeSize width height levelCount transferFunction colorModel samples writer
// supercompressionScheme, then per level (level 0 first) its stored byte length and its uncompressedByteLength.
// With DUMP_DIR, each level's stored bytes as ktx-parse found them go to DUMP_DIR/level_I.bin (ktx-parse does
// not inflate Zstandard: the test does, with the zstd command). Exits 1 if ktx-parse throws.
import fs from 'fs';
import path from 'path';
import { fileURLToPath } from 'url';
const here = path.dirname(fileURLToPath(import.meta.url));
const { read } = await import(path.join(here, '..', 'node_modules', 'ktx-parse', 'dist', 'index.mjs'));
try {
  const k = read(new Uint8Array(fs.readFileSync(process.argv[2])));
  const dfd = k.dataFormatDescriptor[0];
  const writer = (k.keyValue.KTXwriter || '').toString().replace(/\0+$/, '');
  const parts = [k.vkFormat, k.typeSize, k.pixelWidth, k.pixelHeight, k.levels.length, dfd.transferFunction,
                 dfd.colorModel, dfd.samples.length, writer, k.supercompressionScheme];
  k.levels.forEach((l, i) => {
    parts.push(l.levelData.byteLength, l.uncompressedByteLength);
    if (process.argv[3]) fs.writeFileSync(path.join(process.argv[3], `level_${i}.bin`), l.levelData);
  });
  console.log(parts.join(' '));
} catch (e) {
  console.error('ktx-parse failed: ' + e);
  process.exit(1);
}
