#!/usr/bin/env bash
# Installs fsd's build dependencies from Debian/Ubuntu packages. Idempotent:
# packages already present are skipped, and apt is not touched if nothing is missing.
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libceres-dev libnlopt-cxx-dev libopencv-dev
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev ccache
)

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
