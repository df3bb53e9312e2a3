#!/usr/bin/env bash
# Recording the running pipeline: the real-time case 1 (20 Hz) with one
# worker, and `sigmaplan-record --all` on RECORDER_BACKEND for 3 s, started
# 1.5 s into the run. /cmd_vel and /odom must be in the bag at about 20 Hz,
# /tf_static too although it was published before the recorder started
# (transient local), and the bag must read back (info, export).
# Usage: record_pipeline_test.sh BUILD_DIR SOURCE_DIR DOMAIN VENDORS RECORDER_BACKEND
recorder_backend="${5:?usage: record_pipeline_test.sh BUILD_DIR SOURCE_DIR DOMAIN VENDORS RECORDER_BACKEND}"
source "$(dirname "$0")/lib.sh"
BAG_BIN="${BUILD_DIR}/services/bag"
out="${PIPELINE_LOGS}/run"
bag="${PIPELINE_LOGS}/bag"
mkdir -p "${out}"
start_pipeline "${CONFIG_RT}" w1
(
  sleep 1.5
  rc=0
  timeout 30 "${BAG_BIN}/sigmaplan-record" --config "${CONFIG_RT}" --domain "${DOMAIN}" \
    --backend "${recorder_backend}" --all --duration 3 --output "${bag}" \
    > "${PIPELINE_LOGS}/record.out" 2> "${PIPELINE_LOGS}/record.log" || rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/record.rc"
) &
recording=$!
run_sim "${CONFIG_RT}" "${out}"
wait "${recording}"
cat "${PIPELINE_LOGS}/record.out"
[ "$(cat "${PIPELINE_LOGS}/record.rc")" = 0 ] || fail "sigmaplan-record failed"

# count TOPIC: the messages the recorder reported for TOPIC.
count() { awk -v t="$1" '$1 == t { print $3 }' "${PIPELINE_LOGS}/record.out"; }
# The simulator's odometry runs through the whole window: 3 s at 20 Hz is 60;
# the bounds leave room for a loaded 2-core host.
n="$(count /odom)"
[ -n "${n}" ] && [ "${n}" -ge 45 ] && [ "${n}" -le 66 ] || fail "/odom: ${n:-no} messages in 3 s, not about 60"
# The planner stops commanding once the robot is at its goal (5-6 s into the
# run), which a recorder that started late on a loaded host sees inside its
# window; /cmd_vel is checked below on the recorded stamps.
[ "$(count /cmd_vel)" -ge 20 ] || fail "/cmd_vel: $(count /cmd_vel) messages in 3 s, not 20 Hz for at least 1 s"
[ "$(count /tf_static)" -ge 1 ] || fail "/tf_static (transient local) was not recorded"
for topic in /tf /sigmaplan/detections /sigmaplan/beliefs /sigmaplan/planner_status /sigmaplan/plan; do
  [ "$(count "${topic}")" -ge 1 ] || fail "${topic} was not recorded"
done
"${BAG_BIN}/sigmaplan-bag" info "${bag}" > "${PIPELINE_LOGS}/info.out" || fail "sigmaplan-bag info"
grep -q "Topic: /cmd_vel | Type: geometry_msgs/msg/Twist | Count: $(count /cmd_vel) |" \
  "${PIPELINE_LOGS}/info.out" || fail "info disagrees with the recorder: $(cat "${PIPELINE_LOGS}/info.out")"
"${BAG_BIN}/sigmaplan-bag" export "${bag}" "${PIPELINE_LOGS}/csv" --topic /cmd_vel,/odom > /dev/null ||
  fail "sigmaplan-bag export"
rows="$(($(wc -l < "${PIPELINE_LOGS}/csv/odom.csv") - 1))"
[ "${rows}" -eq "$(count /odom)" ] || fail "odom.csv has ${rows} rows"
# The median gap between recorded commands is the planner's period, 50 ms
# (the mean is not: a late-joining reader may receive the writer's last few
# samples at once when it matches).
gap="$(awk -F, 'NR > 2 { print ($1 - p) / 1e6 } NR > 1 { p = $1 }' "${PIPELINE_LOGS}/csv/cmd_vel.csv" |
  sort -n | awk '{ g[NR] = $1 } END { print g[int((NR + 1) / 2)] }')"
awk -v g="${gap}" 'BEGIN { exit !(g >= 40 && g <= 60) }' ||
  fail "/cmd_vel: the median gap between recorded commands is ${gap} ms, not 50"
# The odometry moves: the robot drives towards its goal.
moved="$(awk -F, 'NR == 2 { x = $5; y = $6 } END { printf "%.3f", sqrt(($5 - x) ^ 2 + ($6 - y) ^ 2) }' \
  "${PIPELINE_LOGS}/csv/odom.csv")"
awk -v m="${moved}" 'BEGIN { exit !(m > 0.1) }' || fail "the recorded odometry moved ${moved} m only"
echo "PASS: ${VENDORS} pipeline recorded on ${recorder_backend}: /cmd_vel $(count /cmd_vel)," \
  "median gap ${gap} ms, /odom $(count /odom) in 3 s, /tf_static $(count /tf_static); the robot moved ${moved} m"
