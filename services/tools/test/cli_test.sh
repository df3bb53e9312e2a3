#!/usr/bin/env bash
# End-to-end test of sigmaplan-episode and sigmaplan-eval (ctest: tools_cli_test).
# Usage: cli_test.sh SIM_BINARY EVAL_BINARY SOURCE_DIR
# Runs one real episode (~5-10 s) and a 2-variant x 2-episode evaluation, then
# short episodes and a 2 x 3 evaluation of a scenario family.
set -uo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: $0 SIM_BINARY EVAL_BINARY SOURCE_DIR" >&2
  exit 2
fi
sim=$1
eval_bin=$2
cd "$3" || exit 2
scenario=deploy/config/case1_paper.pbtxt

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect_exit CODE STDERR_FRAGMENT -- COMMAND...: runs COMMAND, checks its exit
# status and (if the fragment is non-empty) that stderr contains the fragment.
expect_exit() {
  local want=$1 fragment=$2
  shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [[ $got -ne $want ]]; then
    fail "'$*' exited $got, expected $want; stderr: $(cat "$tmp/err")"
    return
  fi
  if [[ -n $fragment ]] && ! grep -qF -- "$fragment" "$tmp/err"; then
    fail "'$*': stderr lacks '$fragment': $(cat "$tmp/err")"
  fi
  if [[ $want -eq 2 ]] && ! grep -qF -- "see --help" "$tmp/err"; then
    fail "'$*': stderr lacks 'see --help': $(cat "$tmp/err")"
  fi
  if [[ $want -eq 2 && $(wc -l <"$tmp/err") -ne 1 ]]; then
    fail "'$*': error is not one line: $(cat "$tmp/err")"
  fi
}

# --help
for bin in "$sim" "$eval_bin"; do
  expect_exit 0 "" -- "$bin" --help
  grep -qF -- "--scenario" "$tmp/out" || fail "$bin --help does not list --scenario"
  grep -qF -- "example" "$tmp/out" || fail "$bin --help has no example"
done

# Bad input: exit 2 with a clear one-line message.
expect_exit 2 "unknown flag" -- "$sim" --scenario "$scenario" --bogus
expect_exit 2 "unknown flag" -- "$eval_bin" --bogus
expect_exit 2 "ecut-bogus" -- "$sim" --scenario "$scenario" --variant ecut-bogus
expect_exit 2 "ecut-bogus" -- "$eval_bin" --scenario "$scenario" --variants ecut-aware,ecut-bogus \
  --episodes 1
expect_exit 2 "no-such-file.pbtxt" -- "$sim" --scenario "$tmp/no-such-file.pbtxt"
expect_exit 2 "no-such-file.pbtxt" -- "$eval_bin" --scenario "$tmp/no-such-file.pbtxt" \
  --variants ecut-aware --episodes 1
expect_exit 2 "needs a value" -- "$sim" --scenario
expect_exit 2 "--seed" -- "$sim" --scenario "$scenario" --seed 3x
expect_exit 2 "--episodes" -- "$eval_bin" --scenario "$scenario" --variants ecut-aware --episodes two
expect_exit 2 "--jobs" -- "$eval_bin" --scenario "$scenario" --variants ecut-aware --episodes 1 --jobs 0
expect_exit 2 "--out-dir" -- "$sim" --scenario "$scenario" --plots
printf 'name: "broken"\nmppi { samples: -3 }\n' >"$tmp/bad.pbtxt"
expect_exit 2 "bad.pbtxt:2:" -- "$sim" --scenario "$tmp/bad.pbtxt"

# One real episode: summary on stdout, CSVs with the plot scripts' headers.
expect_exit 0 "" -- "$sim" --scenario "$scenario" --seed 3 --out-dir "$tmp/sim" --quiet \
  --record "$tmp/sim/episode.rec"
for field in "variant:  *ecut-aware" "seed:  *3" "goal reached:" "min distance to people:" \
  "agent violations:" "cumulative Q_c:" "planner ms/iteration:"; do
  grep -q -- "$field" "$tmp/out" || fail "sim summary lacks '$field'"
