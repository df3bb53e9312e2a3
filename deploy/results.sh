#!/usr/bin/env bash
# Regenerates docs/RESULTS.md: case 1 in both profiles (the paper's text, the
# authors' code), case 2 (the hospital, both routes) and the benchmark suite
# (deploy/suite/) in the realistic and the paper profile. Every number in the
# file comes from this run.
# Usage: deploy/results.sh            (about 95 min on 2 cores, AVX2, and 40 min
#        more for case 2)
# Env:   EPISODES (50) case-1 and case-2 episodes per variant and suite
#        instances per family; EPISODES_SLOW (20) for the suite with the
#        paper's planner settings and for case 1 at 70 steps; EPISODES_MC
#        (10) for mc-20 in the authors' profile; EPISODES_BASELINES (10)
#        suite instances per family for ecut-mean; OUT (out/results). Parts already in
#        OUT are kept: delete it to start over. SIGMAPLAN_BUILD_DIR (build).
#        ANIMATIONS=1: also one GIF per suite family, OUT/animations/FAMILY.gif
#        (deploy/plots/animate_episode.py; about 15 s each, not in RESULTS.md).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir="${SIGMAPLAN_BUILD_DIR:-build}"
deploy/build.sh > /dev/null
episodes="${EPISODES:-50}"
slow="${EPISODES_SLOW:-20}"
mc_episodes="${EPISODES_MC:-10}"
baseline_episodes="${EPISODES_BASELINES:-10}"
out="${OUT:-out/results}"
mkdir -p "${out}"
eval_bin="${build_dir}/services/tools/sigmaplan-eval"
started=$(date +%s)
isa="no AVX2"
grep -qw avx2 /proc/cpuinfo && isa="AVX2"
grep -qw avx512f /proc/cpuinfo && isa="AVX-512"
cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $(nproc) cores, ${isa}"

# case1 NAME SCENARIO STEPS EPISODES VARIANTS: sigmaplan-eval and the
# convergence table of one case-1 configuration (kept if already in OUT:
# delete OUT to start over).
case1() {
  local name="$1" scenario="$2" steps="$3" n="$4" variants="$5"
  local file="${out}/${name}.pbtxt"
  [ -s "${out}/${name}.convergence.md" ] && return 0
  sed "s/^episode_steps: .*/episode_steps: ${steps}/" "${scenario}" > "${file}"
  "${eval_bin}" --scenario "${file}" --variants "${variants}" --episodes "${n}" \
    --out-dir "${out}/${name}" > "${out}/${name}.md" 2> /dev/null
  python3 deploy/suite/case1_report.py "${out}/${name}/steps.csv" -3 -2 > "${out}/${name}.convergence.md"
}

paper_variants=ecut-aware,ecut-unaware,ecut-mean,mc-20,mc-100,const-velocity
case1 case1_paper_70 deploy/config/case1_paper.pbtxt 70 "${episodes}" "${paper_variants}"
# The authors' code has people repel each other, which only the reference
# evaluator computes (about 8 s an episode at M = 1000): Monte Carlo and
# 70 steps get fewer episodes.
case1 case1_reference_49 deploy/config/case1_reference.pbtxt 49 "${episodes}" \
  ecut-aware,ecut-unaware,ecut-mean,const-velocity
case1 case1_reference_49_mc deploy/config/case1_reference.pbtxt 49 "${mc_episodes}" mc-20
case1 case1_reference_70 deploy/config/case1_reference.pbtxt 70 "${slow}" ecut-aware,ecut-unaware

# suite PROFILE N VARIANTS TAG [run_suite flags...] (kept if already in OUT)
suite() {
  local profile="$1" n="$2" variants="$3" tag="$4"
  shift 4
  [ -s "${out}/suite_${profile}_${tag}/report.md" ] && return 0
  python3 deploy/suite/run_suite.py --build "${build_dir}" --profile "${profile}" --episodes "${n}" \
    --variants "${variants}" --out "${out}/suite_${profile}_${tag}" "$@" > /dev/null
}
suite realistic "${episodes}" ecut-aware,ecut-unaware,const-velocity main
# The same people with the paper's planner settings: what the seven options change.
suite realistic "${slow}" ecut-aware,ecut-unaware,const-velocity plain \
  --set risk_discount=1 --set target_ess=0 --set geodesic=false --set barrier_range=0 \
  --set linear_goal=false --set goal_weight=2 --set noise_correlation=0 \
  --set obstruction_weight=0
suite paper "${episodes}" ecut-aware,ecut-unaware,const-velocity main
# The realistic profile seen through a tracker less sure of each person's
# position: the paper's 0.05 m² (sigma 0.22 m instead of 0.14 m;
# docs/PLANNING.md, "The tracker's uncertainty").
suite realistic "${slow}" ecut-aware,ecut-unaware,const-velocity tracker \
  --set belief_variance=0.05
# ecut-mean (double precision only: about 5-10 ms an iteration in the
# crowds) on fewer instances, beside ecut-aware on the same ones. mc-20
# (120-150 ms an iteration in a crowd of 20 on 2 cores: no 20 Hz) is not
# run over the suite.
suite realistic "${baseline_episodes}" ecut-aware,ecut-mean baselines

