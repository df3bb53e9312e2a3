#!/usr/bin/env bash
# Builds sigmaplan and runs case 1 as the multi-process pipeline on loopback,
# in real time at 20 Hz: simulator, estimator, two predictor workers and the
# planner, each its own process talking over DDS (Fast DDS unless VENDORS
# says otherwise). Prints the run's summary and writes CSVs, plots and every
# process's log.
# Env: OUT (default: out/demo), SIGMAPLAN_BUILD_DIR (default: build),
#      SIGMAPLAN_DOMAIN (default: the config's, 42), CONFIG (default:
#      deploy/config/pipeline_case1.pbtxt), VENDORS (fastdds (default),
#      cyclonedds, or mixed: sim and estimator on Cyclone DDS, the rest on
#      Fast DDS), SECURE=1 (DDS Security: a fresh keystore in OUT/keystore,
#      every process authenticated as its role with its own permissions,
#      discovery and data encrypted; fastdds or cyclonedds, not mixed).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"
out_dir="${OUT:-out/demo}"
config="${CONFIG:-deploy/config/pipeline_case1.pbtxt}"
vendors="${VENDORS:-fastdds}"
domain=()
[ -n "${SIGMAPLAN_DOMAIN:-}" ] && domain=(--domain "${SIGMAPLAN_DOMAIN}")

mkdir -p "${out_dir}/logs"
echo "demo: building (log: ${out_dir}/build.log)"
if ! deploy/build.sh > "${out_dir}/build.log" 2>&1; then
  tail -n 30 "${out_dir}/build.log" >&2
  echo "demo: build failed, see ${out_dir}/build.log" >&2
  exit 1
fi

PIPELINE_BIN="${build_dir}/services/nodes"
PIPELINE_LOGS="${out_dir}/logs"
source deploy/pipeline.sh
if [ "${SECURE:-0}" = 1 ]; then
  [ "${vendors}" != mixed ] || { echo "demo: SECURE=1 needs VENDORS=fastdds or cyclonedds" >&2; exit 2; }
  rm -rf "${out_dir}/keystore"
  # A throwaway keystore: valid on every domain, whatever the file or SIGMAPLAN_DOMAIN says.
  deploy/security/make_keystore.sh "${out_dir}/keystore" --workers w1,w2 --domain 0-232 \
    > "${out_dir}/keystore.log"
  export ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE="${out_dir}/keystore"
  echo "demo: DDS Security on (keystore: ${out_dir}/keystore)"
fi
trap pipeline_stop EXIT
pipeline_backend "${vendors}" sim > /dev/null  # an unknown VENDORS fails here, before anything starts
echo "demo: starting estimator, predictor workers w1 and w2, planner on ${vendors} (logs: ${PIPELINE_LOGS}/)"
pipeline_role "${vendors}" estimator estimator --config "${config}" "${domain[@]}"
pipeline_role "${vendors}" w1 predictor --config "${config}" --id w1 "${domain[@]}"
pipeline_role "${vendors}" w2 predictor --config "${config}" --id w2 "${domain[@]}"
pipeline_role "${vendors}" planner planner --config "${config}" "${domain[@]}"
echo "demo: simulator running $(basename "${config}") in real time"
sim_status=0
"${PIPELINE_BIN}/sigmaplan-sim" --config "${config}" "${domain[@]}" --out-dir "${out_dir}" \
  --backend "$(pipeline_backend "${vendors}" sim)" 2> "${PIPELINE_LOGS}/sim.log" || sim_status=$?
failed=0
pipeline_check "demo: " "${sim_status}" || failed=1
pipeline_stop
trap - EXIT
if [ "${failed}" -ne 0 ]; then
  echo "demo: failed; every process's log is in ${PIPELINE_LOGS}/" >&2
  exit 1
fi
grep -h " timings " "${PIPELINE_LOGS}/planner.log" | sed 's/^/demo: planner /' || true

/usr/bin/python3 deploy/plots/plot_episode.py "${out_dir}" > /dev/null
echo "demo: outputs in ${out_dir}/"
find "${out_dir}" -maxdepth 1 -name '*.png' -print | sort | sed 's/^/  /'
