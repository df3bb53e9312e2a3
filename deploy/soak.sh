#!/usr/bin/env bash
# Soak test: the real-time pipeline (simulator, estimator, two workers,
# planner; case 1 with the goal moved out of reach, so the robot plans the
# whole time) for MINUTES. Every PERIOD seconds it writes each process's
# resident memory and CPU share to OUT/samples.csv; at the end, per process,
# the RSS slope over the second half of the run (a least-squares line; the
# first half holds the warm-up and the allocators' growth to their working
# set). Fails if a process died or the slope of a deployed role (estimator,
# workers, planner) is above MAX_SLOPE MiB per hour. The simulator is
# reported, not checked: it is the test harness and records every step of
# its episode (latencies, trajectory) for its summary and files.
# Usage: deploy/soak.sh
# Env:   MINUTES (30), PERIOD (10 s), MAX_SLOPE (20 MiB/h), OUT (out/soak),
#        VENDORS (fastdds; or cyclonedds, mixed), SIGMAPLAN_BUILD_DIR (build),
#        SIGMAPLAN_DOMAIN (44).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root="$(pwd)"
build_dir="${SIGMAPLAN_BUILD_DIR:-build}"
minutes="${MINUTES:-30}"
period="${PERIOD:-10}"
max_slope="${MAX_SLOPE:-20}"
out="${OUT:-out/soak}"
vendors="${VENDORS:-fastdds}"
domain="${SIGMAPLAN_DOMAIN:-44}"
case "${out}" in /*) ;; *) out="${root}/${out}" ;; esac

[ -x "${build_dir}/services/nodes/sigmaplan-sim" ] || deploy/build.sh > /dev/null
mkdir -p "${out}"
steps="$(awk -v m="${minutes}" 'BEGIN { printf "%d", m * 60 * 20 + 40 }')"
PIPELINE_BIN="${build_dir}/services/nodes"
PIPELINE_LOGS="${out}"
source deploy/pipeline.sh
pipeline_long_run "${out}" "${steps}"
trap pipeline_stop EXIT
flags=(--config "${out}/pipeline.pbtxt" --domain "${domain}")
pipeline_role "${vendors}" estimator estimator "${flags[@]}"
pipeline_role "${vendors}" w1 predictor "${flags[@]}" --id w1
pipeline_role "${vendors}" w2 predictor "${flags[@]}" --id w2
pipeline_role "${vendors}" planner planner "${flags[@]}"
pipeline_role "${vendors}" sim sim "${flags[@]}" --out-dir "${out}"
echo "soak: ${minutes} min, ${vendors}, samples every ${period} s in ${out}/samples.csv"

ticks="$(getconf CLK_TCK)"
declare -A last_cpu=()
echo "t_s,process,rss_mib,cpu_percent" > "${out}/samples.csv"
start=$(date +%s)
end=$((start + $(awk -v m="${minutes}" 'BEGIN { printf "%d", m * 60 }')))
died=""
while [ "$(date +%s)" -lt "${end}" ]; do
  now=$(($(date +%s) - start))
  for name in estimator w1 w2 planner sim; do
    pid="${PIPELINE_PIDS[${name}]}"
    if ! [ -r "/proc/${pid}/stat" ]; then
      died="${died} ${name}"
      continue
    fi
    rss_kib="$(awk '/^VmRSS:/ { print $2 }' "/proc/${pid}/status")"
    # utime + stime (fields 14 and 15, after the command in parentheses).
    cpu="$(sed 's/^.*) //' "/proc/${pid}/stat" | awk '{ print $12 + $13 }')"
    share=""
    if [ -n "${last_cpu[${name}]:-}" ]; then
      share="$(awk -v a="${last_cpu[${name}]}" -v b="${cpu}" -v t="${ticks}" -v p="${period}" \
        'BEGIN { printf "%.1f", 100 * (b - a) / t / p }')"
    fi
    last_cpu[${name}]="${cpu}"
    echo "${now},${name},$(awk -v k="${rss_kib}" 'BEGIN { printf "%.2f", k / 1024 }'),${share}" \
      >> "${out}/samples.csv"
  done
  [ -n "${died}" ] && break
  sleep "${period}"
done
if [ -n "${died}" ]; then
  echo "soak: FAIL: process(es)${died} died; logs in ${out}/" >&2
  exit 1
fi
pipeline_stop
trap - EXIT

# Per process: RSS at the start and end, the slope over the second half,
# the mean CPU share.
awk -F, -v half="$(( (end - start) / 2 ))" -v max="${max_slope}" '
  NR == 1 { next }
  {
    p = $2
    if (!(p in first)) first[p] = $3
    last[p] = $3
    if ($4 != "") { cpu[p] += $4; nc[p]++ }
    if ($1 >= half) { n[p]++; sx[p] += $1; sy[p] += $3; sxx[p] += $1 * $1; sxy[p] += $1 * $3 }
  }
  END {
    printf "| process | RSS start / end [MiB] | slope, second half [MiB/h] | CPU [%% of a core] |\n"
    printf "|---|---:|---:|---:|\n"
    bad = 0
    for (p in first) {
      d = n[p] * sxx[p] - sx[p] * sx[p]
      slope = (n[p] > 1 && d > 0) ? 3600 * (n[p] * sxy[p] - sx[p] * sy[p]) / d : 0
      printf "| %s | %.1f / %.1f | %+.1f | %.1f |\n", p, first[p], last[p], slope, nc[p] ? cpu[p] / nc[p] : 0
      if (p != "sim" && slope > max) { bad = 1; printf "soak: FAIL: %s grows %.1f MiB/h (limit %s)\n", p, slope, max > "/dev/stderr" }
    }
    exit bad
  }' "${out}/samples.csv" | tee "${out}/summary.md"
rc="${PIPESTATUS[0]}"
[ "${rc}" -eq 0 ] && echo "soak: PASS (RSS slopes within ${max_slope} MiB/h)"
exit "${rc}"
