#!/usr/bin/env bash
# Re-renders every golden image in tests/goldens/ (the only way goldens change). Look at each new
# image before committing it:  git diff --stat tests/goldens/  and open the PNGs.
# Usage: scripts/update-goldens.sh [ctest -R filter, default: MatchesGolden]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release
VITRINE_UPDATE_GOLDENS=1 ctest --preset release -R "${1:-MatchesGolden}"
git status --short tests/goldens/
