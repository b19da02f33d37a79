#!/usr/bin/env bash
# Configures and builds temos-viz into build/ (Release, Ninja, ccache when present): everything,
# tests included, or only the targets named in TEMOS_VIZ_TARGETS (scripts/run.sh: temos-viz).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for t in ${TEMOS_VIZ_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build build -j "$(nproc)" "${targets[@]}"
