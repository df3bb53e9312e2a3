#!/usr/bin/env bash
# Real time; while the pipeline runs, a peer floods it with a global plan of
# 300 000 poses (~22 MB) and batches of 100 000 detections (~6 MB) every
# 500 ms. Every process lives, the robot keeps its rate and reaches the
# goal, the planner's and the estimator's peak memory stay under a ceiling,
# and where the planner reads with Fast DDS the plans are refused by size
# before they are deserialised (rejected_malformed:plan). Cyclone DDS
# delivers samples up to msgs::kMaxAnySampleBytes (64 MiB): the planner
# takes such a plan's last pose.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${CONFIG_RT}" w1
(
  sleep 2
  rc=0
  bounded 120 "${BUILD_DIR}/tests/integration/flood" --config "${CONFIG_RT}" --domain "${DOMAIN}" \
    --backend "$(backend_of tracker)" --seconds 8 \
    > "${PIPELINE_LOGS}/flood.out" 2>&1 || rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/flood.rc"
) &
flooder=$!
run_sim "${CONFIG_RT}" "${out}"
wait "${flooder}"
cat "${PIPELINE_LOGS}/flood.out"
[ "$(cat "${PIPELINE_LOGS}/flood.rc")" = 0 ] || fail "the flood tool failed"
# Peak resident memory [MiB] of a process of the pipeline, which must still run.
peak_mib() {
  local pid="${PIPELINE_PIDS[$1]}"
  kill -0 "${pid}" 2> /dev/null || fail "$1 is not running"
  awk '/^VmHWM:/ { printf "%d", $2 / 1024 }' "/proc/${pid}/status"
}
ceiling=200
for name in planner estimator w1; do
  peak="$(peak_mib "${name}")"
  echo "${name}: peak RSS ${peak} MiB"
  [ "${peak}" -le "${ceiling}" ] || fail "${name} peaked at ${peak} MiB > ${ceiling} MiB"
done
if [ "$(backend_of planner)" = fastdds ]; then
  grep -q "^planner rejected_malformed:plan: [1-9]" "${PIPELINE_LOGS}/flood.out" ||
    fail "the planner did not count the oversized plans"
fi
# Detections are best effort: a batch of ~90 UDP fragments is rarely
# delivered whole on loopback, so what the estimator counted is only shown.
grep "^estimator " "${PIPELINE_LOGS}/flood.out" || echo "estimator: no oversized batch arrived whole"
rate="$(field "control rate" "${out}/summary.txt" | cut -d' ' -f1)"
awk -v r="${rate}" 'BEGIN { exit !(r >= 18.0) }' || fail "control rate ${rate} Hz < 18 Hz"
grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "goal not reached"
echo "PASS: flood survived; peaks under ${ceiling} MiB; control rate ${rate} Hz; goal reached"
