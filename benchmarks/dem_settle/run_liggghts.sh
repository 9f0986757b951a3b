#!/bin/bash
# dem_settle benchmark, LIGGGHTS half, end to end:
#   1. install LIGGGHTS from Debian if it is missing and record its version
#   2. pour and settle beds of 1e4 and 1e5 spheres (in.settle), export bed.csv (x,y,z,r)
#   3. build the ~1e6 bed by tiling the settled 1e5 bed 3 x 3 side by side (900,000 spheres,
#      L = 0.3 m, same bed depth 0.07 m, so depth/width 0.23 instead of 0.7: see LIGGGHTS.md
#      for why stacking copies was dropped)
#   4. time STEPS steps from each bed.csv (in.timed) on 1 and 2 ranks, REPEATS times each,
#      with /usr/bin/time -v on every rank for the peak resident memory
#   5. print the table (fastest of the repeats)
#
# usage: run_liggghts.sh [WORKDIR]          (default /work/bench_dem_settle; data stay out of git)
# environment knobs (defaults in brackets):
#   SIZES ["10000 100000"]   beds poured and settled here
#   BIG [tile]               tile: build the 900k bed from the 1e5 one; none: skip it
#   STEPS [2000]  REPEATS [2]  RANKS ["1 2"]
#   RUNS_BIG ["1:$REPEATS 2:$REPEATS"]   ranks:repeats for the 900k bed
#   FORCE [0]                1: redo settled beds and timings that are already there
#   RETIME [0]               1: redo the timings only (the beds stay; run_side_by_side.sh)
set -euo pipefail

HERE=$(cd "$(dirname "$0")" && pwd)
W=${1:-/work/bench_dem_settle}
PY=/usr/bin/python3
TOOLS=$HERE/bed_tools.py
SIZES=${SIZES:-"10000 100000"}
BIG=${BIG:-tile}
STEPS=${STEPS:-2000}
REPEATS=${REPEATS:-2}
RANKS=${RANKS:-"1 2"}
RUNS_BIG=${RUNS_BIG:-"1:$REPEATS 2:$REPEATS"}
FORCE=${FORCE:-0}
RETIME=${RETIME:-0}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$W"
RESULTS=$W/results.tsv

log() { echo "[$(date +%H:%M:%S)] $*"; }

# ---- 1. LIGGGHTS -------------------------------------------------------------------------
if ! command -v liggghts >/dev/null; then
  log "installing liggghts from Debian"
  apt-get update -qq && apt-get install -y liggghts
fi
{
  echo "package: liggghts $(dpkg-query -W -f '${Version}' liggghts)"
  echo "banner:  $(cd "$W" && liggghts -log none -h </dev/null 2>&1 | head -1)"
  echo "mpi:     $(mpirun --version 2>&1 | head -1)"
  echo "cpu:     $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
} | tee "$W/versions.txt"

# geometry: L = 0.1 (N/1e5)^(1/3) m, box height 1.8 L, insertion from 0.3 L up to the lid
geom() {
  $PY -c "
N=$1; L=0.1*(N/1e5)**(1/3)
print(f'L={L:.10g} H={1.8*L:.10g} ZLO={0.3*L:.10g}')"
}

# ---- 2. pour and settle ------------------------------------------------------------------
settle() {
  local N=$1 D=$W/n$1
  mkdir -p "$D"
  if [[ -s $D/bed.csv && $FORCE != 1 ]]; then log "n$N: settled bed exists"; return; fi
  eval "$(geom "$N")"
  echo "L=$L H=$H" > "$D/geom.env"
  log "n$N: pour and settle (L=$L m, H=$H m)"
  # NB: '-screen none' makes fix insert/pack segfault in this build (Region::reset_random
  # prints to a null screen), so the screen goes to a file.
  (cd "$D" && /usr/bin/time -v -o settle.time liggghts -in "$HERE/in.settle" \
    -var N "$N" -var L "$L" -var H "$H" -var ZLO "$ZLO" -var SEED 32452867 \
    -var OUT bed_settled.dump -var CHUNK 5000 -var TMIN 0.25 -var TMAX 0.8 -var KETOL 2e-10 \
    -log log.settle -screen settle.screen)
  $PY "$TOOLS" dump2csv "$D/bed_settled.dump" "$D/bed.csv"
  $PY "$TOOLS" stats "$D/bed.csv" "$L" "$H" > "$D/stats.json"
  rm -f "$D/bed.data"
  log "n$N: $(grep SETTLED "$D/log.settle" | tail -1)"
}

