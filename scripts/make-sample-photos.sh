#!/usr/bin/env bash
# Re-makes the bundled sample's photographs, assets/turntable/*.jpg (assets/turntable/README.md): builds the
# generator tests/process/make_sample_photos (not part of the `vitrine` binary) and renders the set with it,
# headless (lavapipe where there is no GPU). Extra arguments go to the generator (--size WxH, --per-ring N,
# --rings E1,E2); its defaults are what is committed, and SamplePhotos in process_tests checks the count and
# sizes. Look at the photos, and run scripts/sample.sh, before committing a new set.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release --target make_sample_photos
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
dest=assets/turntable
# Rendered into a fresh folder and moved in only when complete, so that a failed run leaves the old set.
tmp=$(mktemp -d "${TMPDIR:-/tmp}/vitrine-sample-photos.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
build/release/tests/process/make_sample_photos "$tmp/photos" "$@"
mkdir -p "$dest"
rm -f "$dest"/*.jpg
mv "$tmp"/photos/*.jpg "$dest"/
du -sh "$dest"
git status --short "$dest"
