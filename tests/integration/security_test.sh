#!/usr/bin/env bash
# DDS Security: the lockstep pipeline with every process authenticated as
# its role's enclave (deploy/security/make_keystore.sh, SROS2 layout,
# encrypted discovery and data) reaches the goal with the same trajectory
# as the in-process episode. Meanwhile a participant without credentials
# matches nothing (it can neither read nor write any topic: no cmd_vel
# hijack, no fake goal, no hidden people), and one with the tracker's grant
# may write detections, which the estimator reads, and nothing else.
source "$(dirname "$0")/lib.sh"
out="${PIPELINE_LOGS}"
keystore="${out}/keystore"
"${SOURCE_DIR}/deploy/security/make_keystore.sh" "${keystore}" --domain "${DOMAIN}" \
  --workers w1 > "${out}/keystore.log"
export ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE="${keystore}"

start_pipeline "${CONFIG_LOCKSTEP}" w1
probe() {  # probe NAME ROLE [env...]: security_probe as ROLE into NAME.out
  local name="$1" role="$2"
  shift 2
  env "$@" "${BUILD_DIR}/tests/integration/security_probe" --config "${CONFIG_LOCKSTEP}" \
    --domain "${DOMAIN}" --backend "$(backend_of tracker)" --role "${role}" --wait-ms 6000 \
    > "${out}/${name}.out" 2> "${out}/${name}.err"
}
probe intruder intruder -u ROS_SECURITY_ENABLE -u ROS_SECURITY_KEYSTORE &
intruder=$!
probe tracker tracker &
tracker=$!
wait "${intruder}" || fail "the probe without credentials failed: $(cat "${out}/intruder.err")"
wait "${tracker}" || fail "the tracker's probe failed: $(cat "${out}/tracker.err")"
echo "-- without credentials:"
cat "${out}/intruder.out"
echo "-- with the tracker's grant:"
cat "${out}/tracker.out"

# Without credentials every endpoint is created (no security locally) and
# none matches a secured peer.
for endpoint in "writer cmd_vel" "writer goal_pose" "writer detections" "reader odom" \
  "reader beliefs"; do
  grep -qx "${endpoint} matched 0" "${out}/intruder.out" ||
    fail "without credentials: expected '${endpoint} matched 0'"
done
# The tracker's permissions: detections only.
grep -qE "^writer detections matched [1-9]" "${out}/tracker.out" ||
  fail "the tracker's detections writer did not match the estimator"
for endpoint in "writer cmd_vel" "writer goal_pose" "reader odom" "reader beliefs"; do
  grep -qx "${endpoint} refused" "${out}/tracker.out" ||
    fail "the tracker's permissions should refuse '${endpoint}'"
done

mkdir -p "${out}/run"
run_sim "${CONFIG_LOCKSTEP}" "${out}/run"
pipeline_stop
for role in sim estimator planner w1; do
  grep -q "security=on enclave=${keystore}/enclaves/sigmaplan/" "${out}/${role}.log" ||
    fail "${role} did not run secured"
done
grep -q "^goal reached: *yes" "${out}/run/summary.txt" || fail "goal not reached"
grep -q "^lockstep timeouts: *0" "${out}/run/summary.txt" || fail "lockstep timeouts"
same_as_episode "${out}/run" "the secured pipeline"
echo "PASS: secured pipeline = in-process episode; no credentials: nothing matched;" \
  "tracker's grant: detections only"
