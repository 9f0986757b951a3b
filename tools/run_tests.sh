#!/usr/bin/env bash
# The whole test suite: set-up, build, then every CTest test (unit, MPI at 1/2/3 ranks,
# regression cases, a brief fixed-seed fuzz run). Long validations, benchmarks and long fuzz
# runs are separate (see README and tests/fuzz/README.md).
#   tools/run_tests.sh              the suite, in build/
#   tools/run_tests.sh --sanitize   the unit, MPI and short regression tests built with
#                                   AddressSanitizer + UndefinedBehaviorSanitizer, in build-sanitize/
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/setup.sh"
. "$root/tools/mpi_env.sh"
if [ "${1:-}" != "--sanitize" ]; then
  ctest --test-dir "$root/build" --output-on-failure -j2 --timeout 900
  exit
fi
build=$root/build-sanitize
log=$build/build.log
mkdir -p "$build"
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
launcher=""
command -v ccache > /dev/null && launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo $launcher \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  > "$log" 2>&1 || { cat "$log"; exit 1; }
cmake --build "$build" -j2 >> "$log" 2>&1 || { tail -50 "$log"; exit 1; }
# Open MPI and PETSc keep allocations to the end by design: leaks are not checked (a leak
# in the project's own code shows in its unit tests under valgrind instead). A sanitizer
# report ends the run with status 1 and its stack trace in the test's output.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The tests that take under 20 s in a Release build (a few times that here).
short="^(unit|mpi_np[123]|fluid_coupling_np[12]|options_doc|standalone|bad_input|output_files|output_mpi"
short+="|xdmf_check|taylor_green|poiseuille|poiseuille_implicit|duct|mpi_cavity|averages|gas_heat|les_heat"
short+="|low_mach|low_mach_bed|wall_heat_patches|dem_agglomerates|dem_conduction|dem_linear_friction"
short+="|dem_source_count|coupled_bed_height|coupled_drying|coupled_packed_bed|coupled_packed_heating"
short+="|coupled_settling)$"
ctest --test-dir "$build" --output-on-failure -j2 --timeout 1800 -R "$short"
