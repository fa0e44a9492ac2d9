#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# colcon test: a workspace whose src/ holds this repository (as a team would clone it)
# and tests/colcon/fsd_colcon_consumer; `colcon build` builds fsd's libraries into the
# install space, then the consumer against it; the consumer's program must pass.
#   tests/colcon/run.sh [WORKSPACE]   (default build/colcon-ws; build/ is kept for ccache
#                                      and incremental rebuilds, install/ is made anew)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
WS="${1:-$ROOT/build/colcon-ws}"
mkdir -p "$WS"
WS="$(cd "$WS" && pwd)"  # absolute: the script changes into it
# FSD_COLCON_CMAKE_ARGS: more CMake arguments for both packages (e.g. a compiler launcher).
read -r -a extra_args <<<"${FSD_COLCON_CMAKE_ARGS:-}"

"$ROOT/scripts/install-deps.sh" colcon

# package.xml and CMakeLists.txt must name the same version.
cmake_version="$(sed -n 's/^project(fsd VERSION \([0-9.]*\).*/\1/p' "$ROOT/CMakeLists.txt")"
xml_version="$(sed -n 's:.*<version>\(.*\)</version>.*:\1:p' "$ROOT/package.xml")"
if [ -z "$cmake_version" ] || [ "$cmake_version" != "$xml_version" ]; then
  echo "colcon: FAIL - package.xml version '$xml_version' != CMakeLists.txt version '$cmake_version'" >&2
  exit 1
fi

mkdir -p "$WS/src"
rm -rf "$WS/install" "$WS/log" "$WS/src/fsd" "$WS/src/fsd_colcon_consumer"
ln -s "$ROOT" "$WS/src/fsd"
ln -s "$ROOT/tests/colcon/fsd_colcon_consumer" "$WS/src/fsd_colcon_consumer"
cd "$WS"

listing="$(colcon list)"
echo "$listing"
for expected in "fsd	src/fsd	(ros.cmake)" "fsd_colcon_consumer	src/fsd_colcon_consumer	(ros.cmake)"; do
  grep -qF "$expected" <<<"$listing" || { echo "colcon: FAIL - colcon list lacks '$expected'" >&2; exit 1; }
done
[ "$(wc -l <<<"$listing")" -eq 2 ] || { echo "colcon: FAIL - colcon found other packages too" >&2; exit 1; }

# fsd's libraries only (no tests, benchmarks, apps): what a team's workspace builds.
colcon build --event-handlers console_cohesion+ --parallel-workers 1 \
  --cmake-args -G Ninja -DCMAKE_BUILD_TYPE=Release \
               -DFSD_BUILD_TESTS=OFF -DFSD_BUILD_BENCHMARKS=OFF -DFSD_BUILD_APPS=OFF "${extra_args[@]}" \
  2>&1 | tail -n 40
[ -f "$WS/install/fsd/lib/cmake/fsd/fsdConfig.cmake" ] || { echo "colcon: FAIL - fsd not installed" >&2; exit 1; }
[ -x "$WS/install/fsd_colcon_consumer/bin/fsd_colcon_consumer" ] || { echo "colcon: FAIL - consumer not built" >&2; exit 1; }

# As a team would run it: in a shell that sourced the workspace (colcon's setup scripts
# read unset variables, so no -u).
bash -c "set -e; source '$WS/install/setup.bash'; fsd_colcon_consumer"
echo "colcon: ok"
