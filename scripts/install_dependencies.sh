#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the Debian packages CGAL_tubes needs, only those that are missing.
# Idempotent: when everything is present it only runs dpkg-query and exits.
set -euo pipefail
packages=(build-essential cmake libcgal-dev libeigen3-dev libboost-dev catch2 libgmp-dev libmpfr-dev
          libpugixml-dev zlib1g-dev libtbb-dev libhdf5-dev
          libnifti2-dev libteem-dev
          clang-14 libclang-rt-14-dev) # clang: the sanitizer step of CI (its unit compiles in 2/3 of gcc's time)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all ${#packages[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -eq 0 ]; then
  echo "install_dependencies: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install_dependencies: missing packages: ${missing[*]}" >&2
  echo "run: sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
