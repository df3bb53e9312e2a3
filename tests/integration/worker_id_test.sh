#!/usr/bin/env bash
# A worker id belongs to the participant that uses it: a second worker
# started with the id of a live one (a misconfigured host, or a peer posing
# as it) is refused by the planner, counted and logged, instead of being
# mixed in; the lockstep run of case 1 is the in-process episode's, bit for
# bit, and the first w1 does the work.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}"

start_pipeline "${CONFIG_LOCKSTEP}" w1
sleep 1  # the first w1 is heard first
role_start w1_again predictor "${CONFIG_LOCKSTEP}" --id w1
mkdir -p "${out}/run"
run_sim "${CONFIG_LOCKSTEP}" "${out}/run"
pipeline_stop
grep -q "^goal reached: *yes" "${out}/run/summary.txt" || fail "goal not reached"
share="$(field "samples by workers" "${out}/run/summary.txt")"
[[ "${share}" != 0.0* ]] || fail "the first w1 evaluated no samples (${share})"
grep -q "rejected rejected_worker_id_in_use: worker 'w1' from participant" "${out}/planner.log" ||
  fail "the second w1 was not refused: $(grep -c worker "${out}/planner.log") worker lines"
same_as_episode "${out}/run" "the pipeline with two workers named w1"
echo "PASS: the second w1 refused ($(grep -m1 rejected_worker_id_in_use "${out}/planner.log" |
  sed 's/.*rejected_worker_id_in_use: //')); the run equals the in-process episode"
