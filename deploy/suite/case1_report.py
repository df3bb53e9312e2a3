#!/usr/bin/env python3
"""Case-1 figures the paper's Fig. 2-4 show, from sigmaplan-eval's steps.csv:
per variant, the final distance to the goal, the slope of the cumulative
Q_c over the last 0.5 s (about 0 once the robot has converged), the final
cumulative cost, and the episodes with a person closer than 0.25 m.

  deploy/suite/case1_report.py STEPS_CSV GOAL_X GOAL_Y
"""

import math
import statistics
import sys
import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import metrics  # noqa: E402

SLOPE_WINDOW_S = 0.5   # [s] the last part of the episode the Q_c slope is fitted on
VIOLATION_M = 0.25     # [m] a person this close counts as a violation (centre to centre)


def slope(t, y):
    """Least-squares slope of y(t)."""
    mt, my = statistics.mean(t), statistics.mean(y)
    return sum((a - mt) * (b - my) for a, b in zip(t, y)) / sum((a - mt) ** 2 for a in t)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    goal = (float(sys.argv[2]), float(sys.argv[3]))
    by_variant = {}
    for (variant, _), rows in metrics.read_eval_csv(sys.argv[1]).items():
        end = rows[-1]
        tail = [r for r in rows if r["t"] >= end["t"] - SLOPE_WINDOW_S]
        by_variant.setdefault(variant, []).append({
            "distance": math.dist((end["robot_x"], end["robot_y"]), goal),
            "qc_slope": slope([r["t"] for r in tail], [r["cum_qc"] for r in tail]),
            "cost": end["cum_cost"],
            "violation": min(r["min_agent_dist"] for r in rows) < VIOLATION_M,
        })
    print("| variant | episodes | final distance to goal [m] | Q_c slope, last 0.5 s [1/s] | "
          "final cum. cost | episodes with a person < 0.25 m |")
    print("|---|---:|---|---:|---|---|")
    for variant, eps in by_variant.items():
        d = metrics.bootstrap_ci([e["distance"] for e in eps])
        c = metrics.bootstrap_ci([e["cost"] for e in eps])
        v = metrics.rate_ci([e["violation"] for e in eps])
        print(f"| {variant} | {len(eps)} | {d[0]:.2f} [{d[1]:.2f}, {d[2]:.2f}] | "
              f"{statistics.mean(e['qc_slope'] for e in eps):.1f} | "
              f"{c[0]:.0f} [{c[1]:.0f}, {c[2]:.0f}] | "
              f"{100 * v[0]:.0f} % [{100 * v[1]:.0f}, {100 * v[2]:.0f}] |")


if __name__ == "__main__":
    main()
