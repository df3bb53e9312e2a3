#!/usr/bin/env bash
# Rollout benchmarks (tests/benchmarks/mppi_bench.cc): ms per MPPI
# iteration of case 1 for M = 500 ... 20000 with 1 and 2 threads, batched
# against the reference path in the same run (ratio), for ecut-aware, mc-20
# and mc-100 (the other variants at M = 500 and 2000), and the batched
# ecut-aware cost per (sample, step, agent) over agents and horizons, and
# case 2 (the hospital) at M = 500, 2000 and 10000 against its reference.
# Writes out/bench_rollouts/{bench.json,summary.md} and prints the summary.
# Usage: deploy/bench_rollouts.sh [google-benchmark filter regex]
#        (default: everything, about 10 minutes on 2 cores; e.g.
#        'Iteration/.*/0/|Scaling' for ecut-aware and the scaling only)
# Env: OUT (default out/bench_rollouts), SIGMAPLAN_BUILD_DIR (default build),
#      REPETITIONS (default 1; more: the summary shows medians, as this VM's
#      timings vary by up to 25 % from run to run).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir="${SIGMAPLAN_BUILD_DIR:-build}"
out="${OUT:-out/bench_rollouts}"
filter="${1:-Iteration|Scaling|Hospital}"
deploy/build.sh > /dev/null
mkdir -p "${out}"
"${build_dir}/tests/benchmarks/sigmaplan_bench" --benchmark_filter="${filter}" \
  --benchmark_repetitions="${REPETITIONS:-1}" \
  --benchmark_out="${out}/bench.json" --benchmark_out_format=json >&2
/usr/bin/python3 deploy/plots/bench_summary.py "${out}/bench.json" > "${out}/summary.md"
cat "${out}/summary.md"
