#!/usr/bin/env bash
# A brief fuzz run (the CTest test fuzz_brief): each in-process harness for HARNESS_RUNS
# inputs (default 50000, all side by side), then the process fuzzer for PROCESS_RUNS
# inputs (default 200) on 2 workers. Counts, not seconds, and fixed seeds: the same inputs
# on every machine, so a finding here is reproducible and the test fails the same way
# everywhere. Fails on any finding; the process fuzzer's table is in WORK/process.
#   fuzz_brief.sh TSUNAGI WORK [HARNESS_RUNS] [PROCESS_RUNS]
# clang++ with libFuzzer is required (tools/setup.sh installs clang and libclang-rt-14-dev).
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tsunagi=$1
work=$2
harness_runs=${3:-50000}
process_runs=${4:-200}
python=${PYTHON:-/usr/bin/python3}
command -v "${CXX_FUZZ:-clang++}" > /dev/null || { echo "fuzz_brief: clang++ missing: run tools/setup.sh"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
"$here/build.sh" "$work/bin" || exit 1
failed=0
pids=()
names=(expression particle_csv options_files checkpoint_checks)
for name in "${names[@]}"; do
  mkdir -p "$work/corpus_$name" "$work/artifacts_$name"
  "$work/bin/fuzz_$name" "$work/corpus_$name" "$here/corpus/$name" -runs="$harness_runs" -seed=1 \
    -timeout=5 -rss_limit_mb=2048 -artifact_prefix="$work/artifacts_$name/" -print_final_stats=1 \
    > "$work/fuzz_$name.log" 2>&1 &
  pids+=($!)
done
for k in "${!names[@]}"; do
  name=${names[$k]}
  if wait "${pids[$k]}"; then
    echo "fuzz_$name: no finding in $(awk '/number_of_executed_units/ {n = $2} /average_exec_per_sec/ {r = $2}
      END {print n " inputs (" r "/s)"}' "$work/fuzz_$name.log")"
  else
    failed=1
    echo "fuzz_$name: FINDING (reproducer in $work/artifacts_$name/):"
    grep -E -A12 'ERROR: |SUMMARY|==[0-9]+==' "$work/fuzz_$name.log" | head -40
  fi
done
"$python" "$here/process_fuzz.py" --tsunagi "$tsunagi" --work "$work/process" --runs "$process_runs" \
  --seed 2026 --minimize 0 || failed=1
exit $failed
