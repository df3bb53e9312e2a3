#!/usr/bin/python3
"""Plots one sigmaplan episode.

Usage: plot_episode.py DIR

Reads DIR/steps.csv, DIR/agents.csv, DIR/world.csv and, if there, DIR/walls.csv
and DIR/map.txt (the occupancy map's map_server YAML file); writes
DIR/trajectory.png (world: map, walls, obstacles, goal; agent paths, robot
path) and DIR/metrics.png (cumulative costs and minimum distances over time).
With a map the view is the episode's extent, not the whole map.
"""

import os
import sys

import matplotlib.pyplot as plt
import numpy as np

from plotlib import (bounding_box, die, draw_map, draw_walls, read_csv, read_map_file,
                     read_map_yaml, read_walls, save, zero_line)

STEPS_HEADER = ("step", "t", "robot_x", "robot_y", "robot_theta", "cmd_x", "cmd_y",
                "stage_cost", "cum_cost", "cum_qc", "min_agent_dist",
                "min_obstacle_dist", "planner_ms", "min_agent_clearance")
AGENTS_HEADER = ("step", "agent", "x", "y")
WORLD_HEADER = ("kind", "x", "y", "r")
WORLD_KINDS = ("obstacle", "goal", "start", "path")


def episode_box(steps, agents, world, walls, map_extent):
    """The view around everything of the episode but the map, within the map."""
    xs = [world["x"], steps["robot_x"], agents["x"], walls["x"]]
    ys = [world["y"], steps["robot_y"], agents["y"], walls["y"]]
    for kind in ("obstacle", "goal"):
        mine = world["kind"] == kind
        for sign in (-1, 1):
            xs.append(world["x"][mine] + sign * world["r"][mine])
            ys.append(world["y"][mine] + sign * world["r"][mine])
    return bounding_box(xs, ys, map_extent)


def plot_trajectory(steps, agents, world, walls, map_yaml, path):
    fig, ax = plt.subplots(figsize=(7, 7))

    map_extent = None
    if map_yaml is not None:
        shade, map_extent = read_map_yaml(map_yaml)
        draw_map(ax, shade, map_extent)
    walls_handle = draw_walls(ax, walls)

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
    if map_extent is None:
        ax.autoscale_view()
    else:
        box = episode_box(steps, agents, world, walls, map_extent)
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Trajectories")
    ax.grid(True, alpha=0.3)
    handles, _ = ax.get_legend_handles_labels()
    if walls_handle is not None:
        handles.append(walls_handle)
    ax.legend(handles=handles, loc="best", fontsize="small")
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

    plot_trajectory(steps, agents, world, read_walls(directory), read_map_file(directory),
                    os.path.join(directory, "trajectory.png"))
    plot_metrics(steps, os.path.join(directory, "metrics.png"))


if __name__ == "__main__":
    main(sys.argv)
