#!/usr/bin/env bash
# Lockstep pipeline (sim, estimator, 2 workers, planner as processes over
# Fast DDS): reaches the goal of case 1 without collision; its trajectory is
# the in-process episode's (sigmaplan-episode, same seed); and with no
# workers the planner computes the same plans, bit for bit (equal robot
# states to 17 digits at every step).
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}"

start_pipeline "${CONFIG_LOCKSTEP}" w1 w2
mkdir -p "${out}/two"
run_sim "${CONFIG_LOCKSTEP}" "${out}/two"
pipeline_stop
grep -q "^goal reached: *yes" "${out}/two/summary.txt" || fail "goal not reached"
grep -q "^collisions: *0 steps with a person closer than 0.25 m, 0 inside" "${out}/two/summary.txt" ||
  fail "collision"
grep -q "^lockstep timeouts: *0" "${out}/two/summary.txt" || fail "lockstep timeouts"
share="$(field "samples by workers" "${out}/two/summary.txt")"
[[ "${share}" != 0.0* ]] || fail "workers evaluated no samples (${share})"

same_as_episode "${out}/two" "the pipeline"
echo "trajectory equals the in-process episode ($(wc -l < "${out}/two/steps.csv") rows)"

start_pipeline "${CONFIG_LOCKSTEP}"
mkdir -p "${out}/none"
run_sim "${CONFIG_LOCKSTEP}" "${out}/none"
grep -q "^samples by workers: *0.0 %" "${out}/none/summary.txt" || fail "expected no workers"
cmp "${out}/two/robot_exact.csv" "${out}/none/robot_exact.csv" ||
  fail "plans with two workers differ from plans with none"
echo "PASS: with two workers (${share} of the samples) and with none: the same plans"
