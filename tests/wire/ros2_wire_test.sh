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
#   planner  sigmaplan-estimator + sigmaplan-planner; the fake node is robot
#            (odom), RViz (goal_pose) and a people tracker seeing nobody
#            (empty sigmaplan/detections: they keep the beliefs fresh), and
#            checks cmd_vel.
# Exit 0 pass, 1 fail (logs printed).
set -euo pipefail
if [ $# -lt 5 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR DOMAIN VENDOR MODE [SERVICES_VENDOR]" >&2
  exit 2
fi
BUILD_DIR="$1"
SOURCE_DIR="$2"
DOMAIN="$3"
VENDOR="$4"
MODE="$5"
SERVICES="${6:-$4}"
PIPELINE_BIN="${BUILD_DIR}/services/nodes"
PIPELINE_LOGS="$(mktemp -d "${TMPDIR:-/tmp}/sigmaplan_wire.XXXXXX")"
source "${SOURCE_DIR}/deploy/pipeline.sh"
CONFIG="${SOURCE_DIR}/tests/wire/pipeline_wire.pbtxt"
FAKE="${BUILD_DIR}/tests/wire/ros2_wire_${VENDOR}"
echo "fake ROS 2 node: ${VENDOR}, services: ${SERVICES}, mode ${MODE}, DDS domain ${DOMAIN}," \
  "logs: ${PIPELINE_LOGS}"

on_exit() {
  local rc=$?
  pipeline_stop
  if [ "${rc}" -ne 0 ]; then
    for f in "${PIPELINE_LOGS}"/*.log; do
      [ -e "${f}" ] || continue
      echo "==== ${f} (last 20 lines)"
      tail -n 20 "${f}"
    done
  else
    rm -rf "${PIPELINE_LOGS}"
  fi
}
trap on_exit EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

[ -x "${FAKE}" ] || fail "${FAKE} is not built"
case "${MODE}" in sim | planner) ;; *) fail "MODE must be sim or planner, got '${MODE}'" ;; esac

args=(--config "${CONFIG}" --domain "${DOMAIN}" --backend "${SERVICES}")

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

pipeline_start estimator estimator "${args[@]}"
pipeline_start planner planner "${args[@]}"
if [ "${MODE}" = sim ]; then
  pipeline_start sim sim "${args[@]}"
  # The simulator steps once it has heard the planner; then the planner
  # goes (its last command is a stop), and only the fake node drives. The
  # fake node checks that the robot stands before it sends anything.
  wait_log sim pipeline_ready 60
  pipeline_stop planner
  sleep 1
fi

rc=0
"${FAKE}" --domain "${DOMAIN}" --mode "${MODE}" || rc=$?
for name in "${!PIPELINE_PIDS[@]}"; do
  kill -0 "${PIPELINE_PIDS[${name}]}" 2> /dev/null || fail "sigmaplan ${name} died during the test"
done
[ "${rc}" -eq 0 ] || fail "the ${VENDOR} fake ROS 2 node against the ${SERVICES} services (exit ${rc})"
echo "PASS: ros2_wire ${MODE}, fake node ${VENDOR}, services ${SERVICES}"
