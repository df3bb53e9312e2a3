#!/usr/bin/env bash
# Builds sigmaplan and runs the whole test suite.
# Usage: deploy/test.sh [extra cmake configure args...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"

deploy/build.sh "$@"
if ctest --test-dir "${build_dir}" --output-on-failure -j2; then
  echo "sigmaplan tests: PASSED"
else
  echo "sigmaplan tests: FAILED" >&2
  exit 1
fi
