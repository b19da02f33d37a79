#!/usr/bin/env bash
# Installs every Debian 12 package temos-viz needs to build, test and run.
# Idempotent: packages already present are skipped by apt; safe to run twice.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libgtest-dev googletest
  libglm-dev nlohmann-json3-dev libstb-dev libtinygltf-dev
  libglfw3-dev libimgui-dev
  libosmesa6-dev libgl1-mesa-dri libegl-dev libgl-dev
  libtorch-dev libgloo-dev libopenblas0-openmp
  python3-torch python3-glad
  xvfb xauth xz-utils
  blender
)
# blender: the real-client tests import the exports into it (tests/app/clients_blender_test.cpp).
# Node.js (for the Khronos glTF validator) ships with the machine image; Debian's nodejs
# is installed only where no node is on PATH, since it conflicts with the image's npm.
command -v node >/dev/null 2>&1 || packages+=(nodejs npm)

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
