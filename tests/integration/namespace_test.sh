#!/usr/bin/env bash
# Two whole pipelines on one DDS domain, each in a ROS 2 namespace of its own
# (transport.ros_namespace "/robot1" and "/robot2"), each with a worker
# named w1: every topic is /robotN/..., so neither sees the other. Both
# robots reach their goals; no process reports a second cmd_vel or odometry
# writer or a worker id in use; each planner has exactly one worker; each
# node is announced in its namespace. (Without namespaces the second
# pipeline's planner drives the first robot too: second_planner_test.sh.)
source "$(dirname "$0")/lib.sh"
for n in 1 2; do
  sed -e "s#^transport {#transport {\n  ros_namespace: \"/robot${n}\"#" \
    -e "s#^scenario: \"#scenario: \"${SOURCE_DIR}/deploy/config/#" \
    -e "s#profiles_file: \"\.\./#profiles_file: \"${SOURCE_DIR}/deploy/#" \
    -e "s#cyclonedds_config: \"\.\./#cyclonedds_config: \"${SOURCE_DIR}/deploy/#" \
    "${CONFIG_RT}" > "${PIPELINE_LOGS}/pipeline${n}.pbtxt"
  cfg="${PIPELINE_LOGS}/pipeline${n}.pbtxt"
  role_start "estimator${n}" estimator "${cfg}"
  role_start "w1_${n}" predictor "${cfg}" --id w1
  role_start "planner${n}" planner "${cfg}"
done
mkdir -p "${PIPELINE_LOGS}/run1" "${PIPELINE_LOGS}/run2"
timeout 120 "${PIPELINE_BIN}/sigmaplan-sim" --config "${PIPELINE_LOGS}/pipeline1.pbtxt" \
  --domain "${DOMAIN}" --backend "$(backend_of sim)" --out-dir "${PIPELINE_LOGS}/run1" \
  > "${PIPELINE_LOGS}/run1/summary.txt" 2> "${PIPELINE_LOGS}/sim1.log" &
sim1=$!
timeout 120 "${PIPELINE_BIN}/sigmaplan-sim" --config "${PIPELINE_LOGS}/pipeline2.pbtxt" \
  --domain "${DOMAIN}" --backend "$(backend_of sim)" --out-dir "${PIPELINE_LOGS}/run2" \
  > "${PIPELINE_LOGS}/run2/summary.txt" 2> "${PIPELINE_LOGS}/sim2.log" || fail "simulator 2 failed"
wait "${sim1}" || fail "simulator 1 failed"
for n in 1 2; do
  summary="${PIPELINE_LOGS}/run${n}/summary.txt"
  grep -E "^(goal reached|control rate|worker)" "${summary}" | sed "s#^#robot${n}: #"
  grep -q "^goal reached: *yes" "${summary}" || fail "robot ${n} did not reach its goal"
  [ "$(grep -c "^worker " "${summary}")" = 1 ] || fail "planner ${n} does not have exactly one worker"
  returned="$(grep -m1 "^worker " "${summary}" | sed 's/.*returned \([0-9]*\).*/\1/')"
  [ "${returned}" -ge 70 ] || fail "planner ${n}'s worker returned only ${returned} shards"
done
for log in "${PIPELINE_LOGS}"/*.log; do
  if grep -E "duplicate_writers|id_in_use|rejected_worker_id" "${log}"; then
    fail "$(basename "${log}") saw the other pipeline"
  fi
done
for n in 1 2; do
  grep -q "ros_node=/robot${n}/sigmaplan_planner" "${PIPELINE_LOGS}/planner${n}.log" ||
    fail "planner ${n} is not announced in /robot${n}"
done
echo "PASS: two pipelines in /robot1 and /robot2 on one domain, each reached its goal on its own"
