#!/usr/bin/env bash
# The README's test command: builds and runs every test. Three passes:
#   1. format: clang-format finds nothing to change in the tracked C++ and GLSL;
#   2. release build, all tests (Vulkan ones on lavapipe with the validation layer on);
#   3. ASan+UBSan build, all tests again (our host code around lavapipe included) except the CLI
#      test, which caps the address space to provoke out-of-memory and so cannot host ASan, and
#      the mpirun tests, whose OpenMPI/hwloc allocations LeakSanitizer reports as leaks (the
#      in-process sort-last tests cover the same compositing code under the sanitizers).
# GPU-only tests report themselves as skipped where no GPU is present.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

echo "== format check"
git ls-files '*.cpp' '*.hpp' '*.cu' '*.comp' '*.glsl' | xargs clang-format --dry-run --Werror

echo "== release build and tests"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build -j "$jobs" --output-on-failure --timeout 600

echo "== sanitizer build (ASan+UBSan)"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DVKINSITU_SANITIZE=ON \
  -DVKINSITU_CUDA=OFF >/dev/null
cmake --build build-asan -j "$jobs"
# Left out under the sanitizers: tests that drive subprocesses through mpirun (LeakSanitizer
# flags OpenMPI's own allocations), the CLI test (it runs the tool as a subprocess), the
# out-of-tree install test (a sanitized library cannot link into an unsanitized example), and
# bench_accuracy's quick run (a benchmark's rows; the renderer and reference code it drives are
# the sanitized tests' own).
ctest --test-dir build-asan -j "$jobs" --output-on-failure --timeout 600 \
  -E '^(cli|cli_bad_input|bench_accuracy_quick|mpi_render|mpi_faults|dem_mpi.*|demo_mpi.*|insitu_mpi.*|insitu_install_out_of_tree)$'
