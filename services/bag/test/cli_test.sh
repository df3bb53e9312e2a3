#!/usr/bin/env bash
# sigmaplan-bag and sigmaplan-record without DDS (ctest: bag_cli_test): flags
# and exit codes, info / print / export of a sample bag, and damaged bags
# (one-line errors naming the file, exit status 2).
# Usage: cli_test.sh BAG_BINARY RECORD_BINARY SAMPLE_TOOL
set -uo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: $0 BAG_BINARY RECORD_BINARY SAMPLE_TOOL" >&2
  exit 2
fi
bag=$1
record=$2
sample=$3

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect_exit CODE STDERR_FRAGMENT -- COMMAND...: runs COMMAND, checks its exit
# status and (if the fragment is non-empty) that stderr contains the fragment;
# an error (status 2) is one line unless LINES says how many.
expect_exit() {
  local want=$1 fragment=$2 lines=${LINES_OF_ERROR:-1}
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
  if [[ $want -eq 2 && $(wc -l <"$tmp/err") -ne $lines ]]; then
    fail "'$*': error is not one line: $(cat "$tmp/err")"
  fi
}

# ---- flags
expect_exit 0 "" -- "$bag" --help
grep -qF "export BAG DIR" "$tmp/out" || fail "sigmaplan-bag --help does not list export"
for command in info print export play; do
  expect_exit 0 "" -- "$bag" "$command" --help
  grep -qF "usage: sigmaplan-bag $command BAG" "$tmp/out" || fail "$command --help: no usage line"
done
expect_exit 0 "" -- "$record" --help
grep -qF "/sigmaplan/beliefs" "$tmp/out" || fail "sigmaplan-record --help does not list the topics"
expect_exit 2 "missing command" -- "$bag"
expect_exit 2 "unknown command 'bogus'" -- "$bag" bogus
expect_exit 2 "info: missing BAG" -- "$bag" info
expect_exit 2 "export: missing DIR" -- "$bag" export "$tmp/x"
expect_exit 2 "unknown flag '--bogus'" -- "$bag" info "$tmp/x" --bogus
expect_exit 2 "--rate: must be in (0, 1000], got 0" -- "$bag" play "$tmp/x" --rate 0
expect_exit 2 "--rate: not a number: 'fast'" -- "$bag" play "$tmp/x" --rate fast
expect_exit 2 "--limit: not a non-negative integer" -- "$bag" print "$tmp/x" --limit -1
expect_exit 2 "give --topics LIST or --all" -- "$record"
expect_exit 2 "give --topics LIST or --all" -- "$record" --all --topics /cmd_vel
expect_exit 2 "/nope is not one of the project's topics" -- "$record" --topics /cmd_vel,/nope
expect_exit 2 "unknown type 'std_msgs/msg/String'" -- "$record" --topics /x:std_msgs/msg/String
expect_exit 2 "--duration: not a number: '1x'" -- "$record" --all --duration 1x
expect_exit 2 "--duration: must be in (0" -- "$record" --all --duration 0
expect_exit 2 "--domain: must be in [0, 232]" -- "$record" --all --domain 300
expect_exit 2 "--backend: unknown DDS backend 'rti'" -- "$record" --all --backend rti
expect_exit 2 "--best-effort: /odom is not recorded" -- "$record" --topics /cmd_vel --best-effort /odom
expect_exit 2 "--best-effort: '' is not a ROS 2 topic name (empty)" -- "$record" --all --best-effort /odom,
mkdir -p "$tmp/exists"
expect_exit 2 "--output: $tmp/exists: already exists" -- "$record" --all --output "$tmp/exists"
expect_exit 2 "no_such.pbtxt" -- "$record" --all --config "$tmp/no_such.pbtxt"

# ---- a sample bag: 5 rounds of 11 topics, 20 ms apart
"$sample" write "$tmp/s" 5 20 || fail "bag_sample_tool write"
expect_exit 0 "" -- "$bag" info "$tmp/s"
grep -qxF "Files:             s_0.db3" "$tmp/out" || fail "info: files: $(cat "$tmp/out")"
grep -qxF "Storage id:        sqlite3" "$tmp/out" || fail "info: storage id"
grep -qxF "Duration:          0.080000010s" "$tmp/out" || fail "info: duration: $(grep Duration "$tmp/out")"
grep -qxF "Messages:          55" "$tmp/out" || fail "info: messages"
grep -qF "Topic information: Topic: /cmd_vel | Type: geometry_msgs/msg/Twist | Count: 5 | Serialization Format: cdr" \
  "$tmp/out" || fail "info: /cmd_vel line: $(cat "$tmp/out")"
grep -qF "Topic: /test/extra_twist | Type: geometry_msgs/msg/Twist | Count: 5" "$tmp/out" ||
  fail "info: /test/extra_twist line"
grep -qE "^Start: .* UTC \([0-9]+\.[0-9]{9}\)$" "$tmp/out" || fail "info: start: $(grep Start "$tmp/out")"

expect_exit 0 "" -- "$bag" print "$tmp/s"
[[ $(wc -l <"$tmp/out") -eq 55 ]] || fail "print: $(wc -l <"$tmp/out") lines, not 55"
head -1 "$tmp/out" | grep -qE '^[0-9]+\.[0-9]{9} /cmd_vel linear \(0\.625, -0, 0\) angular \(0, 0, -0\.3\)$' ||
  fail "print: first line: $(head -1 "$tmp/out")"
grep -qE "/sigmaplan/planner_status \['map' [0-9.]+\] iteration 2 STOPPED 'beliefs stale, 120 ms \"old\"'" \
  "$tmp/out" || fail "print: planner status: $(grep planner_status "$tmp/out" | sed -n 3p)"
