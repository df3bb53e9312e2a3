#!/usr/bin/env bash
# Checks deploy/security/make_keystore.sh with openssl (and python3's
# standard library for the XML): layout as SROS2's, certificates, S/MIME
# signatures, governance, the exact grants of every role (the table below),
# subjects and validity, and that an existing keystore is not overwritten.
#
#   tests/security/keystore_test.sh [SOURCE_DIR]
#
# SOURCE_DIR: the repository (default: two levels above this script).
# Uses no DDS and no network; exits 0 when every check passed.
set -euo pipefail
src="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
make_keystore="${src}/deploy/security/make_keystore.sh"
[ -x "${make_keystore}" ] || { echo "FAIL: ${make_keystore} missing or not executable"; exit 1; }
command -v openssl >/dev/null || { echo "FAIL: openssl not found"; exit 1; }
command -v python3 >/dev/null || { echo "FAIL: python3 not found"; exit 1; }

# ---------------------------------------------------------------------------
# The grants every role must have: exactly these, nothing else. From the
# processes' writers and readers (services/nodes/*_main.cc); the last three
# groups are what ROS 2 needs. <node> is /sigmaplan/<role>.
#   ROLE        publish|subscribe  TOPIC
# ---------------------------------------------------------------------------
expected_grants() {
  cat <<'EOF'
simulator   publish    rt/odom
simulator   publish    rt/tf
simulator   publish    rt/tf_static
simulator   publish    rt/sigmaplan/detections
simulator   publish    rt/sigmaplan/ground_truth
simulator   publish    rt/clock
simulator   publish    rt/map
simulator   subscribe  rt/cmd_vel
simulator   subscribe  rt/sigmaplan/plan
simulator   subscribe  rt/sigmaplan/planner_status
simulator   subscribe  rt/odom
estimator   publish    rt/sigmaplan/beliefs
estimator   publish    rt/sigmaplan/estimator_status
estimator   subscribe  rt/sigmaplan/detections
tracker     publish    rt/sigmaplan/detections
planner     publish    rt/cmd_vel
planner     publish    rt/sigmaplan/plan
planner     publish    rt/local_plan
planner     publish    rt/sigmaplan/planner_status
planner     publish    rt/sigmaplan/rollout_request
planner     publish    rt/sigmaplan/sample_markers
planner     subscribe  rt/sigmaplan/beliefs
planner     subscribe  rt/odom
planner     subscribe  rt/tf
planner     subscribe  rt/tf_static
planner     subscribe  rt/goal_pose
planner     subscribe  rt/plan
planner     subscribe  rt/sigmaplan/rollout_costs
planner     subscribe  rt/sigmaplan/worker_status
planner     subscribe  rt/cmd_vel
planner     subscribe  rt/map
worker_*    publish    rt/sigmaplan/rollout_costs
worker_*    publish    rt/sigmaplan/worker_status
worker_*    publish    rt/sigmaplan/forecast
worker_*    publish    rt/sigmaplan/forecast_markers
worker_*    subscribe  rt/sigmaplan/rollout_request
worker_*    subscribe  rt/sigmaplan/plan
worker_*    subscribe  rt/map
robot       publish    rt/odom
robot       publish    rt/tf
robot       publish    rt/tf_static
robot       publish    rt/map
robot       subscribe  rt/cmd_vel
operator    publish    rt/goal_pose
operator    publish    rt/plan
operator    subscribe  rt/odom
operator    subscribe  rt/tf
operator    subscribe  rt/tf_static
operator    subscribe  rt/cmd_vel
operator    subscribe  rt/local_plan
operator    subscribe  rt/clock
operator    subscribe  rt/rosout
operator    subscribe  rt/sigmaplan/detections
operator    subscribe  rt/sigmaplan/beliefs
operator    subscribe  rt/sigmaplan/estimator_status
operator    subscribe  rt/sigmaplan/plan
operator    subscribe  rt/sigmaplan/planner_status
operator    subscribe  rt/sigmaplan/worker_status
operator    subscribe  rt/sigmaplan/forecast
operator    subscribe  rt/sigmaplan/forecast_markers
operator    subscribe  rt/sigmaplan/sample_markers
operator    subscribe  rt/sigmaplan/ground_truth
operator    subscribe  rt/map
*           publish    ros_discovery_info
*           subscribe  ros_discovery_info
*           publish    rt/rosout
@rosnode    publish    rt/parameter_events
@rosnode    subscribe  rt/parameter_events
@rosnode    publish    rr<node>/describe_parametersReply
@rosnode    subscribe  rq<node>/describe_parametersRequest
@rosnode    publish    rr<node>/get_parameter_typesReply
@rosnode    subscribe  rq<node>/get_parameter_typesRequest
@rosnode    publish    rr<node>/get_parametersReply
@rosnode    subscribe  rq<node>/get_parametersRequest
@rosnode    publish    rr<node>/list_parametersReply
@rosnode    subscribe  rq<node>/list_parametersRequest
@rosnode    publish    rr<node>/set_parametersReply
@rosnode    subscribe  rq<node>/set_parametersRequest
@rosnode    publish    rr<node>/set_parameters_atomicallyReply
@rosnode    subscribe  rq<node>/set_parameters_atomicallyRequest
EOF
}
ros_node_roles="tracker robot operator"  # the roles that are ROS 2 (rclcpp) nodes: @rosnode

