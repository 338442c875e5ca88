#!/usr/bin/env bash
# The whole test suite from a clean clone: install what is missing, build (Release), run ctest.
# Exits non-zero on any failure. Usage: scripts/test.sh [extra ctest args, e.g. -R Colour]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release -j "$(nproc)" --timeout 900 "$@"
