#!/usr/bin/env bash
# Installs the Debian packages aerobpm needs (idempotent, non-interactive) and builds it in Release.
# Usage: scripts/setup.sh [build-dir [target ...]]   (default: build, every target)
#   AEROBPM_EXTRA_PACKAGES: more Debian packages a build needs (the clang builds: scripts/fuzz.sh, scripts/test.sh),
#     or a test (slurm-wlm munge for tests/parallel/slurm_test.sh: not installed by default, docs/cluster.md)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
shift $(( $# > 0 ? 1 : 0 ))
targets=("$@")

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libnlopt-dev libnlopt-cxx-dev libpagmo-dev libhdf5-dev hdf5-tools catch2 libopenmpi-dev openmpi-bin
  libtomlplusplus-dev libcli11-dev nettle-dev libspdlog-dev libfmt-dev libbenchmark-dev
  python3-matplotlib python3-numpy python3-h5py python3-dev pybind11-dev python3-pytest python3-scipy
  ${AEROBPM_EXTRA_PACKAGES:-}
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release ${AEROBPM_CMAKE_ARGS:-}
if ((${#targets[@]})); then
  cmake --build "$build" -j"$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build" -j"$(nproc)"
fi
