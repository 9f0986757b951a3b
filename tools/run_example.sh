#!/usr/bin/env bash
# The default case end to end: set-up, build, run on 1 or 2 MPI ranks, draw its pictures (tools/plot_*.py),
# say where the output is.
#   tools/run_example.sh [options file] [extra tsunagi options]
# Default: the Tsuji et al. (1993) jet bed (examples/tsuji1993_jet.opts), 1 s of it.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
. "$root/tools/mpi_env.sh"
case_file=${1:-$root/examples/tsuji1993_jet.opts}
shift || true
cd "$root"
# Ranks: TSUNAGI_RANKS, or the cores idle now (1 or 2). A rank waiting for another spins, so
# on a core another job holds two ranks cost several times the CPU of one (benchmarks/
# README.md, "A busy core"). Idle = the share of CPU time not used over half a second.
idle_cores() {
  local a b
  read -r -a a < <(grep '^cpu ' /proc/stat)
  sleep 0.5
  read -r -a b < <(grep '^cpu ' /proc/stat)
  local total=0 i
  for i in 1 2 3 4 5 6 7 8; do total=$(( total + b[i] - a[i] )); done
  local idle=$(( b[4] - a[4] + b[5] - a[5] ))
  echo $(( (idle * $(nproc) + total / 2) / (total > 0 ? total : 1) ))
}
ranks=${TSUNAGI_RANKS:-$(idle_cores)}
(( ranks > 2 )) && ranks=2
(( ranks < 1 )) && ranks=1
extra=()
if [[ $(basename "$case_file") == tsuji1993_jet.opts && $# -eq 0 ]]; then
  # A short default run; on 2 ranks the bed is cut down the middle so both carry particles.
  extra=(-end_time 1)
fi
echo "tsunagi: running on $ranks MPI rank(s) (TSUNAGI_RANKS=N to choose)"
mpiexec -n "$ranks" "$root/build/app/tsunagi" -options_file "$case_file" "${extra[@]}" "$@"
out=$(awk '$1 == "-output_dir" {print $2}' "$case_file" | tail -1)
case $(basename "$case_file") in
  cavity.opts)
    /usr/bin/python3 "$root/tools/plot_cavity.py" "$root/$out" 2>/dev/null &&
      echo "Centre-line profiles against Ghia et al. (1982): $root/$out/centrelines.png" || true ;;
  *)
    if ls "$root/$out"/particles_*.h5 >/dev/null 2>&1; then
      /usr/bin/python3 "$root/tools/plot_bed.py" "$root/$out" --skip 0.3 &&
        echo "Pictures: $root/$out/snapshots.png (particles), $root/$out/pressure_drop.png" || true
      if ls "$root/$out"/fields_*.h5 >/dev/null 2>&1; then
        /usr/bin/python3 "$root/tools/bubbles.py" "$root/$out" --skip 0.3 >/dev/null &&
          echo "Bubbles: $root/$out/bubbles.json, bubbles.png, pressure_spectrum.png, circulation.png" || true
      fi
    fi
    if grep -q '^-heat true' "$root/$out/case.opts" 2>/dev/null; then
      /usr/bin/python3 "$root/tools/plot_heat.py" "$root/$out" >/dev/null &&
        /usr/bin/python3 "$root/tools/plot_particles.py" "$root/$out" --field temperature --slice 0.001 >/dev/null &&
        echo "Heating: $root/$out/heating.png, $root/$out/particles_temperature.png" || true
    fi ;;
esac
