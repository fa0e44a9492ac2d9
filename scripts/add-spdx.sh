#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Puts the SPDX licence line on every tracked source file of the repository that lacks
# it. Idempotent: a file whose first three lines hold a comment line
# `SPDX-License-Identifier: ...` is left as it is.
#   scripts/add-spdx.sh           add the line where it is missing
#   scripts/add-spdx.sh --check   change nothing; list the files without it, exit 1 if any
# Which files: C++ sources and headers (`// SPDX...` as line 1), CMake files, shell and
# Python scripts (`# SPDX...`, after the `#!` line where there is one). Data (tracks,
# DBCs, logs, models), docs, JSON and YAML configs are not touched.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
LICENSE_ID="MIT"

mode=add
case "${1:-}" in
  "") ;;
  --check) mode=check ;;
  *) echo "usage: scripts/add-spdx.sh [--check]" >&2; exit 2 ;;
esac

# Prints the comment prefix for a path, or nothing when the file is not a source file.
comment_prefix() {
  case "$1" in
    data/*|*/testdata/*) ;;
    *.hpp|*.cpp|*.h|*.cpp.in|*.hpp.in) echo "//" ;;
    CMakeLists.txt|*/CMakeLists.txt|*.cmake|*.cmake.in|*.sh|*.py|scripts/fsd|.ci/run) echo "#" ;;
  esac
}

has_spdx() { head -n 3 "$1" | grep -qE "^(//|#) SPDX-License-Identifier: "; }

missing=0
while IFS= read -r -d '' f; do
  [ -f "$f" ] || continue
  prefix="$(comment_prefix "$f")"
  [ -n "$prefix" ] || continue
  has_spdx "$f" && continue
  missing=$((missing + 1))
  if [ "$mode" = check ]; then
    echo "no SPDX-License-Identifier line: $f"
    continue
  fi
  line="$prefix SPDX-License-Identifier: $LICENSE_ID"
  tmp="$(mktemp)"
  if head -n 1 "$f" | grep -q '^#!'; then
    { head -n 1 "$f"; echo "$line"; tail -n +2 "$f"; } >"$tmp"
  else
    { echo "$line"; cat "$f"; } >"$tmp"
  fi
  chmod --reference="$f" "$tmp"
  mv "$tmp" "$f"
done < <(git ls-files -z)

if [ "$mode" = check ]; then
  if [ "$missing" -gt 0 ]; then
    echo "spdx: $missing file(s) without the licence line; run scripts/add-spdx.sh" >&2
    exit 1
  fi
  echo "spdx: every source file carries SPDX-License-Identifier"
else
  echo "spdx: added the licence line to $missing file(s)"
fi
