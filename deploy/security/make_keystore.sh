#!/usr/bin/env bash
# Makes a DDS Security keystore for a sigmaplan deployment, laid out as
# ROS 2's SROS2 lays one out (`ros2 security create_keystore` and
# `create_enclave`), with openssl only. See deploy/security/README.md.
#
#   deploy/security/make_keystore.sh KEYSTORE_DIR [--domain N|MIN-MAX] [--workers N|IDS]
#                                    [--robot] [--operator] [--rtps-protection SIGN|ENCRYPT]
#                                    [--force]
#
# --domain           DDS domain id, or an inclusive range MIN-MAX, in the
#                    governance and in every grant (default 42, the shipped
#                    pipeline files' transport.domain_id); 0..232.
# --workers N|IDS    predictor workers: enclaves worker_1..worker_N (default 2, 0..64), or
#                    worker_<id> for each id of a comma-separated list of the workers'
#                    --id values (e.g. w1,w2: worker_w1, worker_w2).
# --robot            also an enclave for a real robot's driver (publishes odom, tf and map,
#                    reads cmd_vel).
# --operator         also an enclave for an operator's console (publishes goal_pose and
#                    plan, reads the status, plan and marker topics).
# --rtps-protection  governance rtps_protection_kind (default SIGN, as SROS2).
# --force            replace the public/, private/ and enclaves/ of an existing keystore.
#
# Makes: public/{ca,identity_ca,permissions_ca}.cert.pem, private/{ca,...}.key.pem,
# enclaves/governance.{xml,p7s} and enclaves/sigmaplan/<role>/{cert.pem, key.pem,
# identity_ca.cert.pem, permissions_ca.cert.pem, governance.p7s, permissions.xml,
# permissions.p7s} for the roles simulator, estimator, tracker, planner, worker_1..N
# (and robot, operator when asked for). Refuses a non-empty KEYSTORE_DIR without --force.
set -euo pipefail

prog="make_keystore.sh"
usage() { sed -n '2,/^set /{/^set /d;p}' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "${prog}: $*" >&2; exit 2; }

keystore=""
domain="42"
workers="2"
force=0
with_robot=0
with_operator=0
rtps_protection="SIGN"
while [ $# -gt 0 ]; do
  case "$1" in
    --domain) [ $# -ge 2 ] || die "--domain needs a value"; domain="$2"; shift 2 ;;
    --domain=*) domain="${1#*=}"; shift ;;
    --workers) [ $# -ge 2 ] || die "--workers needs a value"; workers="$2"; shift 2 ;;
    --workers=*) workers="${1#*=}"; shift ;;
    --rtps-protection) [ $# -ge 2 ] || die "--rtps-protection needs a value"; rtps_protection="$2"; shift 2 ;;
    --rtps-protection=*) rtps_protection="${1#*=}"; shift ;;
    --robot) with_robot=1; shift ;;
    --operator) with_operator=1; shift ;;
    --force) force=1; shift ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option '$1' (--help)" ;;
    *) [ -z "${keystore}" ] || die "one KEYSTORE_DIR only (got '${keystore}' and '$1')"; keystore="$1"; shift ;;
  esac
done
[ -n "${keystore}" ] || { usage >&2; exit 2; }
command -v openssl >/dev/null || die "openssl not found"

# --- arguments -------------------------------------------------------------
is_uint() { [[ "$1" =~ ^[0-9]+$ ]] && [ "${#1}" -le 4 ]; }
if [[ "${domain}" == *-* ]]; then
  domain_min="${domain%%-*}"
  domain_max="${domain#*-}"
else
  domain_min="${domain}"
  domain_max="${domain}"
fi
if ! is_uint "${domain_min}" || ! is_uint "${domain_max}"; then
  die "--domain: '${domain}' is not N or MIN-MAX"
