#!/usr/bin/env bash
# The README's main job: build vkinsitu and render the built-in sample scene to out/sample.png.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target vkinsitu
mkdir -p out
./build/apps/vkinsitu render --particles sample --size 1024x1024 --out out/sample.png
echo "main job: the image is at $(pwd)/out/sample.png"
