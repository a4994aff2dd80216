#!/usr/bin/env bash
# Everything docs/performance.md reports from a GPU machine, as one runner, from a build made
# elsewhere (build-gpu/, configured on Debian 12 with CUDA on) and the Vulkan loader and validation
# layer debs in .gl/ (see README, "Running on a GPU"). Results go to $OUT (or out/).
#   STAGES="tests readback render billion interop accuracy pipelines demo" bash ci/gpu-run.sh
#                                                                  (default: all of them)
# render-short (not in the default): the 100M and 6M rows of the targets and newest variants.
# sweep (not in the default): bench/occlusion_sweep.sh, the first marks' sample in both orders.
# alt (not in the default): ALT_BENCH beside this build's bench_render and nothing else, on the
# 100M frame of a simulation's next step (--move 0.25), random and Morton order, ROUNDS rounds.
# quick (not in the default; its parts quick-tests, quick-demo, quick-render are stages too): what
# the open issues wait on, for a call of a few minutes: the tests that have not yet run on a GPU
# (QUICK_TESTS), the demo at K = 10 on one rank and on DEMO_RANKS (default 4) ranks sharing the
# GPU, occlusion culling (default, off, workgroup gather; input and Morton order) at 6M and 100M
# in the order that decides, with ALT_BENCH's 100M default among them (ROUNDS rounds, default 2).
# tests: the whole suite on the GPU (validation layer on) and ci/gpu-suite.sh (CUDA tests,
# compute-sanitizer, CUDA combine bench); readback: where a frame's readback time goes
# (bench_readback); render: the renderer table; billion: 10^9 particles
# at 4096x4096; interop: zero copy vs copy-in per frame (bench_zero_copy); accuracy:
# bench_accuracy; pipelines: GGG/GCG/GCC (bench/pipelines.sh); demo: visualization overhead
# (bench/demo_overhead.sh, 6M particles on the CUDA DEM); demo-ranks (not in the default): the
# same on DEMO_RANKS ranks only. Exit status 3: no Vulkan device works.
set -uo pipefail
cd "$(dirname "$0")/.." || exit 1
out=${OUT:-out}
mkdir -p "$out"
stages=" ${STAGES:-tests readback render billion interop accuracy pipelines demo} "
# quick is its three parts, which a short call can also run as stages of their own.
stages=${stages/ quick / quick-tests quick-demo quick-render }
status=0  # non-zero when the tests failed (a benchmark's failure shows in its output)
B=${BUILD:-build-gpu}
if ! . ci/gpu-env.sh; then
  # Without Vulkan only the CUDA-only steps can say something (gpu-suite.sh names which failed).
  [[ $stages == *" tests "* ]] && OUT="$out" BUILD="$B" bash ci/gpu-suite.sh
  exit 3  # "no Vulkan device", told apart from a failed stage (gpu-session.sh skips the rest)
fi
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"
# The device as vkinsitu sees it: its subgroups decide the culling pass's path (survivors_listed).
"$B/apps/vkinsitu" info > "$out/info.txt" 2>&1 && grep -m1 "subgroups of" "$out/info.txt"
ldd "$B/apps/vkinsitu" | grep "not found" && echo "missing shared libraries (above)"

# The example tests run the cmake the build was configured with (/usr/bin/cmake on Debian);
# the GPU machine has its own elsewhere on PATH.
cmake_here=$(grep -m1 '^CMAKE_COMMAND:INTERNAL=' "$B/CMakeCache.txt" | cut -d= -f2)
if [ -n "$cmake_here" ] && [ ! -x "$cmake_here" ] && command -v cmake >/dev/null; then
  mkdir -p "$(dirname "$cmake_here")" && ln -sf "$(command -v cmake)" "$cmake_here" ||
    echo "cannot link $cmake_here to this cmake"
