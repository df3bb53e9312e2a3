# Sourced by deploy/demo.sh, the integration tests and the pipeline
# benchmark: start the roles of one host in the background, stop them all.
#   pipeline_start NAME ROLE ARGS...   logs to ${PIPELINE_LOGS}/NAME.log
#   pipeline_stop [NAME]               SIGTERM, then SIGKILL after 5 s
#   pipeline_kill NAME                 SIGKILL (a crash)
#   pipeline_backend VENDORS ROLE      the --backend of ROLE in a vendor
#                                      configuration (below)
#   pipeline_role VENDORS NAME ROLE ARGS...  pipeline_start with that --backend
#   pipeline_long_run DIR STEPS [SED_ARGS...]  configuration files of case 1
#                                      (or PIPELINE_CASE=hospital) for a run
#                                      of STEPS steps (below)
#   pipeline_check PREFIX SIM_STATUS   after the simulator ran (its log in
#                                      ${PIPELINE_LOGS}/sim.log): each role no
#                                      longer running and a failed simulator,
#                                      with status and last log line (stderr);
#                                      status 1 if there was any
# Needs PIPELINE_BIN (folder of the sigmaplan-* binaries) and PIPELINE_LOGS.

declare -gA PIPELINE_PIDS=()

pipeline_start() {
  local name="$1" role="$2"
  shift 2
  "${PIPELINE_BIN}/sigmaplan-${role}" "$@" > "${PIPELINE_LOGS}/${name}.log" 2>&1 &
  PIPELINE_PIDS["${name}"]=$!
}

pipeline_check() {
  local prefix="$1" sim_status="$2" name pid status rc=0
  # Roles that fail as the simulator did (a bad file): let them end first.
  [ "${sim_status}" -eq 0 ] || sleep 1
  for name in "${!PIPELINE_PIDS[@]}"; do
    pid="${PIPELINE_PIDS[${name}]}"
    kill -0 "${pid}" 2> /dev/null && continue
    status=0
    wait "${pid}" 2> /dev/null || status=$?
    echo "${prefix}${name} exited early (status ${status}): $(tail -n 1 "${PIPELINE_LOGS}/${name}.log")" >&2
    rc=1
  done
  if [ "${sim_status}" -ne 0 ]; then
    echo "${prefix}the simulator failed (status ${sim_status}): $(tail -n 1 "${PIPELINE_LOGS}/sim.log")" >&2
    rc=1
  fi
  return "${rc}"
}

pipeline_kill() {
  local pid="${PIPELINE_PIDS[$1]:-}"
  [ -n "${pid}" ] && kill -KILL "${pid}" 2> /dev/null || true
  [ -n "${pid}" ] && wait "${pid}" 2> /dev/null || true
  unset "PIPELINE_PIDS[$1]"
}

pipeline_stop() {
  local names=("$@") name pid i
  [ ${#names[@]} -eq 0 ] && names=("${!PIPELINE_PIDS[@]}")
  for name in "${names[@]}"; do
    pid="${PIPELINE_PIDS[${name}]:-}"
    [ -n "${pid}" ] && kill -TERM "${pid}" 2> /dev/null || true
  done
  for name in "${names[@]}"; do
    pid="${PIPELINE_PIDS[${name}]:-}"
    [ -z "${pid}" ] && continue
    for i in $(seq 50); do
      kill -0 "${pid}" 2> /dev/null || break
      sleep 0.1
    done
    kill -KILL "${pid}" 2> /dev/null || true
    wait "${pid}" 2> /dev/null || true
    unset "PIPELINE_PIDS[${name}]"
  done
}

# Vendor configurations of a deployment: fastdds or cyclonedds (every
# process on it), or mixed: the simulator and the estimator (the robot and
# perception side) on Cyclone DDS, the predictor workers, the planner and
# anything else (e.g. a user's tracker) on Fast DDS.
pipeline_backend() {
  case "$1" in
    fastdds | cyclonedds) echo "$1" ;;
    mixed) case "$2" in sim | estimator) echo cyclonedds ;; *) echo fastdds ;; esac ;;
    *) echo "unknown vendor configuration '$1' (fastdds, cyclonedds or mixed)" >&2; return 2 ;;
  esac
}

pipeline_role() {
  local vendors="$1" name="$2" role="$3" backend
  shift 3
  backend="$(pipeline_backend "${vendors}" "${role}")"
  pipeline_start "${name}" "${role}" --backend "${backend}" "$@"
}

# pipeline_long_run DIR STEPS [SED_ARGS...]: DIR/scenario.pbtxt, the
# pipeline's scenario for STEPS steps, edited further by SED_ARGS (sed -e
# ...), and DIR/pipeline.pbtxt naming it, all paths absolute. The scenario is
# case 1 with the goal out of reach (at the goal the planner would stop
# planning), or with PIPELINE_CASE=hospital the hospital as it is (robot 1's
# goal far down the corridor). DIR must be absolute; run from the repository
# root.
pipeline_long_run() {
  local dir="$1" steps="$2" root scenario config
  shift 2
  root="$(pwd)"
  case "${PIPELINE_CASE:-case1}" in
    case1)
      scenario=deploy/config/case1_pipeline.pbtxt config=deploy/config/pipeline_case1.pbtxt
      sed -e "s/^episode_steps: .*/episode_steps: ${steps}/" \
        -e "s/^goal { .* }/goal { x: -100000 y: -100000 }/" "$@" "${scenario}" > "${dir}/scenario.pbtxt"
      if ! grep -q "^goal { x: -100000" "${dir}/scenario.pbtxt"; then
        echo "pipeline_long_run: no goal line to move in ${scenario}" >&2
        return 2
      fi
      ;;
    hospital)
      scenario=deploy/config/hospital.pbtxt config=deploy/config/pipeline_hospital.pbtxt
      sed -e "s/^episode_steps: .*/episode_steps: ${steps}/" \
        -e "s#map: \"hospital/#map: \"${root}/deploy/config/hospital/#" "$@" "${scenario}" \
        > "${dir}/scenario.pbtxt"
      ;;
    *)
      echo "pipeline_long_run: PIPELINE_CASE is case1 or hospital, not '${PIPELINE_CASE}'" >&2
      return 2
      ;;
  esac
  sed -e "s#^scenario: .*#scenario: \"${dir}/scenario.pbtxt\"#" \
    -e "s#: \"\.\./dds/#: \"${root}/deploy/dds/#" \
    -e "s/^  steps: .*/  steps: ${steps}/" \
    "${config}" > "${dir}/pipeline.pbtxt"
}
