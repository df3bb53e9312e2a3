#!/usr/bin/env python3
"""The benchmark suite's metrics and tables for the episodes of one scenario
file (not a family): sigmaplan-eval's steps.csv files of that scenario, every
variant with the same seeds, so the comparison is paired.

  deploy/suite/scenario_report.py --scenario deploy/config/hospital.pbtxt \\
      out/case2/steps.csv [out/case2_mean/steps.csv ...]

Start, goal, goal tolerance, step and episode length come from the scenario
file; a collision is a step where the robot's body overlaps a person's (the
steps' min_agent_clearance < 0). Prints a markdown table, how often each
variant reached the goal at all, and the paired differences of ecut-aware
against every other variant.
"""

import argparse
import math
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics  # noqa: E402
import run_suite  # noqa: E402

NUMBER = r"([-+0-9.eE]+)"


def scenario_facts(text):
    """(start, goal, goal_tolerance, dt, episode_seconds) of a scenario file's text:
    the top-level dt, episode_steps and goal_tolerance (the schema's defaults, 0.05 s,
    70 and 0.2 m, where absent), the goal and the robot's start. Raises ValueError
    naming what is missing."""
    def top(field, default):
        m = re.search(rf"^{field}:\s*{NUMBER}", text, re.M)
        return default if m is None else float(m.group(1))

    goal = re.search(rf"^goal\s*{{\s*x:\s*{NUMBER}\s+y:\s*{NUMBER}", text, re.M)
    if goal is None:
        raise ValueError("the scenario has no top-level goal { x: .. y: .. }")
    robot = re.search(r"^robot\s*{(.*?)^}", text, re.M | re.S)
    start = robot and re.search(rf"start\s*{{\s*x:\s*{NUMBER}\s+y:\s*{NUMBER}", robot.group(1))
    if start is None:
        raise ValueError("the scenario's robot block has no start { x: .. y: .. }")
    dt = top("dt", 0.05)
    return ((float(start.group(1)), float(start.group(2))),
            (float(goal.group(1)), float(goal.group(2))), top("goal_tolerance", 0.2), dt,
            top("episode_steps", 70) * dt)


def episode_rows(steps_files, facts):
    """{variant: [metrics dict per seed]} of every (variant, seed) in the files."""
    start, goal, tolerance, dt, seconds = facts
    rows = {}
    for path in steps_files:
        for (variant, seed), steps in sorted(metrics.read_eval_csv(path).items()):
            if any("min_agent_clearance" not in r for r in steps):
                raise ValueError(f"{path}: no min_agent_clearance column")
            episode = metrics.Episode(
                variant=variant, seed=seed, dt=dt, t=[r["t"] for r in steps],
                robot=[(r["robot_x"], r["robot_y"]) for r in steps],
                min_agent_dist=[r["min_agent_dist"] for r in steps], start=start, goal=goal,
                goal_tolerance=tolerance, contact_distance=0.0, episode_time=seconds,
                min_agent_clearance=[r["min_agent_clearance"] for r in steps],
                contact_margin=0.0)
            m = metrics.episode_metrics(episode)
            m["planner_ms"] = statistics.mean(r["planner_ms"] for r in steps)
            m["seed"] = seed
            rows.setdefault(variant, []).append(m)
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", required=True, help="the scenario file the episodes ran")
    parser.add_argument("steps", nargs="+", help="sigmaplan-eval --out-dir steps.csv files")
    args = parser.parse_args()
    try:
        with open(args.scenario) as f:
            facts = scenario_facts(f.read())
        rows = episode_rows(args.steps, facts)
    except (OSError, ValueError) as e:
        sys.exit(f"scenario_report: {e}")
    # The suite's order first (ecut-aware, the proposed one, on top), then any other.
    order = run_suite.DEFAULT_VARIANTS.split(",")
    variants = sorted(rows, key=lambda v: (order.index(v) if v in order else len(order), v))
    seeds = sorted({m["seed"] for ms in rows.values() for m in ms})
    print(f"{len(seeds)} episodes per variant (seeds {seeds[0]} to {seeds[-1]}), the same seed "
          "for every variant. Intervals: 95 % (Wilson for rates, percentile bootstrap for the "
          "rest). Collision: the robot's body overlaps a person's, at any time of the episode; "
          "success: the goal reached with no collision before it.")
    print()
    print("\n".join(run_suite.family_table(rows, variants)))
    print()
    print("Goal reached, with or without a collision before it:")
    print()
    for v in variants:
        times = [m["time_to_goal"] for m in rows[v] if not math.isnan(m["time_to_goal"])]
        mean = f", mean time {statistics.mean(times):.1f} s" if times else ""
        print(f"* {v}: {len(times)} of {len(rows[v])}{mean}")
    print()
    print("\n".join(run_suite.paired_lines(rows, variants)))


if __name__ == "__main__":
    main()
