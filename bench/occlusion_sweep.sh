#!/usr/bin/env bash
# Occlusion culling's knobs on one scene, as one markdown table: input order (random, Morton)
# x pass 1's streams (--cull-streams: 1 = input order, 0 = the default) x the first pass's
# sample (--marked-runs-every: one run of 8 particles in every N; 1 marks every particle first)
# x the culling pass's parts (--cull-parts, 0 = the default) x the marks of the frame before
# (--occluder-history; MOVE: each timed frame's particles moved by up to MOVE radii from the
# frame before's, 0: the same scene), each row bench_render's medians,
# after one untimed run of the default (a GPU just started runs its first frames slow:
# docs/performance.md, the forty-third session's rows). The knobs act
# where the survivors are listed: on a GPU by default, on a CPU device with SURVIVORS=list.
#
#   bench/occlusion_sweep.sh [BUILD_DIR]   (default: build; env: PARTICLES=random:100000000
#                                           SIZE=4096x4096 REPEAT=5 DEVICE=gpu SURVIVORS=auto
#                                           ORDERS="input morton" STREAMS="0" EVERY="1 2 3 4 8"
#                                           PARTS="0" HISTORY="auto" MOVE=0)
set -euo pipefail
BUILD=${1:-build}
BIN=$BUILD/bench/bench_render
PARTICLES=${PARTICLES:-random:100000000}
SIZE=${SIZE:-4096x4096}
REPEAT=${REPEAT:-5}
DEVICE=${DEVICE:-gpu}
SURVIVORS=${SURVIVORS:-auto}
read -ra ORDERS <<< "${ORDERS:-input morton}"
read -ra STREAMS <<< "${STREAMS:-0}"
read -ra EVERY <<< "${EVERY:-1 2 3 4 8}"
read -ra PARTS <<< "${PARTS:-0}"
read -ra HISTORY <<< "${HISTORY:-auto}"
MOVE=${MOVE:-0}
[[ -x $BIN ]] || { echo "occlusion_sweep: no $BIN (build bench_render first)" >&2; exit 2; }

"$BIN" --device "$DEVICE" --particles "$PARTICLES" --size "$SIZE" --repeat "$REPEAT" \
  --occlusion-culling on --occlusion-survivors "$SURVIVORS" >/dev/null
echo "| order | streams | runs marked first, one in | culling pass parts | history | render ms |" \
  "first marks | cull | survivors | of which sort | occluded |"
echo "| --- | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |"
for order in "${ORDERS[@]}"; do
  for streams in "${STREAMS[@]}"; do
    for every in "${EVERY[@]}"; do
      for parts in "${PARTS[@]}"; do
        for history in "${HISTORY[@]}"; do
          json=$("$BIN" --device "$DEVICE" --particles "$PARTICLES" --size "$SIZE" \
            --repeat "$REPEAT" --order "$order" --occlusion-culling on \
            --occlusion-survivors "$SURVIVORS" --cull-streams "$streams" \
            --marked-runs-every "$every" --cull-parts "$parts" --occluder-history "$history" \
            --move "$MOVE" | tail -1)
          python3 -c '
import json, sys
d, knobs = json.loads(sys.argv[1]), sys.argv[2:]
m = d["median_ms"]
cells = [knobs[0]] + [k if k != "0" else "default" for k in knobs[1:]] + ["%.3f" % m[k] for k in
         ("render", "occluders", "occlusion_cull", "occlusion_survivors", "survivor_binning")]
print("| " + " | ".join(cells + [str(d["occluded"])]) + " |")
' "$json" "$order" "$streams" "$every" "$parts" "$history"
        done
      done
    done
  done
done
echo
echo "Device: $("$BIN" --device "$DEVICE" --particles random:1 --size 1x1 --repeat 1 | tail -1 |
  python3 -c 'import json, sys; print(json.load(sys.stdin)["device"])')"
