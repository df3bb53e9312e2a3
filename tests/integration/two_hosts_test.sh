#!/usr/bin/env bash
# Two hosts simulated by network namespaces joined by a veth pair (no
# multicast used): host A runs the simulator and the estimator, host B two
# workers and the planner, with deploy/dds/fastdds_peers.xml's fixed-peer
# discovery (the addresses replaced by the namespaces'), then with a
# discovery server on host A (fastdds_discovery_client.xml), then with the
# vendors mixed (VENDORS=mixed, when built with Cyclone DDS): host A on
# Cyclone DDS (deploy/dds/cyclonedds_peers.xml), host B on Fast DDS (fixed
# peers). Needs root for `ip netns`; exit 77
# (skipped) where namespaces cannot be made.
source "$(dirname "$0")/lib.sh"
ns_a="spA$$"
ns_b="spB$$"
addr_a=10.231.$((RANDOM % 200 + 10)).1
addr_b="${addr_a%.1}.2"
cleanup_ns() { ip netns del "${ns_a}" 2> /dev/null || true; ip netns del "${ns_b}" 2> /dev/null || true; }
trap 'rc=$?; pipeline_stop; cleanup_ns; exit ${rc}' EXIT
if ! ip netns add "${ns_a}" 2> /dev/null; then
  echo "SKIP: cannot create network namespaces here (needs root and iproute2)"
  exit 77
fi
ip netns add "${ns_b}"
ip link add "va$$" type veth peer name "vb$$"
ip link set "va$$" netns "${ns_a}"
ip link set "vb$$" netns "${ns_b}"
ip -n "${ns_a}" addr add "${addr_a}/24" dev "va$$"
ip -n "${ns_b}" addr add "${addr_b}/24" dev "vb$$"
for ns in "${ns_a}" "${ns_b}"; do ip -n "${ns}" link set lo up; done
ip -n "${ns_a}" link set "va$$" up
ip -n "${ns_b}" link set "vb$$" up

# run_two_hosts LABEL VENDORS FASTDDS_XML FASTDDS_PROFILE [CYCLONEDDS_XML]
run_two_hosts() {
  local label="$1" vendors="$2" xml="$3" profile="$4" cyclone_xml="${5:-}" out="${PIPELINE_LOGS}/$1"
  mkdir -p "${out}"
  sed -e "s#^scenario: .*#scenario: \"${SOURCE_DIR}/deploy/config/case1_pipeline.pbtxt\"#" \
    -e "s#profiles_file: .*#profiles_file: \"${xml}\"#" \
    -e "s#participant_profile: .*#participant_profile: \"${profile}\"#" \
    -e "s#cyclonedds_config: .*#cyclonedds_config: \"${cyclone_xml}\"#" \
    "${CONFIG_RT}" > "${out}/pipeline.pbtxt"
  local cfg="${out}/pipeline.pbtxt"
  # Host A runs the sim and the estimator, host B the workers and the planner.
  local a=(--config "${cfg}" --domain "${DOMAIN}" --backend "$(pipeline_backend "${vendors}" sim)")
  local b=(--config "${cfg}" --domain "${DOMAIN}" --backend "$(pipeline_backend "${vendors}" planner)")
  in_ns "${ns_a}" "${label}_estimator" estimator "${a[@]}"
  in_ns "${ns_b}" "${label}_b1" predictor "${b[@]}" --id b1
  in_ns "${ns_b}" "${label}_b2" predictor "${b[@]}" --id b2
  in_ns "${ns_b}" "${label}_planner" planner "${b[@]}"
  timeout 120 ip netns exec "${ns_a}" "${PIPELINE_BIN}/sigmaplan-sim" "${a[@]}" \
    > "${out}/summary.txt" 2> "${PIPELINE_LOGS}/${label}_sim.log" || fail "${label}: simulator failed"
  pipeline_stop "${label}_estimator" "${label}_b1" "${label}_b2" "${label}_planner"
  cat "${out}/summary.txt"
  grep -q "^goal reached: *yes" "${out}/summary.txt" || fail "${label}: goal not reached"
  grep -q "^worker b1 *alive" "${out}/summary.txt" || fail "${label}: worker b1 not used"
  grep -q "^worker b2 *alive" "${out}/summary.txt" || fail "${label}: worker b2 not used"
  local rate
  rate="$(field "control rate" "${out}/summary.txt" | cut -d' ' -f1)"
  awk -v r="${rate}" 'BEGIN { exit !(r >= 18.0) }' || fail "${label}: control rate ${rate} Hz"
  echo "PASS (${label}): sim + estimator on ${addr_a} (${a[5]}), workers + planner on ${addr_b} (${b[5]}), ${rate} Hz"
}

sed -e "s/192.0.2.10/${addr_a}/; s/192.0.2.11/${addr_b}/" \
  "${SOURCE_DIR}/deploy/dds/fastdds_peers.xml" > "${PIPELINE_LOGS}/peers.xml"
run_two_hosts peers fastdds "${PIPELINE_LOGS}/peers.xml" sigmaplan_peers

sed -e "s/192.0.2.10/${addr_a}/" \
  "${SOURCE_DIR}/deploy/dds/fastdds_discovery_client.xml" > "${PIPELINE_LOGS}/client.xml"
ip netns exec "${ns_a}" /usr/bin/fast-discovery-server -i 0 -l "${addr_a}" -p 11811 \
  > "${PIPELINE_LOGS}/discovery_server.log" 2>&1 &
PIPELINE_PIDS[discovery_server]=$!
sleep 0.5
run_two_hosts discovery_server fastdds "${PIPELINE_LOGS}/client.xml" sigmaplan_discovery_client
pipeline_stop discovery_server

# With the Cyclone DDS backend (VENDORS=mixed): host A on Cyclone DDS.
[ "${VENDORS}" = mixed ] || exit 0
sed -e "s/192.0.2.10/${addr_a}/; s/192.0.2.11/${addr_b}/" \
  "${SOURCE_DIR}/deploy/dds/cyclonedds_peers.xml" > "${PIPELINE_LOGS}/cyclonedds_peers.xml"
run_two_hosts mixed_peers mixed "${PIPELINE_LOGS}/peers.xml" sigmaplan_peers \
  "${PIPELINE_LOGS}/cyclonedds_peers.xml"
