#!/usr/bin/env bash
# The test command of the README: installs the Debian packages, builds, and runs the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# The Khronos glTF validator for the export tests, pinned by the committed package-lock.json.
(cd tests/gltf_validator && npm ci --no-audit --no-fund)
bash scripts/build.sh
eval "$(bash scripts/prepare-data.sh 1)"
export TEMOS_VIZ_DATA TEMOS_VIZ_UNPACKED
cd build
ctest --output-on-failure -j 2 "$@"
