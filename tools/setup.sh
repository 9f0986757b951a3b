#!/usr/bin/env bash
# Installs the Debian 12 packages Tsunagi needs (only those missing), then configures and
# builds into build/. Safe to run again: the second time it only rebuilds what changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
packages="cmake g++ make pkg-config petsc-dev libopenmpi-dev openmpi-bin libhdf5-openmpi-dev
          libeigen3-dev libyaml-dev catch2 python3-numpy python3-h5py python3-matplotlib
          clang libclang-rt-14-dev"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "tsunagi setup: installing$missing"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing
fi
mkdir -p "$root/build"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release > "$root/build/setup.log" 2>&1 ||
  { cat "$root/build/setup.log"; exit 1; }
cmake --build "$root/build" -j"$(nproc)" >> "$root/build/setup.log" 2>&1 ||
  { tail -50 "$root/build/setup.log"; exit 1; }
echo "tsunagi setup: built $root/build/app/tsunagi"
