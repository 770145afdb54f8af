#!/usr/bin/env bash
# Sanitizer build of the file parsers, their unit tests under AddressSanitizer +
# UndefinedBehaviorSanitizer, and a bounded libFuzzer run of every parser the project owns.
#   bash scripts/fuzz.sh            5 s per target (what CI runs)
#   bash scripts/fuzz.sh 600        10 minutes per target (a longer hunt)
# Inputs that crash are written to build-fuzz/crashes/; the committed seeds are in
# native/fuzz/corpus/<target>/ and are never modified (new inputs go to build-fuzz/corpus/).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-5}"
CMAKE=/usr/bin/cmake
$CMAKE -S native/fuzz -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
       -DCMAKE_CXX_COMPILER=clang++ > build-fuzz.log 2>&1 || { cat build-fuzz.log; exit 1; }
$CMAKE --build build-fuzz -j "$(nproc)" >> build-fuzz.log 2>&1 || { tail -40 build-fuzz.log; exit 1; }

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "[fuzz] parser unit tests under ASan + UBSan"
./build-fuzz/parser_tests_asan --gtest_brief=1

mkdir -p build-fuzz/crashes
status=0
for target in off obj ply stl skeleton_json; do
  work="build-fuzz/corpus/$target"
  mkdir -p "$work"
  echo "[fuzz] fuzz_$target for ${SECONDS_PER_TARGET} s"
  if ! ./build-fuzz/fuzz_$target -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -malloc_limit_mb=1024 \
       -timeout=10 -print_final_stats=0 -artifact_prefix="build-fuzz/crashes/${target}_" \
       "$work" "native/fuzz/corpus/$target" > "build-fuzz/fuzz_$target.log" 2>&1; then
    echo "[fuzz] fuzz_$target FAILED; see build-fuzz/fuzz_$target.log and build-fuzz/crashes/"
    tail -30 "build-fuzz/fuzz_$target.log"
    status=1
  else
    grep -E "^#[0-9]+.*DONE|Done [0-9]+ runs" "build-fuzz/fuzz_$target.log" | tail -1 || true
  fi
done
exit $status
