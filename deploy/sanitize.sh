#!/usr/bin/env bash
# The real processes under a sanitizer: builds with -DSIGMAPLAN_SANITIZE=KIND
# into build-KIND (ASan + UBSan for "address", TSan for "thread") and runs
# the tests that start them: the lockstep pipeline on every vendor
# configuration (its checks hardly depend on speed, which a sanitizer costs
# 2x to 15x; under TSan on 2 cores a few steps still exceed the 2 s
# lockstep timeout and fail that check), the malformed-CDR and transport
# tests, and the unit tests.
# A sanitizer report ends the process (halt_on_error), so its test fails;
# the logs are kept where ctest prints them.
# Usage: deploy/sanitize.sh address|thread
#
# One report is not ours and is turned off: Fast DDS 2.9.1 deletes a
# DataReader's listener-side objects through a base pointer whose operator
# delete ASan sees with another size (new-delete-type-mismatch at reader
# deletion, inside libfastrtps). ASan has no per-site suppression for that
# check, so new_delete_type_mismatch=0 turns it off for the whole process.
# Leaks are not checked (detect_leaks=0): both DDS libraries keep
# process-wide singletons until exit. TSan: deploy/tsan.supp says what of
# Fast DDS (not instrumented) is suppressed and why; nothing of ours is.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
kind="${1:-}"
case "${kind}" in
  address | thread) ;;
  *)
    echo "usage: deploy/sanitize.sh address|thread" >&2
    exit 2
    ;;
esac
build_dir="build-${kind}"
SIGMAPLAN_BUILD_DIR="${build_dir}" deploy/build.sh -DSIGMAPLAN_SANITIZE="${kind}" > /dev/null
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=0:new_delete_type_mismatch=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$(pwd)/deploy/tsan.supp"
jobs="${SIGMAPLAN_JOBS:-2}"
# Unit and transport tests (the malformed-CDR ones included), then the
# lockstep pipelines: real processes over DDS.
ctest --test-dir "${build_dir}" -LE "integration|suite" --output-on-failure -j"${jobs}"
ctest --test-dir "${build_dir}" -R "^pipeline_(fastdds|cyclonedds|mixed)_lockstep$" \
  --output-on-failure
echo "sanitize: ${kind}: no report"
