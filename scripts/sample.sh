#!/usr/bin/env bash
# The main job on the bundled sample: install what is missing, build (Release), and render the
# Stanford bunny scan headless (no window, no display server) into out/sample/.
# The last line printed is the output folder.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target vitrine
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
vitrine=build/release/app/vitrine
scan=assets/bunny/bunny.stl
out=out/sample
mkdir -p "$out"
# Default studio lighting, front three-quarter view.
"$vitrine" render "$scan" --out "$out/bunny.png"
# Calibrated: a pi-lux light from the camera direction (a white Lambertian patch would read 255).
"$vitrine" render "$scan" --out "$out/bunny_side.png" --camera orbit:-60,10 \
  --light directional:0.87,-0.17,-0.5:3.14159 --env uniform:0.1,0.1,0.1
# PBR Neutral tone mapping, a warm key and a cool fill, 16-bit.
"$vitrine" render "$scan" --out "$out/bunny_neutral16.png" --camera orbit:-35,20 --format png16 --tonemap neutral \
  --light directional:0.5,-0.6,-0.6:3:1.0,0.85,0.7 --light directional:-0.7,-0.2,-0.5:0.8:0.7,0.8,1.0 \
  --env uniform:0.15,0.15,0.18
echo "sample renders written to $(cd "$out" && pwd)"