# Who alone may publish what (spelled out again, so that the reason a grant
# is wrong shows in the output): TOPIC  the only publishers.
exclusive_publishers() {
  cat <<'EOF'
rt/cmd_vel                    planner
rt/sigmaplan/detections       simulator tracker
rt/sigmaplan/rollout_costs    worker_*
rt/sigmaplan/worker_status    worker_*
rt/sigmaplan/rollout_request  planner
rt/sigmaplan/plan             planner
rt/sigmaplan/beliefs          estimator
rt/odom                       simulator robot
rt/tf                         simulator robot
rt/tf_static                  simulator robot
rt/goal_pose                  operator
rt/map                        simulator robot
EOF
}

tmp="$(mktemp -d)"
trap 'rm -rf -- "${tmp}"' EXIT
failures=0
checks=0
ok() { checks=$((checks + 1)); [ -z "${1:-}" ] || echo "ok   $1"; }
fail() { checks=$((checks + 1)); failures=$((failures + 1)); echo "FAIL: $*"; }
check() {  # DESCRIPTION COMMAND...: passes when COMMAND succeeds
  local what="$1"
  shift
  if "$@" >"${tmp}/check.log" 2>&1; then ok "${what}"; else fail "${what}"; sed 's/^/    /' "${tmp}/check.log" | head -20; fi
}

workers=3
domain=161
ks="${tmp}/keystore"
echo "== make_keystore.sh ${ks} --domain ${domain} --workers ${workers} --robot --operator"
"${make_keystore}" "${ks}" --domain "${domain}" --workers "${workers}" --robot --operator
roles=(simulator estimator tracker planner)
for ((i = 1; i <= workers; ++i)); do roles+=("worker_${i}"); done
roles+=(robot operator)

# ---- layout (SROS2's) -------------------------------------------------------
for f in public/ca.cert.pem public/identity_ca.cert.pem public/permissions_ca.cert.pem \
         private/ca.key.pem private/identity_ca.key.pem private/permissions_ca.key.pem \
         enclaves/governance.xml enclaves/governance.p7s; do
  check "keystore has ${f}" test -f "${ks}/${f}" -a -s "${ks}/${f}"
done
check "identity CA = permissions CA = ca.cert.pem (as SROS2)" \
  cmp "${ks}/public/identity_ca.cert.pem" "${ks}/public/ca.cert.pem"
check "permissions_ca.cert.pem = ca.cert.pem" cmp "${ks}/public/permissions_ca.cert.pem" "${ks}/public/ca.cert.pem"
enclave_files=(cert.pem key.pem identity_ca.cert.pem permissions_ca.cert.pem governance.p7s permissions.xml permissions.p7s)
for role in "${roles[@]}"; do
  for f in "${enclave_files[@]}"; do
    check "enclave ${role} has ${f}" test -f "${ks}/enclaves/sigmaplan/${role}/${f}" -a -s "${ks}/enclaves/sigmaplan/${role}/${f}"
  done
  check "enclave ${role}: identity_ca.cert.pem is the keystore's" \
    cmp "${ks}/enclaves/sigmaplan/${role}/identity_ca.cert.pem" "${ks}/public/identity_ca.cert.pem"
  check "enclave ${role}: governance.p7s is the keystore's" \
    cmp "${ks}/enclaves/sigmaplan/${role}/governance.p7s" "${ks}/enclaves/governance.p7s"
