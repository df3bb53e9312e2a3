#!/usr/bin/env bash
# Real time; the estimator is paused (SIGSTOP) 3 s in for 1.5 s and then
# resumed, with the backlog of detections it missed still queued. The
# planner stops on stale beliefs during the pause; afterwards no command may
# rest on detections older than planner.max_stamp_age_ms (300 ms) by their
# stamp, however fresh their arrival: the simulator's detection->cmd_vel
# latencies after the pause stay below it.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${CONFIG_RT}" w1
(
  sleep 4
  kill -STOP "${PIPELINE_PIDS[estimator]}"
  sleep 1.5
  kill -CONT "${PIPELINE_PIDS[estimator]}"
) &
pauser=$!
run_sim "${CONFIG_RT}" "${out}"
wait "${pauser}"
grep -m1 " planner stop beliefs stale" "${PIPELINE_LOGS}/planner.log" ||
  fail "planner did not stop while the estimator was paused"
grep " planner stop beliefs from detections stamped" "${PIPELINE_LOGS}/planner.log" || true
head -1 "${out}/latency.csv"
worst="$(awk -F, 'NR > 1 && $NF != "" { if ($NF > w) w = $NF } END { printf "%.1f", w }' "${out}/latency.csv")"
echo "worst detection->cmd_vel latency: ${worst} ms"
awk -v w="${worst}" 'BEGIN { exit !(w < 300.0) }' || fail "a command rested on detections ${worst} ms old"
grep -q "planning resumed" "${PIPELINE_LOGS}/planner.log" || fail "planning did not resume"
echo "PASS: stopped while paused; no command on detections older than 300 ms; resumed"
