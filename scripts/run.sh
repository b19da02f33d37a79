#!/usr/bin/env bash
# The main command of the README: installs the Debian packages, builds, and runs temos-viz on the
# default model. With a display it opens the window; without one (a server, CI) it generates
# motions for a sentence headless and writes a picture and a glTF file into out/.
#   scripts/run.sh                 window, or the headless demo without a display
#   scripts/run.sh ARGS...         temos-viz ARGS...
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
TEMOS_VIZ_TARGETS=temos-viz bash scripts/build.sh -DTEMOS_VIZ_BUILD_TESTS=OFF  # the program only; scripts/test.sh builds the tests
if [ $# -gt 0 ]; then exec build/bin/temos-viz "$@"; fi
if [ -n "${DISPLAY:-}" ]; then exec build/bin/temos-viz; fi
mkdir -p out
text="a person walks forward and waves with the right hand"
build/bin/temos-viz --headless --text "$text" --samples 3 --seed 0 --layout row \
  --render out/demo.png --export out/demo.glb
echo "wrote out/demo.png and out/demo.glb (3 samples of \"$text\")"
