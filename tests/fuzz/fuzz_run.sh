#!/usr/bin/env bash
# Runs one fuzz target for ctest (tests/fuzz/CMakeLists.txt).
#   fuzz_run.sh regressions BIN DIR       every file in DIR once (none: passes);
#       files named open-* (known, not yet fixed) are replayed and reported
#       but do not fail the test
#   fuzz_run.sh smoke BIN CORPUS RUNDIR   $ORCHARD_FUZZ_SECONDS s (default 30) of
#       fuzzing on a scratch copy of CORPUS in RUNDIR/corpus (the seeds are never
#       modified), seed $ORCHARD_FUZZ_SEED (default 1); crash/leak/timeout files
#       land in RUNDIR/artifacts/.
# Exit status non-zero on any crash, leak or sanitizer report.
set -euo pipefail
mode=$1 bin=$2
case "$mode" in
  regressions)
    dir=$3
    shopt -s nullglob
    fixed=() open=()
    for f in "$dir"/*; do
      case "$(basename "$f")" in open-*) open+=("$f") ;; *) fixed+=("$f") ;; esac
    done
    for f in "${open[@]}"; do
      "$bin" -timeout=10 "$f" >/dev/null 2>&1 && echo "open regression now passes (rename it): $f" \
        || echo "open regression still fails (known): $f"
    done
    if [ ${#fixed[@]} -eq 0 ]; then echo "no fixed regression inputs in $dir"; exit 0; fi
    exec "$bin" -timeout=10 "${fixed[@]}"
    ;;
  smoke)
    corpus=$3 run=$4
    rm -rf "$run"
    mkdir -p "$run/corpus" "$run/artifacts"
    cp "$corpus"/* "$run/corpus/"
    # Seeded, so a CI run can be replayed (ORCHARD_FUZZ_SEED=0: libFuzzer picks one).
    exec "$bin" -seed="${ORCHARD_FUZZ_SEED:-1}" -max_total_time="${ORCHARD_FUZZ_SECONDS:-30}" -timeout=10 -print_final_stats=1 \
      -artifact_prefix="$run/artifacts/" "$run/corpus"
    ;;
  *) echo "usage: $0 regressions|smoke BIN DIR [RUNDIR]" >&2; exit 2 ;;
esac
