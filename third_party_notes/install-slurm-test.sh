#!/usr/bin/env bash
# Installs the Debian 12 packages the Slurm array test (tests/slurm) needs:
# a single-node Slurm (slurmctld, slurmd, client commands) and munge.
# Idempotent; run as root (or through sudo). Called from .ci/run.
set -euo pipefail

packages=(
  slurm-wlm slurmctld slurmd slurm-client munge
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
