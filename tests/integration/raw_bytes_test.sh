#!/usr/bin/env bash
# Real time; while the pipeline runs (estimator, worker w1, planner, the
# simulator for 35 s with the goal out of reach, so that the planner plans
# all the time), raw_inject publishes malformed and adversarial samples on
# every topic the pipeline uses for RAW_SECONDS (15; longer until each of its
# big samples went once): raw bytes from a Fast DDS writer registered under
# each real type name, and typed extremes from a writer of the tracker's
# backend (raw_inject.cc has the list). Requires:
#   * every process alive at the end, the simulator's run complete;
#   * the planner planning at >= 18 Hz during the campaign, the simulator's
#     control rate >= 18 Hz over the run, and no stop of the robot longer
#     than 500 ms;
#   * each process that reads with Fast DDS (planner, estimator, worker)
#     counted rejected_malformed:<topic> for every topic it reads, and the
#     simulator's log shows its refusals (it publishes no counters): at
#     least 100 malformed samples on Fast DDS; on Cyclone DDS, which drops
#     undecodable samples before any reader, the plan with no controls that
#     its converter refuses;
#   * every refusal reason of the typed extremes counted, on either vendor;
#   * the planner's, the estimator's and the worker's peak RSS <= 200 MiB.
# Usage: raw_bytes_test.sh BUILD_DIR SOURCE_DIR DOMAIN VENDORS [SEED]
#   env: SIGMAPLAN_RAW_SEED (the campaign's seed; default SEED, else 176),
#        RAW_SECONDS (15), RAW_ARGS (more raw_inject flags, e.g.
#        "--period-ms 10 --big-period-ms 100" for a heavier campaign)
source "$(dirname "$0")/lib.sh"
seed="${SIGMAPLAN_RAW_SEED:-${5:-176}}"
campaign_s="${RAW_SECONDS:-15}"
out="${PIPELINE_LOGS}/run"
config_dir="${PIPELINE_LOGS}/config"
mkdir -p "${out}" "${config_dir}"
# 35 s of case 1 with the goal out of reach (at the goal the planner would
# stop planning, and stop reading costs).
(cd "${SOURCE_DIR}" && pipeline_long_run "${config_dir}" 700)
config="${config_dir}/pipeline.pbtxt"
start_pipeline "${config}" w1
# Who counts raw bytes: the processes whose readers are Fast DDS.
expect=""
for role in planner estimator; do
  [ "$(backend_of "${role}")" = fastdds ] && expect="${expect}${role},"
done
[ "$(backend_of predictor)" = fastdds ] && expect="${expect}w1,"
started="$(date +%s.%N)"
(
  rc=0
  bounded 150 "${BUILD_DIR}/tests/integration/raw_inject" --config "${config}" --domain "${DOMAIN}" \
    --backend "$(backend_of tracker)" --seconds "${campaign_s}" --seed "${seed}" --workers w1 \
    --expect-malformed "${expect}" ${RAW_ARGS:-} > "${PIPELINE_LOGS}/raw_inject.out" 2>&1 || rc=$?
  echo "${rc}" > "${PIPELINE_LOGS}/raw_inject.rc"
) &
injector=$!
sim_status=0
run_sim "${config}" "${out}" || sim_status=$?
wait "${injector}"
elapsed="$(awk -v s="${started}" -v e="$(date +%s.%N)" 'BEGIN { printf "%.0f", e - s }')"
cat "${PIPELINE_LOGS}/raw_inject.out"
echo "---- simulator summary"
cat "${out}/summary.txt"

