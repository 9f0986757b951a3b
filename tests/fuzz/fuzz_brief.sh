#!/usr/bin/env bash
# A brief fuzz run (the CTest test fuzz_brief): each in-process harness for HARNESS_SECONDS
# (default 20, the two side by side), then the process fuzzer for PROCESS_SECONDS (default
# 60) on 2 workers. Fails on any finding; the process fuzzer's table is in WORK/process.
#   fuzz_brief.sh TSUNAGI WORK [HARNESS_SECONDS] [PROCESS_SECONDS]
# Exit status 77 (skipped) if clang++ is missing (tools/setup.sh installs it).
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tsunagi=$1
work=$2
harness_seconds=${3:-20}
process_seconds=${4:-60}
python=${PYTHON:-/usr/bin/python3}
command -v "${CXX_FUZZ:-clang++}" > /dev/null || { echo "fuzz_brief: clang++ missing, skipped"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
"$here/build.sh" "$work/bin" || exit 1
failed=0
pids=()
names=(expression particle_csv)
for name in "${names[@]}"; do
  mkdir -p "$work/corpus_$name" "$work/artifacts_$name"
  "$work/bin/fuzz_$name" "$work/corpus_$name" "$here/corpus/$name" -max_total_time="$harness_seconds" \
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
"$python" "$here/process_fuzz.py" --tsunagi "$tsunagi" --work "$work/process" --runs 1000000 \
  --seconds "$process_seconds" --minimize 0 || failed=1
exit $failed
