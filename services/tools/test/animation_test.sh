#!/usr/bin/env bash
# End-to-end test of sigmaplan-episode --animation-data and
# deploy/plots/animate_episode.py (ctest: tools_animation_test).
# Usage: animation_test.sh SIM_BINARY SOURCE_DIR
# Short episodes of case 1 (with a wall added) and of the hospital (its map),
# their animation files, GIFs with the expected frame counts, and the
# script's errors; the walls and the map with --plots (plot_episode.py's
# trajectory.png). Exit status 77 (skipped) without Debian's matplotlib.
set -uo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 SIM_BINARY SOURCE_DIR" >&2
  exit 2
fi
sim=$1
cd "$2" || exit 2
python=/usr/bin/python3
animate=deploy/plots/animate_episode.py
if ! "$python" -c "import matplotlib" 2>/dev/null; then
  echo "tools_animation_test: SKIP: $python has no matplotlib (python3-matplotlib)"
  exit 77
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

check_csv() {  # FILE HEADER ROWS
  [[ -f $1 ]] || { fail "$1 missing"; return; }
  [[ $(head -n1 "$1") == "$2" ]] || fail "$1 header: $(head -n1 "$1")"
  local rows=$(($(wc -l <"$1") - 1))
  [[ $rows -eq $3 ]] || fail "$1 has $rows data rows, expected $3"
}

