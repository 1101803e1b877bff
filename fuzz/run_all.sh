#!/usr/bin/env bash
# Runs every fuzz target (or the ones named) for 1 M executions or 30 minutes, whichever comes
# first, on one core, and prints a row per target: executions, seconds, crashes (0 or 1: libFuzzer
# stops at the first), and the corpus size after the run. Crashing inputs land in
# fuzz/artifacts/<target>/. Needs cargo-fuzz (`cargo install cargo-fuzz`); on a stable toolchain
# RUSTC_BOOTSTRAP=1 lets its nightly flags through.
#
#   bash fuzz/run_all.sh                 # every target
#   RUNS=100000 SECONDS_PER_TARGET=60 bash fuzz/run_all.sh obj stl
set -uo pipefail
cd "$(dirname "$0")/.."
export RUSTC_BOOTSTRAP=1
runs=${RUNS:-1000000}
seconds=${SECONDS_PER_TARGET:-1800}
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(ls fuzz/fuzz_targets | sed 's/\.rs$//')
fi
cargo fuzz build -a >/dev/null 2>&1 || { echo "cargo fuzz build failed" >&2; exit 1; }
mkdir -p fuzz/logs
printf 'target\texecutions\tseconds\tcrashes\tcorpus_files\n'
for t in "${targets[@]}"; do
  mkdir -p "fuzz/corpus/$t"
  start=$(date +%s)
  cargo fuzz run -a "$t" "fuzz/corpus/$t" -- -runs="$runs" -max_total_time="$seconds" -rss_limit_mb=2048 \
    -timeout=20 -print_final_stats=1 >"fuzz/logs/$t.log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "fuzz/logs/$t.log" | grep -o '[0-9]*$' | tail -1)
  crashes=$([ $rc -eq 0 ] && echo 0 || echo 1)
  printf '%s\t%s\t%s\t%s\t%s\n' "$t" "${execs:-?}" "$(( $(date +%s) - start ))" "$crashes" "$(ls "fuzz/corpus/$t" | wc -l)"
done
