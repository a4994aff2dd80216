#!/usr/bin/env bash
# A GPU session's measurements in two calls of ~9 minutes (a device call may run 10): each stage
# of ci/gpu-run.sh under its own time limit, the most needed first, so that a call cut short
# still brings back the stages before. The first call (the default PLAN) runs the target rows,
# the suite and the demo; the second, PLAN="billion:180 pipelines:240 accuracy:60 render:60".
# The demo overhead runs for K = 10 only (the issue's targets); set EVERY="1 10 100" for the
# whole sweep when a call has the time.
#   OUT=... BUILD=build-gpu bash ci/gpu-session.sh   # $OUT/log.txt, the rest in $OUT/results.tar.gz
# Exit status non-zero if any stage failed, ran out of time or was skipped.
set -uo pipefail
cd "$(dirname "$0")/.." || exit 1
export OUT=${OUT:-out} BUILD=${BUILD:-build-gpu} EVERY=${EVERY:-10}
mkdir -p "$OUT"
log=$OUT/log.txt
: >"$log"
failed=0 vulkan=yes
# The whole plan takes two calls: PLAN names the stages of one, as stage:seconds.
plan=${PLAN:-render-short:100 tests:300 demo:90 interop:25}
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
done
# The lines worth reading first.
grep -hE "gpu-env|tests passed|Failed|fails alone|SUMMARY|not found" "$log" | head -40
# A device call brings back at most 8 files: everything goes back as one archive beside the log.
results=$(find "$OUT" -mindepth 1 -maxdepth 1 ! -name log.txt ! -name results.tar.gz -printf '%P\n')
if [ -n "$results" ]; then
  # shellcheck disable=SC2086  # one name per line, none with spaces (the stages name them)
  tar -czf "$OUT/results.tar.gz" -C "$OUT" $results && (cd "$OUT" && rm -rf $results)
fi
exit $failed
