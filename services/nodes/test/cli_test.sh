#!/usr/bin/env bash
# Command-line test of the four processes (ctest: nodes_cli_test): --help, exit
# codes and one-line errors. Every case exits in ParseNodeArgs, before a DDS
# participant is created; each run is capped at a few seconds so a process that
# starts up instead fails the test quickly.
# Usage: cli_test.sh ESTIMATOR PREDICTOR PLANNER SIM SOURCE_DIR
set -uo pipefail

if [[ $# -ne 5 ]]; then
  echo "usage: $0 ESTIMATOR PREDICTOR PLANNER SIM SOURCE_DIR" >&2
  exit 2
fi
estimator=$1
predictor=$2
planner=$3
sim=$4
cd "$5" || exit 2
config=deploy/config/pipeline_case1_lockstep.pbtxt
scenario=$PWD/deploy/config/case1_pipeline.pbtxt
[[ -f $config && -f $scenario ]] || { echo "FAIL: $config or $scenario missing" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect_exit CODE STDERR_FRAGMENT -- COMMAND...: runs COMMAND (at most 10 s),
# checks its exit status and (if the fragment is non-empty) that stderr contains
# the fragment; an exit 2 must be one line on stderr ending "(see --help)".
expect_exit() {
  local want=$1 fragment=$2
  shift 3
  timeout -k 2 10 "$@" </dev/null >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [[ $got -eq 124 || $got -eq 137 ]]; then
    fail "'$*' did not exit within 10 s (started up?); stderr: $(head -c 2000 "$tmp/err")"
    return
  fi
  if [[ $got -ne $want ]]; then
    fail "'$*' exited $got, expected $want; stderr: $(head -c 2000 "$tmp/err")"
    return
  fi
  if [[ -n $fragment ]] && ! grep -qF -- "$fragment" "$tmp/err"; then
    fail "'$*': stderr lacks '$fragment': $(cat "$tmp/err")"
  fi
  if [[ $want -eq 2 ]]; then
    [[ $(wc -l <"$tmp/err") -eq 1 ]] || fail "'$*': error is not one line: $(cat "$tmp/err")"
    [[ $(tail -n1 "$tmp/err") == *"(see --help)" ]] ||
      fail "'$*': error does not end with '(see --help)': $(cat "$tmp/err")"
  fi
}

# Configurations with one bad value each (the scenario by absolute path).
printf '# bad worker threads\nscenario: "%s"\nworker {\n  threads: 0\n}\n' "$scenario" \
  >"$tmp/bad_threads.pbtxt"
printf 'scenario: "%s"\ntransport { domain_id: 300 }\n' "$scenario" >"$tmp/bad_domain.pbtxt"
printf 'scenario: "%s"\nplanner {\n  shard_dedline_ms: 5\n}\n' "$scenario" >"$tmp/bad_field.pbtxt"
printf 'scenario: "no-such-scenario.pbtxt"\n' >"$tmp/bad_scenario.pbtxt"

for role in estimator predictor planner sim; do
  bin=${!role}
  id=()
  [[ $role == predictor ]] && id=(--id w1)

  # --help: exit 0, usage on stdout naming the flags, nothing on stderr.
  expect_exit 0 "" -- "$bin" --help
  grep -qF "usage: sigmaplan-$role" "$tmp/out" || fail "$role --help: no usage line: $(cat "$tmp/out")"
  flags=(--config --domain --backend --help)
  [[ $role == predictor ]] && flags+=(--id)
  [[ $role == sim ]] && flags+=(--out-dir)
  [[ $role == planner ]] && flags+=(--sample-markers --sample-markers-every)
  for flag in "${flags[@]}"; do
    grep -qF -- "$flag" "$tmp/out" || fail "$role --help does not name $flag"
  done
  grep -qF "example" "$tmp/out" || fail "$role --help has no example"
  [[ -s $tmp/err ]] && fail "$role --help wrote to stderr: $(cat "$tmp/err")"
  # --help wins over anything else on the line.
  expect_exit 0 "" -- "$bin" --config "$tmp/bad_threads.pbtxt" --bogus --help

  # No --config.
  expect_exit 2 "missing required flag '--config'" -- "$bin" "${id[@]}"
  expect_exit 2 "sigmaplan-$role:" -- "$bin" "${id[@]}"
  # Flags.
  expect_exit 2 "unknown flag '--bogus'" -- "$bin" --config "$config" "${id[@]}" --bogus
  expect_exit 2 "needs a value" -- "$bin" "${id[@]}" --config
  # Bad values in the configuration: file:line:col: field.
  expect_exit 2 "$tmp/bad_threads.pbtxt:4:3: worker.threads: must be in [1, 256], got 0" -- \
    "$bin" --config "$tmp/bad_threads.pbtxt" "${id[@]}"
  expect_exit 2 "$tmp/bad_domain.pbtxt:2:13: transport.domain_id" -- \
    "$bin" --config "$tmp/bad_domain.pbtxt" "${id[@]}"
  expect_exit 2 "$tmp/bad_field.pbtxt:3:" -- "$bin" --config "$tmp/bad_field.pbtxt" "${id[@]}"
  grep -qF "shard_dedline_ms" "$tmp/err" || fail "$role: unknown field not named: $(cat "$tmp/err")"
  expect_exit 2 "$tmp/bad_scenario.pbtxt:1:1: pipeline.scenario: cannot open" -- \
    "$bin" --config "$tmp/bad_scenario.pbtxt" "${id[@]}"
  expect_exit 2 "$tmp/missing.pbtxt" -- "$bin" --config "$tmp/missing.pbtxt" "${id[@]}"
  # --domain out of range or not a number.
  expect_exit 2 "--domain" -- "$bin" --config "$config" "${id[@]}" --domain 999
  grep -qF "999" "$tmp/err" || fail "$role --domain 999: value not named: $(cat "$tmp/err")"
  expect_exit 2 "--domain" -- "$bin" --config "$config" "${id[@]}" --domain -1
  expect_exit 2 "--domain" -- "$bin" --config "$config" "${id[@]}" --domain x1
  # The backend: --backend over SIGMAPLAN_DDS_BACKEND over transport.backend.
  expect_exit 2 "--backend: unknown DDS backend 'opendds' (fastdds or cyclonedds)" -- \
    "$bin" --config "$config" "${id[@]}" --backend opendds
  expect_exit 2 "SIGMAPLAN_DDS_BACKEND: unknown DDS backend 'rti'" -- \
    env SIGMAPLAN_DDS_BACKEND=rti "$bin" --config "$config" "${id[@]}"
  expect_exit 2 "--backend: unknown DDS backend 'opendds'" -- \
    env SIGMAPLAN_DDS_BACKEND=rti "$bin" --config "$config" "${id[@]}" --backend opendds
done

# A robot file (no simulation) runs every role but the simulator.
printf 'robot: "%s"\n' "$(dirname "$scenario")/robot_case1.pbtxt" >"$tmp/robot.pbtxt"
expect_exit 2 "robot.pbtxt names a robot file, not a scenario: there is no world to simulate" -- \
  "$sim" --config "$tmp/robot.pbtxt"

# The predictor needs --id; the others do not take it.
expect_exit 2 "missing required flag '--id'" -- "$predictor" --config "$config"
expect_exit 2 "needs a" -- "$predictor" --config "$config" --id ""
# Readers refuse worker ids longer than 256 bytes: refused at start.
expect_exit 2 "--id must have 1 to 256 bytes, not 257" -- "$predictor" --config "$config" \
  --id "$(printf 'w%.0s' $(seq 257))"
for role in estimator planner sim; do
  bin=${!role}
  expect_exit 2 "unknown flag '--id'" -- "$bin" --config "$config" --id w1
done

# The planner's marker flags: counts in range, numbers only.
expect_exit 2 "--sample-markers" -- "$planner" --config "$config" --sample-markers -1
expect_exit 2 "--sample-markers" -- "$planner" --config "$config" --sample-markers many
expect_exit 2 "--sample-markers-every" -- "$planner" --config "$config" --sample-markers-every 0

if [[ $failures -ne 0 ]]; then
  echo "nodes_cli_test: $failures failure(s)" >&2
  exit 1
fi
echo "nodes_cli_test: OK"
