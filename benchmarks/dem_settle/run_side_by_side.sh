#!/bin/bash
# dem_settle, LIGGGHTS and Tsunagi alternated run by run on the same beds, so that both see
# the same machine (the run time of one binary on this VM drifts by 30 % over an hour).
# Needs the beds of run_liggghts.sh. Per (N, ranks): REPEATS pairs, LIGGGHTS first, then
# Tsunagi; writes WORKDIR/side_by_side.tsv (one row per run) and prints the best of each.
#
# usage: run_side_by_side.sh [WORKDIR]    environment: SIZES ["10000 100000"], RANKS ["1 2"],
#                                         REPEATS [3], STEPS [2000]
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
W=${1:-/work/bench_dem_settle}
SIZES=${SIZES:-"10000 100000"}
RANKS=${RANKS:-"1 2"}
REPEATS=${REPEATS:-3}
export STEPS=${STEPS:-2000}
OUT=$W/side_by_side.tsv
printf "code\tN\tranks\trep\tsteps\tloop_s\n" > "$OUT"
for N in $SIZES; do
  for np in $RANKS; do
    for rep in $(seq 1 "$REPEATS"); do
      SIZES=$N RANKS=$np REPEATS=1 BIG=none RETIME=1 "$HERE/run_liggghts.sh" "$W" > "$W/side_liggghts.log" 2>&1
      awk -F'\t' -v r="$rep" 'NR > 1 {print "liggghts\t" $1 "\t" $2 "\t" r "\t" $4 "\t" $5}' "$W/results.tsv" >> "$OUT"
      SIZES=$N RANKS=$np REPEATS=1 "$HERE/run_tsunagi.sh" "$W" > "$W/side_tsunagi.log" 2>&1
      awk -F'\t' -v r="$rep" 'NR > 1 {print "tsunagi\t" $1 "\t" $2 "\t" r "\t" $4 "\t" $5}' "$W/results_tsunagi.tsv" >> "$OUT"
      tail -2 "$OUT"
    done
  done
done
/usr/bin/python3 - "$OUT" <<'PY'
import csv, sys
best = {}
for row in csv.DictReader(open(sys.argv[1]), delimiter="\t"):
    key = (int(row["N"]), int(row["ranks"]))
    best.setdefault(key, {}).setdefault(row["code"], []).append(float(row["loop_s"]))
print("N\tranks\tLIGGGHTS best (all)\tTsunagi best (all)\tthroughput ratio Tsunagi/LIGGGHTS")
for (n, r), codes in sorted(best.items()):
    l, t = codes.get("liggghts", [float("nan")]), codes.get("tsunagi", [float("nan")])
    print("%d\t%d\t%.2f (%s)\t%.2f (%s)\t%.2f" % (n, r, min(l), ", ".join("%.2f" % x for x in l), min(t),
                                                ", ".join("%.2f" % x for x in t), min(l) / min(t)))
PY
