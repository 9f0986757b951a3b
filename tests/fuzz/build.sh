#!/usr/bin/env bash
# Builds the in-process libFuzzer harnesses with clang++ (address + undefined-behaviour
# sanitizers) into build-fuzz/ (or $1). Needs clang and libclang-rt-14-dev (tools/setup.sh
# installs them). Each harness is compiled together with the plain C++ sources it tests; none
# needs PETSc or MPI. A build takes a few seconds, so it is always done anew.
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
  [particle_csv]="src/dem/sources.cpp"
)
for name in "${!sources[@]}"; do
  harness=$root/tests/fuzz/fuzz_$name.cpp
  files=("$harness")
  for s in ${sources[$name]}; do files+=("$root/$s"); done
  echo "fuzz build: fuzz_$name"
  "$cxx" "${flags[@]}" "${files[@]}" -o "$out/fuzz_$name"
done
