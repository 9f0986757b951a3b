#!/bin/bash
# dem_settle benchmark, Tsunagi half: the same 2000 steps that run_liggghts.sh times in
# LIGGGHTS, from the same settled beds (WORKDIR/nN/bed.csv, box in WORKDIR/nN/geom.env),
# with the same materials, contact model, walls, skin and time step:
#   Hertz normal with damping from e = 0.9 (Tsuji's form; LIGGGHTS's hertz model damps
#   with the same sqrt(m* k_n) scaling), the total Mindlin spring F = -k_t xi with history
#   (-dem_contact_tangential mindlin_total, LIGGGHTS's tangential history; Tsunagi's default
#   is the incremental form) and a tangential dashpot from the same e (as LIGGGHTS's default
#   tangential_damping on),
#   mu = 0.3, E = 5 MPa, nu = 0.45, rho = 2500 kg/m3, six walls of the particle material (as
#   LIGGGHTS's wall/gran with material type 1), skin 0.4 mm, dt 1e-5 s.
# The figure is Tsunagi's own step timer (summary.json: particles.step_wall_time_s, the
# 2000 steps without set-up and output), as LIGGGHTS's "Loop time" is; peak resident
# memory from /usr/bin/time -v on each rank.
#
# usage: run_tsunagi.sh [WORKDIR]     (default /work/bench_dem_settle; run run_liggghts.sh first)
# environment: SIZES ["10000 100000 800000"] (those with a bed), RANKS ["1 2"], REPEATS [2],
#              STEPS [2000], TSUNAGI [build/app/tsunagi]
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
W=${1:-/work/bench_dem_settle}
TSUNAGI=${TSUNAGI:-$ROOT/build/app/tsunagi}
SIZES=${SIZES:-"10000 100000 800000"}
RANKS=${RANKS:-"1 2"}
REPEATS=${REPEATS:-2}
STEPS=${STEPS:-2000}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
RESULTS=$W/results_tsunagi.tsv
printf "N\tranks\trep\tsteps\tloop_s\tparticle_steps_per_s\trss_kb_sum\n" > "$RESULTS.new"
for N in $SIZES; do
  D=$W/n$N
  [[ -s $D/bed.csv && -s $D/geom.env ]] || { echo "n$N: no bed in $D, skipped"; continue; }
  # shellcheck disable=SC1091
  source "$D/geom.env"
  for np in $RANKS; do
    for rep in $(seq 1 "$REPEATS"); do
      R=$D/tsunagi_np${np}_rep${rep}
      rm -rf "$R"
      mkdir -p "$R"
      args=(-particles -dem_source file -dem_source_file "$D/bed.csv" -dem_source_overlap 0.1
            -dem_domain "0,0,0,$L,$L,$H" -gravity 0,0,-9.81 -dem_density 2500 -dem_young 5e6
            -dem_poisson 0.45 -dem_wall_young 5e6 -dem_wall_poisson 0.45 -dem_restitution 0.9
            -dem_contact_tangential mindlin_total -dem_tangential_restitution 0.9 -dem_friction 0.3
            -dem_skin 0.0004 -dt 1e-5 -max_steps "$STEPS" -end_time 1 -output_every 1
            -dem_processors "$np,1,1" -output_dir "$R/out" -quiet)
      if [[ $np == 1 ]]; then
        /usr/bin/time -v -o "$R/time.rank0" "$TSUNAGI" "${args[@]}" > "$R/stdout.txt" 2>&1
      else
        mpiexec -n "$np" --oversubscribe sh -c 'exec /usr/bin/time -v -o '"$R"'/time.rank$OMPI_COMM_WORLD_RANK "$@"' \
          sh "$TSUNAGI" "${args[@]}" > "$R/stdout.txt" 2>&1
      fi
      loop=$(/usr/bin/python3 -c "import json; print(json.load(open('$R/out/summary.json'))['particles']['step_wall_time_s'])")
      rate=$(/usr/bin/python3 -c "print($N * $STEPS / $loop)")
      rss=$(awk '/Maximum resident/ {s+=$6} END {print s}' "$R"/time.rank*)
      printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\n" "$N" "$np" "$rep" "$STEPS" "$loop" "$rate" "$rss" >> "$RESULTS.new"
      echo "n$N np$np rep$rep: $loop s for $STEPS steps, $(printf %.3g "$rate") particle-steps/s, RSS $rss kB"
    done
  done
done
mv "$RESULTS.new" "$RESULTS"
echo "results: $RESULTS"
