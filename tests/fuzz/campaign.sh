#!/usr/bin/env bash
# A long fuzzing campaign outside CI: every target (or those named) for RUNS
# executions (default 10^6) or MAX_TIME seconds (default: no limit), whichever
# comes first, JOBS targets at a time (default 2), in fork mode so
# a crash, leak or OOM is recorded and fuzzing goes on. Per target, in OUT:
# corpus/ (grows; the seeds in tests/fuzz/corpus are read, never written),
# artifacts/ (crash-*, leak-*, oom-*, timeout-*) and log.txt; summary.txt has
# the final figures (executions, exec/s, cov, crashes).
#   tests/fuzz/campaign.sh BUILD_DIR OUT [TARGET...]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build=$(realpath "$1") out=$(realpath -m "$2")
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=($(cd "$here/corpus" && ls))
export RUNS="${RUNS:-1000000}" MAX_TIME="${MAX_TIME:-0}" BUILD="$build" OUT="$out" SEEDS="$here/corpus"
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0"
mkdir -p "$out/bin"
# A copy of the binaries: a rebuild while the campaign runs must not swap them.
for t in "${targets[@]}"; do cp "$build/tests/fuzz/fuzz_$t" "$out/bin/"; done
one() {
  t=$1 d="$OUT/$1"
  mkdir -p "$d/corpus" "$d/artifacts"
  [ ! -f "$d/log.txt" ] || mv "$d/log.txt" "$d/log-$(date +%H%M%S).txt"  # an earlier run's
  start=$(date +%s)
  "$OUT/bin/fuzz_$t" -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 -timeout=10 -runs="$RUNS" -max_total_time="$MAX_TIME" \
    -artifact_prefix="$d/artifacts/" "$d/corpus" "$SEEDS/$t" > "$d/log.txt" 2>&1 || true
  last=$(grep -E '^#[0-9]+: cov:' "$d/log.txt" | tail -1)
  echo "$t | $(( $(date +%s) - start )) s | $last | artifacts: $(ls "$d/artifacts" | wc -l)" >> "$OUT/summary.txt"
}
export -f one
printf '%s\n' "${targets[@]}" | xargs -P "${JOBS:-2}" -I{} bash -c 'one {}'
cat "$out/summary.txt"
