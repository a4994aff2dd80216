#!/usr/bin/env bash
# Visualization overhead of `vkinsitu demo` as a share of simulation time, for a frame every K
# steps (K in 1, 10, 100) at 1024x1024 and 8192x2048, synchronous and --async; prints a markdown
# table. Usage: bench/demo_overhead.sh [VKINSITU_BINARY] [extra demo flags...]
# Environment: STEPS (default 200), PARTICLES (default: the demo's for the device), LAUNCH (e.g.
# "mpirun -np 4" to run distributed), SIZES, EVERY, MODES to narrow the sweep, RUNS_JSONL (a file
# each run's whole --json report is appended to: its stage totals). On a CUDA machine
# pass --backend: its default is cuda without --async but cpu with it, so the two modes would
# step different DEMs.
set -euo pipefail
bin=${1:-build/apps/vkinsitu}
shift || true
steps=${STEPS:-200}
sizes=${SIZES:-"1024x1024 8192x2048"}
every=${EVERY:-"1 10 100"}
modes=${MODES:-"sync async"}
particles=()
[[ -n "${PARTICLES:-}" ]] && particles=(--particles "$PARTICLES")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "| size | K | mode | frames | simulation s | visualization s | per frame ms | first frame ms | overhead vs simulation | after the first frame | share of total | hidden |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for size in $sizes; do
  for k in $every; do
    for mode in $modes; do
      flags=(--steps "$steps" --every "$k" --size "$size" --out "$work/frames" --no-video --json)
      [[ $mode == async ]] && flags+=(--async)
      # shellcheck disable=SC2086  # LAUNCH is a command line
      ${LAUNCH:-} "$bin" demo "${particles[@]}" "${flags[@]}" "$@" 2>/dev/null >"$work/run.json"
      python3 - "$size" "$k" "$mode" "$work/run.json" <<'PY'
import json, sys
size, k, mode, path = sys.argv[1:]
r = json.load(open(path))
ms = r["ms"]
print("| %s | %s | %s | %d | %.2f | %.2f | %.1f | %.1f | %.1f%% | %.1f%% | %.1f%% | %s |" % (
    size, k, mode, r["frames"], ms["simulation"] / 1e3, ms["visualization"] / 1e3,
    ms["visualize"] / max(1, r["frames"]), ms["first_frame"],
    100 * r["vis_overhead_vs_simulation"], 100 * r["steady_overhead_vs_simulation"],
    100 * r["vis_share_of_total"], "%.0f%%" % (100 * r["hidden_share"]) if r["async"] else "-"))
PY
      [[ -n "${RUNS_JSONL:-}" ]] && { tr -d '\n' <"$work/run.json"; echo; } >>"$RUNS_JSONL"
      rm -rf "$work/frames"
    done
  done
done
echo
python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print("last run, first frame stages (ms):", r["ms"]["first_frame_stages"])' "$work/run.json"
python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print("%d particles, %d steps, %d rank(s), %s" % (r["particles"], r["steps"], r["ranks"], r["device"]))' "$work/run.json"