done
found_enclaves="$(cd "${ks}/enclaves" && find . -name key.pem | sed 's#^\./#/#; s#/key.pem$##' | LC_ALL=C sort | tr '\n' ' ')"
want_enclaves="$(printf '/sigmaplan/%s\n' "${roles[@]}" | LC_ALL=C sort | tr '\n' ' ')"
check "the enclaves are exactly: ${want_enclaves}" test "${found_enclaves}" = "${want_enclaves}"
mode() { stat -c %a "$1"; }
check "private/ is mode 700" test "$(mode "${ks}/private")" = 700
check "private/ca.key.pem is mode 600" test "$(mode "${ks}/private/ca.key.pem")" = 600
for role in "${roles[@]}"; do
  check "enclave ${role}: key.pem is mode 600" test "$(mode "${ks}/enclaves/sigmaplan/${role}/key.pem")" = 600
done

# ---- certificates -------------------------------------------------------------
ca="${ks}/public/ca.cert.pem"
text() { openssl x509 -noout -text -in "$1"; }
check "CA is self-signed and verifies against itself" openssl verify -CAfile "${ca}" "${ca}"
check "CA key is ECDSA P-256 (prime256v1)" grep -q 'ASN1 OID: prime256v1' <(text "${ca}")
check "CA has basicConstraints critical CA:TRUE" grep -A1 -q 'Basic Constraints: critical' <(text "${ca}")
check "CA is CA:TRUE" grep -q 'CA:TRUE' <(text "${ca}")
check "CA signature is ecdsa-with-SHA256" grep -q 'Signature Algorithm: ecdsa-with-SHA256' <(text "${ca}")
check "CA private key matches the CA certificate" test \
  "$(openssl pkey -in "${ks}/private/ca.key.pem" -pubout)" = "$(openssl x509 -in "${ca}" -noout -pubkey)"
for role in "${roles[@]}"; do
  e="${ks}/enclaves/sigmaplan/${role}"
  check "${role}: cert.pem verifies against identity_ca.cert.pem" openssl verify -CAfile "${e}/identity_ca.cert.pem" "${e}/cert.pem"
  check "${role}: subject is CN=/sigmaplan/${role}" \
    test "$(openssl x509 -noout -subject -nameopt RFC2253 -in "${e}/cert.pem")" = "subject=CN=/sigmaplan/${role}"
  check "${role}: issuer is the CA's subject" \
    test "$(openssl x509 -noout -issuer -nameopt RFC2253 -in "${e}/cert.pem" | sed 's/^issuer=//')" = \
         "$(openssl x509 -noout -subject -nameopt RFC2253 -in "${ca}" | sed 's/^subject=//')"
  check "${role}: key is ECDSA P-256" grep -q 'ASN1 OID: prime256v1' <(text "${e}/cert.pem")
  check "${role}: certificate is CA:FALSE" grep -q 'CA:FALSE' <(text "${e}/cert.pem")
  check "${role}: key.pem matches cert.pem" test \
    "$(openssl pkey -in "${e}/key.pem" -pubout)" = "$(openssl x509 -in "${e}/cert.pem" -noout -pubkey)"
  check "${role}: certificate valid now (checkend 0)" openssl x509 -noout -checkend 0 -in "${e}/cert.pem"
  check "${role}: certificate valid 9.9 years from now" openssl x509 -noout -checkend $((3615 * 86400)) -in "${e}/cert.pem"
  check "${role}: certificate expires within 10 years" bash -c "! openssl x509 -noout -checkend $((3651 * 86400)) -in '${e}/cert.pem'"
done

# ---- S/MIME signatures --------------------------------------------------------
smime_content() {  # P7S CA_FILE OUT: verifies, writes the signed content (CRLF -> LF)
  openssl smime -verify -text -in "$1" -CAfile "$2" -out "$3.crlf" && tr -d '\r' <"$3.crlf" >"$3"
}
check "governance.p7s verifies against permissions_ca" \
  smime_content "${ks}/enclaves/governance.p7s" "${ks}/public/permissions_ca.cert.pem" "${tmp}/gov.out"
check "governance.p7s content = governance.xml" cmp "${tmp}/gov.out" "${ks}/enclaves/governance.xml"
check "governance.p7s is S/MIME text/plain, clear-signed (openssl smime -sign -text)" \
  grep -q '^Content-Type: text/plain' "${ks}/enclaves/governance.p7s"
