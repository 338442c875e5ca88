#!/usr/bin/env bash
# Installs every Debian (bookworm) and npm package Vitrine needs, and only what is missing.
# Idempotent: a second run installs nothing and takes about a second.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  # toolchain (ccache: rebuilds in fresh clones and worktrees reuse earlier compiles)
  cmake ninja-build g++ pkg-config ccache
  # Vulkan: loader, lavapipe (CPU device), validation layer, shader compiler and validator
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslc spirv-tools vulkan-tools
  # window, maths, glTF, images, UI
  libglfw3-dev libglm-dev libtinygltf-dev nlohmann-json3-dev libopenimageio-dev openimageio-tools
  libimgui-dev libstb-dev libeigen3-dev libx11-dev libxi-dev libxrandr-dev
  # KTX2 Zstandard supercompression (libzstd-dev); zstd, the command-line decoder the KTX2 tests check with
  libzstd-dev zstd
  # geometry and image processing
  libtbb-dev libmeshoptimizer-dev libembree-dev libnanoflann-dev libcgal-dev libopencv-dev
  libopencv-contrib-dev libraw-dev liblcms2-dev
  # photogrammetry: COLMAP's structure from motion, run as a subprocess (CPU build, no CUDA)
  colmap
  # tests: GoogleTest, a display server for the viewer, sample glTF models, test images
  libgtest-dev xvfb xauth assimp-testmodels python3-skimage
  # tests: a real browser for report.html (headless, at desktop and phone widths)
  chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# npm packages used by tests (glTF validator, KTX2 reader) and the sample scan (stl-models).
if [ ! -f tests/node_modules/.vitrine-ok ] || [ tests/package.json -nt tests/node_modules/.vitrine-ok ]; then
  echo "setup: npm install in tests/"
  (cd tests && npm install --no-audit --no-fund --loglevel=error && touch node_modules/.vitrine-ok)
fi
