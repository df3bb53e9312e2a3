#!/usr/bin/env bash
# Real time: the robot starts at its goal (GOAL_REACHED at once) and a
# person who does not stop for it walks straight at it. The planner must
# give way (logged "giving_way", counted as gave_way_at_goal), nobody is
# touched, and the robot comes back and stops at the goal again.
source "$(dirname "$0")/lib.sh"
config="${SOURCE_DIR}/tests/integration/pipeline_give_way.pbtxt"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${config}" w1
run_sim "${config}" "${out}"
log="${PIPELINE_LOGS}/planner.log"
grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "the simulator saw no goal reached"
# No contact: the centres stay farther apart than the two bodies (0.3 + 0.25 m).
closest=$(sed -n 's/^min distance to people: *\([0-9.]*\) m.*/\1/p' "${out}/summary.txt")
awk -v d="${closest}" 'BEGIN { exit !(d != "" && d > 0.55) }' ||
  fail "the person came within ${closest} m of the robot's centre (bodies touch below 0.55 m)"
gave=$(grep -n -m1 "giving_way" "${log}" | cut -d: -f1)
[ -n "${gave}" ] || fail "the planner never gave way"
tail -n "+${gave}" "${log}" | grep -q "goal_reached" || fail "no GOAL_REACHED after giving way"
# Where it stopped the last time: "reached: robot at (X, Y)", the goal at (0, 0).
last=$(grep "goal_reached" "${log}" | tail -n 1 | sed -n 's/.*robot at (\([-0-9.]*\), \([-0-9.]*\)).*/\1 \2/p')
awk -v p="${last}" 'BEGIN { split(p, xy, " "); exit !(p != "" && sqrt(xy[1]^2 + xy[2]^2) <= 0.2) }' ||
  fail "the robot last stopped at (${last}), not back at the goal"
echo "PASS: gave way at the goal (${closest} m from the person at the closest), stopped again at (${last})"
