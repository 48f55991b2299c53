#!/usr/bin/env bash
# Builds the program and the tests a second time with AddressSanitizer and
# UndefinedBehaviorSanitizer (gcc, -O1 -g, never -DNDEBUG) into build-asan/
# and runs the CTest suite under them, all but the tests labelled "slow".
# Any sanitizer report fails the test that triggered it (abort_on_error /
# halt_on_error), so a green run is a clean run. Leak false positives from the uninstrumented Debian Simbody are
# suppressed by tests/sanitizers/lsan.supp, and its one piece of undefined behaviour
# by tests/sanitizers/ubsan.supp (each entry justified there).
#   usage: scripts/run-sanitized-tests.sh      (after scripts/setup.sh)
#   env:   FLEXFOLD_ASAN_BUILD_DIR (default build-asan), FLEXFOLD_JOBS,
#          FLEXFOLD_CTEST_ARGS (extra ctest arguments, e.g. "-R PlateModel"),
#          FLEXFOLD_ASAN_ALL=1 (also the tests labelled slow: about an hour)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${FLEXFOLD_ASAN_BUILD_DIR:-$here/build-asan}
JOBS=${FLEXFOLD_JOBS:-$(nproc)}
CXX_BIN=${FLEXFOLD_ASAN_CXX:-g++}

echo "=================================================================="
echo "== flexfold: test suite under AddressSanitizer + UBSan ($CXX_BIN)"
echo "=================================================================="
start=$(date +%s)

mkdir -p "$BUILD_DIR"
# Debug build type so that no NDEBUG can sneak in; -O1 keeps it fast enough.
cmake -S "$here" -B "$BUILD_DIR" \
  -DCMAKE_CXX_COMPILER="$CXX_BIN" \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DFLEXFOLD_SANITIZE=ON -DFLEXFOLD_BUILD_BENCH=OFF -DFLEXFOLD_BUILD_FUZZ=OFF \
  ${FLEXFOLD_ASAN_CMAKE_ARGS:-} >"$BUILD_DIR/configure.log" 2>&1 \
  || { cat "$BUILD_DIR/configure.log"; exit 1; }
# Only what the suite runs: the program and the test executables (target
# flexfold_tests; no examples, no benchmarks), the render tests included
# (cheap, and the renderer's C interface to OSMesa is worth checking).
cmake --build "$BUILD_DIR" -j "$JOBS" --target flexfold_tests
built=$(date +%s)

supp="$here/tests/sanitizers"
# verify_asan_link_order=0: the InstalledPackageConsumer test builds a plain
# (uninstrumented) program against the installed, instrumented library, so
# the ASan runtime is not first in its library list; every other program
# links the runtime first anyway.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:verify_asan_link_order=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
# Tests labelled "slow" in tests/CMakeLists.txt (long physics runs, 8-10x
# slower under ASan) are left out: they run in the normal build. Every other
# test runs (see docs/robustness.md). FLEXFOLD_ASAN_ALL=1 runs them too.
# Tests labelled "memory" measure resident memory, which under ASan holds its
# quarantine of freed blocks, and the one labelled "external" drives Simbody's
# viewer process: they run in the normal build only.
label_args=(-LE 'slow|memory|external')
[ "${FLEXFOLD_ASAN_ALL:-0}" = 1 ] && label_args=()
set +e
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" "${label_args[@]}" ${FLEXFOLD_CTEST_ARGS:-}
rc=$?
set -e
end=$(date +%s)
if [ $rc -eq 0 ]; then verdict="CLEAN"; else verdict="FAILED (ctest exit $rc)"; fi
echo "== sanitizer run: $verdict; build $((built - start)) s, tests $((end - built)) s (wall)"
echo "== CPU time (user, system) of this shell and of its children:"; times
exit $rc