fi
domain_min=$((10#${domain_min}))
domain_max=$((10#${domain_max}))
[ "${domain_max}" -le 232 ] || die "--domain: ${domain_max} is above 232"
[ "${domain_min}" -le "${domain_max}" ] || die "--domain: ${domain_min} > ${domain_max}"
worker_ids=()
if is_uint "${workers}"; then
  workers=$((10#${workers}))
  for ((i = 1; i <= workers; ++i)); do worker_ids+=("${i}"); done
else
  IFS=, read -r -a worker_ids <<< "${workers}"
  for id in "${worker_ids[@]}"; do
    [[ "${id}" =~ ^[A-Za-z0-9_]+$ ]] || die "--workers: '${id}' is not a worker id ([A-Za-z0-9_]+)"
  done
fi
[ "${#worker_ids[@]}" -le 64 ] || die "--workers: at most 64 (the planner knows at most 64 workers)"
case "${rtps_protection}" in
  SIGN | ENCRYPT) ;;
  *) die "--rtps-protection: SIGN or ENCRYPT, not '${rtps_protection}'" ;;
esac

if [ -e "${keystore}" ] && [ ! -d "${keystore}" ]; then
  die "${keystore} exists and is not a directory"
fi
if [ -d "${keystore}" ] && [ -n "$(ls -A "${keystore}")" ] && [ "${force}" -ne 1 ]; then
  die "${keystore} exists and is not empty: not overwriting it (--force replaces its keystore)"
fi

# --- the grants: what each role publishes and subscribes -------------------
# From services/nodes/*_main.cc (every CreateWriter / CreateReader; the
# topic names are services/nodes/node.h's topics::, on the wire "rt/" +
# name, services/transport/transport.cc RosTopic). Readers that only count
# writers (the planner's of cmd_vel, the simulator's of odom) need the
# subscribe grant as well: without it the process cannot create them.
enclave_ns="sigmaplan"
roles=(simulator estimator tracker planner)
for id in "${worker_ids[@]}"; do roles+=("worker_${id}"); done
[ "${with_robot}" -eq 1 ] && roles+=(robot)
[ "${with_operator}" -eq 1 ] && roles+=(operator)

# grants ROLE: prints "publish TOPIC" and "subscribe TOPIC" lines (DDS topic names).
grants() {
  local pub=() sub=()
  case "$1" in
    simulator)  # sim_main.cc: the robot (odom, tf, clock) and a people tracker (detections)
      pub=(rt/odom rt/tf rt/tf_static rt/sigmaplan/detections rt/sigmaplan/ground_truth rt/clock
           rt/map)
      sub=(rt/cmd_vel rt/sigmaplan/plan rt/sigmaplan/planner_status rt/odom) ;;
    estimator)  # estimator_main.cc
      pub=(rt/sigmaplan/beliefs rt/sigmaplan/estimator_status)
      sub=(rt/sigmaplan/detections) ;;
    tracker)    # an external people tracker (README, "Connecting your own people tracker")
      pub=(rt/sigmaplan/detections) ;;
    planner)    # planner_main.cc (sample_markers only with --sample-markers > 0)
      pub=(rt/cmd_vel rt/sigmaplan/plan rt/local_plan rt/sigmaplan/planner_status
           rt/sigmaplan/rollout_request rt/sigmaplan/sample_markers)
      sub=(rt/sigmaplan/beliefs rt/odom rt/tf rt/tf_static rt/goal_pose rt/plan
           rt/sigmaplan/rollout_costs rt/sigmaplan/worker_status rt/cmd_vel rt/map) ;;
    worker_*)   # predictor_main.cc
      pub=(rt/sigmaplan/rollout_costs rt/sigmaplan/worker_status rt/sigmaplan/forecast
           rt/sigmaplan/forecast_markers)
      sub=(rt/sigmaplan/rollout_request rt/sigmaplan/plan rt/map) ;;
    robot)      # a real robot's driver, localiser and map server in place of the simulator
                # (docs/ROBOT.md)
      pub=(rt/odom rt/tf rt/tf_static rt/map)
      sub=(rt/cmd_vel) ;;
    operator)   # goals (RViz "2D Goal Pose", a global planner's plan) and watching
      pub=(rt/goal_pose rt/plan)
      sub=(rt/odom rt/tf rt/tf_static rt/cmd_vel rt/local_plan rt/clock rt/rosout rt/sigmaplan/detections
           rt/sigmaplan/beliefs rt/sigmaplan/estimator_status rt/sigmaplan/plan
           rt/sigmaplan/planner_status rt/sigmaplan/worker_status rt/sigmaplan/forecast
           rt/sigmaplan/forecast_markers rt/sigmaplan/sample_markers
           rt/sigmaplan/ground_truth rt/map) ;;
    *) die "internal: no grants for role '$1'" ;;
  esac
  local t
  for t in "${pub[@]}"; do echo "publish ${t}"; done
  for t in "${sub[@]}"; do echo "subscribe ${t}"; done
}

