#!/usr/bin/env bash
# Builds sigmaplan, runs one case-1 episode with the proposed planner and
# writes its CSVs and plots.
# Env: OUT (default: out/demo, relative to the repo root), SIGMAPLAN_BUILD_DIR.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"
out_dir="${OUT:-out/demo}"

deploy/build.sh
"${build_dir}/services/sigmaplan-sim" \
  --scenario deploy/config/case1_paper.pbtxt \
  --variant ecut-aware --seed 1 \
  --out-dir "${out_dir}" --plots

echo "demo: outputs in ${out_dir}/"
find "${out_dir}" -name '*.png' -print | sort | sed 's/^/  /'