done
[[ -s $tmp/err ]] && fail "--quiet run wrote to stderr: $(cat "$tmp/err")"
check_csv() {  # FILE HEADER ROWS
  [[ -f $1 ]] || { fail "$1 missing"; return; }
  [[ $(head -n1 "$1") == "$2" ]] || fail "$1 header: $(head -n1 "$1")"
  local rows=$(($(wc -l <"$1") - 1))
  [[ $rows -eq $3 ]] || fail "$1 has $rows data rows, expected $3"
}
check_csv "$tmp/sim/steps.csv" \
  "step,t,robot_x,robot_y,robot_theta,cmd_x,cmd_y,stage_cost,cum_cost,cum_qc,min_agent_dist,min_obstacle_dist,planner_ms,min_agent_clearance" 70
check_csv "$tmp/sim/agents.csv" "step,agent,x,y" 700
check_csv "$tmp/sim/world.csv" "kind,x,y,r" 4
# Case 1 has no walls and no map: neither walls.csv nor map.txt.
[[ -e $tmp/sim/walls.csv || -e $tmp/sim/map.txt ]] && fail "case 1 wrote walls.csv or map.txt"
[[ -s $tmp/sim/episode.rec ]] || fail "recording missing or empty"

# A small evaluation.
expect_exit 0 "" -- "$eval_bin" --scenario "$scenario" --episodes 2 \
  --variants const-velocity,ecut-aware --jobs 2 --out-dir "$tmp/eval"
summary=$tmp/eval/summary.md
[[ -f $summary ]] || fail "summary.md missing"
for variant in const-velocity ecut-aware; do
  grep -q "^| $variant | 2 |" "$summary" || fail "summary.md has no row for $variant"
done
cmp -s "$summary" "$tmp/out" || fail "stdout differs from summary.md"
grep -qF "episodes" "$tmp/err" || fail "no progress bar on stderr"
check_csv "$tmp/eval/steps.csv" \
  "variant,episode,seed,step,t,cum_cost,cum_qc,min_agent_dist,min_obstacle_dist,planner_ms,robot_x,robot_y,min_agent_clearance" 280
# Sorted by the variant order given, then episode, then step; paired seeds.
[[ $(sed -n 2p "$tmp/eval/steps.csv" | cut -d, -f1-4) == "const-velocity,0,1,0" ]] ||
  fail "first eval row: $(sed -n 2p "$tmp/eval/steps.csv")"
[[ $(tail -n1 "$tmp/eval/steps.csv" | cut -d, -f1-4) == "ecut-aware,1,2,69" ]] ||
  fail "last eval row: $(tail -n1 "$tmp/eval/steps.csv")"
# Episode 0 of the evaluation is the sim run with seed 1.
expect_exit 0 "" -- "$sim" --scenario "$scenario" --variant ecut-aware --seed 1 --out-dir "$tmp/sim1" \
  --quiet
cmp -s <(grep '^ecut-aware,0,' "$tmp/eval/steps.csv" | cut -d, -f5-9) \
  <(tail -n +2 "$tmp/sim1/steps.csv" | cut -d, -f2,9-12) ||
  fail "eval episode 0 differs from sim --seed 1"

# A scenario family (30 steps of deploy/config/families/crowd20.pbtxt):
# --seed S runs its instance S, --write-instance writes it, and the written
# file replays the episode; eval runs episode e on instance seed-base + e for
# every variant, and --instances-dir writes those.
family=$tmp/crowd20.pbtxt
sed 's/^episode_steps: 300$/episode_steps: 30/' deploy/config/families/crowd20.pbtxt >"$family"
grep -qx "episode_steps: 30" "$family" || fail "could not shorten the family"
expect_exit 2 "--write-instance: $scenario is no scenario family" -- "$sim" --scenario "$scenario" \
  --write-instance "$tmp/x.pbtxt"
expect_exit 2 "--instances-dir: $scenario is no scenario family" -- "$eval_bin" \
  --scenario "$scenario" --variants ecut-aware --episodes 1 --instances-dir "$tmp/x"
expect_exit 0 "" -- "$sim" --scenario "$family" --seed 5 --write-instance "$tmp/inst5.pbtxt" \
  --out-dir "$tmp/fam5" --quiet
