#!/usr/bin/env bash
# Builds sigmaplan, runs one case-1 episode with the proposed planner and
# writes its CSVs and plots.
# Env: OUT (default: out/demo, relative to the repo root), SIGMAPLAN_BUILD_DIR.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"
out_dir="${OUT:-out/demo}"

mkdir -p "${out_dir}"
echo "demo: building (log: ${out_dir}/build.log)"
if ! deploy/build.sh > "${out_dir}/build.log" 2>&1; then
  tail -n 30 "${out_dir}/build.log" >&2
  echo "demo: build failed, see ${out_dir}/build.log" >&2
  exit 1
fi
"${build_dir}/services/tools/sigmaplan-sim" \
  --scenario deploy/config/case1_paper.pbtxt \
  --variant ecut-aware --seed 1 \
  --out-dir "${out_dir}" --plots

echo "demo: outputs in ${out_dir}/"
find "${out_dir}" -name '*.png' -print | sort | sed 's/^/  /'
