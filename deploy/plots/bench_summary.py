#!/usr/bin/env python3
"""Markdown summary of sigmaplan_bench's JSON output (deploy/bench_rollouts.sh).

Iteration/<batched|float|reference>/<variant>/<M>/<threads>: one row per
variant, M and thread count, with the batched path's ms per iteration in float
and in double and the reference's, all from the same run, and the ratios.
Scaling/<agents>/<H>: the batched ecut-aware (float) ns per (sample, step,
agent). Hospital/<0 float|1 reference>/<M>/<threads>: case 2, float batched
against the reference. With repetitions, the medians. Skipped runs (float with ecut-mean)
show as "-".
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
    hospital = {}
    runs = data["benchmarks"]
    if any(b.get("aggregate_name") == "median" for b in runs):
        runs = [b for b in runs if b.get("aggregate_name") == "median"]  # repetitions: medians
    for b in runs:
        if b.get("error_occurred"):
            continue
        parts = parse(b.get("run_name", b["name"]))
        scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b["time_unit"]]
        t = b["real_time"] * scale
        if parts[0] == "Iteration":
            kind, v, m, threads = parts[1], int(parts[2]), int(parts[3]), int(parts[4])
            ms[(kind, v, m, threads)] = t
            per_unit[(kind, v, m, threads)] = b["per_sample_step_agent"] * 1e9
        elif parts[0] == "Hospital":
            hospital[(int(parts[1]), int(parts[2]), int(parts[3]))] = t
        elif parts[0] == "Scaling":
            scaling.append((int(parts[1]), int(parts[2]), t, b["per_sample_step_agent"] * 1e9))
    ctx = data.get("context", {})
    print(f"sigmaplan_bench on {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} CPUs, "
          f"{ctx.get('date', '')}; wall time per MPPI iteration (real time).\n")
    if ms:
        print("| variant | M | threads | float [ms] | double [ms] | reference [ms] | "
              "reference / float | reference / double | float ns per sample·step·agent |")
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        rows = sorted({(v, m, threads) for (_, v, m, threads) in ms})
        for (v, m, threads) in rows:
            f = ms.get(("float", v, m, threads))
            d = ms.get(("batched", v, m, threads))
            r = ms.get(("reference", v, m, threads))
            cell = lambda x: f"{x:.2f}" if x else "-"
            ratio = lambda a, b: f"{a / b:.1f}x" if a and b else "-"
            unit = per_unit.get(("float", v, m, threads))
            print(f"| {VARIANTS[v]} | {m} | {threads} | {cell(f)} | {cell(d)} | {cell(r)} | "
                  f"{ratio(r, f)} | {ratio(r, d)} | {f'{unit:.1f}' if unit else '-'} |")
        print()
    if scaling:
        print("| agents | H | batched ecut-aware in float, M = 2000, 1 thread [ms] | "
              "ns per sample·step·agent |")
        print("|---:|---:|---:|---:|")
        for agents, horizon, t, unit in scaling:
            print(f"| {agents} | {horizon} | {t:.2f} | {unit:.1f} |")
        print()
    if hospital:
        print("| case 2 (hospital), ecut-aware | M | threads | float [ms] | reference [ms] | "
              "reference / float |")
        print("|---|---:|---:|---:|---:|---:|")
        for (m, threads) in sorted({(m, threads) for (_, m, threads) in hospital}):
            f, r = hospital.get((0, m, threads)), hospital.get((1, m, threads))
            cell = lambda x: f"{x:.2f}" if x else "-"
            ratio = f"{r / f:.1f}x" if f and r else "-"
            print(f"| | {m} | {threads} | {cell(f)} | {cell(r)} | {ratio} |")


if __name__ == "__main__":
    main()
