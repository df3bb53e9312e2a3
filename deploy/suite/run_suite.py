#!/usr/bin/env python3
"""The benchmark suite: every family x variant, paired seeds, social-navigation
metrics with intervals, as a markdown report.

  deploy/suite/run_suite.py --build build --profile realistic --episodes 50 \\
      --out out/suite [--families crowd20,crossing] [--variants ecut-aware,...]

Instance s of a family is the same scenario file for every variant, and
every variant runs it with seed s (people's noise and planner samples), so
the comparison is paired. Writes OUT/<family>/<seed>.pbtxt (the scenario),
OUT/<family>/<seed>/steps.csv (sigmaplan-eval's), OUT/metrics.csv (one row
per episode) and OUT/report.md; prints the report.
"""

import argparse
import csv
import math
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import families  # noqa: E402
import metrics  # noqa: E402

DEFAULT_VARIANTS = "ecut-aware,ecut-unaware,ecut-mean,const-velocity,mc-20"
PROPOSED = "ecut-aware"


def run_instance(eval_bin, family, profile, seed, variants, out_dir, jobs, reuse=False):
    """Runs every variant on instance `seed`; returns ({variant: metrics dict},
    whether an earlier run was reused). With `reuse`, an earlier run of the
    same scenario file and variants in out_dir is read instead of run again."""
    directory = os.path.join(out_dir, family)
    os.makedirs(directory, exist_ok=True)
    path = os.path.join(directory, f"{seed}.pbtxt")
    precision = "DOUBLE" if "ecut-mean" in variants else "FLOAT"
    text = families.scenario_text(family, profile, seed, precision)
    run_dir = os.path.join(directory, str(seed))
    steps = os.path.join(run_dir, "steps.csv")
    reused = False
    if reuse and os.path.exists(path) and os.path.exists(steps):
        with open(path) as f:
            same_file = f.read() == text
        reused = same_file and {v for v, _ in metrics.read_eval_csv(steps)} == set(variants)
    if not reused:
        with open(path, "w") as f:
            f.write(text)
        subprocess.run([eval_bin, "--scenario", path, "--variants", ",".join(variants),
                        "--episodes", "1", "--seed-base", str(seed), "--jobs", str(jobs),
                        "--out-dir", run_dir], check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
    result = {}
    for (variant, s), rows in metrics.read_eval_csv(os.path.join(run_dir, "steps.csv")).items():
        episode = metrics.Episode(
            variant=variant, seed=s, dt=0.05, t=[r["t"] for r in rows],
            robot=[(r["robot_x"], r["robot_y"]) for r in rows],
            min_agent_dist=[r["min_agent_dist"] for r in rows], start=families.START,
            goal=families.GOAL, goal_tolerance=0.3, contact_distance=profile.contact,
            episode_time=profile.seconds,
            min_agent_clearance=([r["min_agent_clearance"] for r in rows]
                                 if all("min_agent_clearance" in r for r in rows) else None),
            contact_margin=families.contact_margin(profile))
        m = metrics.episode_metrics(episode)
        m["planner_ms"] = statistics.mean(r["planner_ms"] for r in rows)
        result[variant] = m
    return result, reused


def pct(triple):
    rate, low, high = triple
    return f"{100 * rate:.0f} % [{100 * low:.0f}, {100 * high:.0f}]"


def num(triple, digits=2):
    value, low, high = triple
    if math.isnan(value):
        return "n/a"
    return f"{value:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def family_table(rows, variants):
    """Markdown table of one family: rows = {variant: [metrics dicts]}."""
    lines = ["| variant | n | success | collision | timeout | time to goal [s] | path [m] | "
             "jerk [m/s³] | freezing [s] | intrusions <0.45 / 1.2 / 3.6 m | min dist [m] | "
             "planner [ms] |",
             "|---|---:|---|---|---:|---|---:|---:|---:|---|---|---:|"]
    for v in variants:
        ms = rows.get(v, [])
        if not ms:
            continue
        ok = [m for m in ms if m["success"]]
        mean = statistics.mean
        lines.append(
            f"| {v} | {len(ms)} | {pct(metrics.rate_ci([m['success'] for m in ms]))} | "
            f"{pct(metrics.rate_ci([m['collision'] for m in ms]))} | "
            f"{100 * mean(m['timeout'] for m in ms):.0f} % | "
            f"{num(metrics.bootstrap_ci([m['time_to_goal'] for m in ok]))} | "
            f"{mean(m['path_length'] for m in ms):.2f} | "
            f"{statistics.median(m['jerk'] for m in ms):.0f} | "
            f"{mean(m['freezing_time'] for m in ms):.2f} | "
            + " / ".join(f"{100 * mean(m[f'intrusion_{b}'] for m in ms):.1f} %"
                         for b in metrics.BANDS) + " | "
            f"{num(metrics.bootstrap_ci([m['min_distance'] for m in ms], stat=statistics.median))} | "
            f"{mean(m['planner_ms'] for m in ms):.1f} |")
    return lines


def paired_lines(rows, variants):
    """Paired differences ecut-aware minus each other variant."""
    lines = []
    if PROPOSED not in rows:
        return lines
    mine = {m["seed"]: m for m in rows[PROPOSED]}
    for v in variants:
        if v == PROPOSED or v not in rows:
            continue
        other = {m["seed"]: m for m in rows[v]}
        parts = []
        for key, label in (("min_distance", "min dist [m]"), ("success", "success"),
                           ("collision", "collision")):
            d = metrics.paired_difference({s: float(m[key]) for s, m in mine.items()},
                                          {s: float(m[key]) for s, m in other.items()})
            parts.append(f"{label} {d[0]:+.3f} [{d[1]:+.3f}, {d[2]:+.3f}]")
        both = [s for s in mine if s in other and mine[s]["success"] and other[s]["success"]]
        if both:
            ratio = statistics.mean(mine[s]["time_to_goal"] / other[s]["time_to_goal"]
                                    for s in both)
            parts.append(f"time to goal ×{ratio:.3f} where both succeed (n = {len(both)})")
        lines.append(f"* {PROPOSED} − {v}: " + "; ".join(parts))
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default="build", help="build directory (sigmaplan-eval)")
    parser.add_argument("--profile", default="realistic", choices=sorted(families.PROFILES))
    parser.add_argument("--families", default=",".join(families.FAMILIES))
    parser.add_argument("--variants", default=DEFAULT_VARIANTS)
    parser.add_argument("--episodes", type=int, default=50, help="instances per family")
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        help="override one of the profile's fields (families.Profile), "
                             "e.g. risk_discount=1 or geodesic=false; repeatable")
    parser.add_argument("--reuse", action="store_true",
                        help="read the instances already run in OUT (same scenario file and "
                             "variants) instead of running them again: resumes a run, or "
                             "reruns only the instances whose directory was deleted")
    args = parser.parse_args()
    try:
        profile = families.override(families.PROFILES[args.profile], args.set)
    except ValueError as e:
        sys.exit(f"run_suite: {e}")
    eval_bin = os.path.join(args.build, "services", "tools", "sigmaplan-eval")
    if not os.access(eval_bin, os.X_OK):
        sys.exit(f"run_suite: {eval_bin} is not built (deploy/build.sh)")
    variants = args.variants.split(",")
    names = args.families.split(",")
    for name in names:
        if name not in families.FAMILIES:
            sys.exit(f"run_suite: unknown family {name!r}; one of {', '.join(families.FAMILIES)}")
    os.makedirs(args.out, exist_ok=True)
    started = time.monotonic()
    changed = f" with {', '.join(args.set)}" if args.set else ""
    report = [f"# Benchmark suite: profile `{args.profile}`{changed}", "",
              f"{args.episodes} instances per family (seeds {args.first_seed} to "
              f"{args.first_seed + args.episodes - 1}), the same instance and seed for every "
              f"variant. Intervals: 95 % (Wilson for rates, percentile bootstrap for the "
              f"rest). Collision: {families.collision_rule(profile)}.", ""]
    all_rows = {}
    reused = 0
    with open(os.path.join(args.out, "metrics.csv"), "w", newline="") as f:
        writer = None
        for name in names:
            rows = {}
            for seed in range(args.first_seed, args.first_seed + args.episodes):
                result, was_reused = run_instance(eval_bin, name, profile, seed, variants,
                                                  args.out, args.jobs, args.reuse)
                reused += was_reused
                for v, m in result.items():
                    m = dict(m, family=name, variant=v, seed=seed)
                    rows.setdefault(v, []).append(m)
                    all_rows.setdefault(v, []).append(m)
                    if writer is None:
                        writer = csv.DictWriter(f, fieldnames=list(m))
                        writer.writeheader()
                    writer.writerow(m)
            report += [f"## {name}", ""] + family_table(rows, variants) + [""] + \
                paired_lines(rows, variants) + [""]
            print(f"run_suite: {name} done after {time.monotonic() - started:.0f} s",
                  file=sys.stderr)
    report += ["## All families", ""] + family_table(all_rows, variants) + [""]
    report += [f"Wall time {time.monotonic() - started:.0f} s on {args.jobs} jobs" +
               (f" ({reused} instances read from an earlier run)." if reused else "."), ""]
    text = "\n".join(report)
    with open(os.path.join(args.out, "report.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
