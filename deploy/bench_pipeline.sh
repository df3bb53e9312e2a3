#!/usr/bin/env bash
# Benchmark of the real-time pipeline on this host: case 1 (or, with
# PIPELINE_CASE=hospital, case 2) for 60 s at 20 Hz (1200 steps) with two
# predictor workers, for M = 500 and M = 2000.
# Per M it reports detection -> cmd_vel latency p50/p99, missed periods and
# control rate (from the simulator), and where the planner's time went: a
# shard's round trip to a worker, the worker's compute time, the transport
# share (round trip minus compute) and the in-process evaluation of the same
# shard, all measured in the same run (planner's "timings" log line).
# Then the same scenario in one process (sigmaplan-episode) for comparison.
# Each M runs once per vendor configuration (deploy/pipeline.sh: fastdds,
# cyclonedds, mixed) and security setting, one after the other in the same
# invocation; CPU is the user + system time of the estimator, the workers
# and the planner over the run.
# Usage: deploy/bench_pipeline.sh [M...]   (default: 500 2000)
# Env: OUT (default out/bench_pipeline), SECONDS_PER_RUN (default 60),
#      PIPELINE_CASE (case1, the default, or hospital),
#      VENDOR_CONFIGS (default "fastdds"; e.g. "fastdds cyclonedds mixed"),
#      SECURITY (default "off"; "off on" also runs every process with DDS
#      Security: a keystore in OUT/keystore, deploy/security/),
#      SIGMAPLAN_BUILD_DIR, SIGMAPLAN_DOMAIN (default 43).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root="$(pwd)"
build_dir="${SIGMAPLAN_BUILD_DIR:-build}"
out="${OUT:-out/bench_pipeline}"
case "${out}" in /*) ;; *) out="${root}/${out}" ;; esac
seconds="${SECONDS_PER_RUN:-60}"
domain="${SIGMAPLAN_DOMAIN:-43}"
read -r -a vendor_configs <<< "${VENDOR_CONFIGS:-fastdds}"
read -r -a security_settings <<< "${SECURITY:-off}"
samples=("$@")
[ ${#samples[@]} -eq 0 ] && samples=(500 2000)
steps=$((seconds * 20))

deploy/build.sh > /dev/null
mkdir -p "${out}"
PIPELINE_BIN="${build_dir}/services/nodes"
PIPELINE_LOGS="${out}"
source deploy/pipeline.sh
trap pipeline_stop EXIT

if [[ " ${security_settings[*]} " == *" on "* ]]; then
  rm -rf "${out}/keystore"
  deploy/security/make_keystore.sh "${out}/keystore" --domain "${domain}" --workers w1,w2 \
    > "${out}/keystore.log"
fi
# cpu_seconds PID...: their user + system time so far [s].
cpu_seconds() {
  local ticks=0 pid stat
  for pid in "$@"; do
    stat="$(cat "/proc/${pid}/stat" 2> /dev/null)" || continue
    stat="${stat##*) }"  # the fields after the command name
    read -r -a f <<< "${stat}"
    ticks=$((ticks + f[11] + f[12]))  # utime, stime: fields 14 and 15
  done
  awk -v t="${ticks}" -v hz="$(getconf CLK_TCK)" 'BEGIN { printf "%.1f", t / hz }'
}

table="${out}/summary.md"
{
  echo "| vendors | security | M | CPU [s] | latency p50 / p99 [ms] | missed periods | control rate | iteration p50 / p99 [ms] | shard round trip p50 [ms] | transport p50 / p99 [ms] | worker / local [us per sample] | in-process iteration [ms] |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
} > "${table}"
for security in "${security_settings[@]}"; do
case "${security}" in
  on) export ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE="${out}/keystore" ;;
  off) unset ROS_SECURITY_ENABLE ROS_SECURITY_KEYSTORE ;;
  *) echo "bench: SECURITY: 'on' or 'off', not '${security}'" >&2; exit 2 ;;
esac
for vendors in "${vendor_configs[@]}"; do
for m in "${samples[@]}"; do
  run="${out}/${vendors}_m${m}"
  [ "${security}" = on ] && run="${out}/${vendors}_secure_m${m}"
  mkdir -p "${run}"
  pipeline_long_run "${run}" "${steps}" -e "s/^\( *\)samples: [0-9]*/\1samples: ${m}/"
  cfg="${run}/pipeline.pbtxt"
  echo "bench: ${vendors}, security ${security}, M = ${m}, ${seconds} s real time (logs in ${run}/)"
  PIPELINE_LOGS="${run}"
  flags=(--config "${cfg}" --domain "${domain}")
  pipeline_role "${vendors}" estimator estimator "${flags[@]}"
  pipeline_role "${vendors}" w1 predictor "${flags[@]}" --id w1
  pipeline_role "${vendors}" w2 predictor "${flags[@]}" --id w2
  pipeline_role "${vendors}" planner planner "${flags[@]}"
  sim_status=0
  "${PIPELINE_BIN}/sigmaplan-sim" "${flags[@]}" --backend "$(pipeline_backend "${vendors}" sim)" \
    --out-dir "${run}" \
    2> "${run}/sim.log" > "${run}/summary.txt" || sim_status=$?
  if ! pipeline_check "bench: " "${sim_status}"; then
    echo "bench: failed; logs in ${run}/" >&2
    exit 1
  fi
  cpu="$(cpu_seconds "${PIPELINE_PIDS[@]}")"
  pipeline_stop
  cat "${run}/summary.txt"
  timings="$(grep -h " timings " "${run}/planner.log")"
  echo "planner: ${timings#* timings }"
  # The same scenario in one process, 70 steps: iteration time without DDS.
  sed -i "s/^episode_steps: .*/episode_steps: 70/" "${run}/scenario.pbtxt"
  "${build_dir}/services/tools/sigmaplan-episode" --scenario "${run}/scenario.pbtxt" --seed 1 \
    --quiet > "${run}/episode.txt"
  inproc="$(grep -m1 "planner ms/iteration" "${run}/episode.txt" | sed 's/.*: *//')"
  echo "in-process: ${inproc}"
  get() { echo "${timings}" | tr ' ' '\n' | grep "^$1=" | cut -d= -f2; }
  lat="$(grep -m1 "^detection->cmd_vel" "${run}/summary.txt" | sed 's/.*p99 //; s/ ms.*//')"
  missed="$(grep -m1 "^missed periods" "${run}/summary.txt" | sed 's/.*: *//; s/ .*//')"
  rate="$(grep -m1 "^control rate" "${run}/summary.txt" | sed 's/.*: *//; s/ (.*//')"
  rt="$(get shard_round_trip_ms | cut -d/ -f1)"
  echo "| ${vendors} | ${security} | ${m} | ${cpu} | ${lat} | ${missed} of ${steps} | ${rate} | $(get iteration_ms | sed 's#/# / #') | ${rt} | $(get transport_ms | sed 's#/# / #') | $(get worker_us_per_sample | cut -d/ -f1) / $(get local_us_per_sample | cut -d/ -f1) | ${inproc} |" >> "${table}"
done
done
done
trap - EXIT
echo
cat "${table}"
