#!/usr/bin/env bash
# The main job on the bundled sample: install what is missing, build (Release), then run `vitrine process` on
# the bundled photographs (assets/turntable/: 16 turntable views of a textured artefact with ArUco markers, and
# one ColorChecker shot) with its default options: colour calibration, reconstruction in mm, the master,
# derived mid- and low-poly and quad models, maps with the diffuse projected from the photos, pictures and
# the report. Then it renders the master and the textured low-poly model headless (no window, no display
# server) into out/sample/. About 5 minutes after the build on two cores. The last line printed is the
# output folder.
#   scripts/sample.sh --bunny   the same chain from a scan instead (the Stanford bunny, assets/bunny/), into
#                               out/sample-bunny/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target vitrine
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
vitrine=build/release/app/vitrine

if [ "${1:-}" = "--bunny" ]; then
  # From a scan: the master (repair, classification, bounded isotropic remesh), the derived models, maps baked
  # from the master's vertex colours, pictures, the report.
  out=out/sample-bunny
  mkdir -p "$out"
  "$vitrine" process assets/bunny/bunny.stl --units m --out "$out/package" # the STL is in metres (assets/README.md)
  "$vitrine" render "$out/package/master.glb" --out "$out/master.png" --env studio --camera orbit:-35,20
  echo "report: $(cd "$out/package" && pwd)/report.html"
  echo "sample outputs written to $(cd "$out" && pwd)"
  exit 0
fi

out=out/sample
mkdir -p "$out"
# The whole chain from photographs (vitrine process PHOTOS): the chart found among the photos and the camera
# calibrated (CIEDE2000), the noise measured, every photo corrected; COLMAP's structure from motion scaled to
# mm by the markers, our multi-view stereo, fusion and Poisson; the turntable cut away; the scholars' master,
# the visitors' derived models with their measured deviation, UV atlases and baked maps (the diffuse from the
# photos, the capture's shading divided out), pictures, the evidence, report.json and report.html.
"$vitrine" process assets/turntable --out "$out/package"

# Larger renders in the built-in studio environment, same camera: the master and the textured low-poly model.
"$vitrine" render "$out/package/master.glb" --out "$out/master.png" --env studio --camera orbit:-35,20
"$vitrine" render "$out/package/derived/low.glb" --out "$out/low.png" --env studio --camera orbit:-35,20
# Calibrated: a pi-lux, 4000 K key light (a white Lambertian patch would read 255), 16-bit.
"$vitrine" render "$out/package/derived/low.glb" --out "$out/low_4000K_16bit.png" --format png16 --camera orbit:-60,10 \
  --light directional:0.87,-0.4,-0.5:3.14159:4000K --env uniform:0.08,0.08,0.08
echo "report: $(cd "$out/package" && pwd)/report.html"
echo "sample outputs written to $(cd "$out" && pwd)"
