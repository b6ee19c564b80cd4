#!/usr/bin/env bash
# Everything CI checks (README command 2, after tools/setup.sh), in two builds and a fuzz run:
#   build/           Release, warnings as errors, benchmarks built; every test
#   build-sanitize/  clang, AddressSanitizer and UndefinedBehaviorSanitizer, warnings as errors, no
#                    benchmarks; every test again, and the five libFuzzer harnesses of fuzz/
#                    (COLDGAS_FUZZ: the libraries they link carry the fuzzer's coverage too, so
#                    they are compiled once for both, fuzz/instrument.cmake). A Debug build
#                    (assertions on) compiled -O1 -g1: the optimisation ASan is meant for, line
#                    tables for its reports, and much quicker to compile than -O2 -g on CI's 2 cores.
#                    The harnesses run side by side, reproducibly (seed 1: every committed seed,
#                    fuzz/corpus/ and fuzz/grown/, then a fixed number of new executions each,
#                    about 22 s of CPU), so that a failure here is the commit's and replays the
#                    same; COLDGAS_FUZZ_SECONDS=N explores with random seeds for N s instead. Any
#                    finding fails. The tests whose subject is a tools/ script or chromium, not
#                    coldgas's C++, run in build/ only (tests/CMakeLists.txt).
# Stops at the first failure. Each ctest prints its summary; the two are repeated at the end.
# The Release tests run beside the sanitizer build's compile, the fuzz run beside the sanitizer
# tests (below). Each stage prints the seconds since the start and the CPU seconds (user + sys)
# of the processes it waited for. Each GoogleTest suite runs in $shards processes (below), one
# ctest entry each; the closing line counts tests, from the shards' result files. README's
# command 2 has the figures of a fresh clone on a quiet 2-core machine, stage by stage, and what
# the shards, the precompiled headers and the unity batches bought.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${COLDGAS_JOBS:-2}
# Each GoogleTest suite runs in this many processes, whole test suites a process (per 8: a suite of
# many long tests has more, tests/CMakeLists.txt; tests/shard_main.cpp), not one process per test:
# COLDGAS_TEST_SHARDS=0 gives one ctest entry per test again.
shards=${COLDGAS_TEST_SHARDS:-8}

# configure DIR ARGS...: CMake with the Ninja generator (ninja-build): one graph over every
# target, so -j keeps both cores busy across folders. A folder configured before with another
# generator is configured afresh (CMake refuses to switch generators in place).
configure() {
  local dir=$1
  shift
  if [[ -f $dir/CMakeCache.txt ]] && ! grep -qx 'CMAKE_GENERATOR:INTERNAL=Ninja' "$dir/CMakeCache.txt"; then
    rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
  fi
  cmake -S . -B "$dir" -G Ninja "$@"
}

# A ctest leaves a core idle much of the time (tests that wait on a process, a browser, the
# installed-package test's serial build): the next build compiles beside it. Each ctest writes its
# log, printed whole when it ends; a failure still stops the run, after that log is printed.
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT  # a ctest still running when a stage fails
stage() {  # the wall seconds since the start, and the CPU seconds of the processes waited for
  local times_file cpu
  times_file=$(mktemp)
  times >"$times_file"  # a builtin: in this shell, not in a subshell that has waited for nothing
  cpu=$(tail -1 "$times_file" | awk '{ split($1, u, /[ms]/); split($2, s, /[ms]/); printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }')
  rm -f "$times_file"
  echo "-- $1: ${SECONDS} s since the start, ${cpu} s of CPU"
}
finish_ctest() {  # finish_ctest PID LOG: wait for a ctest run in the background, print its log
  local status=0
  wait "$1" || status=$?
  cat "$2"
  return "$status"
}
sanitizer_env=(ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
               UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}")

echo "== Release build (build/)"
configure build -DCMAKE_BUILD_TYPE=Release -DCOLDGAS_WERROR=ON -DCOLDGAS_TEST_SHARDS="$shards"
cmake --build build -j"$jobs"
stage "Release built"
rm -rf build/tests/gtest
ctest --test-dir build --output-on-failure -j"$jobs" >build/ctest.log 2>&1 &
release_ctest=$!

echo "== Sanitizer build (build-sanitize/: the tests and the fuzz harnesses), beside the Release tests"
configure build-sanitize -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DCOLDGAS_WERROR=ON -DCOLDGAS_SANITIZE=ON -DCOLDGAS_FUZZ=ON -DCOLDGAS_BENCHMARKS=OFF \
  -DCOLDGAS_TEST_SHARDS="$shards"
cmake --build build-sanitize -j"$jobs"
stage "sanitizer built"
echo "== Release tests (build/)"
finish_ctest "$release_ctest" build/ctest.log
stage "Release tested"
rm -rf build-sanitize/tests/gtest
env "${sanitizer_env[@]}" ctest --test-dir build-sanitize --output-on-failure -j"$jobs" \
  >build-sanitize/ctest.log 2>&1 &
sanitizer_ctest=$!

echo "== Fuzz run (build-sanitize/), beside the sanitizer tests"
fuzz/run.sh build-sanitize "${COLDGAS_FUZZ_SECONDS:---reproducible}" >build-sanitize/fuzz.log 2>&1 \
  || { cat build-sanitize/fuzz.log; exit 1; }
cat build-sanitize/fuzz.log
stage "fuzzed"
echo "== Sanitizer tests (build-sanitize/)"
finish_ctest "$sanitizer_ctest" build-sanitize/ctest.log
stage "sanitizer tested"

echo "== Summary"
# tests DIR: the number of tests its ctest ran: the entries that are not GoogleTest shards, and
# the GoogleTest tests each shard wrote to its result file (tests/gtest/*.xml, tests/CMakeLists.txt).
# (Any failure has stopped the run before this point, after its ctest log.)
tests() {
  local log=$1/ctest.log entries shards gtests=0 xml
  entries=$(grep -oE 'out of [0-9]+' "$log" | grep -oE '[0-9]+')
  shards=$(grep -cE 'Test +#[0-9]+: test_[a-z_]+\.shard[0-9]+ ' "$log" || true)
  for xml in "$1"/tests/gtest/*.xml; do
    [[ -f $xml ]] && gtests=$(( gtests + $(grep -m1 -oE '<testsuites tests="[0-9]+"' "$xml" | grep -oE '[0-9]+') ))
  done
  echo $(( entries - shards + gtests ))
}
release_tests=$(tests build)
sanitizer_tests=$(tests build-sanitize)
echo "Release:   $(grep -E 'tests passed|tests failed' build/ctest.log) ctest entries, ${release_tests} tests"
echo "Sanitizer: $(grep -E 'tests passed|tests failed' build-sanitize/ctest.log) ctest entries, ${sanitizer_tests} tests"
echo "Fuzz:      $(tail -1 build-sanitize/fuzz.log)"
# One plain closing line over both builds, "N passed, N failed" (tests, not ctest entries), for
# whoever reads only the last line.
failed() { grep -oE '[0-9]+ tests failed' "$1" | grep -oE '^[0-9]+'; }
bad=$(( $(failed build/ctest.log) + $(failed build-sanitize/ctest.log) ))
echo "ctest: $(( release_tests + sanitizer_tests - bad )) passed, ${bad} failed"
