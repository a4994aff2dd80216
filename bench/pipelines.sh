#!/usr/bin/env bash
# The paper's Figures 9-12 on this machine: stage breakdown (render, transfer, combine) of GGG,
# GCG and GCC at 1024x1024, 2048x1024 and 8192x2048 with 6 000 000 particles on P ranks sharing
# the GPU (or one GPU each: ranks bind to GPUs by local rank), as one markdown table, then the
# combine alone on P virtual ranks (local transport) unless EXTRAS=0.
#
#   bench/pipelines.sh [BUILD_DIR]    (default: build; env: RANKS=8 PARTICLES=6000000
#                                       STRATEGY=binary-swap TRANSPORT=cuda-ipc REPEAT=3,
#                                       SIZES="1024x1024 ..." PIPELINES="ggg gcg gcc"
#                                       PLACEMENT=identity|auto|LIST EXTRAS=1)
#
# Per cell the best of REPEAT runs (by composite time) is kept. Columns, from rank 0's JSON:
# render = slowest rank's render, composite = colour composite (executor, gather included),
# combine = time decoding and min-combining received messages, transfer = composite - combine
# (encode + moving bytes + waiting). GGG's Vulkan<->CUDA key copies are outside composite.
set -euo pipefail
BUILD=${1:-build}
BIN=$BUILD/apps/vkinsitu
RANKS=${RANKS:-8}
PARTICLES=${PARTICLES:-6000000}
STRATEGY=${STRATEGY:-binary-swap}
PLACEMENT=${PLACEMENT:-identity}
EXTRAS=${EXTRAS:-1}
TRANSPORT=${TRANSPORT:-cuda-ipc}
REPEAT=${REPEAT:-3}
read -ra SIZES <<< "${SIZES:-1024x1024 2048x1024 8192x2048}"
read -ra PIPELINES <<< "${PIPELINES:-ggg gcg gcc}"
export VKINSITU_DEVICE=${VKINSITU_DEVICE:-gpu}
if [[ $(id -u) == 0 ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

for size in "${SIZES[@]}"; do
  for pipeline in "${PIPELINES[@]}"; do
    extra=()
    [[ $pipeline == ggg ]] && extra=(--transport "$TRANSPORT")
    for ((i = 0; i < REPEAT; i++)); do
      mpirun --oversubscribe -np "$RANKS" "$BIN" render --particles "random:$PARTICLES:1" \
        --size "$size" --out "$WORK/o.png" --strategy "$STRATEGY" --pipeline "$pipeline" \
        --placement "$PLACEMENT" \
        "${extra[@]}" --json > "$WORK/$pipeline-$size-$i.json"
    done
  done
done

python3 - "$WORK" "$REPEAT" "$RANKS" "$PARTICLES" "$STRATEGY" "${SIZES[*]}" "${PIPELINES[*]}" <<'PY'
import json, sys
work, repeat, ranks, particles, strategy = sys.argv[1], int(sys.argv[2]), *sys.argv[3:6]
sizes, pipelines = sys.argv[6].split(), sys.argv[7].split()

def cell(pipeline, size):
    runs = []
    for i in range(repeat):
        with open("%s/%s-%s-%d.json" % (work, pipeline, size, i)) as f:
            text = f.read()
        runs.append(json.loads(text[text.index("{"):]))
    best = min(runs, key=lambda j: j["composite"]["color_ms"])
    c = best["composite"]
    combine = sum(r.get("combine_ms", 0) for r in c["rounds_rank0"])
    render = max(r["render_ms"] for r in c["per_rank"])
    return c["transport"], c["combine"], render, c["color_ms"] - combine, combine, c["color_ms"]

print("P = %s ranks, %s particles, %s, exact codec; ms (best of %d)\n"
      % (ranks, particles, strategy, repeat))
print("| size | pipeline | transport | combine | render | transfer | combine ms | composite "
      "| render + composite |")
print("| --- | --- | --- | --- | ---: | ---: | ---: | ---: | ---: |")
composite = {}
for size in sizes:
    for p in pipelines:
        transport, backend, render, transfer, combine, total = cell(p, size)
        composite[(size, p)] = total
        print("| %s | %s | %s | %s | %.2f | %.2f | %.2f | %.2f | %.2f |"
              % (size, p.upper(), transport, backend, render, transfer, combine, total,
                 render + total))
print()
for size in sizes:
    if ("ggg" in pipelines and "gcc" in pipelines):
        print("%s: GCC / GGG composite = %.1fx" % (size, composite[(size, "gcc")] /
                                                   max(composite[(size, "ggg")], 1e-9)))
PY

# The combine alone, on virtual ranks in one process (no transfer cost to speak of).
[[ $EXTRAS == 0 ]] && exit 0
if [[ -x $BUILD/bench/bench_composite ]]; then
  combines=(cpu vulkan)
  [[ -x $BUILD/tests/gpu/bench_cuda_combine ]] && combines+=(cuda)
  echo
  echo "Combine on $RANKS virtual ranks (local transport, bench_composite --mode sweep):"
  "$BUILD/bench/bench_composite" --mode sweep --ranks "$RANKS" --strategies "$STRATEGY" \
    --codecs exact --combines "${combines[@]}" --sizes "${SIZES[@]}" \
    --particles "random:$PARTICLES:1" || true
fi
if [[ -x $BUILD/tests/gpu/bench_cuda_combine ]]; then
  echo
  echo "CUDA combine throughput (bench_cuda_combine):"
  "$BUILD/tests/gpu/bench_cuda_combine"
fi
