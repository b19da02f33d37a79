#!/usr/bin/env bash
# Unpacks the Bandai Namco archives of ../shared/data (or $TEMOS_VIZ_DATA) into build/data, once.
# Prints the two environment variables the tests read. Does nothing when the data is absent.
#   scripts/prepare-data.sh [1] [2]     which archives (default: 1)
set -euo pipefail
cd "$(dirname "$0")/.."
data="${TEMOS_VIZ_DATA:-$(cd .. && pwd)/shared/data}"
[ -d "$data" ] || { echo "prepare-data: no shared data at $data; data tests will skip" >&2; exit 0; }
out="$(pwd)/build/data"
mkdir -p "$out"
for n in "${@:-1}"; do
  dir="$out/Bandai-Namco-Research-Motiondataset-$n"
  if [ ! -f "$dir/.unpacked" ] && [ -f "$data/bandai-namco-$n.tar.xz" ]; then
    echo "prepare-data: unpacking bandai-namco-$n" >&2
    tar xJf "$data/bandai-namco-$n.tar.xz" -C "$out"
    touch "$dir/.unpacked"
  fi
done
echo "export TEMOS_VIZ_DATA=$data"
echo "export TEMOS_VIZ_UNPACKED=$out"
