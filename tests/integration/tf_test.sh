#!/usr/bin/env bash
# tf (REP 105) in the lockstep pipeline: the simulator's odometry is in an
# odom frame whose origin lies at (3, -2), turned by 0.5 rad, in the world
# (a localiser's correction, on /tf_static); the planner takes the robot's
# pose into map through it and drives case 1 to its goal along the
# in-process episode's path (to 1 mm: the round trip through the transform
# rounds the last bits).
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}"
config="${out}/pipeline_tf.pbtxt"
sed -e "s|\"case1_pipeline.pbtxt\"|\"${SOURCE_DIR}/deploy/config/case1_pipeline.pbtxt\"|" \
  -e "s|\"\.\./dds/|\"${SOURCE_DIR}/deploy/dds/|g" \
  -e '/^simulator {/a\  odom_offset { x: 3 y: -2 theta: 0.5 }' \
  "${CONFIG_LOCKSTEP}" > "${config}"
grep -q "odom_offset" "${config}" || fail "no odom_offset in ${config}"

start_pipeline "${config}"
mkdir -p "${out}/tf"
run_sim "${config}" "${out}/tf"
pipeline_stop
grep -q "^goal reached: *yes" "${out}/tf/summary.txt" || fail "goal not reached"
grep -q "^lockstep timeouts: *0" "${out}/tf/summary.txt" || fail "lockstep timeouts"

"${BUILD_DIR}/services/tools/sigmaplan-episode" \
  --scenario "${SOURCE_DIR}/deploy/config/case1_pipeline.pbtxt" --seed 1 --quiet \
  --out-dir "${out}/episode" > "${out}/episode.txt"
# steps.csv: step, t, robot x, y, theta, ... (the world frame, both).
worst="$(paste -d, <(cut -d, -f3,4 "${out}/episode/steps.csv") <(cut -d, -f3,4 "${out}/tf/steps.csv") |
  awk -F, 'NR > 1 { d = ($1 - $3) ^ 2 + ($2 - $4) ^ 2; if (d > m) m = d } END { printf "%.6f", sqrt(m) }')"
awk -v w="${worst}" 'BEGIN { exit !(w < 0.001) }' ||
  fail "the path through the odom frame is ${worst} m off the in-process episode's"
echo "PASS: odometry 3.6 m and 0.5 rad off the world, taken back through /tf_static:" \
  "goal reached, ${worst} m from the in-process episode's path at worst"
