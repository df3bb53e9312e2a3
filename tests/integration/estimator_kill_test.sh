#!/usr/bin/env bash
# Real time; the estimator is killed (SIGKILL) 3 s in and restarted 1 s
# later. The planner commands a stop within 150 ms and says why; when the
# estimator is back, planning resumes by itself.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${CONFIG_RT}" w1
(
  sleep 5
  date -u +%H:%M:%S.%3NZ > "${PIPELINE_LOGS}/killed_at"  # just before: the delay is not understated
  pipeline_kill estimator
  sleep 1
  role_start estimator2 estimator "${CONFIG_RT}"
  sleep 4
  pipeline_stop estimator2
) &
killer=$!
run_sim "${CONFIG_RT}" "${out}"
wait "${killer}"
stop_line="$(grep -m1 " planner stop beliefs stale" "${PIPELINE_LOGS}/planner.log")" ||
  fail "planner did not stop on stale beliefs"
killed="$(ms_of "$(cat "${PIPELINE_LOGS}/killed_at")")"
stopped="$(ms_of "${stop_line}")"
delay=$((stopped - killed))
echo "estimator killed at $(cat "${PIPELINE_LOGS}/killed_at"); planner: ${stop_line}"
[ "${delay}" -le 150 ] || fail "stop ${delay} ms after the kill (> 150 ms)"
awk '/planner stop beliefs stale/ { stopped = 1 } stopped && /planning resumed/ { ok = 1 }
     END { exit !ok }' "${PIPELINE_LOGS}/planner.log" || fail "planning did not resume"
echo "PASS: stop ${delay} ms after the kill (timed from just before the kill), then resumed"
