#!/usr/bin/env bash
# Everything docs/performance.md reports from a GPU machine, as one runner, from a build made
# elsewhere (build-gpu/, configured on Debian 12 with CUDA on) and the Vulkan loader and validation
# layer debs in .gl/ (see README, "Running on a GPU"). Results go to $OUT (or out/).
#   STAGES="tests render accuracy pipelines demo" bash ci/gpu-run.sh     (default: all of them)
# tests: the whole suite on the GPU (validation layer on) and ci/gpu-suite.sh (CUDA tests,
# compute-sanitizer, CUDA combine bench); render: the renderer table; accuracy: bench_accuracy;
# pipelines: GGG/GCG/GCC (bench/pipelines.sh); demo: visualization overhead (bench/demo_overhead.sh).
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}
mkdir -p "$out"
stages=" ${STAGES:-tests render accuracy pipelines demo} "
B=${BUILD:-build-gpu}
. ci/gpu-env.sh
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"
ldd "$B/apps/vkinsitu" | grep "not found" && echo "missing shared libraries (above)"

if [[ $stages == *" tests "* ]]; then
  echo "== the suite on the GPU"
  ctest --test-dir "$B" -j 8 --output-on-failure --timeout 300 -E '^insitu_install_out_of_tree$' \
    > "$out/ctest.txt" 2>&1
  tail -30 "$out/ctest.txt"
  OUT="$out" BUILD="$B" bash ci/gpu-suite.sh
fi
if [[ $stages == *" render "* ]]; then
  echo "== renderer table"
  for args in "random:6000000" "random:6000000 --order morton" \
    "random:6000000 --quality fast --splat-below 2" "random:6000000 --renderer graphics" \
    "random:1000000" "random:1000000 --renderer graphics" "random:1000 --size 4096x4096" \
    "random:1000 --size 4096x4096 --large-threshold 1073741824" \
    "random:1000 --size 4096x4096 --renderer graphics" "random:100000000 --size 4096x4096"; do
    # shellcheck disable=SC2086  # the arguments are split on purpose
    "$B/bench/bench_render" --particles $args --repeat 15 | tee -a "$out/bench.jsonl"
  done
  "$B/dem/bench_dem_cuda" | tee -a "$out/dem_cuda.jsonl"
fi
if [[ $stages == *" accuracy "* ]]; then
  echo "== accuracy"
  "$B/bench/bench_accuracy" --json-out "$out/accuracy.json" | tee "$out/accuracy.md"
fi
if [[ $stages == *" pipelines "* ]]; then
  echo "== GGG / GCG / GCC"
  bash bench/pipelines.sh "$B" | tee "$out/pipelines.md"
fi
if [[ $stages == *" demo "* ]]; then
  echo "== visualization overhead"
  bash bench/demo_overhead.sh "$B/apps/vkinsitu" | tee "$out/demo_overhead.md"
fi
