#!/usr/bin/env bash
# The suite on a busy machine: runs .ci/run from a fresh clone of this checkout's branch, RUNS
# times in a row (default 3), while two busy processes keep both cores loaded; the load stops
# whatever happens. Exit code 0 only when every run is green.
#
#   scripts/ci-under-load.sh [RUNS]
#
# The clone goes beside this checkout (CI_CLONE_DIR overrides), so that ../shared/data resolves
# as it does here; it is deleted afterwards. Only committed work is tested. Logs are kept in
# CI_LOG_DIR (default a temporary folder), one per run.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
RUNS=${1:-3}
BRANCH=$(git -C "$ROOT" rev-parse --abbrev-ref HEAD)
CLONE=${CI_CLONE_DIR:-"$(dirname "$ROOT")/ci-check-$(basename "$ROOT")"}
LOGS=${CI_LOG_DIR:-$(mktemp -d "${TMPDIR:-/tmp}/ci-under-load.XXXXXX")}
mkdir -p "$LOGS"

if [ -n "$(git -C "$ROOT" status --porcelain --untracked-files=no)" ]; then
  echo "ci-under-load: note: uncommitted changes in $ROOT are not part of the clone"
fi

burn() { while :; do :; done; }
burn & LOAD1=$!
burn & LOAD2=$!
stop_load() {
  kill "$LOAD1" "$LOAD2" 2>/dev/null || true
  wait "$LOAD1" "$LOAD2" 2>/dev/null || true
  rm -rf "$CLONE"
}
trap stop_load EXIT INT TERM

echo "ci-under-load: $RUNS runs of .ci/run on $BRANCH ($(git -C "$ROOT" rev-parse --short HEAD)), $(nproc) cores," \
  "two busy processes (pids $LOAD1 $LOAD2); logs in $LOGS"
failed=0
total_start=$(date +%s)
for k in $(seq 1 "$RUNS"); do
  rm -rf "$CLONE"
  git clone -q --branch "$BRANCH" "$ROOT" "$CLONE"
  start=$(date +%s)
  if (cd "$CLONE" && bash .ci/run) >"$LOGS/run$k.log" 2>&1; then result=green; else result=RED; failed=$((failed + 1)); fi
  seconds=$(( $(date +%s) - start ))
  tests=$(sed 's/\x1b\[[0-9;]*m//g' "$LOGS/run$k.log" | grep -aE '^ *Tests ' | tr -s ' ' | paste -sd ';' - || true)
  printf 'run %d: %s in %dm%02ds (load average %s) —%s\n' "$k" "$result" $((seconds / 60)) $((seconds % 60)) \
    "$(cut -d' ' -f1-3 /proc/loadavg)" "${tests:- no test summary}"
  if [ "$result" = RED ]; then
    echo "---- last lines of run $k ($LOGS/run$k.log)"
    sed 's/\x1b\[[0-9;]*m//g' "$LOGS/run$k.log" | grep -aE 'FAIL|AssertionError|Error:' | head -20 || true
  fi
done
total=$(( $(date +%s) - total_start ))
echo "ci-under-load: $((RUNS - failed)) of $RUNS green, $((total / 60))m$((total % 60))s in all"
[ "$failed" -eq 0 ]
