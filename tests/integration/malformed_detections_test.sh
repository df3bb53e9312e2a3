#!/usr/bin/env bash
# Real time; malformed detections injected while the pipeline runs (NaN,
# infinite, non-positive-definite and NaN covariances, duplicate ids, stamps
# going backwards or years ahead, unknown frame, too many agents): the estimator counts each
# under its own reason, and the pipeline keeps its rate. Then plans of the
# wrong shape (no controls, fewer than the horizon) on sigmaplan/plan: the
# worker counts both, and the simulator (which reads plans too) lives on.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${CONFIG_RT}" w1
(
  sleep 2
  rc=0
  # Plans first: a short plan is only looked at while the planner plans
  # (it stops at the goal).
  bounded 120 "${BUILD_DIR}/tests/integration/inject_plans" --config "${CONFIG_RT}" --domain "${DOMAIN}" \
    --backend "$(backend_of tracker)" \
    > "${PIPELINE_LOGS}/inject.out" 2>&1 || rc=$?
  bounded 120 "${BUILD_DIR}/tests/integration/inject_detections" --config "${CONFIG_RT}" --domain "${DOMAIN}" \
    --backend "$(backend_of tracker)" \
    >> "${PIPELINE_LOGS}/inject.out" 2>&1 || rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/inject.rc"
) &
injector=$!
run_sim "${CONFIG_RT}" "${out}"
wait "${injector}"
cat "${PIPELINE_LOGS}/inject.out"
[ "$(cat "${PIPELINE_LOGS}/inject.rc")" = 0 ] || fail "not every malformed input was counted"
rate="$(field "control rate" "${out}/summary.txt" | cut -d' ' -f1)"
awk -v r="${rate}" 'BEGIN { exit !(r >= 18.0) }' || fail "control rate ${rate} Hz < 18 Hz"
grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "goal not reached"
echo "PASS: rejections counted by reason; control rate ${rate} Hz; goal reached"