# Alive: every role still running, the simulator done without an error.
pipeline_check "" "${sim_status}" || fail "a process did not survive the campaign"
crash=" fatal |terminate called|Segmentation|Aborted"
for f in "${PIPELINE_LOGS}"/*.log; do
  ! grep -a -E -q "${crash}" "${f}" ||
    fail "$(basename "${f}" .log): $(grep -a -E -m1 "${crash}" "${f}")"
done
grep -q "^pipeline: *real time, 700 steps" "${out}/summary.txt" ||
  fail "the simulator's run did not complete"
[ "$(cat "${PIPELINE_LOGS}/raw_inject.rc")" = 0 ] ||
  fail "raw_inject: not every refusal was counted (or it failed)"

# Memory: what the campaign made each process hold at its peak (a sequence
# claiming one element per byte left once made the planner peak at 1.65 GB).
ceiling=200
for name in planner estimator w1; do
  peak="$(awk '/^VmHWM:/ { printf "%d", $2 / 1024 }' "/proc/${PIPELINE_PIDS[${name}]}/status")"
  echo "${name}: peak RSS ${peak} MiB"
  [ "${peak}" -le "${ceiling}" ] || fail "${name} peaked at ${peak} MiB > ${ceiling} MiB"
done

# Rate: the planner's during the campaign, the simulator's over its run.
report="${PIPELINE_LOGS}/raw_inject.out"
planning="$(sed -n 's/^planner during the campaign: \([0-9.]*\) Hz.*/\1/p' "${report}")"
[ -n "${planning}" ] || fail "raw_inject printed no planning rate"
awk -v r="${planning}" 'BEGIN { exit !(r >= 18.0) }' ||
  fail "the planner planned at ${planning} Hz < 18 Hz during the campaign"
rate="$(field "control rate" "${out}/summary.txt" | cut -d' ' -f1)"
awk -v r="${rate}" 'BEGIN { exit !(r >= 18.0) }' || fail "control rate ${rate} Hz < 18 Hz"
# No input starved for long: the longest run of steps the planner had the
# robot stopped (a 16 MiB plan that took the planner's receive thread for
# 2.4-2.7 s once stopped it for 2.25 s).
longest="$(field "planner stopped" "${out}/summary.txt" | sed -n 's/.*longest \([0-9]*\) ms.*/\1/p')"
[ -n "${longest}" ] || fail "no 'planner stopped' line in the simulator's summary"
[ "${longest}" -le 500 ] ||
  fail "the planner had the robot stopped for ${longest} ms at a stretch (> 500 ms)"

# The simulator: its log shows its refusals (the 1st, 10th, 100th, ...), its
# summary their counts.
sim_log="${PIPELINE_LOGS}/sim.log"
sim_malformed=0
if grep -a -q " sim rejected rejected_malformed: " "${sim_log}"; then
  sim_malformed="$(grep -a " sim rejected rejected_malformed: " "${sim_log}" |
    sed -n 's/.*(\([0-9]*\) so far)$/\1/p' | sort -n | tail -n 1)"
  sim_malformed="${sim_malformed:-1}"
fi
echo "sim: rejected_malformed logged up to ${sim_malformed};" \
  "$(grep -a -c "cmd_vel is not finite" "${sim_log}") non-finite cmd_vel refused"
if [ "$(backend_of sim)" = fastdds ]; then
  [ "${sim_malformed}" -ge 100 ] ||
    fail "the simulator logged ${sim_malformed} malformed samples, fewer than 100"
  # Its summary counts them per topic: each topic it reads.
  for topic in cmd_vel odom sigmaplan/plan sigmaplan/planner_status; do
    n="$(sed -n "s#^refused rejected_malformed:${topic}: *\([0-9]*\)\$#\1#p" "${out}/summary.txt")"
    echo "sim: rejected_malformed:${topic} ${n:-0}"
    [ "${n:-0}" -ge 1 ] || fail "the simulator counted no malformed sample on ${topic}"
  done
else
  [ "${sim_malformed}" -ge 1 ] || fail "the simulator (Cyclone DDS) logged no malformed plan"
fi
grep -a -q "cmd_vel is not finite" "${sim_log}" ||
  fail "the simulator did not refuse a non-finite cmd_vel"
echo "PASS: ${VENDORS}: seed ${seed}," \
  "$(sed -n 's/^sent \([0-9]*\) raw samples in all$/\1/p' "${report}") raw samples in" \
  "$(sed -n 's/^campaign ran \([0-9.]*\) s.*/\1/p' "${report}") s; every process alive;" \
  "planning ${planning} Hz during the campaign, control rate ${rate} Hz, longest stop" \
  "${longest} ms; every refusal counted (${elapsed} s)"