# ---- 3. tiled ~1e6 bed -------------------------------------------------------------------
big_bed() {
  local S=$W/n100000 D=$W/n900000
  mkdir -p "$D"
  if [[ -s $D/bed.csv && $FORCE != 1 ]]; then log "n900000: bed exists"; return; fi
  log "n900000: tile the settled 1e5 bed 3 x 3 side by side"
  local Lb
  Lb=$($PY "$TOOLS" tile "$S/bed.csv" "$D/bed.csv" 3 3 1 0.1)
  # same box height as the 1e5 bed: the bed is no deeper
  echo "L=$Lb H=0.18" > "$D/geom.env"
  $PY "$TOOLS" stats "$D/bed.csv" "$Lb" 0.18 > "$D/stats.json"
  rm -f "$D/bed.data"
}

# ---- 4. timed runs -----------------------------------------------------------------------
timed() {
  local N=$1 np=$2 rep=$3 D=$W/n$1
  local R=$D/timed_np${np}_rep${rep}
  if [[ -s $R/log.timed && $FORCE != 1 && $RETIME != 1 ]] && grep -q "Loop time" "$R/log.timed"; then
    log "n$N np$np rep$rep: done before"
  else
    # shellcheck disable=SC1091
    source "$D/geom.env"
    [[ -s $D/bed.data ]] || $PY "$TOOLS" csv2data "$D/bed.csv" "$D/bed.data" "$L" "$H"
    rm -rf "$R"; mkdir -p "$R"
    log "n$N np$np rep$rep: $STEPS timed steps"
    if [[ $np == 1 ]]; then
      (cd "$R" && /usr/bin/time -v -o time.rank0 liggghts -in "$HERE/in.timed" -var DATA ../bed.data \
        -var PX 1 -var PY 1 -var STEPS "$STEPS" -log log.timed -screen screen.txt)
    else
      # split horizontally: np x 1 x 1 (x is cut, never z); one /usr/bin/time per rank
      (cd "$R" && mpirun -np "$np" --oversubscribe sh -c \
        'exec /usr/bin/time -v -o time.rank$OMPI_COMM_WORLD_RANK "$@"' sh \
        liggghts -in "$HERE/in.timed" -var DATA ../bed.data -var PX "$np" -var PY 1 \
        -var STEPS "$STEPS" -log log.timed -screen screen.txt)
    fi
  fi
  local loop rss_sum rss_max
  loop=$($PY "$TOOLS" loglast "$R/log.timed" | $PY -c "import json,sys; print(json.load(sys.stdin)['loop_time'])")
  rss_sum=$(awk '/Maximum resident/ {s+=$6} END {print s}' "$R"/time.rank*)
  rss_max=$(awk '/Maximum resident/ {if ($6>m) m=$6} END {print m}' "$R"/time.rank*)
  printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\n" "$N" "$np" "$rep" "$STEPS" "$loop" "$rss_sum" "$rss_max" >> "$RESULTS.new"
  log "n$N np$np rep$rep: loop $loop s, RSS $rss_sum kB"
}

for N in $SIZES; do settle "$N"; done
[[ $BIG == tile ]] && big_bed

printf "N\tranks\trep\tsteps\tloop_s\trss_kb_sum\trss_kb_max\n" > "$RESULTS.new"
for N in $SIZES; do
  for np in $RANKS; do for rep in $(seq 1 "$REPEATS"); do timed "$N" "$np" "$rep"; done; done
done
if [[ $BIG == tile ]]; then
  for spec in $RUNS_BIG; do
    for rep in $(seq 1 "${spec#*:}"); do timed 900000 "${spec%%:*}" "$rep"; done
  done
fi
mv "$RESULTS.new" "$RESULTS"

# ---- 5. table ----------------------------------------------------------------------------
$PY "$TOOLS" table "$W" | tee "$W/table.md"
