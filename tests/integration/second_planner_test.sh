#!/usr/bin/env bash
# Two planners on one domain (a second deployment, or one started twice):
# both drive the same robot. Each planner sees a second cmd_vel writer and
# says so; the simulator sees two cmd_vel writers too.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${CONFIG_RT}" w1
role_start planner2 planner "${CONFIG_RT}"
run_sim "${CONFIG_RT}" "${out}" > /dev/null
for log in planner planner2 sim; do
  grep -q "duplicate_writers 2 writers of cmd_vel" "${PIPELINE_LOGS}/${log}.log" ||
    fail "${log} did not report the second cmd_vel writer"
done
grep -h "duplicate_writers" "${PIPELINE_LOGS}/planner.log" "${PIPELINE_LOGS}/sim.log" | head -n 2
echo "PASS: both planners and the simulator reported two cmd_vel writers"
