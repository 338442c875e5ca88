#!/usr/bin/env bash
# The main job on the bundled sample: install what is missing, build (Release), then run the pipeline
# on the Stanford bunny scan (master model, derived mid- and low-poly models with measured deviation)
# and render the scan, the master and the low-poly model headless (no window, no display server)
# into out/sample/. The last line printed is the output folder.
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

# The scholars' master model (repair, classification, bounded isotropic remesh) and the visitors'
# derived models; report.json holds every figure in mm.
"$vitrine" master "$scan" --units m --out "$out/package"
"$vitrine" derive "$out/package/master.glb" --out "$out/package"

# Renders: default studio lighting, front three-quarter view.
"$vitrine" render "$scan" --units m --out "$out/scan.png"
"$vitrine" render "$out/package/master.glb" --out "$out/master.png" --env studio --camera orbit:-35,20
"$vitrine" render "$out/package/derived/low.glb" --out "$out/low.png" --env studio --camera orbit:-35,20
"$vitrine" render "$out/package/derived/low_deviation.glb" --out "$out/low_deviation.png" --camera orbit:-35,20 \
  --env uniform:1,1,1 --light directional:0,0,-1:0
# Calibrated: a pi-lux, 4000 K key light (a white Lambertian patch would read 255), 16-bit.
"$vitrine" render "$scan" --units m --out "$out/scan_4000K_16bit.png" --format png16 --camera orbit:-60,10 \
  --light directional:0.87,-0.4,-0.5:3.14159:4000K --env uniform:0.08,0.08,0.08
echo "sample outputs written to $(cd "$out" && pwd)"
