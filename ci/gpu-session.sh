#!/usr/bin/env bash
# A GPU session's measurements in calls of ~9 minutes (a device call may run 10): each stage
# of ci/gpu-run.sh under its own time limit, the most needed first, so that a call cut short
# still brings back the stages before. The first call (the default PLAN) runs the quick stage
# (what the open issues wait on, in ~4 minutes: machines are scarce and a session often gets one
# short call) and then the whole suite; the second, PLAN="render-short:150 demo:90 readback:30
# interop:25 billion:180"; the third, PLAN="pipelines:240 accuracy:60 render:200".
# The demo overhead runs for K = 10 only (the issue's targets); set EVERY="1 10 100" for the
# whole sweep when a call has the time.
#   OUT=... BUILD=build-gpu bash ci/gpu-session.sh   # $OUT/log.txt, the rest in $OUT/results.tar.gz
# Exit status non-zero if any stage failed, ran out of time or was skipped.
set -uo pipefail
cd "$(dirname "$0")/.." || exit 1
export BUILD=${BUILD:-build-gpu} EVERY=${EVERY:-10}
out=${OUT:-out}
mkdir -p "$out"
log=$out/log.txt
: >"$log"
# A device call brings back at most 8 files: the stages write elsewhere, and after each stage
# everything they wrote is packed into $out/results.tar.gz (moved in whole), so a call cut short
# at its limit still brings back what the stages before wrote.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OUT=$work/results
mkdir -p "$OUT"
pack() {
  tar -czf "$work/results.tar.gz" -C "$work" results && mv "$work/results.tar.gz" "$out/" ||
    { echo "== packing the results failed" | tee -a "$log"; failed=1; }
}
failed=0 vulkan=yes
# The whole plan takes two calls: PLAN names the stages of one, as stage:seconds.
plan=${PLAN:-quick:240 tests:320}
for stage_limit in $plan; do
  if [[ $stage_limit != *:* ]]; then
    echo "PLAN: '$stage_limit' is not stage:seconds" | tee -a "$log"
    exit 2
  fi
done
for stage_limit in $plan; do
  stage=${stage_limit%:*} limit=${stage_limit#*:}
  # Without Vulkan only the tests stage can say something (its CUDA-only steps).
  if [ "$stage" != tests ] && [ $vulkan = no ]; then
    echo "== $stage: skipped (no Vulkan device)" | tee -a "$log"
    failed=1
    continue
  fi
  echo "== $stage (at most $limit s)" | tee -a "$log"
  STAGES=$stage timeout "$limit" bash ci/gpu-run.sh >> "$log" 2>&1
  status=$?
  [ $status -eq 0 ] || failed=1
  if [ $status -eq 3 ]; then
    vulkan=no
    echo "== $stage: no Vulkan device (the log says what it saw)" | tee -a "$log"
  elif [ $status -eq 124 ]; then
    echo "== $stage: ran out of its $limit s" | tee -a "$log"
  elif [ $status -ne 0 ]; then
    echo "== $stage: exit status $status" | tee -a "$log"
  fi
  pack
done
# The lines worth reading first.
grep -hE "gpu-env|tests passed|Failed|fails alone|SUMMARY|not found" "$log" | head -40
exit $failed
