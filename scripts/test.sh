#!/usr/bin/env bash
# The whole test suite from a clean clone: install what is missing, build (Release), run ctest; then the
# same suite built with ASan + UBSan (the asan preset), then every fuzz target for 20 s (scripts/fuzz.sh).
# Exits non-zero on any failure. docs/testing.md says what each stage checks and how long it takes.
# Usage: scripts/test.sh [extra ctest args, e.g. -R Colour]   (extra args apply to both ctest runs)
# VITRINE_TEST_STAGES picks the stages: "release fuzz" by default; "release asan fuzz" adds the sanitizer
# suite, which does not pass whole yet (docs/testing.md, "Sanitizers": leaks at exit inside OpenCV and the
# Vulkan driver), so CI does not run it until it does.
set -euo pipefail
cd "$(dirname "$0")/.."
STAGES="${VITRINE_TEST_STAGES:-release fuzz}"
bash scripts/setup.sh
stage() { case " $STAGES " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }
took() { echo "test.sh: $1 took $(( $(date +%s) - $2 )) s"; }

if stage release; then
  t=$(date +%s)
  cmake --preset release >/dev/null
  cmake --build --preset release
  ctest --preset release -j "$(nproc)" --timeout 900 "$@"
  took "release build + suite" "$t"
fi
if stage asan; then
  t=$(date +%s)
  cmake --preset asan >/dev/null
  cmake --build --preset asan
  took "asan build" "$t"
  t=$(date +%s)
  # Sanitized code runs 2-5x slower: the same per-test limit, scaled.
  ctest --preset asan -j "$(nproc)" --timeout 2700 "$@"
  took "asan suite" "$t"
fi
if stage fuzz; then
  t=$(date +%s)
  bash scripts/fuzz.sh 20
  took "fuzz build + 8 targets x 20 s" "$t"
fi
