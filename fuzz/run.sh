#!/usr/bin/env bash
# Builds the libFuzzer programs with clang and fuzzes each target for SECONDS (default 25),
# starting from the committed corpus (fuzz/corpus/<target>); new interesting inputs go to a
# scratch corpus in the build folder, a crash to build/fuzz/findings/. Exit status non-zero on
# any finding.
#   fuzz/run.sh [SECONDS] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-25}
build=${2:-build/fuzz}
cmake -S fuzz -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$build" -j2
mkdir -p "$build/findings"
status=0
for program in "$build"/fuzz_*; do
  target=${program##*/fuzz_}
  scratch="$build/corpus/$target"
  mkdir -p "$scratch"
  echo "== fuzz $target for $seconds s"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
       "$program" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix="$build/findings/$target-" -print_final_stats=1 \
       "$scratch" "fuzz/corpus/$target" 2>"$build/$target.log"; then
    status=1
    tail -40 "$build/$target.log"
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added|Done [0-9]+ runs" "$build/$target.log" || true
done
exit $status
