#!/usr/bin/env bash
# The test command of the README: installs the Debian packages, builds, and runs the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --tests
# The Khronos glTF validator for the export tests and three.js for the client tests, each pinned by
# its committed package-lock.json.
(cd tests/gltf_validator && npm ci --no-audit --no-fund)
(cd tests/clients && npm ci --no-audit --no-fund)
bash scripts/build.sh -DTEMOS_VIZ_BUILD_TESTS=ON
eval "$(bash scripts/prepare-data.sh 1)"
export TEMOS_VIZ_DATA TEMOS_VIZ_UNPACKED
cd build
ctest --output-on-failure -j 2 "$@"
