#!/usr/bin/env bash
# The whole test suite from a clean clone: install what is missing, build (Release), run ctest; then the
# suite built with ASan + UBSan (the asan preset), then every fuzz target for 20 s (scripts/fuzz.sh).
# Exits non-zero on any failure. docs/testing.md says what each stage checks and how long it takes.
# Usage: scripts/test.sh [extra ctest args, e.g. -R Colour]   (extra args apply to both ctest runs)
# VITRINE_TEST_STAGES picks the stages: "release asan fuzz" by default. The asan stage leaves out the three
# end-to-end runs that take minutes even in Release (photos to scan, dense MVS, the bumpy sphere's
# process), whose code the smaller tests run under ASan too, to keep CI within its time (docs/testing.md);
# the stage "asan-full" runs every test under ASan.
set -euo pipefail
cd "$(dirname "$0")/.."
STAGES="${VITRINE_TEST_STAGES:-release asan fuzz}"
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
if stage asan || stage asan-full; then
  t=$(date +%s)
  cmake --preset asan >/dev/null
  cmake --build --preset asan
  took "asan build" "$t"
  t=$(date +%s)
  # Sanitized code runs 2-5x slower: the same per-test limit, scaled.
  if stage asan-full; then
    ctest --preset asan -j "$(nproc)" --timeout 2700 "$@"
  else
    ctest --preset asan -j "$(nproc)" --timeout 2700 -E '^(ReconstructSfm|ReconstructDense|Process|Shading|BakeScanTextureCli)\.' "$@"
  fi
  took "asan suite" "$t"
fi
if stage fuzz; then
  t=$(date +%s)
  bash scripts/fuzz.sh 20
  took "fuzz build + 8 targets x 20 s" "$t"
fi