fi
# ALT_BENCH: another build's bench_render (an experiment's branch, or an older commit to tell a
# regression from a slower card), alternated ROUNDS times with this build's on the scenes given,
# each line tagged with the build it came from.
alternate_builds() {
  [ -n "${ALT_BENCH:-}" ] || return 0
  # The card's clocks, power and throttle reasons twice a second beside the rows (each row tagged
  # with when it started), to tell a slow row from a slower build: some rows ran every pass,
  # even those that read no particle, 1.5-2x slower (docs/performance.md).
  local fields=timestamp,clocks.sm,clocks.mem,power.draw,temperature.gpu
  nvidia-smi --query-gpu="$fields,clocks_throttle_reasons.active" --format=csv -lms 500 \
    >"$out/clocks.csv" 2>&1 &
  local sampler=$!
  for round in $(seq "${ROUNDS:-2}"); do
    for args in "$@"; do
      for bench in "$B/bench/bench_render" "$ALT_BENCH"; do
        tag=$([ "$bench" = "$ALT_BENCH" ] && echo alt || echo this)
        started=$(date +%T)
        # shellcheck disable=SC2086  # the arguments are split on purpose
        "$bench" --particles $args --repeat 5 |
          sed "s/^{/{\"build\":\"$tag\",\"round\":$round,\"started\":\"$started\",/" |
          tee -a "$out/bench_alt.jsonl"
      done
    done
  done
  kill "$sampler" 2>/dev/null
}
if [[ $stages == *" quick-tests "* ]]; then
  echo "== quick: the tests not yet run on a GPU"
  quick_tests='Occlu|SurvivorList|ComputeRasterizerTest|Extremes|VkCore|FrameTimings'
  quick_tests=${QUICK_TESTS:-$quick_tests}
  ctest --test-dir "$B" -j 8 --output-on-failure --timeout 300 -E '^insitu_install_out_of_tree$' \
    -R "$quick_tests" > "$out/ctest_quick.txt" 2>&1 || status=1
  tail -15 "$out/ctest_quick.txt"
fi
if [[ $stages == *" quick-demo "* ]]; then
  # The CUDA DEM on one rank, then on P slabs (halos through the host) compositing with ggg.
  PARTICLES=6000000 MODES=sync STEPS=100 EVERY=10 RUNS_JSONL="$out/demo_runs.jsonl" \
    bash bench/demo_overhead.sh "$B/apps/vkinsitu" --backend cuda | tee "$out/demo_overhead.md"
  PARTICLES=6000000 MODES=sync STEPS=100 EVERY=10 RUNS_JSONL="$out/demo_ranks_runs.jsonl" \
    LAUNCH="mpirun --oversubscribe -np ${DEMO_RANKS:-4}" bash bench/demo_overhead.sh \
    "$B/apps/vkinsitu" --backend cuda --pipeline ggg | tee "$out/demo_overhead_ranks.md"
fi
if [[ $stages == *" quick-render "* ]]; then
  # Occlusion culling at 6M @1024² and 100M @4096², the rows that decide first (a call is often
  # cut short): the default (culled, survivors listed on a GPU) and without it at both sizes,
  # Morton order (a DEM code's cell order), with ALT_BENCH its 100M default beside this build's,
  # then Morton without culling, the workgroup gather, 16 bins across (the fourth session's
  # fastest binning of this scene), no bins, and the default with the driver's statistics of
  # each pipeline (registers: what limits the culling pass's occupancy). Each row at most 60 s.
  s6="random:6000000 --size 1024x1024 --repeat 9" s1="random:100000000 --size 4096x4096 --repeat 5"
  rows=("$s6" "$s6 --occlusion-culling off" "$s1" "$s1 --occlusion-culling off"
    "$s1 --order morton" alt "$s1 --order morton --occlusion-culling off"
    "$s6 --occlusion-survivors workgroup" "$s1 --occlusion-survivors workgroup"
    "$s1 --screen-bins-x 16" "$s1 --screen-bins off" "$s1 --pipeline-stats")
  for round in $(seq "${ROUNDS:-2}"); do
    for row in "${rows[@]}"; do
      bench=$B/bench/bench_render tag=this
      if [ "$row" = alt ]; then
        [ -n "${ALT_BENCH:-}" ] || continue
        bench=$ALT_BENCH tag=alt row=$s1
      fi
      # shellcheck disable=SC2086  # the arguments are split on purpose
      timeout 60 "$bench" --particles $row |
        sed "s/^{/{\"build\":\"$tag\",\"round\":$round,/" | tee -a "$out/bench_occlusion.jsonl"
    done
  done
