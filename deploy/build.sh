#!/usr/bin/env bash
# Bootstraps, configures (Release) and builds sigmaplan.
# Usage: deploy/build.sh [extra cmake configure args...]
# Env:   SIGMAPLAN_BUILD_DIR (default: build, relative to the repo root)
#        SIGMAPLAN_JOBS      (default: 2)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"

deploy/bootstrap.sh
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "${build_dir}" -j"${SIGMAPLAN_JOBS:-2}"
