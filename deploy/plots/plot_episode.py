#!/usr/bin/python3
"""Plots one sigmaplan episode.

Usage: plot_episode.py DIR

Reads DIR/steps.csv, DIR/agents.csv and DIR/world.csv; writes DIR/trajectory.png
(world, agent paths, robot path) and DIR/metrics.png (cumulative costs and
minimum distances over time).
"""

import os
import sys

import matplotlib.pyplot as plt
import numpy as np

from plotlib import die, read_csv, save, zero_line

STEPS_HEADER = ("step", "t", "robot_x", "robot_y", "robot_theta", "cmd_x", "cmd_y",
                "stage_cost", "cum_cost", "cum_qc", "min_agent_dist",
                "min_obstacle_dist", "planner_ms", "min_agent_clearance")
AGENTS_HEADER = ("step", "agent", "x", "y")
WORLD_HEADER = ("kind", "x", "y", "r")
WORLD_KINDS = ("obstacle", "goal", "start", "path")


def plot_trajectory(steps, agents, world, path):
    fig, ax = plt.subplots(figsize=(7, 7))

    for x, y, r in zip(*(world[k][world["kind"] == "obstacle"] for k in ("x", "y", "r"))):
        ax.add_patch(plt.Circle((x, y), r, facecolor="0.6", edgecolor="0.3", zorder=1))

    ids = np.unique(agents["agent"])
    shades = plt.cm.Reds(np.linspace(0.45, 0.95, len(ids)))
    for n, (agent, colour) in enumerate(zip(ids, shades)):
        mine = agents["agent"] == agent
        order = np.argsort(agents["step"][mine], kind="stable")
        xs, ys = agents["x"][mine][order], agents["y"][mine][order]
        ax.plot(xs, ys, color=colour, linewidth=1.2, zorder=2,
                label="agents" if n == 0 else None)
        ax.plot(xs[0], ys[0], "o", color=colour, markersize=5, zorder=3,
                label="agent start" if n == 0 else None)

    followed = world["kind"] == "path"  # the global path, in order
    if followed.any():
        ax.plot(world["x"][followed], world["y"][followed], color="tab:blue", linestyle="--",
                linewidth=1.2, zorder=3, label="global path")

    order = np.argsort(steps["step"], kind="stable")
    ax.plot(steps["robot_x"][order], steps["robot_y"][order], color="green",
            linewidth=2.0, zorder=4, label="robot")

    for kind, marker, colour in (("start", "s", "green"), ("goal", "*", "gold")):
        mine = world["kind"] == kind
        ax.plot(world["x"][mine], world["y"][mine], marker, color=colour, markersize=14,
                markeredgecolor="black", linestyle="none", zorder=5, label=kind)
        for x, y, r in zip(world["x"][mine], world["y"][mine], world["r"][mine]):
            if r > 0:
                ax.add_patch(plt.Circle((x, y), r, fill=False, edgecolor=colour,
                                        linestyle=":", zorder=5))

    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Trajectories")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    save(fig, path)


def plot_metrics(steps, path):
    order = np.argsort(steps["t"], kind="stable")
    t = steps["t"][order]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    panels = (
        (axes[0, 0], "cum_cost", "cumulative cost", False),
        (axes[0, 1], "cum_qc", "cumulative $Q_c$", False),
        (axes[1, 0], "min_agent_dist", "min distance to agents [m]", True),
        (axes[1, 1], "min_obstacle_dist", "min distance to obstacle boundary [m]", True),
    )
    for ax, column, label, with_zero in panels:
        ax.plot(t, steps[column][order], color="green")
        if with_zero:
            zero_line(ax)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    save(fig, path)


def main(argv):
    if len(argv) != 2:
        die(f"usage: {os.path.basename(argv[0])} DIR")
    directory = argv[1]
    if not os.path.isdir(directory):
        die(f"{directory}: not a directory")
    steps = read_csv(os.path.join(directory, "steps.csv"), STEPS_HEADER)
    agents = read_csv(os.path.join(directory, "agents.csv"), AGENTS_HEADER,
                      text_columns=("agent",), allow_empty=True)
    world = read_csv(os.path.join(directory, "world.csv"), WORLD_HEADER, text_columns=("kind",))
    unknown = sorted(set(world["kind"]) - set(WORLD_KINDS))
    if unknown:
        die(f"world.csv: unknown kind(s) {unknown}; expected one of {list(WORLD_KINDS)}")

    plot_trajectory(steps, agents, world, os.path.join(directory, "trajectory.png"))
    plot_metrics(steps, os.path.join(directory, "metrics.png"))


if __name__ == "__main__":
    main(sys.argv)