fi
if [[ $stages == *" alt "* ]]; then
  echo "== alt: ALT_BENCH beside this build, 100M @4096², the particles moved a quarter radius"
  [ -n "${ALT_BENCH:-}" ] || echo "alt: no ALT_BENCH given, nothing to compare"
  # A GPU just started runs its first frames slow: one untimed row first.
  "$B/bench/bench_render" --particles random:100000000 --size 4096x4096 --repeat 1 >/dev/null
  alternate_builds "random:100000000 --size 4096x4096 --move 0.25" \
    "random:100000000 --size 4096x4096 --move 0.25 --order morton"
fi
if [[ $stages == *" sweep "* ]]; then
  # Occlusion culling's first-marks sample and streams at 100M @4096², random and Morton order
  # (bench/occlusion_sweep.sh's defaults, one markdown table): what decides the sample's default.
  bash bench/occlusion_sweep.sh "$B" | tee "$out/occlusion_sweep.md"
fi
if [[ $stages == *" tests "* ]]; then
  echo "== the suite on the GPU"
  # TESTS_REGEX: only the tests it matches (a re-run after a fix); SUITE=0: not gpu-suite.sh.
  ctest --test-dir "$B" -j 8 --output-on-failure --timeout 300 -E '^insitu_install_out_of_tree$' \
    ${TESTS_REGEX:+-R "$TESTS_REGEX"} > "$out/ctest.txt" 2>&1 || status=1
  tail -30 "$out/ctest.txt"
  if [ "${SUITE:-1}" != 0 ]; then
    OUT="$out" BUILD="$B" GPU_CTEST=0 bash ci/gpu-suite.sh || status=1
  fi
fi
if [[ $stages == *" readback "* ]]; then
  echo "== readback: GPU copy, host copy, page faults"
  "$B/bench/bench_readback" --device gpu | tee -a "$out/readback.jsonl"
fi
if [[ $stages == *" render "* ]]; then
  echo "== renderer table"
  # The 100M rows first: the issue's target, and what a short call must not miss.
  for args in "--screen-bins off" "" "--shared-tiles on" "--deferred-shading off" \
    "--shared-tiles on --deferred-shading off" "--screen-bins-x 64" "--screen-bins-x 16" \
    "--order morton --screen-bins off" "--order morton" "--order morton --shared-tiles on"; do
    # shellcheck disable=SC2086
    "$B/bench/bench_render" --particles random:100000000 --size 4096x4096 $args --repeat 5 |
      tee -a "$out/bench.jsonl"
  done
  for args in "random:6000000" "random:6000000 --deferred-shading off" \
    "random:6000000 --screen-bins on" "random:6000000 --order morton" \
    "random:6000000 --quality fast --splat-below 2" "random:6000000 --renderer graphics" \
    "random:1000000" "random:1000000 --renderer graphics" "random:1000 --size 4096x4096" \
    "random:1000 --size 4096x4096 --large-threshold 1073741824" \
    "random:1000 --size 4096x4096 --renderer graphics" \
    "random:6000000 --size 4096x4096 --screen-bins off" "random:6000000 --size 4096x4096" \
    "random:6000000 --size 4096x4096 --shared-tiles on" \
    "random:6000000 --size 4096x4096 --deferred-shading off" "random:6000000 --size 8192x2048" \
    "random:6000000 --size 8192x2048 --shared-tiles on"; do
    # shellcheck disable=SC2086  # the arguments are split on purpose
    "$B/bench/bench_render" --particles $args --repeat 15 | tee -a "$out/bench.jsonl"
  done
  "$B/dem/bench_dem_cuda" | tee -a "$out/dem_cuda.jsonl"