# Roles that are ROS 2 nodes (rclcpp): besides the ROS 2 graph topics every
# role gets, an rclcpp node publishes and reads parameter_events and serves
# its parameter services; its node name is taken to be its enclave path
# (start it with -r __ns:=/sigmaplan -r __node:=<role>).
is_ros_node() { case "$1" in tracker | robot | operator) return 0 ;; *) return 1 ;; esac; }
ros_node_grants() {
  local node="/${enclave_ns}/$1" s
  echo "publish rt/parameter_events"
  echo "subscribe rt/parameter_events"
  for s in describe_parameters get_parameter_types get_parameters list_parameters \
           set_parameters set_parameters_atomically; do
    echo "publish rr${node}/${s}Reply"
    echo "subscribe rq${node}/${s}Request"
  done
}
# Every role: ROS 2's graph topic (what SROS2 grants with allow_ros_discovery_topic)
# and rosout, so that the processes may join the ROS 2 graph.
ros_graph_grants() {
  echo "publish ros_discovery_info"
  echo "subscribe ros_discovery_info"
  echo "publish rt/rosout"
}

# --- XML -------------------------------------------------------------------
domains_xml() {  # INDENT
  local in="$1"
  echo "${in}<domains>"
  if [ "${domain_min}" -eq "${domain_max}" ]; then
    echo "${in}  <id>${domain_min}</id>"
  else
    echo "${in}  <id_range>"
    echo "${in}    <min>${domain_min}</min>"
    echo "${in}    <max>${domain_max}</max>"
    echo "${in}  </id_range>"
  fi
  echo "${in}</domains>"
}

