#!/usr/bin/env bash
# The README's main job: build vkinsitu and run the in situ demo (the DEM fluidized bed rendered
# every K steps) with the defaults for this machine; frames (and demo.mp4 with ffmpeg) go to out/.
# Extra arguments go to the demo, e.g. `ci/main-job.sh --particles 50000 --async`.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target vkinsitu
./build/apps/vkinsitu demo --out out "$@"
echo "main job: the frames are in $(pwd)/out/"
