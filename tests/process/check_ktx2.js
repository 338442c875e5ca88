// Usage: node check_ktx2.js FILE.ktx2 ... — opens each file with ktx-parse (an independent KTX2 reader) and
// prints "FILE vkFormat W H LEVELS BYTES0 SCHEME" per file (BYTES0: level 0 as stored; SCHEME: the
// supercompressionScheme, 2 for Zstandard); exits 1 when a file cannot be parsed.
const fs = require('fs');
const path = require('path');
const { read } = require(path.join(process.env.VITRINE_NODE_MODULES || path.join(__dirname, '..', 'node_modules'), 'ktx-parse'));
let failed = 0;
for (const file of process.argv.slice(2)) {
  try {
    const k = read(new Uint8Array(fs.readFileSync(file)));
    console.log(`${path.basename(file)} ${k.vkFormat} ${k.pixelWidth} ${k.pixelHeight} ${k.levels.length} ${k.levels[0].levelData.byteLength} ${k.supercompressionScheme}`);
  } catch (e) {
    console.log(`${path.basename(file)} FAILED ${e}`);
    failed = 1;
  }
}
process.exit(failed);
