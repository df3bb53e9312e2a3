#!/usr/bin/env bash
# Recording across processes: `sigmaplan-bag play` (on PLAYER_BACKEND) sends
# a bag of known messages (bag_sample_tool: eleven topics of ten types, one
# of them transient local, one outside the project's list) into DOMAIN;
# `sigmaplan-record` (on RECORDER_BACKEND) records them; every recorded
# message must be the sent one (bag_sample_tool compare: same payloads in
# order, each decoding, the same time span).
# Usage: record_test.sh BUILD_DIR SOURCE_DIR DOMAIN PLAYER_BACKEND RECORDER_BACKEND
set -euo pipefail
BUILD_DIR="$1"
SOURCE_DIR="$2"
DOMAIN="$3"
PLAYER="$4"
RECORDER="$5"
BAG_BIN="${BUILD_DIR}/services/bag"
CONFIG="${SOURCE_DIR}/deploy/config/pipeline_case1.pbtxt"  # its loopback DDS profiles
out="$(mktemp -d "${TMPDIR:-/tmp}/sigmaplan_record.XXXXXX")"
echo "logs: ${out} (DDS domain ${DOMAIN}, player ${PLAYER}, recorder ${RECORDER})"
recorder=""
on_exit() {
  local rc=$?
  if [ -n "${recorder}" ]; then
    kill -KILL "${recorder}" 2> /dev/null || true
    wait "${recorder}" 2> /dev/null || true
  fi
  if [ "${rc}" -ne 0 ]; then
    for f in "${out}"/*.out "${out}"/*.err; do
      [ -f "${f}" ] && echo "==== ${f}" && tail -n 20 "${f}"
    done
  fi
}
trap on_exit EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

"${BAG_BIN}/bag_sample_tool" write "${out}/sent" 25 20
topics="$("${BAG_BIN}/bag_sample_tool" topics)"
"${BAG_BIN}/sigmaplan-record" --config "${CONFIG}" --domain "${DOMAIN}" --backend "${RECORDER}" \
  --topics "${topics}" --output "${out}/recorded" > "${out}/record.out" 2> "${out}/record.err" &
recorder=$!
for _ in $(seq 100); do
  grep -q "recording 11 topics" "${out}/record.err" && break
  kill -0 "${recorder}" 2> /dev/null || fail "sigmaplan-record exited early"
  sleep 0.1
done
grep -q "recording 11 topics" "${out}/record.err" || fail "sigmaplan-record did not start"

# --delay 1: a Fast DDS writer that reports its Cyclone DDS reader matched
# can still lose its first sample to it (one of 25 on two topics, once in a
# CI run); the player waits a second after the match before it plays.
timeout 60 "${BAG_BIN}/sigmaplan-bag" play "${out}/sent" --config "${CONFIG}" --domain "${DOMAIN}" \
  --backend "${PLAYER}" --wait-matched 20 --delay 1 > "${out}/play.out" 2> "${out}/play.err" ||
  fail "sigmaplan-bag play failed"
cat "${out}/play.out"
grep -q "no reader matched" "${out}/play.err" && fail "a writer of the player was not matched"
grep -qx "played: 275 messages" "${out}/play.out" || fail "the player did not send 275 messages"

# Reliable readers: what was sent arrives; give the last samples a moment.
sleep 1
kill -INT "${recorder}"
status=0
for _ in $(seq 100); do
  kill -0 "${recorder}" 2> /dev/null || break
  sleep 0.1
done
wait "${recorder}" || status=$?
recorder=""
cat "${out}/record.out"
[ "${status}" -eq 0 ] || fail "sigmaplan-record exited with ${status} on SIGINT"
grep -q "^total:    275 messages$" "${out}/record.out" || fail "the recorder did not report 275 messages"

"${BAG_BIN}/bag_sample_tool" compare "${out}/sent" "${out}/recorded" | tee "${out}/compare.out"
grep -q "^compare: 11 topics, 275 messages" "${out}/compare.out" || fail "the recorded bag differs"
"${BAG_BIN}/sigmaplan-bag" info "${out}/recorded" > "${out}/info.out"
grep -qx "Messages:          275" "${out}/info.out" || fail "sigmaplan-bag info: $(cat "${out}/info.out")"
rm -rf "${out}"
echo "PASS: ${PLAYER} -> ${RECORDER}: 275 messages on 11 topics recorded as sent"
