#!/usr/bin/env python3
"""Markdown summary of sigmaplan_bench's JSON output (deploy/bench_rollouts.sh).

Iteration/<batched|reference>/<variant>/<M>/<threads>: one row per variant,
M and thread count, with batched and reference ms per iteration from the same
run and their ratio. Scaling/<agents>/<H>: the batched ecut-aware ns per
(sample, step, agent). With repetitions, the medians.
Usage: bench_summary.py bench.json > summary.md
"""
import json
import sys

VARIANTS = ["ecut-aware", "ecut-mean", "ecut-unaware", "mc-20", "mc-100", "const-velocity"]


def parse(name):
    """'Iteration/batched/0/500/1/min_time:0.500/real_time' -> parts without options."""
    return [p for p in name.split("/") if ":" not in p and p != "real_time"]


def main():
    with open(sys.argv[1]) as f:
        data = json.load(f)
    ms = {}
    per_unit = {}
    scaling = []
    runs = data["benchmarks"]
    if any(b.get("aggregate_name") == "median" for b in runs):
        runs = [b for b in runs if b.get("aggregate_name") == "median"]  # repetitions: medians
    for b in runs:
        parts = parse(b.get("run_name", b["name"]))
        scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b["time_unit"]]
        t = b["real_time"] * scale
        if parts[0] == "Iteration":
            kind, v, m, threads = parts[1], int(parts[2]), int(parts[3]), int(parts[4])
            ms[(kind, v, m, threads)] = t
            per_unit[(kind, v, m, threads)] = b["per_sample_step_agent"] * 1e9
        elif parts[0] == "Scaling":
            scaling.append((int(parts[1]), int(parts[2]), t, b["per_sample_step_agent"] * 1e9))
    ctx = data.get("context", {})
    print(f"sigmaplan_bench on {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} CPUs, "
          f"{ctx.get('date', '')}; wall time per MPPI iteration (real time).\n")
    if ms:
        print("| variant | M | threads | batched [ms] | reference [ms] | speed-up | "
              "batched ns per sample·step·agent |")
        print("|---|---:|---:|---:|---:|---:|---:|")
        for (kind, v, m, threads) in sorted(k for k in ms if k[0] == "batched"):
            b = ms[(kind, v, m, threads)]
            r = ms.get(("reference", v, m, threads))
            ratio = f"{r / b:.1f}x" if r else "-"
            ref = f"{r:.1f}" if r else "not run"
            print(f"| {VARIANTS[v]} | {m} | {threads} | {b:.2f} | {ref} | {ratio} | "
                  f"{per_unit[(kind, v, m, threads)]:.1f} |")
        print()
    if scaling:
        print("| agents | H | batched ecut-aware, M = 2000, 1 thread [ms] | ns per sample·step·agent |")
        print("|---:|---:|---:|---:|")
        for agents, horizon, t, unit in scaling:
            print(f"| {agents} | {horizon} | {t:.2f} | {unit:.1f} |")


if __name__ == "__main__":
    main()