fi
if [[ $stages == *" render-short "* ]]; then
  echo "== renderer table, the target rows and the newest variants only (a short call)"
  alternate_builds "random:100000000 --size 4096x4096" "random:6000000"
  # Deferred shading is the default (auto): the "off" rows are the comparison.
  # The newest variant first, beside the defaults of the same run.
  for args in "random:100000000 --size 4096x4096" \
    "random:100000000 --size 4096x4096 --occlusion-culling on" \
    "random:100000000 --size 4096x4096 --order morton --screen-bins off --occlusion-culling on" \
    "random:6000000 --occlusion-culling on" \
    "random:100000000 --size 4096x4096 --early-depth-test off" \
    "random:100000000 --size 4096x4096 --order morton --screen-bins off" \
    "random:100000000 --size 4096x4096 --order morton --screen-bins off --early-depth-test off" \
    "random:6000000" "random:6000000 --early-depth-test off" \
    "random:100000000 --size 4096x4096 --screen-bins off --early-depth-test off" \
    "random:100000000 --size 4096x4096 --screen-bins off" \
    "random:100000000 --size 4096x4096 --screen-bins-x 16" \
    "random:100000000 --size 4096x4096 --screen-bins-x 8" \
    "random:100000000 --size 4096x4096 --screen-bins off --deferred-shading off" \
    "random:6000000 --deferred-shading off" "random:6000000 --order morton" \
    "random:6000000 --size 4096x4096 --screen-bins off" "random:6000000 --size 4096x4096" \
    "random:6000000 --size 8192x2048" "random:6000000 --quality fast --splat-below 2"; do
    # shellcheck disable=SC2086  # the arguments are split on purpose
    "$B/bench/bench_render" --particles $args --repeat 5 | tee -a "$out/bench.jsonl"
  done
fi
if [[ $stages == *" billion "* ]]; then
  echo "== 10^9 particles"
  "$B/bench/bench_render" --particles random:1000000000 --size 4096x4096 --repeat 2 2>&1 |
    tee -a "$out/billion.jsonl"
fi
if [[ $stages == *" interop "* ]]; then
  echo "== zero copy vs copy-in"
  "$B/tests/gpu/bench_zero_copy" 6000000 1024x1024 30 | tee -a "$out/zero_copy.jsonl"
fi
if [[ $stages == *" accuracy "* ]]; then
  echo "== accuracy"
  "$B/bench/bench_accuracy" --json-out "$out/accuracy.json" | tee "$out/accuracy.md"
fi
if [[ $stages == *" pipelines "* ]]; then
  echo "== GGG / GCG / GCC"
  REPEAT=${REPEAT:-2} bash bench/pipelines.sh "$B" | tee "$out/pipelines.md"
fi
# P = DEMO_RANKS (default 4) ranks sharing the GPU, each stepping its slab with the CUDA DEM
# (halos and migrants through the host) and compositing with DEMO_RANKS_PIPELINE (default ggg),
# for every K of EVERY.
demo_on_ranks() {
  PARTICLES=6000000 MODES=sync STEPS=${DEMO_RANKS_STEPS:-100} \
    LAUNCH="mpirun --oversubscribe -np ${DEMO_RANKS:-4}" RUNS_JSONL="$out/demo_ranks_runs.jsonl" \
    bash bench/demo_overhead.sh "$B/apps/vkinsitu" --backend cuda \
    --pipeline "${DEMO_RANKS_PIPELINE:-ggg}" | tee -a "$out/demo_overhead_ranks.md"
}
if [[ $stages == *" demo-ranks "* ]]; then
  echo "== visualization overhead on ${DEMO_RANKS:-4} ranks sharing the GPU"
  demo_on_ranks
fi
if [[ $stages == *" demo "* ]]; then
  echo "== visualization overhead"
  # The CUDA DEM has no --async (it writes the zero-copy buffers in place); PNGs are written in
  # the background (the demo's default), then (unless SYNC_WRITE=0) once in the visualize call
  # for comparison.
  PARTICLES=6000000 MODES=sync STEPS=100 RUNS_JSONL="$out/demo_runs.jsonl" \
    bash bench/demo_overhead.sh "$B/apps/vkinsitu" --backend cuda |
    tee "$out/demo_overhead.md"
  [ -n "${DEMO_RANKS:-}" ] && demo_on_ranks
  if [ "${SYNC_WRITE:-1}" != 0 ]; then
    PARTICLES=6000000 MODES=sync STEPS=100 EVERY=10 bash bench/demo_overhead.sh \
      "$B/apps/vkinsitu" --backend cuda --write sync | tee "$out/demo_overhead_sync_write.md"
  fi
fi
exit $status
