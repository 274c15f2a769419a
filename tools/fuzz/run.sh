#!/usr/bin/env bash
# Coverage-guided fuzzing under ASan and UBSan (tools/fuzz/README.md): configures and builds the
# fuzz build (clang, FLEXDYN_FUZZ=ON), makes the seed corpus, runs every fuzz_* target for
# SECONDS each, two at a time, and exits non-zero on any finding, naming its reproducer.
#
#   tools/fuzz/run.sh [SECONDS_PER_TARGET] [libFuzzer flags...]   e.g. run.sh 600 -runs=1000000
#
# FUZZ_BUILD (default build-fuzz) is the build directory; FUZZ_OPT (default "-O1
# -gline-tables-only") the optimisation, -O0 compiles in about half the time and runs slower.
# The corpus each run grows is kept in FUZZ_BUILD/fuzz/corpus/<target>, findings in
# FUZZ_BUILD/fuzz/findings, logs in FUZZ_BUILD/fuzz/logs.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-60}
shift || true
build=${FUZZ_BUILD:-$root/build-fuzz}
work=$build/fuzz
opt=${FUZZ_OPT:--O1 -gline-tables-only}

cmake -S "$root" -B "$build" -DFLEXDYN_FUZZ=ON -DFLEXDYN_WITH_SLEPC=OFF \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="$opt" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt" >/dev/null
cmake --build "$build" -j2 --target fuzz
rm -rf "$work/seeds"
"$root/tools/fuzz/make_corpus.sh" "$work/seeds"
mkdir -p "$work/findings" "$work/logs"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}

# One target; its log ends with libFuzzer's final stats, its exit code goes to <name>.rc.
fuzz_one() {
  local target=$1 name=${1#fuzz_} rc=0
  shift
  mkdir -p "$work/corpus/$name" "$work/seeds/$name"
  "$build/bin/$target" "$work/corpus/$name" "$work/seeds/$name" \
    -dict="$root/tools/fuzz/flexdyn.dict" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="$work/findings/$name-" "$@" >"$work/logs/$name.log" 2>&1 || rc=$?
  echo $rc >"$work/logs/$name.rc"
}

targets=()
for exe in "$build"/bin/fuzz_*; do targets+=("$(basename "$exe")"); done
for target in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n; done
  fuzz_one "$target" "$@" &
done
wait

findings=0
printf '%-16s %12s %8s %8s  %s\n' target executions cov ft result
for target in "${targets[@]}"; do
  name=${target#fuzz_}
  log=$work/logs/$name.log
  result=ok
  if [ "$(cat "$work/logs/$name.rc")" != 0 ]; then
    findings=$((findings + 1))
    result="FINDING: $(grep -o 'Test unit written to .*' "$log" | tail -1 | cut -d' ' -f5-) ($log)"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  printf '%-16s %12s %8s %8s  %s\n' "$name" "${execs:--}" "${cov:--}" "${ft:--}" "$result"
done
if [ "$findings" -gt 0 ]; then
  echo "tools/fuzz/run.sh: $findings target(s) found a problem; reproduce with" \
    "$build/bin/fuzz_<target> <reproducer>" >&2
  exit 1
fi
