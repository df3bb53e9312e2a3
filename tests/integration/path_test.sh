#!/usr/bin/env bash
# Path following over DDS: the planner makes and publishes its own grid
# path around a disc, then follows a path a stand-in global planner sends on
# `plan` (path_client checks both) to its end. The simulator's summary says
# the goal was reached.
source "$(dirname "$0")/lib.sh"
config="${SOURCE_DIR}/tests/integration/pipeline_path.pbtxt"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${config}" w1
(
  rc=0
  bounded 120 "${BUILD_DIR}/tests/integration/path_client" --config "${config}" --domain "${DOMAIN}" \
    --backend "$(backend_of tracker)" > "${PIPELINE_LOGS}/path.out" 2>&1 || rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/path.rc"
) &
client=$!
run_sim "${config}" "${out}"
wait "${client}"
cat "${PIPELINE_LOGS}/path.out"
[ "$(cat "${PIPELINE_LOGS}/path.rc")" = 0 ] || fail "path following"
grep -q "grid path of" "${PIPELINE_LOGS}/planner.log" || fail "the planner logged no grid path"
grep -q "poses from a global planner" "${PIPELINE_LOGS}/planner.log" ||
  fail "the planner logged no global planner's path"
echo "PASS: own grid path published, a global planner's path followed"
