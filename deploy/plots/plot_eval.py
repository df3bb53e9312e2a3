#!/usr/bin/python3
"""Plots a sigmaplan evaluation: per variant, the mean over episodes and the 95% band
(mean +/- 1.96 std, population std so a single episode gives a zero-width band) vs time.

Usage: plot_eval.py CSV OUTDIR

Writes OUTDIR/eval_cost.png, eval_min_agent.png, eval_min_obstacle.png, eval_all.png.
Episodes of different lengths are aligned by step; each step's statistics use the
episodes that reached it.
"""

import os
import sys
import warnings

import matplotlib.pyplot as plt
import numpy as np

from plotlib import die, read_csv, save, zero_line

HEADER = ("variant", "episode", "seed", "step", "t", "cum_cost", "cum_qc",
          "min_agent_dist", "min_obstacle_dist", "planner_ms", "robot_x", "robot_y",
          "min_agent_clearance")

# Fixed colours so a variant looks the same in every figure; others get the fallbacks.
VARIANT_COLOURS = {
    "ecut-aware": "tab:blue",
    "ecut-mean": "tab:orange",
    "ecut-unaware": "tab:red",
    "mc-20": "tab:olive",
    "mc-100": "tab:purple",
    "mc-200": "tab:green",
    "const-velocity": "tab:brown",
}
FALLBACK_COLOURS = ("tab:cyan", "tab:pink", "tab:gray", "black", "gold", "navy")

METRICS = {
    "cum_cost": ("cumulative cost", False),
    "cum_qc": ("cumulative $Q_c$", False),
    "min_agent_dist": ("min distance to agents [m]", True),
    "min_obstacle_dist": ("min distance to obstacle boundary [m]", True),
}


def ordered_variants(names):
    known = [v for v in VARIANT_COLOURS if v in names]
    return known + sorted(set(names) - set(known))


def colours_for(variants):
    extra = iter(FALLBACK_COLOURS * (len(variants) // len(FALLBACK_COLOURS) + 1))
    return {v: VARIANT_COLOURS.get(v) or next(extra) for v in variants}


def variant_stats(data, variant):
    """Returns t, {metric: (mean, half_width)} over the episodes of one variant."""
    rows = data["variant"] == variant
    steps = data["step"][rows].astype(int)
    episodes = data["episode"][rows]
    step_ids = np.unique(steps)
    step_index = np.searchsorted(step_ids, steps)
    episode_ids, episode_index = np.unique(episodes, return_inverse=True)
    if len(np.unique(episode_index * len(step_ids) + step_index)) != len(steps):
        die(f"variant '{variant}': duplicate (episode, step) rows")

    t = np.full(len(step_ids), np.nan)
    t[step_index] = data["t"][rows]
    stats = {}
    for metric in METRICS:
        table = np.full((len(episode_ids), len(step_ids)), np.nan)
        values = data[metric][rows]
        table[episode_index, step_index] = np.where(np.isfinite(values), values, np.nan)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN steps stay NaN
            mean = np.nanmean(table, axis=0)
            std = np.nanstd(table, axis=0)
        stats[metric] = (mean, 1.96 * std)
    return t, stats


def draw(ax, metric, series, colours, counts):
    label, with_zero = METRICS[metric]
    for variant, (t, stats) in series.items():
        mean, half = stats[metric]
        ax.plot(t, mean, color=colours[variant], linewidth=1.6,
                label=f"{variant} (n={counts[variant]})")
        ax.fill_between(t, mean - half, mean + half, color=colours[variant], alpha=0.2,
                        linewidth=0)
    if with_zero:
        zero_line(ax)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(label)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")


def figure(metrics, series, colours, counts, path, shape):
    rows, cols = shape
    fig, axes = plt.subplots(rows, cols, figsize=(5.5 * cols, 4.2 * rows), squeeze=False)
    for ax, metric in zip(axes.flat, metrics):
        draw(ax, metric, series, colours, counts)
    save(fig, path)


def main(argv):
    if len(argv) != 3:
        die(f"usage: {os.path.basename(argv[0])} CSV OUTDIR")
    csv_path, out_dir = argv[1], argv[2]
    data = read_csv(csv_path, HEADER, text_columns=("variant", "episode"))
    os.makedirs(out_dir, exist_ok=True)

    variants = ordered_variants(set(data["variant"]))
    colours = colours_for(variants)
    series = {v: variant_stats(data, v) for v in variants}
    counts = {v: len(np.unique(data["episode"][data["variant"] == v])) for v in variants}
    for v in variants:
        print(f"{v}: {counts[v]} episode(s)")

    figures = (
        ("eval_cost.png", ("cum_cost", "cum_qc"), (1, 2)),
        ("eval_min_agent.png", ("min_agent_dist",), (1, 1)),
        ("eval_min_obstacle.png", ("min_obstacle_dist",), (1, 1)),
        ("eval_all.png", tuple(METRICS), (2, 2)),
    )
    for name, metrics, shape in figures:
        figure(metrics, series, colours, counts, os.path.join(out_dir, name), shape)


if __name__ == "__main__":
    main(sys.argv)
