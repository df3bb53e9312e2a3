#!/usr/bin/env bash
# Real time, no goal in the pipeline file: the planner idles (WAITING, zero
# cmd_vel) until a ROS-style goal_pose arrives, drives to it, reports
# GOAL_REACHED and holds the robot; a second goal resumes planning
# (goal_client checks each). The simulator's summary says the goal was
# reached.
source "$(dirname "$0")/lib.sh"
config="${SOURCE_DIR}/tests/integration/pipeline_goal.pbtxt"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${config}" w1
(
  rc=0
  bounded 120 "${BUILD_DIR}/tests/integration/goal_client" --config "${config}" --domain "${DOMAIN}" \
    --backend "$(backend_of tracker)" > "${PIPELINE_LOGS}/goal.out" 2>&1 || rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/goal.rc"
) &
client=$!
run_sim "${config}" "${out}"
wait "${client}"
cat "${PIPELINE_LOGS}/goal.out"
[ "$(cat "${PIPELINE_LOGS}/goal.rc")" = 0 ] || fail "goal handling"
grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "the simulator saw no goal reached"
grep -q "goal_reached" "${PIPELINE_LOGS}/planner.log" || fail "the planner logged no goal_reached"
echo "PASS: idle until goal_pose, GOAL_REACHED, held, resumed on a new goal"
