#!/usr/bin/env bash
# format_check.sh: every tracked C++ file must be as clang-format (.clang-format, 100
# columns) writes it. Exit 1 names each file that differs.
# usage: tools/format_check.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cc' '*.h')
command -v clang-format >/dev/null || { echo "format_check: clang-format not installed" >&2; exit 1; }
bad=0
for f in "${files[@]}"; do
  [[ -f "$f" ]] || { echo "format_check: $f is listed but missing" >&2; bad=1; continue; }
  if [[ ${1:-} == --fix ]]; then
    clang-format -i "$f"
  elif ! clang-format "$f" | cmp -s - "$f"; then
    echo "format_check: $f is not clang-formatted (tools/format_check.sh --fix)" >&2
    bad=1
  fi
done
exit $bad
