#!/bin/bash
# Issue 7's trade-off benchmark: tools/tradeoff.py on its two reference cases.
#   jet  the Tsuji et al. (1993) jet bed of examples/tsuji1993_jet.opts (2400 spheres of
#        4 mm), with a reference modulus of 5e8 Pa (100 times the example's 5e6, whose
#        stiffness is then the knob's 0.01) and the DEM steps per gas step chosen from the
#        limits (-coupling_interval 0), so that a softer contact lengthens the DEM step;
#   bed  the uniform-inflow 3D bubbling bed of benchmarks/tradeoff/bubbling_bed_3d.opts
#        (20,100 spheres of 1.5 mm, reference modulus 5e7 Pa).
#   bed_glass  the same bed with the modulus of glass, 6e10 Pa: issue 7's reference at the
#        real spring constant, its stiffness knob a fraction of that (0.001: about the bed's
#        5e7). About 10 h of CPU for the reference: its runs checkpoint every 0.05 s and a
#        stopped one resumes when the script is run again (tradeoff.py --checkpoint-every).
#        Into WORKDIR/bed_glass; knobs KNOBS_GLASS, combinations COMBINE_GLASS.
#   bed_glass_steady  the same glass reference and knobs, from a common state at steady
#        state instead of from the initial packing: the bed is first run to 3 s at 1/1000 of
#        glass (6e7 Pa, 18 minutes on 2 ranks; WORKDIR/bed_glass_steady_spinup), then every run
#        starts from that checkpoint with its own modulus (tradeoff.py --start-from) and is
#        measured over 3.4-5 s (0.4 s, more than a bubble period, to forget the common start).
#        The glass reference's settling, which the measurement does not use, is not paid:
#        3.4 h of CPU (1.7 h on 2 ranks) instead of 10 or more. Into WORKDIR/bed_glass_steady; knobs KNOBS_GLASS,
#        combinations COMBINE_GLASS_STEADY (with a noise floor: 1/1000 with a tighter
#        pressure tolerance, the same bed but for round-off that chaos then amplifies).
# The jet bed runs 3 s of simulated time, averaged from 1 s; the bubbling bed 7 s, averaged
# from 3 s (its height is still rising until about 3 s: a window from 1 s measured a
# transient, benchmarks/README.md). One knob at a time (KNOBS_JET, KNOBS_BED below, or from
# the environment). Runs already complete in WORKDIR are kept, so
# the sweep can be extended. The tables (tradeoff.md, .csv) and plots (tradeoff.png) are in
# WORKDIR/jet and WORKDIR/bed.
#
# usage: benchmarks/tradeoff/run.sh [WORKDIR]     (default /work/bench_tradeoff)
# environment: CASES ["jet bed"], RANKS [1], JOBS [1] (runs at a time), END_TIME [3],
#              AVERAGE_FROM [1] (the jet's), END_TIME_BED [7], AVERAGE_FROM_BED [3],
#              KNOBS_JET, KNOBS_BED (space-separated NAME=v1,v2 items),
#              COMBINE_BED (combinations, separated by ';', each space-separated NAME=v), TSUNAGI,
#              KNOBS_GLASS, COMBINE_GLASS
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
W=${1:-/work/bench_tradeoff}
CASES=${CASES:-"jet bed"}
RANKS=${RANKS:-1}
END_TIME=${END_TIME:-3}
AVERAGE_FROM=${AVERAGE_FROM:-1}
END_TIME_BED=${END_TIME_BED:-7}
AVERAGE_FROM_BED=${AVERAGE_FROM_BED:-3}
TSUNAGI=${TSUNAGI:-$ROOT/build/app/tsunagi}
KNOBS_JET=${KNOBS_JET:-"stiffness=0.1,0.01,0.001 grid=0.67,1.5 interval=20,100 rtol=1e-6,1e-4 projection=pcm,gaussian"}
KNOBS_BED=${KNOBS_BED:-"seed=2 stiffness=0.1,0.01,0.001 rtol=1e-4"}
COMBINE_BED=${COMBINE_BED:-"stiffness=0.01 cfl=0.9;stiffness=0.001 cfl=0.9"}
KNOBS_GLASS=${KNOBS_GLASS:-"stiffness=0.001,0.0001"}
COMBINE_GLASS=${COMBINE_GLASS:-"stiffness=0.001 cfl=0.9;stiffness=0.0001 cfl=0.9"}
COMBINE_GLASS_STEADY=${COMBINE_GLASS_STEADY:-"stiffness=0.001 rtol=1e-9;stiffness=0.0001 cfl=0.9;stiffness=0.001 cfl=0.9"}
JOBS=${JOBS:-1}
# shellcheck disable=SC1091
. "$ROOT/tools/mpi_env.sh"
knob_args() { for k in $1; do printf -- '--knob=%s\n' "$k"; done; }
combine_args() { local IFS=';'; for c in $1; do printf -- '--combine=%s\n' "$c"; done; }
for c in $CASES; do
  case $c in
    jet)
      mapfile -t knobs < <(knob_args "$KNOBS_JET")
      /usr/bin/python3 "$ROOT/tools/tradeoff.py" "$ROOT/examples/tsuji1993_jet.opts" --work "$W/jet" \
        --end-time "$END_TIME" --average-from "$AVERAGE_FROM" --ranks "$RANKS" --jobs "$JOBS" --tsunagi "$TSUNAGI" \
        --option "-dem_young 5e8" --option "-coupling_interval 0" --option "-output_every 0.02" \
        --title "Tsuji (1993) jet bed, 2400 particles: speed against accuracy" "${knobs[@]}" ;;
    bed)
      mapfile -t knobs < <(knob_args "$KNOBS_BED"; combine_args "$COMBINE_BED")
      /usr/bin/python3 "$ROOT/tools/tradeoff.py" "$HERE/bubbling_bed_3d.opts" --work "$W/bed" \
        --end-time "$END_TIME_BED" --average-from "$AVERAGE_FROM_BED" --ranks "$RANKS" --jobs "$JOBS" \
        --tsunagi "$TSUNAGI" \
        --option "-output_every 0.02" \
        --title "3D bubbling bed, 20,100 particles: speed against accuracy" "${knobs[@]}" ;;
    bed_glass)
      mapfile -t knobs < <(knob_args "$KNOBS_GLASS"; combine_args "$COMBINE_GLASS")
      /usr/bin/python3 "$ROOT/tools/tradeoff.py" "$HERE/bubbling_bed_3d.opts" --work "$W/bed_glass" \
        --end-time "$END_TIME_BED" --average-from "$AVERAGE_FROM_BED" --ranks "$RANKS" --jobs "$JOBS" \
        --tsunagi "$TSUNAGI" --checkpoint-every 0.05 \
        --option "-dem_young 6e10" --option "-output_every 0.02" \
        --title "3D bubbling bed of glass (E = 60 GPa), 20,100 particles: speed against accuracy" "${knobs[@]}" ;;
    bed_glass_steady)
      spinup="$W/bed_glass_steady_spinup"
      if ! grep -qs '"status": "completed"' "$spinup/summary.json"; then
        mpiexec -n "$RANKS" --oversubscribe "$TSUNAGI" -options_file "$HERE/bubbling_bed_3d.opts" -dem_young 6e7 \
          -end_time 3 -output_every 0.5 -checkpoint_every 1 -output_dir "$spinup" -quiet
      fi
      start=$(find "$spinup" -name 'checkpoint_*.h5' | sort | tail -n 1)
      mapfile -t knobs < <(knob_args "$KNOBS_GLASS"; combine_args "$COMBINE_GLASS_STEADY")
      /usr/bin/python3 "$ROOT/tools/tradeoff.py" "$HERE/bubbling_bed_3d.opts" --work "$W/bed_glass_steady" \
        --start-from "$start" --end-time 5 --average-from 3.4 --ranks "$RANKS" --jobs "$JOBS" \
        --tsunagi "$TSUNAGI" --checkpoint-every 0.1 \
        --option "-dem_young 6e10" --option "-output_every 0.02" \
        --title "3D bubbling bed of glass (E = 60 GPa), 20,100 particles, from a common state at 3 s" "${knobs[@]}" ;;
    *) echo "unknown case $c (jet, bed, bed_glass, bed_glass_steady)"; exit 2 ;;
  esac
done
