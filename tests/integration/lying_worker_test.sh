#!/usr/bin/env bash
# Real time with an honest worker (w1) and one that lies (lying_worker: it
# has the planner's parameter hash and evaluates honestly, but reports one
# sample of every shard at cost 0, which would steer the plan). The planner
# re-evaluates part of every shard, finds the liar, evaluates its shard
# itself and keeps it out; the robot keeps its rate and reaches the goal.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
start_pipeline "${CONFIG_RT}" w1
"${BUILD_DIR}/tests/integration/lying_worker" --config "${CONFIG_RT}" --domain "${DOMAIN}" \
  --backend "$(backend_of predictor)" --id liar > "${PIPELINE_LOGS}/liar.log" 2>&1 &
PIPELINE_PIDS[liar]=$!
run_sim "${CONFIG_RT}" "${out}"
grep -q "rejected_worker_costs: liar sent 0" "${PIPELINE_LOGS}/planner.log" ||
  fail "the planner did not catch the lying worker"
grep "rejected_worker_costs" "${PIPELINE_LOGS}/planner.log" | head -n 1
if grep "rejected_worker_costs: w1" "${PIPELINE_LOGS}/planner.log"; then
  fail "the honest worker was refused"
fi
rate="$(field "control rate" "${out}/summary.txt" | cut -d' ' -f1)"
awk -v r="${rate}" 'BEGIN { exit !(r >= 18.0) }' || fail "control rate ${rate} Hz < 18 Hz"
grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "goal not reached"
grep -q "^collisions: *0 steps .*, 0 inside an obstacle" "${out}/summary.txt" ||
  fail "the lie steered the robot: $(grep '^collisions' "${out}/summary.txt")"
# Kept out for 10 s (longer than the episode): at most the shards of the
# periods before the first check.
assigned="$(sed -n 's/^worker liar .*shards assigned \([0-9]*\),.*/\1/p' "${out}/summary.txt")"
[ -n "${assigned}" ] && [ "${assigned}" -le 2 ] || fail "the liar got ${assigned:-no} shards"
grep "^worker " "${out}/summary.txt"
echo "PASS: the lying worker was caught and kept out; control rate ${rate} Hz; goal reached"