# gif_check FILE FRAMES DURATION_MS: the GIF PIL reads, its frame count and
# first frame's duration.
gif_check() {
  local got
  got=$("$python" -c "
import sys
from PIL import Image
im = Image.open(sys.argv[1])
print(im.format, im.n_frames, im.info.get('duration'))" "$1" 2>&1)
  [[ $got == "GIF $2 $3" ]] || fail "$1: expected 'GIF $2 $3' (format, frames, ms), got '$got'"
}

# Case 1, 20 steps (M = 500, H = 40, ten people), with a wall the robot does not reach.
wall='walls { points { x: -6 y: 3 } points { x: -2 y: 3 } points { x: -2 y: 4 } thickness: 0.2 }'
sed -e 's/^episode_steps: .*/episode_steps: 20/' -e "s/^world {\$/world {\n  $wall/" \
  deploy/config/case1_paper.pbtxt >"$tmp/case1.pbtxt"
grep -q "walls {" "$tmp/case1.pbtxt" || fail "the test scenario has no wall"
# Without --animation-data: walls.csv (the scenario has a wall), no map.txt, and
# plot_episode.py draws the wall.
"$sim" --scenario "$tmp/case1.pbtxt" --seed 2 --out-dir "$tmp/plain" --plots --quiet \
  >"$tmp/out" 2>"$tmp/err" || fail "episode without --animation-data failed: $(cat "$tmp/err")"
for name in steps.csv agents.csv world.csv walls.csv; do
  grep -qxF "wrote:                 $tmp/plain/$name" "$tmp/out" ||
    fail "summary without --animation-data does not list $name"
done
grep -qF "plot:                  $tmp/plain/trajectory.png" "$tmp/out" ||
  fail "summary does not list trajectory.png: $(cat "$tmp/out")"
[[ -s $tmp/plain/trajectory.png ]] || fail "case 1 with a wall: no trajectory.png"
grep -qF "error" "$tmp/err" && fail "plot_episode.py with walls: $(cat "$tmp/err")"
check_csv "$tmp/plain/walls.csv" "wall,closed,thickness,x,y" 3
[[ -e $tmp/plain/map.txt || -e $tmp/plain/episode.txt ]] &&
  fail "case 1 without --animation-data wrote map.txt or episode.txt"
"$sim" --scenario "$tmp/case1.pbtxt" --seed 2 --out-dir "$tmp/case1" --animation-data \
  --quiet >"$tmp/out" 2>"$tmp/err" || fail "episode with --animation-data failed: $(cat "$tmp/err")"
for name in episode.txt people.csv forecasts.csv samples.csv walls.csv; do
  grep -qF "wrote:                 $tmp/case1/$name" "$tmp/out" ||
    fail "summary does not list $name"
done
# The same episode: the recording reads the planner, it does not change it.
cmp -s <(cut -d, -f1-12 "$tmp/plain/steps.csv") <(cut -d, -f1-12 "$tmp/case1/steps.csv") ||
  fail "--animation-data changed steps.csv"
cmp -s "$tmp/plain/agents.csv" "$tmp/case1/agents.csv" || fail "--animation-data changed agents.csv"
check_csv "$tmp/case1/people.csv" "step,agent,x,y" 200
# Horizon steps 0, 10, 20, 30, 40 of ten people, 20 steps.
check_csv "$tmp/case1/forecasts.csv" "step,agent,k,x,y,cxx,cxy,cyy" 1000
# The plan and 20 samples of 41 points, 20 steps.
check_csv "$tmp/case1/samples.csv" "step,sample,cost,weight,k,x,y" 17220
check_csv "$tmp/case1/walls.csv" "wall,closed,thickness,x,y" 3
for line in "scenario: case1_paper" "variant: ecut-aware" "seed: 2" "steps: 20" "horizon: 40" \
  "samples: 500"; do
  grep -qx "$line" "$tmp/case1/episode.txt" || fail "episode.txt lacks '$line'"
done
grep -q "^map:" "$tmp/case1/episode.txt" && fail "episode.txt names a map case 1 does not have"
# Samples spread evenly over 0..499; each trajectory starts at the robot (the plan's start).
sampled=$(awk -F, '$1 == 3 && $5 == 0 { printf "%s ", $2 }' "$tmp/case1/samples.csv")
expected="-1 0 26 52 78 105 131 157 183 210 236 262 288 315 341 367 393 420 446 472 499 "
[[ $sampled == "$expected" ]] || fail "samples of step 3: $sampled"
starts=$(awk -F, '$1 == 3 && $5 == 0 { print $6, $7 }' "$tmp/case1/samples.csv" | sort -u | wc -l)
[[ $starts -eq 1 ]] || fail "the trajectories of step 3 start at $starts points, not one"

"$python" "$animate" "$tmp/case1" >"$tmp/out" 2>"$tmp/err" ||
  fail "animate_episode.py: $(cat "$tmp/err")"
grep -qF "wrote $tmp/case1/episode.gif (20 frames)" "$tmp/out" ||
  fail "animate output: $(cat "$tmp/out")"
gif_check "$tmp/case1/episode.gif" 20 50
"$python" "$animate" "$tmp/case1" --out "$tmp/every3.gif" --every 3 --fps 4 \
  >/dev/null 2>"$tmp/err" || fail "animate --every 3: $(cat "$tmp/err")"
gif_check "$tmp/every3.gif" 7 250

# The hospital, 6 steps: the map (episode.txt names it), the followed path.
sed -e 's/^episode_steps: .*/episode_steps: 6/' \
  -e "s#map: \"hospital/map.yaml\"#map: \"$PWD/deploy/config/hospital/map.yaml\"#" \
  deploy/config/hospital.pbtxt >"$tmp/hospital.pbtxt"
"$sim" --scenario "$tmp/hospital.pbtxt" --out-dir "$tmp/hospital" --animation-data --plots \
  --quiet >"$tmp/out" 2>"$tmp/err" || fail "hospital episode failed: $(cat "$tmp/err")"
grep -qx "map: $PWD/deploy/config/hospital/map.yaml" "$tmp/hospital/episode.txt" ||
  fail "hospital episode.txt: $(cat "$tmp/hospital/episode.txt")"
# map.txt names the map for plot_episode.py, which draws it in trajectory.png.
[[ $(cat "$tmp/hospital/map.txt") == "map: $PWD/deploy/config/hospital/map.yaml" ]] ||
  fail "hospital map.txt: $(cat "$tmp/hospital/map.txt")"
for name in map.txt episode.txt; do
  grep -qxF "wrote:                 $tmp/hospital/$name" "$tmp/out" ||
    fail "hospital summary does not list $name"
done
grep -qF "walls.csv" "$tmp/out" && fail "hospital (no walls) lists walls.csv"
grep -qF "plot:                  $tmp/hospital/trajectory.png" "$tmp/out" ||
  fail "hospital summary does not list trajectory.png: $(cat "$tmp/out")"
[[ -s $tmp/hospital/trajectory.png ]] || fail "hospital: no trajectory.png"
grep -qF "error" "$tmp/err" && fail "plot_episode.py with a map: $(cat "$tmp/err")"
grep -q "^path," "$tmp/hospital/world.csv" || fail "hospital world.csv has no path"
"$python" "$animate" "$tmp/hospital" --out "$tmp/hospital.gif" --every 2 --follow 5 \
  >/dev/null 2>"$tmp/err" || fail "animate hospital: $(cat "$tmp/err")"
gif_check "$tmp/hospital.gif" 3 100

# Errors: exit status 1 and a message naming the problem.
expect_error() {  # FRAGMENT DIR [ARGS...]
  local fragment=$1
  shift
  if "$python" "$animate" --out "$tmp/bad.gif" "$@" >/dev/null 2>"$tmp/err"; then
    fail "animate $* succeeded"
  elif ! grep -qF -- "$fragment" "$tmp/err"; then
    fail "animate $*: stderr lacks '$fragment': $(cat "$tmp/err")"
  fi
}
"$sim" --scenario "$tmp/case1.pbtxt" --out-dir "$tmp/no_data" --quiet >/dev/null
expect_error "episode.txt: file not found" "$tmp/no_data"
mkdir -p "$tmp/broken"
cp "$tmp/case1"/*.csv "$tmp/case1/episode.txt" "$tmp/broken/"
rm "$tmp/broken/forecasts.csv"
expect_error "forecasts.csv: file not found" "$tmp/broken"
cp "$tmp/case1/forecasts.csv" "$tmp/broken/"
head -n -1 "$tmp/case1/samples.csv" >"$tmp/broken/samples.csv"
expect_error "step 19, sample 499: expected k = 0..40" "$tmp/broken"
cp "$tmp/case1/samples.csv" "$tmp/broken/"
sed -i 's/^seed: 2$/seed: two/' "$tmp/broken/episode.txt"
expect_error "episode.txt:4: seed: not an integer" "$tmp/broken"
cp "$tmp/case1/episode.txt" "$tmp/broken/"
echo "map: $tmp/no-such-map.yaml" >>"$tmp/broken/episode.txt"
expect_error "no-such-map.yaml: map file not found" "$tmp/broken"
expect_error "--every must be at least 1" "$tmp/case1" --every 0
expect_error "must end in .gif or .mp4" "$tmp/case1" --out "$tmp/x.png"
# The flag needs an output directory (a usage error of the tool, exit 2).
"$sim" --scenario "$tmp/case1.pbtxt" --animation-data >/dev/null 2>"$tmp/err"
[[ $? -eq 2 ]] && grep -qF -- "--animation-data needs --out-dir" "$tmp/err" ||
  fail "--animation-data without --out-dir: $(cat "$tmp/err")"

if [[ $failures -ne 0 ]]; then
  echo "tools_animation_test: $failures failure(s)" >&2
  exit 1
fi
echo "tools_animation_test: OK"
