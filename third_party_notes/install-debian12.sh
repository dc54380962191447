#!/usr/bin/env bash
# Installs every Debian 12 package jcsweep needs to build, test and run.
# Idempotent; run as root (or through sudo). Used by README.md and .ci/run.
set -euo pipefail

packages=(
  build-essential cmake ninja-build git pkg-config
  # Used by CMakeLists.txt when present: rebuilds of unchanged files are cache hits.
  ccache
  libeigen3-dev libceres-dev libsundials-dev libopencv-dev libtbb-dev
  libcli11-dev libtomlplusplus-dev libgtest-dev libgmock-dev libbenchmark-dev
  # tests/sweep/gate_test reads a committed gzip report.
  zlib1g-dev
  # The Slurm array test (tests/slurm) starts a single-node Slurm of its own.
  slurm-wlm slurmctld slurmd slurm-client munge
  # The fuzz targets (tests/fuzz, `cmake --preset fuzz`): Clang, its libFuzzer
  # and sanitizer runtimes, and the OpenMP that SUNDIALS' CMake config asks of it.
  clang libclang-rt-14-dev libomp-14-dev
  # The format test (tests/format/check_format.sh, against .clang-format).
  clang-format
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
