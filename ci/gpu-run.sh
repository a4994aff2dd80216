#!/usr/bin/env bash
# Runs the test suite, the render benchmark and a sample render on a GPU machine, from a build
# made elsewhere (build-gpu/, configured on Debian 12 with CUDA on) and the Vulkan loader and
# validation layer debs in .gl/ (see README, "Running on a GPU"). Results go to $OUT (or out/).
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}
mkdir -p "$out"
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
if ! ls /usr/share/vulkan/icd.d/nvidia_icd*.json /etc/vulkan/icd.d/nvidia_icd*.json >/dev/null 2>&1; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
# CTest files hold the absolute paths of the machine that configured the build.
build_root=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' build-gpu/CMakeCache.txt)
if [ "$build_root" != "$(pwd)" ] && [ ! -e "$build_root" ]; then
  mkdir -p "$(dirname "$build_root")" && ln -s "$(pwd)" "$build_root"
fi
export VKINSITU_DEVICE=gpu
# mpirun runs as root on these machines.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
ldd build-gpu/apps/vkinsitu | grep "not found" && echo "missing shared libraries (above)"
./build-gpu/apps/vkinsitu info | tee "$out/info.txt"
echo "== tests on the GPU"
ctest --test-dir build-gpu -j 8 --output-on-failure --timeout 300 2>&1 | tee "$out/ctest.txt" | tail -40
echo "== benchmarks"
for spec in random:1000000 random:6000000; do
  ./build-gpu/bench/bench_render --particles "$spec" --size 1024x1024 --repeat 50 | tee -a "$out/bench.jsonl"
done
if [ -z "${SKIP_COMPOSITE_BENCH:-}" ]; then
  ./build-gpu/bench/bench_composite --mode throughput --pixels 268435456 --repeat 10 | tee -a "$out/composite.jsonl"
  ./build-gpu/bench/bench_composite --mode wire | tee -a "$out/composite.jsonl"
fi
./build-gpu/apps/vkinsitu render --particles sample --size 1024x1024 --out "$out/sample_gpu.png" \
  --id-out "$out/sample_gpu_ids.npy" --depth-out "$out/sample_gpu_depth.npy" --json > "$out/sample_gpu.json"
cat "$out/sample_gpu.json"
echo "== compositing sweep (last: it may be cut by the time limit; rows are kept as they come)"
timeout "${SWEEP_SECONDS:-300}" ./build-gpu/bench/bench_composite --mode sweep --particles random:6000000 \
  --repeat 3 ${SWEEP_ARGS:-} | tee -a "$out/composite_sweep.jsonl" | tail -3
