#!/usr/bin/env bash
# Large, well-formed samples on a topic that is not the control path must
# not hold up the control path. While the planner plans (its goal out of
# reach), a peer sends it global plans of POSES poses (~11 MB, within the
# type's ceiling, every pose at the goal it already has), a new one
# PERIOD_MS after the last was written, for SECONDS_RUN - 4 s. The planner
# takes them on the plan reader's own thread (counted as global_paths), so
# beliefs, odometry and worker costs keep arriving on the receive thread
# meanwhile. With every reader on the receive thread (the build before)
# this flood gave p99 156-197 ms, 33-37 stopped steps and 17 Hz
# (docs/FAULTS.md, "Large samples and the control path").
# Requires: plans taken, planning rate >= 18 Hz, no stopped step,
# detection -> cmd_vel p99 <= MAX_P99_MS.
#   env: SECONDS_RUN (20), POSES (150000), PERIOD_MS (20), MAX_P99_MS (100)
source "$(dirname "$0")/lib.sh"
seconds="${SECONDS_RUN:-20}"
steps=$(awk -v s="${seconds}" 'BEGIN { printf "%d", s * 20 }')
(cd "${SOURCE_DIR}" && pipeline_long_run "${PIPELINE_LOGS}" "${steps}")
cfg="${PIPELINE_LOGS}/pipeline.pbtxt"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${cfg}" w1
(
  sleep 2
  rc=0
  bounded $((seconds + 60)) "${BUILD_DIR}/tests/integration/flood" --config "${cfg}" \
    --domain "${DOMAIN}" --backend "$(backend_of tracker)" --seconds $((seconds - 4)) \
    --valid --poses "${POSES:-150000}" --detections 0 --period-ms "${PERIOD_MS:-20}" \
    > "${PIPELINE_LOGS}/flood.out" 2>&1 || rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/flood.rc"
) &
flooder=$!
run_sim "${cfg}" "${out}"
wait "${flooder}"
cat "${PIPELINE_LOGS}/flood.out"
[ "$(cat "${PIPELINE_LOGS}/flood.rc")" = 0 ] || fail "the flood tool failed"
taken="$(grep -m1 "^planner global_paths:" "${PIPELINE_LOGS}/flood.out" | awk '{print $3}')"
[ "${taken:-0}" -ge 1 ] || fail "the planner took none of the plans"
rate="$(field "planning rate" "${out}/summary.txt" | cut -d' ' -f1)"
stopped="$(field "planner stopped" "${out}/summary.txt" | cut -d' ' -f1)"
p99="$(field "detection->cmd_vel" "${out}/summary.txt" | awk '{print $6}')"
[ -n "${rate}" ] && [ -n "${stopped}" ] && [ -n "${p99}" ] || fail "summary incomplete"
max_p99="${MAX_P99_MS:-100}"
awk -v r="${rate}" 'BEGIN { exit !(r >= 18.0) }' || fail "planning rate ${rate} Hz < 18 Hz"
[ "${stopped}" = 0 ] || fail "the planner stopped for ${stopped} steps"
awk -v p="${p99}" -v m="${max_p99}" 'BEGIN { exit !(p <= m) }' || fail "latency p99 ${p99} ms > ${max_p99} ms"
echo "PASS: ${taken} plans of ${POSES:-150000} poses taken; planning ${rate} Hz, no stop, detection->cmd_vel p99 ${p99} ms"
