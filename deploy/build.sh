#!/usr/bin/env bash
# Bootstraps, configures (Release) and builds sigmaplan.
# Usage: deploy/build.sh [extra cmake configure args...]
# Env:   SIGMAPLAN_BUILD_DIR (default: build, relative to the repo root)
#        SIGMAPLAN_JOBS      (default: 2)
#        SIGMAPLAN_MARCH     (default: x86-64-v4 where this CPU has AVX-512,
#                            else x86-64-v3 where it has AVX2, else empty =
#                            portable) the -march of the build. The batched
#                            rollouts vectorise with AVX2 and run about 1.6x
#                            faster again with AVX-512 (README, "Building");
#                            results are the same bits either way.
# Two builds of one build directory at once wait for each other (a lock in
# it); cmake configures again only when its arguments, or the installed
# packages, changed since the last configure (the build step itself re-runs
# it when a CMakeLists.txt changed).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${SIGMAPLAN_BUILD_DIR:-build}"

deploy/bootstrap.sh
if [ -z "${SIGMAPLAN_MARCH+set}" ]; then
  SIGMAPLAN_MARCH=""
  has() { grep -qw "$1" /proc/cpuinfo 2>/dev/null; }
  if has avx2 && has fma; then
    SIGMAPLAN_MARCH=x86-64-v3
    if has avx512f && has avx512bw && has avx512cd && has avx512dq && has avx512vl; then
      SIGMAPLAN_MARCH=x86-64-v4
    fi
  fi
fi
mkdir -p "${build_dir}"
exec 9> "${build_dir}/.build.lock"
if ! flock -n 9; then
  echo "build.sh: waiting for another build of ${build_dir}" >&2
  flock 9
fi
configure=(cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release
  -DSIGMAPLAN_MARCH="${SIGMAPLAN_MARCH}" "$@")
stamp="${build_dir}/.configured_with"
if [ ! -f "${build_dir}/CMakeCache.txt" ] || [ ! -f "${stamp}" ] ||
  [ "$(cat "${stamp}")" != "${configure[*]}" ] || [ /var/lib/dpkg/status -nt "${stamp}" ]; then
  rm -f "${stamp}"
  "${configure[@]}"
  echo "${configure[*]}" > "${stamp}"
fi
cmake --build "${build_dir}" -j"${SIGMAPLAN_JOBS:-2}"
