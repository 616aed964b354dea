#!/usr/bin/env bash
# fuzz.sh: builds the libFuzzer harnesses of tests/fuzz/ with clang (ASan + UBSan) into their
# own build directory and fuzzes for SECONDS in all (default 600): two thirds to
# magfilt_scene_fuzz (scene JSON, --set, validation, compile), one third to
# magfilt_request_fuzz (a CreateJob request in the wire format, the daemon's submission
# checks). Each corpus grows in BUILD/corpus-NAME and is kept between runs; a crash, a hang
# (> 10 s on one input) or an input using > 2 GB leaves BUILD/artifacts/{crash,timeout,oom}-*
# and exits 1. Reproduce one with: BUILD/bin/magfilt_scene_fuzz BUILD/artifacts/crash-...
# usage: tools/fuzz.sh [SECONDS]        long run, all seeds and the kept corpus
#        tools/fuzz.sh --ci [SECONDS]   CI: fresh corpus, at most SECONDS (default 60)
# env: MAGFILT_FUZZ_BUILD_DIR (default build-fuzz), MAGFILT_FUZZ_JOBS (parallel fuzzers, 1),
#      CMAKE_CXX_COMPILER_LAUNCHER (e.g. ccache) for the clang build.
set -euo pipefail
cd "$(dirname "$0")/.."
ci=0
if [[ ${1:-} == --ci ]]; then ci=1; shift; fi
seconds=${1:-$([[ $ci == 1 ]] && echo 60 || echo 600)}
build=${MAGFILT_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${MAGFILT_FUZZ_JOBS:-1}

command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not installed (packages clang, libclang-rt-14-dev)" >&2; exit 77; }
echo 'int main(){}' | clang++ -x c++ -fsanitize=fuzzer-no-link,address -o /dev/null - 2>/dev/null ||
  { echo "fuzz.sh: clang cannot link the sanitizers (package libclang-rt-14-dev)" >&2; exit 77; }

launcher=()
[[ -n ${CMAKE_CXX_COMPILER_LAUNCHER:-} ]] && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$CMAKE_CXX_COMPILER_LAUNCHER")
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
  -DMAGFILT_FUZZ=ON "${launcher[@]}" >/dev/null
ninja -C "$build" magfilt_scene_fuzz magfilt_request_fuzz

# seeds: every scene of the repository, and two with --set arguments after NUL bytes
seed=$build/seed
rm -rf "$seed" && mkdir -p "$seed"
for f in scenes/*.json scenes/*/scene.json tests/e2e/e2e_scene.json; do
  cp "$f" "$seed/$(echo "$f" | tr / _)"
done
printf '%s\0%s\0%s' "$(cat scenes/quickstart.json)" process.pressure_pa=2e4 particles.seed=7 \
  >"$seed/quickstart-sets"
printf '%s\0%s' "$(cat scenes/two-particle-collision.json)" particles.explicit.1.z_m=1e-4 \
  >"$seed/explicit-set"

# dictionary: the scene's field and enum names as JSON strings, and awkward numbers
dict=$build/scene.dict
{
  grep -oE '^\s*(repeated\s+)?[A-Za-z0-9]+\s+[a-z_0-9]+\s*=' proto/magfilt/v1/scene.proto |
    awk '{print $(NF-1)}' | sort -u | sed 's/.*/"\\"&\\""/'
  grep -oE '^\s*[A-Z][A-Z_0-9]+\s*=' proto/magfilt/v1/scene.proto | awk '{print $1}' | sort -u |
    sed 's/.*/"\\"&\\""/'
  printf '%s\n' '"1e308"' '"-0"' '"NaN"' '"\"Infinity\""' '"\"-Infinity\""' '"\"NaN\""' \
    '"1e-300"' '"4.9e-324"' '"2147483648"' '"\x00"' '"="' '"."' '"[]"' '"{}"' '"null"' \
    '"\\uD800"' '"particles.explicit.0.z_m="' '"\xff"'
} >"$dict"

# the same scenes as binary CreateJob requests
rseed=$build/seed-request
rm -rf "$rseed" && mkdir -p "$rseed"
"$build/bin/magfilt_request_fuzz" --write-seeds "$rseed" "$seed"/*.json

mkdir -p "$build/artifacts"
status=0
# fuzz NAME SECONDS SEED_DIR
fuzz() {
  local corpus=$build/corpus-$1
  [[ $ci == 1 ]] && rm -rf "$corpus"
  mkdir -p "$corpus"
  local flags=(-max_total_time="$2" -timeout=10 -rss_limit_mb=2048 -max_len=65536
               -error_exitcode=1 -timeout_exitcode=1 -print_final_stats=1
               -artifact_prefix="$build/artifacts/")
  [[ $1 == scene ]] && flags+=(-dict="$dict")
  if [[ $jobs -gt 1 ]]; then flags+=(-jobs="$jobs" -workers="$jobs"); fi
  echo "== fuzz $1: $2 s, corpus $corpus, seeds $3"
  "$build/bin/magfilt_$1_fuzz" "${flags[@]}" "$corpus" "$3" || status=1
}
fuzz scene $((seconds * 2 / 3)) "$seed"
fuzz request $((seconds - seconds * 2 / 3)) "$rseed"
exit $status
