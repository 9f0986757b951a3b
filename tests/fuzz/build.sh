#!/usr/bin/env bash
# Builds the in-process libFuzzer harnesses with clang++ (address + undefined-behaviour
# sanitizers) into build-fuzz/ (or $1). Needs clang and libclang-rt-14-dev (tools/setup.sh
# installs them). Each harness is compiled together with the plain C++ sources it tests and
# the libraries those link (pkg-config names): the particle-file checks format numbers with
# core/options.cpp, and the checkpoint checks share their file with the HDF5 reader, so those
# two link PETSc (and HDF5), though neither harness calls it. A build takes a few seconds, so
# it is always done anew.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=${1:-$root/build-fuzz}
cxx=${CXX_FUZZ:-clang++}
command -v "$cxx" > /dev/null || { echo "fuzz build: $cxx not found; run tools/setup.sh" >&2; exit 1; }
mkdir -p "$out"
flags=(-std=c++17 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
       -fno-sanitize-recover=undefined -I"$root/src")
# harness name -> the project sources it links
declare -A sources=(
  [expression]="src/core/expression.cpp"
  [particle_csv]="src/dem/sources.cpp src/dem/particle_file_checks.cpp src/core/options.cpp"
  [options_files]="src/core/options_files.cpp src/core/options_yaml.cpp"
  [checkpoint_checks]="src/core/checkpoint_verify.cpp src/core/checkpoint_case.cpp"
)
# harness name -> the pkg-config packages those sources need
declare -A packages=(
  [particle_csv]="PETSc mpi"
  [options_files]="yaml-0.1"
  [checkpoint_checks]="PETSc hdf5-openmpi"
)
for name in "${!sources[@]}"; do
  harness=$root/tests/fuzz/fuzz_$name.cpp
  files=("$harness")
  for s in ${sources[$name]}; do files+=("$root/$s"); done
  libs=()
  if [[ -n "${packages[$name]:-}" ]]; then
    found=$(pkg-config --cflags --libs ${packages[$name]}) ||
      { echo "fuzz build: pkg-config ${packages[$name]} failed; run tools/setup.sh" >&2; exit 1; }
    read -r -a libs <<< "$found"
  fi
  echo "fuzz build: fuzz_$name"
  "$cxx" "${flags[@]}" "${files[@]}" "${libs[@]}" -o "$out/fuzz_$name"
done
