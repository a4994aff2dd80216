#!/usr/bin/env bash
# A whole GPU session's measurements in one call of ~9 minutes (a device call may run 10): each
# stage of ci/gpu-run.sh under its own time limit, the most needed first, so that a call cut
# short still brings back the stages before. The demo overhead runs for K = 10 only (the
# issue's targets); set EVERY="1 10 100" for the whole sweep when a call has the time.
#   OUT=... BUILD=build-gpu bash ci/gpu-session.sh      # log in $OUT/log.txt, results beside it
# Exit status non-zero if any stage failed, ran out of time or was skipped.
set -uo pipefail
cd "$(dirname "$0")/.." || exit 1
export OUT=${OUT:-out} BUILD=${BUILD:-build-gpu} EVERY=${EVERY:-10}
mkdir -p "$OUT"
log=$OUT/log.txt
: >"$log"
failed=0 vulkan=yes
for stage_limit in render-short:80 tests:150 demo:90 billion:50 interop:25 accuracy:60 \
  pipelines:90; do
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
exit $failed
