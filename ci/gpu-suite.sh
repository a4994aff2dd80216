#!/usr/bin/env bash
# The GPU tests of cuda_interop/ on an NVIDIA machine, from a build made elsewhere (default
# build-cuda/, configured with -DCMAKE_CUDA_ARCHITECTURES=90) and the Vulkan loader and
# validation layer debs in .gl/ (as ci/gpu-run.sh). Exactly what runs:
#   1. ctest -L gpu                      (interop round trip, 1000-frame ordering, copy-in,
#                                         CUDA combine vs CPU, GCG/GCC pipelines)
#   2. compute-sanitizer (memcheck, racecheck, synccheck) on the interop and combine binaries
#   3. bench_cuda_combine                (min GB/s vs cudaMemcpy D2D; target >= 0.8)
# Output goes to $OUT (or out/). Exit status is non-zero if any step failed.
set -uo pipefail
cd "$(dirname "$0")/.." || exit 1
build=${BUILD:-build-cuda}
out=${OUT:-out}
mkdir -p "$out"
B=$build
# Without Vulkan the CUDA-only steps (combine tests, sanitizers, the combine benchmark) still say
# something; the interop tests then fail, and the status says so.
. ci/gpu-env.sh || echo "gpu-suite: going on without Vulkan: only the CUDA-only steps can pass"
export VKINSITU_VALIDATION=1
status=0
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader

# gpu-run.sh has just run the whole suite, these tests included: GPU_CTEST=0 skips step 1.
if [ "${GPU_CTEST:-1}" != 0 ]; then
  echo "== ctest -L gpu"
  ctest --test-dir "$build" -L gpu --output-on-failure --timeout 300 2>&1 | tee "$out/gpu_ctest.txt" | tail -30
  [ "${PIPESTATUS[0]}" -eq 0 ] || status=1
fi

sanitizer=$(command -v compute-sanitizer || echo /usr/local/cuda/bin/compute-sanitizer)
# racecheck loses track of kernels launched by several host threads at once: in the combine
# test's virtual-rank cases (eight threads) it reported its own "Internal Sanitizer Error:
# Detected a failure to track a kernel launch" once a run, in a different case each time, with
# lazy and eager module loading alike (docs/performance.md, "What ran on the GPU machines").
# So racecheck runs those cases apart, with CUDA_LAUNCH_BLOCKING=1: the same threads and
# kernels, each launch returning only when its kernel is done. A race racecheck looks for is
# inside one kernel's shared memory, which host-side ordering does not change.
# TOOLS and SANITIZED narrow the sweep (gpu-run.sh's quick stage); COMBINE_BENCH=0 skips the
# benchmark after it.
for tool in ${TOOLS:-memcheck racecheck synccheck racecheck-virtual-ranks}; do
  for test in ${SANITIZED:-test_cuda_combine test_cuda_interop}; do
    # The 1000-frame loop is the same code 1000 times: under the sanitizer one frame is enough.
    filter=$([ "$test" = test_cuda_interop ] && echo "--gtest_filter=-*Thousand*" || echo "")
    launch_blocking=0
    if [ "$tool" = racecheck ] && [ "$test" = test_cuda_combine ]; then
      filter="--gtest_filter=-*VirtualRanks*"
    elif [ "$tool" = racecheck-virtual-ranks ]; then
      [ "$test" = test_cuda_combine ] || continue
      filter="--gtest_filter=*VirtualRanks*" launch_blocking=1
    fi
    echo "== compute-sanitizer --tool ${tool%-virtual-ranks} $test $filter"
    log="$out/sanitizer_${tool}_${test}.txt"
    if ! CUDA_LAUNCH_BLOCKING=$launch_blocking "$sanitizer" --tool "${tool%-virtual-ranks}" \
      --error-exitcode 1 "$build/tests/gpu/$test" $filter > "$log" 2>&1; then
      status=1
      # Name the test case: run each one alone under the same tool.
      for case in $("$build/tests/gpu/$test" --gtest_list_tests $filter |
        awk '/^[^ ]/ {suite=$1} /^  / {print suite $1}'); do
        CUDA_LAUNCH_BLOCKING=$launch_blocking "$sanitizer" --tool "${tool%-virtual-ranks}" \
          --error-exitcode 1 "$build/tests/gpu/$test" --gtest_filter="$case" > "$log.case" 2>&1 || {
          echo "   $tool fails alone: $case"
          grep -m 3 -iE "invalid|error|race|hazard" "$log.case"
        }
      done
      rm -f "$log.case"
    fi
    tail -3 "$log"
  done
done

if [ "${COMBINE_BENCH:-1}" != 0 ]; then
  echo "== bench_cuda_combine"
  "$build/tests/gpu/bench_cuda_combine" 268435456 | tee -a "$out/cuda_combine.jsonl" || status=1
fi
exit $status
