#!/usr/bin/env bash
# The main job on the bundled sample: install what is missing, build (Release), then run `vitrine process`
# on the Stanford bunny scan (master, derived mid- and low-poly models, baked maps, pictures, report) and
# render the master and the textured low-poly model headless (no window, no display server) into out/sample/. The last line printed is the output folder.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target vitrine
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
vitrine=build/release/app/vitrine
scan=assets/bunny/bunny.stl # in metres (assets/README.md)
out=out/sample
mkdir -p "$out"

# The whole chain (vitrine process): the scholars' master model (repair, classification, bounded isotropic
# remesh), the visitors' derived models with their measured deviation, UV atlases and baked maps with mip
# chains (PNG + KTX2), pictures of every stage, the with/without-maps evidence, report.json and report.html.
"$vitrine" process "$scan" --units m --out "$out/package"

# Larger renders in the built-in studio environment, same camera: the master and the textured low-poly model.
"$vitrine" render "$out/package/master.glb" --out "$out/master.png" --env studio --camera orbit:-35,20
"$vitrine" render "$out/package/derived/low.glb" --out "$out/low.png" --env studio --camera orbit:-35,20
# Calibrated: a pi-lux, 4000 K key light (a white Lambertian patch would read 255), 16-bit.
"$vitrine" render "$scan" --units m --out "$out/scan_4000K_16bit.png" --format png16 --camera orbit:-60,10 \
  --light directional:0.87,-0.4,-0.5:3.14159:4000K --env uniform:0.08,0.08,0.08
echo "report: $(cd "$out/package" && pwd)/report.html"
echo "sample outputs written to $(cd "$out" && pwd)"
