#!/usr/bin/env bash
# Bootstraps, configures (Release) and builds sigmaplan.
# Usage: deploy/build.sh [extra cmake configure args...]
# Env:   SIGMAPLAN_BUILD_DIR (default: build, relative to the repo root)
#        SIGMAPLAN_JOBS      (default: 2)
#        SIGMAPLAN_MARCH     (default: x86-64-v4 where this CPU has AVX-512,
#                            else x86-64-v3 where it has AVX2, else empty =
#                            portable) the -march of the build. The batched
#                            rollouts vectorise with AVX2 and run about 1.6x
#                            faster again with AVX-512 (README, "Building");
#                            results are the same bits either way.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"

deploy/bootstrap.sh
if [ -z "${SIGMAPLAN_MARCH+set}" ]; then
  SIGMAPLAN_MARCH=""
  has() { grep -qw "$1" /proc/cpuinfo 2>/dev/null; }
  if has avx2 && has fma; then
    SIGMAPLAN_MARCH=x86-64-v3
    if has avx512f && has avx512bw && has avx512cd && has avx512dq && has avx512vl; then
      SIGMAPLAN_MARCH=x86-64-v4
    fi
  fi
fi
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release \
  -DSIGMAPLAN_MARCH="${SIGMAPLAN_MARCH}" "$@"
cmake --build "${build_dir}" -j"${SIGMAPLAN_JOBS:-2}"
