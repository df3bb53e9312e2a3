#!/usr/bin/env bash
# Starts one sigmaplan role on this host, in the foreground (Ctrl-C or
# SIGTERM stops it cleanly). This is how the services are spread over
# machines: run each role where it should live, all with the same pipeline
# file (and a DDS profile that reaches the other hosts).
#
#   deploy/launch.sh ROLE --config FILE [--domain ID] [--backend NAME] [--id NAME] [--out-dir DIR]
#
# ROLE: estimator | predictor (needs --id, unique per worker) | planner | sim
# --backend: fastdds or cyclonedds (else SIGMAPLAN_DDS_BACKEND, else the
#            file's transport.backend); processes of both vendors interoperate.
# Env:  SIGMAPLAN_BUILD_DIR (default: build); builds first if the binary is missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${SIGMAPLAN_BUILD_DIR:-${root}/build}"

usage() { sed -n '2,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
role="${1:-}"
case "${role}" in
  estimator | predictor | planner | sim) shift ;;
  -h | --help) usage; exit 0 ;;
  "") usage >&2; exit 2 ;;
  *) echo "launch.sh: unknown role '${role}' (estimator, predictor, planner, sim)" >&2; exit 2 ;;
esac
bin="${build_dir}/services/nodes/sigmaplan-${role}"
if [ ! -x "${bin}" ]; then
  echo "launch.sh: ${bin} not built yet: running deploy/build.sh" >&2
  SIGMAPLAN_BUILD_DIR="${build_dir}" "${root}/deploy/build.sh" >&2
fi
exec "${bin}" "$@"
