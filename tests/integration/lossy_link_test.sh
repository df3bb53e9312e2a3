#!/usr/bin/env bash
# A lossy link between two hosts: network namespaces A (simulator and
# estimator: the perception host) and B (planner and two workers), joined
# not by a veth pair but by lossy_link, which drops each IP packet with
# probability LOSS and delays the others by DELAY_MS, both ways (the kernel
# here has no sch_netem). Fast DDS fixed peers. The robot drives for SECONDS_RUN
# towards a goal it does not reach, so the planner plans all the time.
# Requires: planning rate >= 18 Hz, no stop longer than MAX_STOP_MS (300),
# detection -> cmd_vel latency p99 <= MAX_P99_MS (250): guards against the
# old behaviour (8 Hz, 222 stops a minute, p99 604 ms), far enough from this
# 20 s run's spread. The targets (no stop over 200 ms, p99 <= 150 ms) are
# met by the 60 s runs of docs/FAULTS.md; over 20 s the p99 is the
# third-worst plan, and a batch whose plan never reached the simulator is
# timed by the plan carried forward from it (+75 ms): 147-188 ms seen. Needs root for `ip netns` and
# /dev/net/tun; exit 77 (skipped) where they cannot be had.
#   env: LOSS (0.2), DELAY_MS (50), SECONDS_RUN (20), LINK_SEED (1),
#   MAX_INPUT_AGE_MS (250: the planner bridges up to four lost beliefs),
#   CMD_VEL_REPEAT_MS (25: each cmd_vel is sent twice; 0: once, field unset),
#   MAX_P99_MS (250), MAX_STOP_MS (300)
source "$(dirname "$0")/lib.sh"
loss="${LOSS:-0.2}"
delay_ms="${DELAY_MS:-50}"
seconds="${SECONDS_RUN:-20}"
ns_a="spLA$$"
ns_b="spLB$$"
dev_a="lla$$"
dev_b="llb$$"
addr_a=10.232.$((RANDOM % 200 + 10)).1
addr_b="${addr_a%.1}.2"
cleanup_ns() { ip netns del "${ns_a}" 2> /dev/null || true; ip netns del "${ns_b}" 2> /dev/null || true; }
trap 'rc=$?; pipeline_stop; cleanup_ns; exit ${rc}' EXIT
if [ ! -c /dev/net/tun ] || ! ip netns add "${ns_a}" 2> /dev/null; then
  echo "SKIP: cannot create network namespaces or tun devices here (needs root, iproute2, /dev/net/tun)"
  exit 77
fi
ip netns add "${ns_b}"
"${BUILD_DIR}/tests/integration/lossy_link" --dev-a "${dev_a}" --dev-b "${dev_b}" \
  --loss "${loss}" --delay-ms "${delay_ms}" --seed "${LINK_SEED:-1}" \
  > "${PIPELINE_LOGS}/link.out" 2>&1 &
PIPELINE_PIDS[link]=$!
for _ in $(seq 50); do
  grep -q '^ready' "${PIPELINE_LOGS}/link.out" && break
  sleep 0.1
done
grep -q '^ready' "${PIPELINE_LOGS}/link.out" || fail "lossy_link did not start: $(cat "${PIPELINE_LOGS}/link.out")"
ip link set "${dev_a}" netns "${ns_a}"
ip link set "${dev_b}" netns "${ns_b}"
ip -n "${ns_a}" addr add "${addr_a}/24" dev "${dev_a}"
ip -n "${ns_b}" addr add "${addr_b}/24" dev "${dev_b}"
for ns in "${ns_a}" "${ns_b}"; do ip -n "${ns}" link set lo up; done
ip -n "${ns_a}" link set "${dev_a}" up
ip -n "${ns_b}" link set "${dev_b}" up

sed -e "s/192.0.2.10/${addr_a}/; s/192.0.2.11/${addr_b}/" \
  "${SOURCE_DIR}/deploy/dds/fastdds_peers.xml" > "${PIPELINE_LOGS}/peers.xml"
# The case-1 pipeline with a goal 400 m away (never reached: the planner
# plans throughout) and the lossy-link settings of docs/FAULTS.md.
repeat="\n  cmd_vel_repeat_ms: ${CMD_VEL_REPEAT_MS:-25}"
[ "${CMD_VEL_REPEAT_MS:-25}" = 0 ] && repeat=""
steps=$(awk -v s="${seconds}" 'BEGIN { printf "%d", s * 20 }')
sed -e 's/^goal { .*/goal { x: 400.0 y: 0.0 }/' -e "s/^episode_steps: .*/episode_steps: ${steps}/" \
  "${SOURCE_DIR}/deploy/config/case1_pipeline.pbtxt" > "${PIPELINE_LOGS}/scenario.pbtxt"
sed -e "s#^scenario: .*#scenario: \"${PIPELINE_LOGS}/scenario.pbtxt\"#" \
  -e "s#profiles_file: .*#profiles_file: \"${PIPELINE_LOGS}/peers.xml\"#" \
  -e 's#participant_profile: .*#participant_profile: "sigmaplan_peers"#' \
  -e "s#max_input_age_ms: .*#max_input_age_ms: ${MAX_INPUT_AGE_MS:-250}${repeat}#" \
  "${CONFIG_RT}" > "${PIPELINE_LOGS}/pipeline.pbtxt"
cfg="${PIPELINE_LOGS}/pipeline.pbtxt"
args=(--config "${cfg}" --domain "${DOMAIN}" --backend fastdds)
in_ns "${ns_a}" estimator estimator "${args[@]}"
in_ns "${ns_b}" b1 predictor "${args[@]}" --id b1
in_ns "${ns_b}" b2 predictor "${args[@]}" --id b2
in_ns "${ns_b}" planner planner "${args[@]}"
out="${PIPELINE_LOGS}/run"
mkdir -p "${out}"
timeout $((seconds + 90)) ip netns exec "${ns_a}" "${PIPELINE_BIN}/sigmaplan-sim" "${args[@]}" \
  --out-dir "${out}" > "${out}/summary.txt" 2> "${PIPELINE_LOGS}/sim.log" || fail "simulator failed"
pipeline_stop estimator b1 b2 planner link
cat "${out}/summary.txt"
cat "${PIPELINE_LOGS}/link.out"
grep -h "predicted_beliefs\|timings" "${PIPELINE_LOGS}/planner.log" | tail -n 3 || true

rate="$(field "planning rate" "${out}/summary.txt" | cut -d' ' -f1)"
longest="$(field "planner stopped" "${out}/summary.txt" | sed 's/.*longest \([0-9.]*\) ms.*/\1/')"
p99="$(field "detection->cmd_vel" "${out}/summary.txt" | awk '{print $6}')"
[ -n "${rate}" ] && [ -n "${longest}" ] && [ -n "${p99}" ] || fail "summary incomplete"
max_p99="${MAX_P99_MS:-250}"
max_stop="${MAX_STOP_MS:-300}"
awk -v r="${rate}" 'BEGIN { exit !(r >= 18.0) }' || fail "planning rate ${rate} Hz < 18 Hz"
awk -v l="${longest}" -v m="${max_stop}" 'BEGIN { exit !(l <= m) }' || fail "a stop of ${longest} ms > ${max_stop} ms"
awk -v p="${p99}" -v m="${max_p99}" 'BEGIN { exit !(p <= m) }' || fail "latency p99 ${p99} ms > ${max_p99} ms"
echo "PASS: loss ${loss}, delay ${delay_ms} ms each way: planning ${rate} Hz, longest stop ${longest} ms, detection->cmd_vel p99 ${p99} ms"
