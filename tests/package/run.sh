#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Package test: install fsd from BUILD_DIR into a fresh prefix, then against it
#  - build and run tests/package (COMPONENTS core models io planning) with a trap prefix
#    first on CMAKE_PREFIX_PATH whose Ceres, OpenCV and NLopt configs stop CMake: the
#    config must not search for them;
#  - check that the trap works: asking for perception, vision or control hits the trap
#    of Ceres, OpenCV or NLopt (each alone in its own trap prefix);
#  - build and run the umbrella test (find_package(fsd), fsd::fsd) and examples/consumer;
#  - check that an unknown component fails with a message listing the available ones;
#  - run the installed apps from a moved install with the checkout hidden: their data
#    (fsd.dbc, the tracks, the shipped configuration) comes from the install's share/fsd.
#   tests/package/run.sh BUILD_DIR
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$(cd "$1" && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

cmake --install "$BUILD" --prefix "$WORK/prefix" >/dev/null
echo "package: installed to $WORK/prefix"

# make_trap DIR PACKAGE...: a prefix whose <PACKAGE>Config.cmake fails naming itself.
make_trap() {
  local dir="$1"; shift
  for pkg in "$@"; do
    mkdir -p "$dir/lib/cmake/$pkg"
    printf 'message(FATAL_ERROR "TRAP: %s was searched for")\n' "$pkg" >"$dir/lib/cmake/$pkg/${pkg}Config.cmake"
  done
}
make_trap "$WORK/trap-all" Ceres OpenCV NLopt

configure() {  # configure SOURCE BUILD PREFIX_PATH [ARGS...]
  local src="$1" bin="$2" prefixes="$3"; shift 3
  cmake -S "$src" -B "$bin" -G Ninja -DCMAKE_PREFIX_PATH="$prefixes" "$@" >"$bin.log" 2>&1
}

if ! configure "$ROOT/tests/package" "$WORK/build-package" "$WORK/trap-all;$WORK/prefix"; then
  echo "package: FAIL - COMPONENTS core models io planning did not configure with Ceres/OpenCV/NLopt trapped:" >&2
  cat "$WORK/build-package.log" >&2; exit 1
fi
cmake --build "$WORK/build-package" >/dev/null
"$WORK/build-package/package_test"
echo "package: core, models, io and planning configured without searching for Ceres, OpenCV or NLopt"

for probe in perception:Ceres vision:OpenCV control:NLopt; do
  component="${probe%%:*}" pkg="${probe##*:}"
  make_trap "$WORK/trap-$pkg" "$pkg"
  if configure "$ROOT/tests/package/probe" "$WORK/build-probe-$component" "$WORK/trap-$pkg;$WORK/prefix" \
        -DFSD_PROBE_COMPONENTS="$component"; then
    echo "package: FAIL - COMPONENTS $component configured without searching for $pkg (is the trap broken?)" >&2
    exit 1
  fi
  if ! grep -q "TRAP: $pkg was searched for" "$WORK/build-probe-$component.log"; then
    echo "package: FAIL - COMPONENTS $component failed, but not at the $pkg trap:" >&2
    cat "$WORK/build-probe-$component.log" >&2; exit 1
  fi
  echo "package: COMPONENTS $component searches for $pkg (the trap catches it)"
done

for project in tests/package/umbrella examples/consumer; do
  name="$(basename "$project")"
  configure "$ROOT/$project" "$WORK/build-$name" "$WORK/prefix" || { cat "$WORK/build-$name.log" >&2; exit 1; }
  cmake --build "$WORK/build-$name" >/dev/null
done
"$WORK/build-umbrella/umbrella_test"
"$WORK/build-consumer/consumer"

if configure "$ROOT/tests/package/bad_component" "$WORK/build-bad" "$WORK/prefix"; then
  echo "package: FAIL - unknown component was accepted" >&2; exit 1
fi
if ! tr -s " \n" "  " <"$WORK/build-bad.log" | grep -q "unknown or unbuilt component .warp_drive.. Available components: core, models, io"; then
  echo "package: FAIL - unknown component message does not list the components:" >&2
  cat "$WORK/build-bad.log" >&2; exit 1
fi
echo "package: unknown component rejected with the list of available ones"

# The installed apps find their data (fsd.dbc, the cone model, the tracks, the shipped
# configuration) in the install's share/fsd, never in the source or build tree: the install
# is moved away from its configured prefix (which is removed), and the apps run from an
# empty folder without FSD_DATA_DIR, with the checkout (and its build tree) hidden behind an
# empty bind mount in a private mount namespace of their own (unshare -m; nothing outside
# that namespace sees the mount). Where the machine allows no mount namespace the checkout
# stays in place and the message says so.
MOVED="$WORK/moved"
cp -a "$WORK/prefix" "$MOVED"
rm -rf "$WORK/prefix"
for app in fsd-sim fsd-car; do
  [ -x "$MOVED/bin/$app" ] || { echo "package: FAIL - $app was not installed (build with FSD_BUILD_APPS=ON)" >&2; exit 1; }
done
mkdir -p "$WORK/run" "$WORK/empty"
cat >"$WORK/apps.sh" <<APPS
set -euo pipefail
cd "$WORK/run"
unset FSD_DATA_DIR
"$MOVED/bin/fsd-sim" --laps 1 --quiet >"$WORK/run/sim.log"
test -s "$WORK/run/out/summary.json"
# --record finds the shipped fsd.dbc and copies it into the recording.
"$MOVED/bin/fsd-sim" --mission acceleration --record "$WORK/run/rec" --out "$WORK/run/accel" --quiet >>"$WORK/run/sim.log"
cmp "$WORK/run/rec/fsd.dbc" "$MOVED/share/fsd/data/can/fsd.dbc"
"$MOVED/bin/fsd-car" --check-config "$MOVED/share/fsd/config/fsd-car.yaml" >"$WORK/run/car.log"
APPS
hidden="the checkout hidden"
if unshare -m --propagation private true 2>/dev/null; then
  unshare -m --propagation private bash -c "mount --bind '$WORK/empty' '$ROOT' && [ -z \"\$(ls -A '$ROOT')\" ] && bash '$WORK/apps.sh'"
else
  hidden="the checkout in place (no private mount namespace here)"
  bash "$WORK/apps.sh"
fi
grep -q ": ok" "$WORK/run/car.log" || { echo "package: FAIL - fsd-car --check-config:" >&2; cat "$WORK/run/car.log" >&2; exit 1; }
echo "package: the moved install ran fsd-sim --laps 1, fsd-sim --record and fsd-car --check-config with its own data ($hidden)"
echo "package: ok"