governance_xml() {
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
$(domains_xml "      ")
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>${rtps_protection}</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# allow_rule_xml: reads "publish T" / "subscribe T" lines on stdin; topics
# sorted and unique per direction, as SROS2's permissions.xsl writes them.
allow_rule_xml() {
  local lines kind t
  lines="$(cat)"
  echo "      <allow_rule>"
  domains_xml "        "
  for kind in publish subscribe; do
    local topics
    topics="$(printf '%s\n' "${lines}" | awk -v k="${kind}" '$1 == k { print $2 }' | LC_ALL=C sort -u)"
    [ -n "${topics}" ] || continue
    echo "        <${kind}>"
    echo "          <topics>"
    while IFS= read -r t; do echo "            <topic>${t}</topic>"; done <<<"${topics}"
    echo "          </topics>"
    echo "        </${kind}>"
  done
  echo "      </allow_rule>"
}

permissions_xml() {  # ROLE SUBJECT NOT_BEFORE NOT_AFTER
  local role="$1" subject="$2"
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="/${enclave_ns}/${role}">
      <subject_name>${subject}</subject_name>
      <validity>
        <not_before>$3</not_before>
        <not_after>$4</not_after>
      </validity>
EOF
  grants "${role}" | allow_rule_xml
  if is_ros_node "${role}"; then ros_node_grants "${role}" | allow_rule_xml; fi
  ros_graph_grants | allow_rule_xml
  cat <<EOF
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# --- openssl ---------------------------------------------------------------
parent="$(dirname -- "${keystore}")"
mkdir -p -- "${parent}"
base="$(basename -- "${keystore}")"
stage="$(mktemp -d "${parent}/.${base}.new.XXXXXX")"
work="$(mktemp -d)"
cleanup() { rm -rf -- "${stage}" "${work}"; }
trap cleanup EXIT

q() { "$@" >"${work}/openssl.log" 2>&1 || { cat "${work}/openssl.log" >&2; die "failed: $*"; }; }

# Validity (as SROS2): from a day ago (hosts whose clocks lag a little still
# accept a fresh keystore) for 3650 days; the grants carry the same window.
now="$(date -u +%s)"
start_asn1="$(date -u -d "@$((now - 86400))" +%y%m%d%H%M%SZ)"
end_asn1="$(date -u -d "@$((now + 3650 * 86400))" +%y%m%d%H%M%SZ)"

mkdir -p "${stage}/public" "${stage}/private" "${stage}/enclaves"
chmod 700 "${stage}/private"
touch "${work}/index.txt"
echo 01 >"${work}/serial"
cat >"${work}/ca.cnf" <<EOF
[ ca ]
default_ca = sigmaplan_ca
[ sigmaplan_ca ]
database = ${work}/index.txt
new_certs_dir = ${work}
serial = ${work}/serial
unique_subject = no
default_md = sha256
policy = policy_cn
copy_extensions = none
[ policy_cn ]
commonName = supplied
[ ext_ca ]
basicConstraints = critical, CA:TRUE, pathlen:1
[ ext_identity ]
basicConstraints = CA:FALSE
EOF
# req_cnf CN: a request configuration with the subject CN (a '/' in the CN
# would be a separator in -subj).
req_cnf() {
  printf '[ req ]\nprompt = no\ndistinguished_name = dn\n[ dn ]\nCN = %s\n' "$1" >"${work}/req.cnf"
}
new_key() { (umask 077 && q openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 \
  -pkeyopt ec_param_enc:named_curve -out "$1"); }
sign_cert() {  # CSR OUT EXT [ca-args...]
  local csr="$1" out="$2" ext="$3"
  shift 3
  q openssl ca -batch -config "${work}/ca.cnf" -in "${csr}" -out "${out}" -notext -preserveDN \
    -rand_serial -md sha256 -startdate "${start_asn1}" -enddate "${end_asn1}" -extensions "${ext}" "$@"
}
smime_sign() {  # IN OUT: S/MIME clear-signed, text/plain, as SROS2 (PKCS7 Text | Detached)
  q openssl smime -sign -text -md sha256 -in "$1" -out "$2" \
    -signer "${stage}/public/permissions_ca.cert.pem" -inkey "${stage}/private/permissions_ca.key.pem"
}

# The CA: one self-signed ECDSA P-256 key and certificate, which is both the
# identity CA and the permissions CA (symlinks, as SROS2).
new_key "${stage}/private/ca.key.pem"
req_cnf "sigmaplanCA"
q openssl req -new -config "${work}/req.cnf" -key "${stage}/private/ca.key.pem" -out "${work}/ca.csr"
sign_cert "${work}/ca.csr" "${stage}/public/ca.cert.pem" ext_ca -selfsign -keyfile "${stage}/private/ca.key.pem"
for name in identity_ca permissions_ca; do
  ln -s ca.cert.pem "${stage}/public/${name}.cert.pem"
  ln -s ca.key.pem "${stage}/private/${name}.key.pem"
done

# Governance.
governance_xml >"${stage}/enclaves/governance.xml"
smime_sign "${stage}/enclaves/governance.xml" "${stage}/enclaves/governance.p7s"

# The grants' validity: the certificates' own window (SROS2 takes it from cert.pem).
iso() { local d; d="$(openssl x509 -noout "-$1" -dateopt iso_8601 -in "$2")"; d="${d#*=}"; d="${d%Z}"; echo "${d/ /T}"; }

for role in "${roles[@]}"; do
  dir="${stage}/enclaves/${enclave_ns}/${role}"
  mkdir -p "${dir}"
  new_key "${dir}/key.pem"
  req_cnf "/${enclave_ns}/${role}"
  q openssl req -new -config "${work}/req.cnf" -key "${dir}/key.pem" -out "${work}/${role}.csr"
  sign_cert "${work}/${role}.csr" "${dir}/cert.pem" ext_identity \
    -cert "${stage}/public/identity_ca.cert.pem" -keyfile "${stage}/private/identity_ca.key.pem"
  ln -s ../../../public/identity_ca.cert.pem "${dir}/identity_ca.cert.pem"
  ln -s ../../../public/permissions_ca.cert.pem "${dir}/permissions_ca.cert.pem"
  ln -s ../../governance.p7s "${dir}/governance.p7s"
  # The subject as openssl prints it in RFC 2253 form (SROS2: "CN=<enclave>").
  subject="$(openssl x509 -noout -subject -nameopt RFC2253 -in "${dir}/cert.pem")"
  subject="${subject#subject=}"
  permissions_xml "${role}" "${subject}" "$(iso startdate "${dir}/cert.pem")" \
    "$(iso enddate "${dir}/cert.pem")" >"${dir}/permissions.xml"
  smime_sign "${dir}/permissions.xml" "${dir}/permissions.p7s"
done

# Into place: a new directory is renamed; an existing one (--force) keeps
# whatever else it holds and gets the three new parts.
chmod 755 "${stage}"
if [ -d "${keystore}" ]; then
  rm -rf -- "${keystore}/public" "${keystore}/private" "${keystore}/enclaves"
  mv -- "${stage}/public" "${stage}/private" "${stage}/enclaves" "${keystore}/"
else
  mv -- "${stage}" "${keystore}"
fi

echo "${prog}: keystore ${keystore}: domain ${domain_min}$([ "${domain_min}" -eq "${domain_max}" ] || echo "-${domain_max}"), rtps_protection ${rtps_protection}, CA CN=sigmaplanCA"
for role in "${roles[@]}"; do
  echo "  enclave /${enclave_ns}/${role}: $(grants "${role}" | grep -c '^publish') publish, $(grants "${role}" | grep -c '^subscribe') subscribe topics"
done
