#!/usr/bin/env bash
# Bootstraps, configures (Release) and builds sigmaplan.
# Usage: deploy/build.sh [extra cmake configure args...]
# Env:   SIGMAPLAN_BUILD_DIR (default: build, relative to the repo root)
#        SIGMAPLAN_JOBS      (default: 2)
#        SIGMAPLAN_MARCH     (default: x86-64-v3 where this CPU has AVX2, else
#                            empty = portable) the -march of the build. The
#                            batched rollouts vectorise only with AVX2; results
#                            are the same bits either way.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"

deploy/bootstrap.sh
if [ -z "${SIGMAPLAN_MARCH+set}" ]; then
  SIGMAPLAN_MARCH=""
  if grep -qw avx2 /proc/cpuinfo 2>/dev/null && grep -qw fma /proc/cpuinfo; then
    SIGMAPLAN_MARCH=x86-64-v3
  fi
fi
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release \
  -DSIGMAPLAN_MARCH="${SIGMAPLAN_MARCH}" "$@"
cmake --build "${build_dir}" -j"${SIGMAPLAN_JOBS:-2}"