# case2 NAME SCENARIO N: the hospital's five variants over N paired episodes
# (ecut-mean in double precision, the others in the scenario's float) and
# the suite's metrics of them (kept if already in OUT). The map's path is
# made absolute: the copy is not beside the scenario.
case2() {
  local name="$1" scenario="$2" n="$3"
  local file="${out}/${name}.pbtxt" mean_file="${out}/${name}_mean.pbtxt"
  [ -s "${out}/${name}.report.md" ] && return 0
  sed "s#\"hospital/#\"$(pwd)/deploy/config/hospital/#" "${scenario}" > "${file}"
  sed 's/precision: FLOAT/precision: DOUBLE/' "${file}" > "${mean_file}"
  "${eval_bin}" --scenario "${file}" --variants ecut-aware,ecut-unaware,const-velocity,mc-20 \
    --episodes "${n}" --out-dir "${out}/${name}" > /dev/null 2>&1
  "${eval_bin}" --scenario "${mean_file}" --variants ecut-mean --episodes "${n}" \
    --out-dir "${out}/${name}_mean" > /dev/null 2>&1
  python3 deploy/suite/scenario_report.py --scenario "${file}" "${out}/${name}/steps.csv" \
    "${out}/${name}_mean/steps.csv" > "${out}/${name}.report.md"
}
case2 case2_robot1 deploy/config/hospital.pbtxt "${episodes}"
case2 case2_robot2 deploy/config/hospital_robot2.pbtxt "${episodes}"

# animations: ecut-aware on the first instance of each family of the
# realistic suite (the same episode as the suite's), every third step
# (kept if already in OUT).
animations() {
  local suite_dir="${out}/suite_realistic_main" anim_dir="${out}/animations" scenario family
  mkdir -p "${anim_dir}"
  for scenario in "${suite_dir}"/*/1.pbtxt; do
    family=$(basename "$(dirname "${scenario}")")
    [ -s "${anim_dir}/${family}.gif" ] && continue
    "${build_dir}/services/tools/sigmaplan-episode" --scenario "${scenario}" --variant ecut-aware \
      --seed 1 --out-dir "${anim_dir}/${family}" --animation-data --quiet > /dev/null
    /usr/bin/python3 deploy/plots/animate_episode.py "${anim_dir}/${family}" --every 3 \
      --out "${anim_dir}/${family}.gif" > /dev/null
  done
  echo "wrote $(ls "${anim_dir}"/*.gif | wc -l) animations in ${anim_dir}"
}
if [ "${ANIMATIONS:-0}" = 1 ]; then
  animations
fi
minutes=$(( ($(date +%s) - started + 59) / 60 ))

# body FILE: a generated markdown file without its first heading.
body() { sed '1{/^# /d}' "$1"; }
{
  cat << EOF
# Results

Generated by \`deploy/results.sh\` (EPISODES=${episodes}, EPISODES_SLOW=${slow},
EPISODES_MC=${mc_episodes}, EPISODES_BASELINES=${baseline_episodes}) on ${cpu}; every table below is its output (a
whole run from nothing took about 95 min on an AMD EPYC VM with 2 cores, AVX2, and the
case-2 sections 40 min more on one with AVX-512; this one computed what was missing in
${minutes} min: parts kept in OUT from an earlier run, possibly on another
CPU, keep the wall times of that run; the numbers are the same bits on
every -march). Intervals are
95 %: mean ± 1.96·std in sigmaplan-eval's own tables (as the paper plots
them), Wilson intervals for rates and percentile bootstraps elsewhere. The
profiles and how to read the tables: [\`docs/PLANNING.md\`](PLANNING.md).

## Case 1, paper profile (\`deploy/config/case1_paper.pbtxt\`), 70 steps

EOF
  body "${out}/case1_paper_70.md"
  echo
  cat "${out}/case1_paper_70.convergence.md"
  echo
  echo "## Case 1, the authors' code (\`deploy/config/case1_reference.pbtxt\`), 49 steps (T = 50)"
  echo
  body "${out}/case1_reference_49.md"
  echo
  cat "${out}/case1_reference_49.convergence.md"
  echo
  echo "mc-20, ${mc_episodes} episodes:"
  echo
  body "${out}/case1_reference_49_mc.md"
  echo
  cat "${out}/case1_reference_49_mc.convergence.md"
  echo
  echo "## Case 1, the authors' code, 70 steps"
  echo
  body "${out}/case1_reference_70.md"
  echo
  cat "${out}/case1_reference_70.convergence.md"
  echo
  echo "## Case 2, the hospital: robot 1 (\`deploy/config/hospital.pbtxt\`), 60 s"
  echo
  cat "${out}/case2_robot1.report.md"
  echo
  echo "## Case 2, the hospital: robot 2 (\`deploy/config/hospital_robot2.pbtxt\`), 60 s"
  echo
  cat "${out}/case2_robot2.report.md"
  for run in realistic_main realistic_plain realistic_tracker paper_main realistic_baselines; do
    echo
    suffix=""
    [ "${run}" = realistic_baselines ] && suffix=", ecut-mean beside ecut-aware"
    sed "1s/\$/${suffix}/; s/^# /## /; s/^## \([a-z_0-9]*\)\$/### \1/; s/^## All families\$/### All families/" \
      "${out}/suite_${run}/report.md"
  done
} > docs/RESULTS.md
echo "wrote docs/RESULTS.md (${minutes} min)"
