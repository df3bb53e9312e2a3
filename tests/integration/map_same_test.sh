#!/usr/bin/env bash
# map_from_topic with the map already in the scenario: every process on
# pipeline_map_sim.pbtxt (the wall's map in the scenario, planner
# map_from_topic: true). The planner waits ("no map") until the simulator
# publishes its world's map, which has the cells it has already: it keeps
# its own (no rebuild, the workers' hash unchanged) and drives around the
# wall to the goal.
source "$(dirname "$0")/lib.sh"
config="${SOURCE_DIR}/tests/integration/pipeline_map_sim.pbtxt"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${config}" w1
wait_for_log "${PIPELINE_LOGS}/planner.log" "waiting no map" 60 ||
  fail "the planner did not wait for a map"
run_sim "${config}" "${out}"
grep -q "the map on map is the scenario's: kept" "${PIPELINE_LOGS}/planner.log" ||
  fail "the planner did not take the simulator's map as its own"
! grep -q "map taken from map" "${PIPELINE_LOGS}/planner.log" "${PIPELINE_LOGS}/w1.log" ||
  fail "a map was built again although it was the scenario's"
grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "the simulator saw no goal reached"
workers="$(field "samples by workers" "${out}/summary.txt" | cut -d' ' -f1)"
python3 -c "import sys; sys.exit(0 if float('${workers}') > 0.0 else 1)" ||
  fail "the worker's costs were not used (samples by workers ${workers} %)"
echo "PASS: map_from_topic satisfied by the simulator's map, the scenario's own; goal reached" \
  "(${workers} % of the samples by the worker)"
