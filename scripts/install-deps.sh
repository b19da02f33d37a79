#!/usr/bin/env bash
# Installs the Debian 12 packages temos-viz needs: to build and run it (scripts/run.sh), or with
# --tests also what the test suite needs (scripts/test.sh).
# Idempotent: packages already present are skipped by apt; safe to run twice.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libglm-dev nlohmann-json3-dev libstb-dev libtinygltf-dev
  libglfw3-dev libx11-dev libimgui-dev
  libosmesa6-dev libgl1-mesa-dri libegl-dev libgl-dev
  libtorch-dev libgloo-dev libopenblas0-openmp
  python3-glad
)
if [ "${1:-}" = "--tests" ]; then
  # GoogleTest; python3-torch for the PyTorch parity tests and the converter; Xvfb and xwininfo
  # (x11-utils) for the window test; xz for the data archives; blender for the real-client tests
  # (clients_blender_test.cpp).
  packages+=(libgtest-dev googletest python3-torch xvfb xauth x11-utils xz-utils blender)
  # Node.js (the Khronos glTF validator, three.js) ships with the machine image; Debian's nodejs
  # is installed only where no node is on PATH, since it conflicts with the image's npm.
  command -v node >/dev/null 2>&1 || packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
