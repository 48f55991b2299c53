#!/usr/bin/env bash
# Sets everything up (packages, build) and runs the whole test suite via CTest.
# A test that needs an external program (ccx, ffmpeg) fails here rather than
# skips when the program is missing (FLEXFOLD_REQUIRE_TOOLS=1, read by
# tests/support/TestSupport.h), and any test CTest reports as skipped fails
# the run, so the README's CalculiX and video claims cannot pass untested.
# A developer without the tools runs ctest directly: the tests skip with the
# reason printed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/setup.sh"
BUILD_DIR=${FLEXFOLD_BUILD_DIR:-$here/build}
export FLEXFOLD_REQUIRE_TOOLS=1
log="$BUILD_DIR/ctest-run-tests.log"
set +e
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "${FLEXFOLD_JOBS:-$(nproc)}" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
set -e
if grep -q '\*\*\*Skipped' "$log"; then
  echo "== run-tests: skipped tests count as failures here (a required tool is missing):"
  grep '\*\*\*Skipped' "$log"
  rc=1
fi
exit "$rc"
