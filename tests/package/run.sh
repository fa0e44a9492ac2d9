#!/usr/bin/env bash
# Package test: install fsd from BUILD_DIR into a fresh prefix, then build and run
# tests/package and examples/consumer against it, and check that an unknown
# component fails with a message listing the available ones.
#   tests/package/run.sh BUILD_DIR
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$(cd "$1" && pwd)"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

cmake --install "$BUILD" --prefix "$WORK/prefix" >/dev/null
echo "package: installed to $WORK/prefix"

for project in tests/package examples/consumer; do
  cmake -S "$ROOT/$project" -B "$WORK/build-$(basename $project)" -G Ninja \
        -DCMAKE_PREFIX_PATH="$WORK/prefix" >/dev/null
  cmake --build "$WORK/build-$(basename $project)" >/dev/null
done
"$WORK/build-package/package_test"
"$WORK/build-package/umbrella_test"
"$WORK/build-consumer/consumer"

if cmake -S "$ROOT/tests/package/bad_component" -B "$WORK/build-bad" \
        -DCMAKE_PREFIX_PATH="$WORK/prefix" >"$WORK/bad.log" 2>&1; then
  echo "package: FAIL - unknown component was accepted" >&2; exit 1
fi
if ! tr -s " \n" "  " <"$WORK/bad.log" | grep -q "unknown or unbuilt component .warp_drive.. Available components: core, models, io"; then
  echo "package: FAIL - unknown component message does not list the components:" >&2
  cat "$WORK/bad.log" >&2; exit 1
fi
echo "package: unknown component rejected with the list of available ones"
echo "package: ok"
