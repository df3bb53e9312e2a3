#!/usr/bin/env bash
# The map on `map` over DDS. The planner and its worker have no map in
# their scenario; the planner (map_from_topic) waits for one (WAITING, "no
# map"). A stand-in map server then publishes map_wall.yaml (a wall between
# the robot and its goal); both take it, and the stand-in goes (its
# transient-local sample with it). The simulator's world has the wall
# (pipeline_map_sim.pbtxt): it checks the robot's distance to it and
# publishes the same map, which the planner finds unchanged and a late
# reader (map_client) gets. The robot must reach the goal around the wall,
# the worker's costs used and verified.
source "$(dirname "$0")/lib.sh"
config="${SOURCE_DIR}/tests/integration/pipeline_map.pbtxt"
sim_config="${SOURCE_DIR}/tests/integration/pipeline_map_sim.pbtxt"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"

start_pipeline "${config}" w1
wait_for_log "${PIPELINE_LOGS}/planner.log" "waiting.*no map" 60 ||
  fail "the planner did not wait for a map"
"${BUILD_DIR}/tests/integration/map_server" --config "${config}" --domain "${DOMAIN}" \
  --backend "$(backend_of tracker)" --map "${SOURCE_DIR}/tests/integration/map_wall.yaml" \
  > "${PIPELINE_LOGS}/map_server.log" 2>&1 &
PIPELINE_PIDS[map_server]=$!
wait_for_log "${PIPELINE_LOGS}/planner.log" "map taken from map" 60 ||
  fail "the planner took no map from map"
wait_for_log "${PIPELINE_LOGS}/w1.log" "map taken from map" 60 || fail "the worker took no map from map"
pipeline_stop map_server
grep "map" "${PIPELINE_LOGS}/planner.log" "${PIPELINE_LOGS}/w1.log"

(
  rc=0
  wait_for_log "${PIPELINE_LOGS}/sim.log" "published on map" 60 &&
    bounded 60 "${BUILD_DIR}/tests/integration/map_client" --config "${sim_config}" \
      --domain "${DOMAIN}" --backend "$(backend_of tracker)" > "${PIPELINE_LOGS}/map_client.out" 2>&1 ||
    rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/map_client.rc"
) &
client=$!
run_sim "${sim_config}" "${out}"
wait "${client}"
cat "${PIPELINE_LOGS}/map_client.out"
[ "$(cat "${PIPELINE_LOGS}/map_client.rc")" = 0 ] || fail "the late reader did not get the simulator's map"
grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "the simulator saw no goal reached"
clearance="$(field "min distance to obstacles" "${out}/summary.txt" | cut -d' ' -f1)"
# The robot's centre from the wall's boundary: above its radius (0.2 m).
python3 -c "import sys; sys.exit(0 if float('${clearance}') > 0.2 else 1)" ||
  fail "the robot touched the wall (its centre ${clearance} m from it, radius 0.2 m)"
[ "$(grep -c "map taken from map" "${PIPELINE_LOGS}/planner.log")" = 1 ] ||
  fail "the planner took a map more than once (the simulator's is the same map)"
grep -q "grid path of" "${PIPELINE_LOGS}/planner.log" || fail "the planner logged no grid path"
workers="$(field "samples by workers" "${out}/summary.txt" | cut -d' ' -f1)"
python3 -c "import sys; sys.exit(0 if float('${workers}') > 0.0 else 1)" ||
  fail "the worker's costs were not used (samples by workers ${workers} %)"
! grep -q "rejected_worker_costs" "${PIPELINE_LOGS}/planner.log" ||
  fail "the planner refused the worker's costs"
echo "PASS: map taken from map by the planner and its worker, the wall gone around" \
  "(clearance ${clearance} m, ${workers} % of the samples by the worker), the simulator's map" \
  "got by a late reader"