cp "$tmp/out" "$tmp/fam5.txt"
grep -qxF "instance:              family crowd20, seed 5" "$tmp/fam5.txt" ||
  fail "the family's summary does not name the instance: $(cat "$tmp/fam5.txt")"
grep -qxF "instance file:         $tmp/inst5.pbtxt" "$tmp/fam5.txt" ||
  fail "the summary does not name the instance file"
expect_exit 0 "" -- "$sim" --scenario "$tmp/inst5.pbtxt" --seed 5 --out-dir "$tmp/inst5" --quiet
grep -q "^instance" "$tmp/out" && fail "an instance file's summary names an instance"
# The same episode: every line of the summary but the file, the timing and
# what was written; the same steps (without planner_ms) and people.
summary_lines() { grep -v -e '^scenario:' -e '^instance' -e '^planner ms' -e '^wrote:' "$1"; }
cmp -s <(summary_lines "$tmp/fam5.txt") <(summary_lines "$tmp/out") ||
  fail "the instance file's summary differs: $(diff <(summary_lines "$tmp/fam5.txt") <(summary_lines "$tmp/out"))"
cmp -s <(cut -d, -f1-12,14 "$tmp/fam5/steps.csv") <(cut -d, -f1-12,14 "$tmp/inst5/steps.csv") ||
  fail "the instance file's steps differ from the family's at seed 5"
cmp -s "$tmp/fam5/agents.csv" "$tmp/inst5/agents.csv" ||
  fail "the instance file's people differ from the family's at seed 5"
expect_exit 0 "" -- "$sim" --scenario "$family" --seed 6 --out-dir "$tmp/fam6" --quiet
cmp -s <(head -n 21 "$tmp/fam5/agents.csv") <(head -n 21 "$tmp/fam6/agents.csv") &&
  fail "seeds 5 and 6 draw the same people"
expect_exit 0 "" -- "$eval_bin" --scenario "$family" --variants const-velocity,ecut-aware \
  --episodes 3 --seed-base 4 --jobs 2 --instances-dir "$tmp/instances" --out-dir "$tmp/feval"
grep -qF -- "- instances: the scenario is the family crowd20" "$tmp/feval/summary.md" ||
  fail "the eval summary does not name the family"
[[ $(ls "$tmp/instances") == $'4.pbtxt\n5.pbtxt\n6.pbtxt' ]] ||
  fail "--instances-dir wrote: $(ls "$tmp/instances")"
[[ $(cat "$tmp/instances"/*.pbtxt | grep -c "^  person {") -eq 60 ]] ||
  fail "the instances do not hold 20 people each"
[[ $(md5sum "$tmp/instances"/*.pbtxt | cut -d' ' -f1 | sort -u | wc -l) -eq 3 ]] ||
  fail "the three instances are not distinct"
cmp -s "$tmp/instances/5.pbtxt" "$tmp/inst5.pbtxt" ||
  fail "eval's instance 5 differs from sigmaplan-episode --write-instance at seed 5"
# Paired: episode 1 of both variants is instance 5, as sigmaplan-episode runs it.
cmp -s <(grep '^ecut-aware,1,5,' "$tmp/feval/steps.csv" | cut -d, -f5-9) \
  <(tail -n +2 "$tmp/fam5/steps.csv" | cut -d, -f2,9-12) ||
  fail "eval's ecut-aware episode 1 differs from the family's episode at seed 5"
expect_exit 0 "" -- "$sim" --scenario "$tmp/instances/5.pbtxt" --variant const-velocity --seed 5 \
  --out-dir "$tmp/cv5" --quiet
cmp -s <(grep '^const-velocity,1,5,' "$tmp/feval/steps.csv" | cut -d, -f5-9) \
  <(tail -n +2 "$tmp/cv5/steps.csv" | cut -d, -f2,9-12) ||
  fail "eval's const-velocity episode 1 differs from instance 5's episode"

if [[ $failures -ne 0 ]]; then
  echo "tools_cli_test: $failures failure(s)" >&2
  exit 1
fi
echo "tools_cli_test: OK"