expect_exit 0 "" -- "$bag" print "$tmp/s" --topic /odom,tf_static --limit 3
[[ $(wc -l <"$tmp/out") -eq 3 ]] || fail "print --limit 3: $(wc -l <"$tmp/out") lines"
grep -qE "^[0-9.]+ /tf_static 1 transforms: 'map' -> 'odom' \(3, -2, 0\.5\)$" "$tmp/out" ||
  fail "print --topic: $(cat "$tmp/out")"
expect_exit 2 "--topic: $tmp/s: no topic /nope in the bag" -- "$bag" print "$tmp/s" --topic /nope

expect_exit 0 "" -- "$bag" export "$tmp/s" "$tmp/csv"
for f in cmd_vel odom goal_pose sigmaplan_detections sigmaplan_beliefs sigmaplan_planner_status \
  tf_static local_plan sigmaplan_plan sigmaplan_ground_truth test_extra_twist; do
  [[ -f "$tmp/csv/$f.csv" ]] || fail "export: no $f.csv"
done
[[ $(head -1 "$tmp/csv/cmd_vel.csv") == "time_ns,linear_x,linear_y,linear_z,angular_x,angular_y,angular_z" ]] ||
  fail "export: cmd_vel header: $(head -1 "$tmp/csv/cmd_vel.csv")"
[[ $(wc -l <"$tmp/csv/cmd_vel.csv") -eq 6 ]] || fail "export: cmd_vel rows"
sed -n 2p "$tmp/csv/cmd_vel.csv" | grep -qE '^[0-9]+,0\.625,-0,0,0,0,-0\.3$' ||
  fail "export: cmd_vel row: $(sed -n 2p "$tmp/csv/cmd_vel.csv")"
head -1 "$tmp/csv/odom.csv" | grep -qF "time_ns,stamp_ns,frame_id,child_frame_id,x,y,yaw,linear_x" ||
  fail "export: odom header"
# Beliefs: one row per agent (rounds 0..4 have 1, 2, 3, 1, 2 agents).
[[ $(wc -l <"$tmp/csv/sigmaplan_beliefs.csv") -eq 10 ]] ||
  fail "export: beliefs: $(wc -l <"$tmp/csv/sigmaplan_beliefs.csv") lines, not 1 + 9"
# Detections: rounds 0..4 have 0, 1, 2, 3, 0: one row each for the empty ones.
[[ $(wc -l <"$tmp/csv/sigmaplan_detections.csv") -eq 9 ]] ||
  fail "export: detections: $(wc -l <"$tmp/csv/sigmaplan_detections.csv") lines, not 1 + 8"
grep -qF ',STOPPED,"beliefs stale, 120 ms ""old""",' "$tmp/csv/sigmaplan_planner_status.csv" ||
  fail "export: planner status reason not quoted"
[[ $(head -1 "$tmp/csv/local_plan.csv") == "time_ns,bytes" ]] || fail "export: local_plan generic"
grep -qF "wrote: $tmp/csv/cmd_vel.csv (5 messages, 5 rows)" "$tmp/out" || fail "export: report"

# ---- damaged bags: one-line errors naming the file
cp -r "$tmp/s" "$tmp/t"
mv "$tmp/t/s_0.db3" "$tmp/t/t_0.db3"
expect_exit 2 "metadata.yaml: relative_file_paths names s_0.db3, which is not in $tmp/t" -- "$bag" info "$tmp/t"
sed -i 's/s_0\.db3/t_0.db3/' "$tmp/t/metadata.yaml"
expect_exit 0 "" -- "$bag" info "$tmp/t"
truncate -s 8000 "$tmp/t/t_0.db3"
expect_exit 2 "$tmp/t/t_0.db3: truncated: its header says" -- "$bag" info "$tmp/t"
expect_exit 2 "$tmp/t/t_0.db3: truncated" -- "$bag" print "$tmp/t"
rm "$tmp/t/metadata.yaml"
expect_exit 2 "$tmp/t/metadata.yaml: missing" -- "$bag" info "$tmp/t"
# A garbage payload: the other messages still print, then exit 2.
cp -r "$tmp/s" "$tmp/g"
python3 - "$tmp/g/s_0.db3" <<'EOF'
import sqlite3, sys
db = sqlite3.connect(sys.argv[1])
db.execute("UPDATE messages SET data = x'00010000dead' WHERE id = (SELECT MIN(id) FROM messages WHERE topic_id = 1)")
db.commit()
EOF
# One line for the message, one for the summary.
LINES_OF_ERROR=2 expect_exit 2 "1 message could not be decoded" -- "$bag" print "$tmp/g"
[[ $(wc -l <"$tmp/out") -eq 55 ]] || fail "print of a garbage payload: $(wc -l <"$tmp/out") lines"
grep -qF "/cmd_vel <cannot decode: truncated sample (6 bytes)>" "$tmp/out" ||
  fail "print: no decode error line: $(head -2 "$tmp/out")"
grep -qF "sigmaplan-bag: $tmp/g: message id 1 on /cmd_vel at " "$tmp/err" ||
  fail "print: the decode error does not name the bag and message: $(cat "$tmp/err")"
LINES_OF_ERROR=2 expect_exit 2 "1 message could not be decoded and was not exported" -- \
  "$bag" export "$tmp/g" "$tmp/gcsv"
[[ $(wc -l <"$tmp/gcsv/cmd_vel.csv") -eq 5 ]] || fail "export of a garbage payload: cmd_vel rows"

if [[ $failures -ne 0 ]]; then
  echo "$failures failure(s)" >&2
  exit 1
fi
echo "PASS: bag_cli_test"
