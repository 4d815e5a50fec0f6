#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Installs the Debian 12 packages FIBER builds and runs with. Idempotent:
# does nothing when every package is already installed.
set -euo pipefail
PKGS=(lammps liblammps-dev python3-lammps libeigen3-dev libopenmpi-dev openmpi-bin
      cmake g++ make libgtest-dev python3-numpy python3-matplotlib dpkg-dev xz-utils)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" != 0 ]; then
    echo "FIBER setup: missing packages ${missing[*]}; run as root or install them." >&2
    exit 1
  fi
  echo "FIBER setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