for role in "${roles[@]}"; do
  e="${ks}/enclaves/sigmaplan/${role}"
  check "${role}: permissions.p7s verifies against permissions_ca" \
    smime_content "${e}/permissions.p7s" "${e}/permissions_ca.cert.pem" "${tmp}/${role}.out"
  check "${role}: permissions.p7s content = permissions.xml" cmp "${tmp}/${role}.out" "${e}/permissions.xml"
done
# Negative controls: the verification above would notice a change.
sed 's#<topic>rt/sigmaplan/detections</topic>#<topic>rt/cmd_vel</topic>#' "${ks}/enclaves/sigmaplan/tracker/permissions.p7s" \
  >"${tmp}/tampered.p7s"
check "a tampered permissions.p7s (tracker given rt/cmd_vel) fails verification" \
  bash -c "! openssl smime -verify -text -in '${tmp}/tampered.p7s' -CAfile '${ca}' -out /dev/null"
"${make_keystore}" "${tmp}/other" --workers 0 >/dev/null
check "a permissions.p7s signed by another keystore's CA fails verification" \
  bash -c "! openssl smime -verify -text -in '${tmp}/other/enclaves/sigmaplan/tracker/permissions.p7s' -CAfile '${ca}' -out /dev/null"
check "a certificate of another keystore fails verification against identity_ca" \
  bash -c "! openssl verify -CAfile '${ca}' '${tmp}/other/enclaves/sigmaplan/planner/cert.pem'"

# ---- governance and permissions XML ---------------------------------------------
# Facts from openssl for the XML check: role, subject, notBefore, notAfter (UTC).
: >"${tmp}/certs.txt"
for role in "${roles[@]}"; do
  c="${ks}/enclaves/sigmaplan/${role}/cert.pem"
  printf '%s\t%s\t%s\t%s\n' "${role}" \
    "$(openssl x509 -noout -subject -nameopt RFC2253 -in "${c}" | sed 's/^subject=//')" \
    "$(openssl x509 -noout -startdate -dateopt iso_8601 -in "${c}" | sed 's/^notBefore=//')" \
    "$(openssl x509 -noout -enddate -dateopt iso_8601 -in "${c}" | sed 's/^notAfter=//')" >>"${tmp}/certs.txt"
done
expected_grants >"${tmp}/grants.txt"
exclusive_publishers >"${tmp}/exclusive.txt"

xml_result=0
python3 - "${ks}" "${tmp}/certs.txt" "${tmp}/grants.txt" "${tmp}/exclusive.txt" "${domain}" \
  "${ros_node_roles}" "${tmp}/xml_counts" <<'PY' || xml_result=$?
import fnmatch, sys, xml.etree.ElementTree as ET
ks, certs_file, grants_file, exclusive_file, domain, ros_nodes, counts_file = sys.argv[1:8]
ros_nodes = ros_nodes.split()
fails = 0
checks = 0
def check(ok, what, detail="", quiet=False):
    global fails, checks
    checks += 1
    if ok and not quiet:
        print("ok   " + what)
    if not ok:
        fails += 1
        print("FAIL: " + what + (("\n    " + detail) if detail else ""))

def text(el, path):
    e = el.find(path)
    return None if e is None else (e.text or "").strip()

# Governance.
g = ET.parse(ks + "/enclaves/governance.xml").getroot()
rules = g.findall("domain_access_rules/domain_rule")
check(len(rules) == 1, "governance: one domain_rule")
r = rules[0]
check([e.text for e in r.findall("domains/id")] == [domain], "governance: domains = {%s}" % domain,
      ET.tostring(r.find("domains"), encoding="unicode"))
want = {
    "allow_unauthenticated_participants": "false",
    "enable_join_access_control": "true",
    "discovery_protection_kind": "ENCRYPT",
    "liveliness_protection_kind": "ENCRYPT",
}
for k, v in want.items():
    check(text(r, k) == v, "governance: %s = %s" % (k, v), "got %r" % text(r, k))
