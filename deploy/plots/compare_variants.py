#!/usr/bin/python3
"""Paired comparison of variants in a sigmaplan-eval per-step CSV.

Usage: compare_variants.py CSV BASELINE

Episode e of every variant ran on the same seed, so per-episode differences
(variant - BASELINE) cancel the common noise. Prints a markdown table: mean
difference of the final cumulative cost, of the final cumulative Q_c and of
the episode's minimum distance to people, each with a 95% confidence
interval (mean +- 1.96 standard errors), over the episodes both variants ran.
"""
import csv
import math
import sys
from collections import defaultdict


def load(path):
    final = defaultdict(dict)  # variant -> episode -> (cost, qc, min agent distance)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            v, e = row["variant"], int(row["episode"])
            cost, qc, dist = float(row["cum_cost"]), float(row["cum_qc"]), float(row["min_agent_dist"])
            old = final[v].get(e)
            final[v][e] = (cost, qc, dist if old is None else min(old[2], dist))
    return final


def interval(diffs):
    n = len(diffs)
    mean = sum(diffs) / n
    if n < 2:
        return mean, float("nan")
    var = sum((d - mean) ** 2 for d in diffs) / (n - 1)
    return mean, 1.96 * math.sqrt(var / n)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip().splitlines()[2])
    final = load(sys.argv[1])
    base = sys.argv[2]
    if base not in final:
        sys.exit(f"compare_variants.py: no variant '{base}' in {sys.argv[1]} (have {', '.join(final)})")
    print(f"| variant - {base} | episodes | final cost | final Q_c | min agent dist [m] |")
    print("|---|---:|---:|---:|---:|")
    for v, episodes in final.items():
        if v == base:
            continue
        common = sorted(set(episodes) & set(final[base]))
        cells = []
        for k in range(3):
            m, h = interval([episodes[e][k] - final[base][e][k] for e in common])
            cells.append(f"{m:+.2f} ± {h:.2f}" if k < 2 else f"{m:+.3f} ± {h:.3f}")
        print(f"| {v} | {len(common)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
