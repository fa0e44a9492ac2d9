#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs fsd's build dependencies from Debian/Ubuntu packages. Idempotent:
# packages already present are skipped, and apt is not touched if nothing is missing.
#   scripts/install-deps.sh [GROUP...]   GROUP: colcon (colcon with its CMake and ROS
#                                         package support), doxygen, slurm (Slurm and
#                                         munge for the single-node cluster test, tests/slurm)
# CI installs the groups its stages need.
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libceres-dev libnlopt-cxx-dev libopencv-dev
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev libyaml-dev ccache
  libcli11-dev nlohmann-json3-dev
)
for group in "$@"; do
  case "$group" in
    colcon) PACKAGES+=(colcon python3-colcon-cmake python3-colcon-ros python3-colcon-recursive-crawl
                       python3-colcon-bash python3-colcon-parallel-executor python3-colcon-library-path
                       python3-colcon-package-selection python3-colcon-package-information
                       python3-colcon-output python3-colcon-defaults) ;;
    doxygen) PACKAGES+=(doxygen) ;;
    slurm) PACKAGES+=(slurm-wlm munge) ;;
    *) echo "install-deps: unknown group '$group' (known: colcon, doxygen, slurm)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO="sudo"
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