check(text(r, "rtps_protection_kind") in ("SIGN", "ENCRYPT"), "governance: rtps_protection_kind SIGN or ENCRYPT")
trs = r.findall("topic_access_rules/topic_rule")
check(len(trs) == 1 and text(trs[0], "topic_expression") == "*", "governance: one topic_rule, for '*'")
want_topic = {
    "enable_discovery_protection": "true",
    "enable_liveliness_protection": "true",
    "enable_read_access_control": "true",
    "enable_write_access_control": "true",
    "metadata_protection_kind": "ENCRYPT",
    "data_protection_kind": "ENCRYPT",
}
for k, v in want_topic.items():
    check(text(trs[0], k) == v, "governance topic_rule: %s = %s" % (k, v), "got %r" % text(trs[0], k))

# The table.
certs = {}
for line in open(certs_file):
    role, subject, nb, na = line.rstrip("\n").split("\t")
    certs[role] = (subject, nb, na)
roles = list(certs)
table = [l.split() for l in open(grants_file) if l.strip() and not l.startswith("#")]
def expected(role):
    want = {"publish": set(), "subscribe": set()}
    for who, kind, topic in table:
        if who == "@rosnode":
            if role not in ros_nodes:
                continue
        elif not fnmatch.fnmatchcase(role, who):
            continue
        want[kind].add(topic.replace("<node>", "/sigmaplan/" + role))
    return want

def iso(openssl_date):  # "2026-12-19 15:40:34Z" -> "2026-12-19T15:40:34"
    return openssl_date.rstrip("Z").replace(" ", "T")

granted = {}
for role in roles:
    p = ET.parse("%s/enclaves/sigmaplan/%s/permissions.xml" % (ks, role)).getroot()
    grants = p.findall("permissions/grant")
    check(len(grants) == 1, "%s: one grant" % role)
    gr = grants[0]
    subject, nb, na = certs[role]
    check(gr.get("name") == "/sigmaplan/" + role, "%s: grant name is the enclave /sigmaplan/%s" % (role, role))
    check(text(gr, "subject_name") == subject,
          "%s: subject_name = the certificate's subject (RFC 2253) %r" % (role, subject),
          "got %r" % text(gr, "subject_name"))
    check(text(gr, "validity/not_before") == iso(nb), "%s: not_before = cert notBefore %s" % (role, iso(nb)),
          "got %r" % text(gr, "validity/not_before"))
    check(text(gr, "validity/not_after") == iso(na), "%s: not_after = cert notAfter %s" % (role, iso(na)),
          "got %r" % text(gr, "validity/not_after"))
    check(text(gr, "default") == "DENY", "%s: default DENY" % role)
    check(not gr.findall("deny_rule"), "%s: no deny_rule (default DENY does it)" % role)
    got = {"publish": set(), "subscribe": set()}
    for rule in gr.findall("allow_rule"):
        ids = [e.text for e in rule.findall("domains/id")]
        check(ids == [domain] and not rule.findall("domains/id_range"),
              "%s: allow_rule for domain %s only" % (role, domain), "got ids %r" % ids, quiet=True)
        for kind in ("publish", "subscribe"):
            for t in rule.findall(kind + "/topics/topic"):
                got[kind].add(t.text.strip())
            check(not rule.findall(kind + "/partitions") and not rule.findall(kind + "/data_tags"),
                  "%s: no partitions or data_tags in %s" % (role, kind), quiet=True)
        check(not rule.findall("relay"), "%s: no relay grants" % role, quiet=True)
    want = expected(role)
    for kind in ("publish", "subscribe"):
        extra = sorted(got[kind] - want[kind])
        missing = sorted(want[kind] - got[kind])
        check(not extra and not missing, "%s may %s exactly the table's %d topics" % (role, kind, len(want[kind])),
              "not in the table: %s; missing: %s" % (extra, missing))
        for t in got[kind]:
            check(not any(c in t for c in "*?[]"), "%s: %s %s is a name, not a pattern" % (role, kind, t), quiet=True)
    granted[role] = got

# Exclusive publishers.
for line in open(exclusive_file):
    if not line.strip():
        continue
    topic, *allowed = line.split()
    pubs = sorted(r for r in roles if topic in granted[r]["publish"])
    bad = [r for r in pubs if not any(fnmatch.fnmatchcase(r, a) for a in allowed)]
    check(not bad and pubs, "only %s may publish %s (publishers: %s)" % (" ".join(allowed), topic, " ".join(pubs)),
          "also: %s" % bad)

