# Shared by the pipeline integration tests (sourced).
# Args of every test: BUILD_DIR SOURCE_DIR DOMAIN [VENDORS]
#   VENDORS: fastdds (default), cyclonedds or mixed (deploy/pipeline.sh,
#   pipeline_backend).
set -euo pipefail
BUILD_DIR="$1"
SOURCE_DIR="$2"
DOMAIN="$3"
VENDORS="${4:-fastdds}"
PIPELINE_BIN="${BUILD_DIR}/services/nodes"
PIPELINE_LOGS="$(mktemp -d "${TMPDIR:-/tmp}/sigmaplan_it.XXXXXX")"
source "${SOURCE_DIR}/deploy/pipeline.sh"
CONFIG_RT="${SOURCE_DIR}/deploy/config/pipeline_case1.pbtxt"
CONFIG_LOCKSTEP="${SOURCE_DIR}/deploy/config/pipeline_case1_lockstep.pbtxt"
echo "logs: ${PIPELINE_LOGS} (DDS domain ${DOMAIN}, vendors: ${VENDORS})"

# backend_of ROLE: the DDS implementation ROLE runs on under VENDORS.
backend_of() { pipeline_backend "${VENDORS}" "$1"; }

# role_start NAME ROLE CONFIG ARGS...: one role in the background, on this
# test's domain and its backend.
role_start() {
  local name="$1" role="$2" config="$3"
  shift 3
  pipeline_role "${VENDORS}" "${name}" "${role}" --config "${config}" --domain "${DOMAIN}" "$@"
}

on_exit() {
  local rc=$?
  pipeline_stop
  if [ "${rc}" -ne 0 ]; then
    for f in "${PIPELINE_LOGS}"/*.log; do
      echo "==== ${f} (last 15 lines)"
      tail -n 15 "${f}"
    done
  fi
}
trap on_exit EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# start_pipeline CONFIG WORKERS...: estimator, workers, planner.
start_pipeline() {
  local config="$1" w
  shift
  role_start estimator estimator "${config}"
  for w in "$@"; do
    role_start "${w}" predictor "${config}" --id "${w}"
  done
  role_start planner planner "${config}"
}

# bounded SECONDS CMD...: CMD with a time limit; on a hang, every thread's
# stack goes to stderr (gdb, where installed) before CMD is killed.
bounded() {
  local limit="$1" pid waited=0
  shift
  "$@" &
  pid=$!
  while kill -0 "${pid}" 2> /dev/null; do
    if [ "${waited}" -ge "$((limit * 10))" ]; then
      echo "TIMEOUT: $* ran longer than ${limit} s; its threads:" >&2
      command -v gdb > /dev/null &&
        timeout 30 gdb -batch -p "${pid}" -ex "thread apply all bt" >&2 2> /dev/null || true
      kill -9 "${pid}" 2> /dev/null || true
      wait "${pid}" || true
      return 124
    fi
    sleep 0.1
    waited=$((waited + 1))
  done
  wait "${pid}"
}

# run_sim CONFIG OUT_DIR: the simulator in the foreground; its summary on stdout.
run_sim() {
  timeout 120 "${PIPELINE_BIN}/sigmaplan-sim" --config "$1" --domain "${DOMAIN}" --out-dir "$2" \
    --backend "$(backend_of sim)" \
    2> "${PIPELINE_LOGS}/sim.log" | tee "$2/summary.txt"
}

# same_as_episode RUN_DIR WHAT: RUN_DIR's lockstep trajectory (step, t, robot
# x, y, theta, command x, y) is the in-process episode's of case 1, seed 1,
# to the printed digit; else fail "WHAT's trajectory differs ...".
same_as_episode() {
  "${BUILD_DIR}/services/tools/sigmaplan-episode" \
    --scenario "${SOURCE_DIR}/deploy/config/case1_pipeline.pbtxt" --seed 1 --quiet \
    --out-dir "${PIPELINE_LOGS}/episode" > "${PIPELINE_LOGS}/episode.txt"
  cmp <(cut -d, -f1-7 "${PIPELINE_LOGS}/episode/steps.csv") <(cut -d, -f1-7 "$1/steps.csv") ||
    fail "$2's trajectory differs from the in-process episode"
}

# in_ns NS NAME ROLE ARGS...: a role started on "host" NS (a network
# namespace: two_hosts_test.sh, lossy_link_test.sh).
in_ns() {
  local ns="$1" name="$2" role="$3"
  shift 3
  ip netns exec "${ns}" "${PIPELINE_BIN}/sigmaplan-${role}" "$@" > "${PIPELINE_LOGS}/${name}.log" 2>&1 &
  PIPELINE_PIDS["${name}"]=$!
}

# wait_for_log FILE PATTERN SECONDS: until FILE has a line matching PATTERN
# (status 1 if it has none after SECONDS).
wait_for_log() {
  local i
  for i in $(seq $(($3 * 10))); do
    grep -q "$2" "$1" 2> /dev/null && return 0
    sleep 0.1
  done
  return 1
}

# field NAME FILE: the value after "NAME:" in a summary.
field() { grep -m1 "^$1:" "$2" | sed "s/^$1: *//"; }

# ms_of "HH:MM:SS.mmmZ ..." -> milliseconds since midnight (UTC).
ms_of() {
  local t="${1%%Z*}"
  local h="${t:0:2}" m="${t:3:2}" s="${t:6:2}" ms="${t:9:3}"
  echo $(((10#$h * 3600 + 10#$m * 60 + 10#$s) * 1000 + 10#$ms))
}
