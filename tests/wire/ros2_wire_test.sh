#!/usr/bin/env bash
# Wire-level ROS 2 interoperability: a fake ROS 2 node (raw vendor API, its
# own IDL of the Humble messages: tests/wire/humble/) against the real
# services, on one DDS domain.
#   ros2_wire_test.sh BUILD_DIR SOURCE_DIR DOMAIN VENDOR MODE [SERVICES_VENDOR]
# VENDOR: the fake node's, fastdds | cyclonedds; SERVICES_VENDOR (default
# VENDOR) the services'. MODE:
#   sim      sigmaplan-sim (+ estimator, + planner until the simulator runs:
#            it starts stepping once a planner has answered); the fake node
#            drives it by cmd_vel and checks odom.
#   planner  sigmaplan-estimator + sigmaplan-planner + a worker, on a robot
#            file (a real robot's configuration); the fake node is robot
#            (odom), RViz (goal_pose) and a people tracker seeing nobody
#            (empty sigmaplan/detections: they keep the beliefs fresh), and
#            checks cmd_vel; the worker must have evaluated shards.
#   map      sigmaplan-sim with a map (+ estimator, planner); the fake node
#            subscribes to map after the simulator published it (transient
#            local, as a late RViz or planner) and checks the map it gets.
#   graph    sigmaplan-estimator + sigmaplan-planner; the fake node reads
#            ros_discovery_info and DDS discovery, as `ros2 node list` and
#            `ros2 node info` would, and checks that both announce their ROS 2
#            nodes with their own participant's GUID and their topics: the
#            planner writes cmd_vel and reads odom, the estimator reads
#            sigmaplan/detections and writes sigmaplan/beliefs
#            (services/nodes/*_main.cc).
# Exit 0 pass, 1 fail (logs printed).
if [ $# -lt 5 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR DOMAIN VENDOR MODE [SERVICES_VENDOR]" >&2
  exit 2
fi
VENDOR="$4"
MODE="$5"
SERVICES="${6:-$4}"
# The integration tests' harness: PIPELINE_*, fail, logs printed on failure,
# role_start on this domain with the services' backend.
source "$2/tests/integration/lib.sh" "$1" "$2" "$3" "${SERVICES}"
# The simulated world for sim mode; a real robot's pipeline (a robot file:
# no people, no goal, no truth model) for the planner and graph modes.
CONFIG="${SOURCE_DIR}/tests/wire/pipeline_robot.pbtxt"
[ "${MODE}" = sim ] && CONFIG="${SOURCE_DIR}/tests/wire/pipeline_wire.pbtxt"
# Map mode: a world with a map (tests/integration/map_wall.yaml, 180 x 120).
[ "${MODE}" = map ] && CONFIG="${SOURCE_DIR}/tests/integration/pipeline_map_sim.pbtxt"
FAKE="${BUILD_DIR}/tests/wire/ros2_wire_${VENDOR}"
echo "fake ROS 2 node: ${VENDOR}, services: ${SERVICES}, mode ${MODE}"

[ -x "${FAKE}" ] || fail "${FAKE} is not built"
case "${MODE}" in
  # The simulator's odometry is in the odom frame (REP 105); the fake
  # robot's, in planner mode, in map (the planner's frame: no tf needed).
  sim) ARGS=(--frame-id odom) ;;
  planner) ARGS=() ;;
  map) ARGS=(--map-size 180x120) ;;
  graph)
    ARGS=(--expect-node sigmaplan_estimator --expect-node sigmaplan_planner
      --expect-writer sigmaplan_planner=rt/cmd_vel --expect-reader sigmaplan_planner=rt/odom
      --expect-reader sigmaplan_estimator=rt/sigmaplan/detections
      --expect-writer sigmaplan_estimator=rt/sigmaplan/beliefs)
    ;;
  *) fail "MODE must be sim, planner, graph or map, got '${MODE}'" ;;
esac

# wait_log NAME PATTERN SECONDS: until the service's log has PATTERN.
wait_log() {
  local i
  for i in $(seq $((10 * $3))); do
    grep -q -- "$2" "${PIPELINE_LOGS}/$1.log" && return 0
    kill -0 "${PIPELINE_PIDS[$1]}" 2> /dev/null || fail "sigmaplan $1 exited before '$2'"
    sleep 0.1
  done
  fail "no '$2' from $1 after $3 s"
}

role_start estimator estimator "${CONFIG}"
role_start planner planner "${CONFIG}"
[ "${MODE}" = planner ] && role_start w1 predictor "${CONFIG}" --id w1
if [ "${MODE}" = sim ]; then
  role_start sim sim "${CONFIG}"
  # The simulator steps once it has heard the planner; then the planner
  # goes (its last command is a stop), and only the fake node drives. The
  # fake node checks that the robot stands before it sends anything.
  wait_log sim pipeline_ready 60
  pipeline_stop planner
  sleep 1
fi
if [ "${MODE}" = map ]; then
  # The fake node joins after the simulator published its map, once.
  role_start sim sim "${CONFIG}"
  wait_log sim "published on map" 60
  sleep 1
fi

rc=0
"${FAKE}" --domain "${DOMAIN}" --mode "${MODE}" "${ARGS[@]}" || rc=$?
for name in "${!PIPELINE_PIDS[@]}"; do
  kill -0 "${PIPELINE_PIDS[${name}]}" 2> /dev/null || fail "sigmaplan ${name} died during the test"
done
[ "${rc}" -eq 0 ] || fail "the ${VENDOR} fake ROS 2 node against the ${SERVICES} services (exit ${rc})"
if [ "${MODE}" = planner ]; then
  # The worker of the robot's pipeline took shards (its round trips timed).
  pipeline_stop planner
  grep -q "timings .* shard_round_trip_ms=[0-9]" "${PIPELINE_LOGS}/planner.log" ||
    fail "the worker w1 evaluated no shard: $(grep timings "${PIPELINE_LOGS}/planner.log")"
fi
echo "PASS: ros2_wire ${MODE}, fake node ${VENDOR}, services ${SERVICES}"