print("xml checks: %d, failed: %d" % (checks, fails))
open(counts_file, "w").write("%d %d\n" % (checks, fails))
print("grants (publish | subscribe); every role also publishes ros_discovery_info and rt/rosout and reads ros_discovery_info:")
ros = {"ros_discovery_info", "rt/parameter_events"}
for role in roles:
    pub = sorted(t for t in granted[role]["publish"] - ros - {"rt/rosout"} if not t.startswith(("rr/", "rq/")))
    sub = sorted(t for t in granted[role]["subscribe"] - ros if not t.startswith(("rr/", "rq/")))
    extra = " (+ rt/parameter_events and its parameter services)" if role in ros_nodes else ""
    print("  %-10s publish %s | subscribe %s%s" % (role, " ".join(pub), " ".join(sub) or "-", extra))
sys.exit(1 if fails else 0)
PY
if [ -s "${tmp}/xml_counts" ]; then
  read -r xml_checks xml_failures <"${tmp}/xml_counts"
  checks=$((checks + xml_checks))
  failures=$((failures + xml_failures))
fi
if [ "${xml_result}" -ne 0 ] && [ ! -s "${tmp}/xml_counts" ]; then fail "the XML check did not run to its end (above)"; fi

# ---- default options, idempotence and --force -----------------------------------
ks2="${tmp}/default"
"${make_keystore}" "${ks2}" >"${tmp}/default.log"
check "default run makes simulator estimator tracker planner worker_1 worker_2" test \
  "$(cd "${ks2}/enclaves/sigmaplan" && find . -mindepth 1 -maxdepth 1 -printf '%f\n' | LC_ALL=C sort | tr '\n' ' ')" = \
  "estimator planner simulator tracker worker_1 worker_2 "
check "default domain is 42" grep -q '<id>42</id>' "${ks2}/enclaves/governance.xml"
sum_before="$(cd "${ks2}" && find . -type f -exec sha256sum {} + | LC_ALL=C sort)"
cp "${ks2}/public/ca.cert.pem" "${tmp}/first_ca.pem"
if "${make_keystore}" "${ks2}" >"${tmp}/again.log" 2>&1; then
  fail "a second run without --force must fail"
else
  ok
  echo "   second run without --force refused: $(cat "${tmp}/again.log")"
fi
check "the refused run left the keystore as it was" \
  test "${sum_before}" = "$(cd "${ks2}" && find . -type f -exec sha256sum {} + | LC_ALL=C sort)"
mkdir -p "${tmp}/nonempty" && touch "${tmp}/nonempty/something"
check "a non-empty directory is refused without --force" bash -c "! '${make_keystore}' '${tmp}/nonempty' >/dev/null 2>&1"
check "a second run with --force succeeds" "${make_keystore}" "${ks2}" --force --workers 1
check "--force made a new CA" bash -c "! cmp -s '${tmp}/first_ca.pem' '${ks2}/public/ca.cert.pem'"
check "--force --workers 1: worker_2 is gone" test ! -e "${ks2}/enclaves/sigmaplan/worker_2"
check "--force left no staging directory behind" test -z "$(find "${tmp}" -maxdepth 1 -name '.default.new.*')"
check "--domain 10-20 writes an id_range" grep -q '<min>10</min>' \
  <("${make_keystore}" "${tmp}/range" --domain 10-20 --workers 0 >/dev/null && cat "${tmp}/range/enclaves/governance.xml")
check "--domain 300 is refused" bash -c "! '${make_keystore}' '${tmp}/bad' --domain 300 >/dev/null 2>&1"
check "a refused run leaves nothing behind" test ! -e "${tmp}/bad"
"${make_keystore}" "${tmp}/ids" --workers w1,gpu_2 > /dev/null
check "--workers w1,gpu_2 makes worker_w1 and worker_gpu_2" \
  test -s "${tmp}/ids/enclaves/sigmaplan/worker_w1/permissions.p7s" -a \
  -s "${tmp}/ids/enclaves/sigmaplan/worker_gpu_2/permissions.p7s"
check "--workers w1,gpu_2 makes no worker_1" test ! -e "${tmp}/ids/enclaves/sigmaplan/worker_1"
check "--workers 'w 1' is refused" bash -c "! '${make_keystore}' '${tmp}/badid' --workers 'w 1' >/dev/null 2>&1"

echo "keystore_test: ${checks} checks, ${failures} failed"
[ "${failures}" -eq 0 ]
