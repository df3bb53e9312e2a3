#!/usr/bin/env bash
# Builds sigmaplan and runs the whole test suite, then fuzzes (deploy/fuzz.sh).
# Usage: deploy/test.sh [extra cmake configure args...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"

deploy/build.sh "$@"
if ! ctest --test-dir "${build_dir}" --output-on-failure -j2; then
  echo "sigmaplan tests: FAILED" >&2
  exit 1
fi
# The fuzz harnesses under libFuzzer, SIGMAPLAN_FUZZ_SECONDS (10) each
# (clang; build-fuzz). 0 skips them.
fuzz_seconds="${SIGMAPLAN_FUZZ_SECONDS:-10}"
if [ "${fuzz_seconds}" != 0 ] && ! deploy/fuzz.sh "${fuzz_seconds}"; then
  echo "sigmaplan tests: FAILED (fuzzing)" >&2
  exit 1
fi
echo "sigmaplan tests: PASSED"
