#!/usr/bin/env bash
# format_check.sh: the listed files must be as clang-format (.clang-format, 100 columns)
# writes them. The list grows as files are brought to the style; the rest of the tree is
# reformatted in one commit of its own. Exit 1 names each file that differs.
# usage: tools/format_check.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
files=(
  io/csv.cc io/csv.h io/proto_json.cc io/proto_json.h io/scene_json.cc io/scene_json.h
  io/set_override.cc io/set_override.h io/sha256.cc io/sha256.h
  server/record_columns.cc server/record_columns.h
  client/cli_table.cc core/format.h core/model/scene_spec.cc core/model/scene_spec.h tools/scene_docs.cc
  tests/core/compile_test.cc tests/core/validation_test.cc core/utf8.h core/model/estimate.h
  tests/fuzz/scene_fuzz.cc tests/fuzz/request_fuzz.cc tests/service/hostile_input_test.cc
  tests/service/hostile_requests_test.cc tests/core/utf8_test.cc
  tests/core/particle_estimate_test.cc tests/core/extreme_scales_test.cc
  core/step/checkpoint.cc core/step/checkpoint.h tests/core/checkpoint_test.cc
)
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
