#!/usr/bin/env bash
# Package test: install fsd from BUILD_DIR into a fresh prefix, then against it
#  - build and run tests/package (COMPONENTS core models io planning) with a trap prefix
#    first on CMAKE_PREFIX_PATH whose Ceres, OpenCV and NLopt configs stop CMake: the
#    config must not search for them;
#  - check that the trap works: asking for perception, vision or control hits the trap
#    of Ceres, OpenCV or NLopt (each alone in its own trap prefix);
#  - build and run the umbrella test (find_package(fsd), fsd::fsd) and examples/consumer;
#  - check that an unknown component fails with a message listing the available ones.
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
echo "package: ok"
