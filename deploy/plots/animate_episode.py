#!/usr/bin/python3
"""Animates one sigmaplan episode as the planner saw it.

Usage: animate_episode.py DIR [--out FILE] [--every N] [--fps F] [--follow R]

Reads what `sigmaplan-episode --out-dir DIR --animation-data` writes:
DIR/episode.txt, steps.csv, world.csv, people.csv, forecasts.csv, samples.csv,
walls.csv if the scenario has walls, and the occupancy map episode.txt names
(ROS map_server YAML + PGM), if any. Frame n shows step n * N when the planner planned it: the
people (true positions), the 2-sigma ellipses of its forecast of each person
it predicted (the belief and every 10th horizon step along its plan), the
sampled robot trajectories (darker: higher MPPI weight), the plan it chose,
the robot and its way so far, and the world (map, walls, circle obstacles,
the followed global path, the goal). Writes FILE (default DIR/episode.gif,
Pillow); a FILE ending in .mp4 is written with ffmpeg, if it is installed.
--follow R shows a window of R metres either side of the robot instead of
the whole episode.
"""

import argparse
import math
import os
import sys

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation
from matplotlib.collections import EllipseCollection, LineCollection, PatchCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from plot_episode import STEPS_HEADER, WORLD_HEADER, WORLD_KINDS
from plotlib import (bounding_box, die, draw_map, draw_walls, read_csv, read_keys,
                     read_map_yaml, read_walls)

PEOPLE_HEADER = ("step", "agent", "x", "y")
FORECASTS_HEADER = ("step", "agent", "k", "x", "y", "cxx", "cxy", "cyy")
SAMPLES_HEADER = ("step", "sample", "cost", "weight", "k", "x", "y")
EPISODE_KEYS = {"scenario": str, "scenario_file": str, "variant": str, "seed": int, "dt": float,
                "steps": int, "horizon": int, "samples": int, "robot_radius": float,
                "agent_radius": float, "map": str}
OPTIONAL_KEYS = ("map",)
ANIMATION_DATA_HINT = " (write it with sigmaplan-episode --animation-data)"

PERSON_COLOUR = "tab:red"
ROBOT_COLOUR = "tab:green"
PLAN_COLOUR = "darkorange"
MIN_DRAWN_RADIUS = 0.12  # [m] people and robot are drawn at least this big
PEOPLE_TRAIL = 20  # steps of each person's way drawn behind them
DPI = 90


def read_episode_txt(path):
    """episode.txt: 'key: value' lines (EPISODE_KEYS) -> dict."""
    info = read_keys(path, EPISODE_KEYS, OPTIONAL_KEYS, hint=ANIMATION_DATA_HINT)
    if info["steps"] < 1 or info["horizon"] < 1 or not info["dt"] > 0:
        die(f"{path}: steps, horizon and dt must be positive")
    return info


def step_slices(steps, count, path):
    """Row ranges of each step 0..count-1 in a table sorted by step."""
    if steps.size and (np.any(steps != np.round(steps)) or steps.min() < 0 or steps.max() >= count):
        die(f"{path}: steps must be whole numbers in [0, {count})")
    bounds = np.searchsorted(steps, np.arange(count + 1))
    return [slice(bounds[i], bounds[i + 1]) for i in range(count)]


def sort_rows(data, keys):
    order = np.lexsort(tuple(data[k] for k in reversed(keys)))
    return {name: column[order] for name, column in data.items()}


def load(directory):
    info = read_episode_txt(os.path.join(directory, "episode.txt"))
    for name in ("people.csv", "forecasts.csv", "samples.csv"):
        if not os.path.isfile(os.path.join(directory, name)):
            die(f"{os.path.join(directory, name)}: file not found{ANIMATION_DATA_HINT}")
    n, horizon = info["steps"], info["horizon"]
    steps = read_csv(os.path.join(directory, "steps.csv"), STEPS_HEADER)
    if steps["step"].size != n:
        die(f"steps.csv has {steps['step'].size} rows, episode.txt says {n} steps")
    steps = sort_rows(steps, ("step",))
    world = read_csv(os.path.join(directory, "world.csv"), WORLD_HEADER, text_columns=("kind",))
    unknown = sorted(set(world["kind"]) - set(WORLD_KINDS))
    if unknown:
        die(f"world.csv: unknown kind(s) {unknown}; expected one of {list(WORLD_KINDS)}")
    walls = read_walls(directory)
    people = sort_rows(read_csv(os.path.join(directory, "people.csv"), PEOPLE_HEADER,
                                allow_empty=True), ("step", "agent"))
    forecasts = sort_rows(read_csv(os.path.join(directory, "forecasts.csv"), FORECASTS_HEADER,
                                   allow_empty=True), ("step", "agent", "k"))
    samples_path = os.path.join(directory, "samples.csv")
    samples = sort_rows(read_csv(samples_path, SAMPLES_HEADER), ("step", "sample", "k"))
    if np.any((forecasts["k"] < 0) | (forecasts["k"] > horizon)):
        die(f"forecasts.csv: k must be in [0, {horizon}] (episode.txt's horizon)")

    # Per step: trajectories (the plan first) as arrays of H + 1 points.
    trajectories = []
    for i, rows in enumerate(step_slices(samples["step"], n, samples_path)):
        ids, ks = samples["sample"][rows], samples["k"][rows]
        starts = np.flatnonzero(np.r_[True, ids[1:] != ids[:-1]]) if ids.size else []
        paths, weights = [], []
        for s, e in zip(starts, list(starts[1:]) + [ids.size]):
            if e - s != horizon + 1 or np.any(ks[s:e] != np.arange(horizon + 1)):
                die(f"{samples_path}: step {i}, sample {ids[s]:.0f}: expected k = 0..{horizon}")
            paths.append(np.column_stack((samples["x"][rows][s:e], samples["y"][rows][s:e])))
            weights.append(samples["weight"][rows][s])
        if not paths or ids[0] != -1:
            die(f"{samples_path}: step {i} has no plan (sample -1)")
        trajectories.append((paths[0], paths[1:], np.array(weights[1:])))
    return {
        "info": info, "steps": steps, "world": world, "walls": walls,
        "people": people, "people_rows": step_slices(people["step"], n, "people.csv"),
        "forecasts": forecasts,
        "forecast_rows": step_slices(forecasts["step"], n, "forecasts.csv"),
        "trajectories": trajectories,
    }


def view_box(data, map_extent):
    """x0, x1, y0, y1 around everything of the episode but the map, within the map."""
    world, steps, people = data["world"], data["steps"], data["people"]
    xs = [world["x"], steps["robot_x"], people["x"], data["walls"]["x"]]
    ys = [world["y"], steps["robot_y"], people["y"], data["walls"]["y"]]
    for kind in ("obstacle", "goal"):
        mine = world["kind"] == kind
        for sign in (-1, 1):
            xs.append(world["x"][mine] + sign * world["r"][mine])
            ys.append(world["y"][mine] + sign * world["r"][mine])
    xs.append(np.array([p[0][0, 0] for p in data["trajectories"]]))
    ys.append(np.array([p[0][0, 1] for p in data["trajectories"]]))
    box = bounding_box(xs, ys, map_extent)
    # At most twice as wide as high or high as wide: the short side grows.
    width, height = box[1] - box[0], box[3] - box[2]
    if height < width / 2:
        grow = (width / 2 - height) / 2
        box[2], box[3] = box[2] - grow, box[3] + grow
    elif width < height / 2:
        grow = (height / 2 - width) / 2
        box[0], box[1] = box[0] - grow, box[1] + grow
    return box


def ellipse_axes(cxx, cxy, cyy):
    """Full axis lengths (2 sigma each way) and angles [deg] of covariance ellipses."""
    cov = np.stack([np.stack([cxx, cxy], -1), np.stack([cxy, cyy], -1)], -2)
    values, vectors = np.linalg.eigh(cov)  # ascending
    values = np.clip(values, 0.0, None)
    major = vectors[..., :, 1]
    angles = np.degrees(np.arctan2(major[..., 1], major[..., 0]))
    return 4 * np.sqrt(values[..., 1]), 4 * np.sqrt(values[..., 0]), angles


class Animator:
    def __init__(self, data, follow):
        self.data = data
        self.follow = follow
        info = data["info"]
        map_extent = None
        if "map" in info:
            shade, map_extent = read_map_yaml(info["map"])
        self.box = view_box(data, map_extent)
        # The figure takes the view's shape (a square one with --follow).
        aspect = 1.0 if follow else (self.box[3] - self.box[2]) / (self.box[1] - self.box[0])
        width = 7.5 if aspect <= 1 else max(7.5 / aspect, 6.0)
        rows = 1 if width >= 7 else 2  # of the legend below the axes
        left, right, top, bottom = 0.8, 0.2, 0.6, 0.55 + 0.2 * rows  # margins [in]
        height = (width - left - right) * aspect + top + bottom
        self.fig, self.ax = plt.subplots(figsize=(width, height))
        self.fig.subplots_adjust(left=left / width, right=1 - right / width, top=1 - top / height,
                                 bottom=bottom / height)
        ax = self.ax
        if map_extent is not None:
            draw_map(ax, shade, map_extent)
        world = data["world"]
        obstacles = world["kind"] == "obstacle"
        ax.add_collection(PatchCollection(
            [Circle((x, y), r) for x, y, r in zip(world["x"][obstacles], world["y"][obstacles],
                                                   world["r"][obstacles])],
            facecolor="0.6", edgecolor="0.3", zorder=1))
        draw_walls(ax, data["walls"])
        path = world["kind"] == "path"
        if path.any():
            ax.plot(world["x"][path], world["y"][path], color="tab:blue", linestyle="--",
                    linewidth=1.0, zorder=2)
        for kind, marker, colour in (("start", "s", ROBOT_COLOUR), ("goal", "*", "gold")):
            mine = world["kind"] == kind
            ax.plot(world["x"][mine], world["y"][mine], marker, color=colour, markersize=13,
                    markeredgecolor="black", linestyle="none", zorder=3)
            for x, y, r in zip(world["x"][mine], world["y"][mine], world["r"][mine]):
                if r > 0:
                    ax.add_patch(Circle((x, y), r, fill=False, edgecolor="goldenrod",
                                        linestyle=":", zorder=3))
        ax.set_xlim(self.box[0], self.box[1])
        ax.set_ylim(self.box[2], self.box[3])
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(True, alpha=0.25)
        handles = [
            Line2D([], [], marker="o", color=ROBOT_COLOUR, linestyle="-", label="robot"),
            Line2D([], [], marker="o", color=PERSON_COLOUR, linestyle="none", label="people"),
            Line2D([], [], marker="o", markerfacecolor="none", markeredgecolor=PERSON_COLOUR,
                   linestyle=":", color=PERSON_COLOUR, label="2σ forecast"),
            Line2D([], [], color="tab:blue", alpha=0.7, label="samples"),
            Line2D([], [], color=PLAN_COLOUR, linewidth=2.5, label="plan"),
        ]
        if path.any():
            handles.append(Line2D([], [], color="tab:blue", linestyle="--", label="global path"))
        handles.append(Line2D([], [], marker="*", color="gold", markeredgecolor="black",
                              linestyle="none", markersize=11, label="goal"))
        self.fig.legend(handles=handles, loc="lower center", ncol=math.ceil(len(handles) / rows),
                        fontsize="small", frameon=False, handlelength=1.5, columnspacing=1.0)
        self.dynamic = []
        self.robot_radius = max(info["robot_radius"], MIN_DRAWN_RADIUS)
        self.person_radius = max(info["agent_radius"], MIN_DRAWN_RADIUS)
        self.title = (f"{info['scenario']} · {info['variant']} · seed {info['seed']}")

    def draw(self, i):
        for artist in self.dynamic:
            artist.remove()
        self.dynamic = []
        ax, data, info = self.ax, self.data, self.data["info"]
        add = self.dynamic.append
        plan, samples, weights = data["trajectories"][i]
        robot = plan[0]

        if samples:
            # Shaded by the rank of their weight among those drawn, heaviest on top.
            order = np.argsort(np.where(np.isfinite(weights), weights, -np.inf), kind="stable")
            shade = np.empty(len(samples))
            shade[order] = np.arange(len(samples)) / max(len(samples) - 1, 1)
            colours = plt.cm.Blues(0.35 + 0.65 * shade)
            colours[:, 3] = 0.45 + 0.5 * shade
            add(ax.add_collection(LineCollection([samples[j] for j in order],
                                                 colors=colours[order], linewidths=0.8,
                                                 zorder=4)))
        add(ax.plot(plan[:, 0], plan[:, 1], color=PLAN_COLOUR, linewidth=2.5, zorder=6)[0])

        f, rows = data["forecasts"], data["forecast_rows"][i]
        if rows.stop > rows.start:
            ks = f["k"][rows]
            horizon = info["horizon"]
            widths, heights, angles = ellipse_axes(f["cxx"][rows], f["cxy"][rows], f["cyy"][rows])
            alpha = 0.9 - 0.65 * ks / horizon
            colours = np.zeros((ks.size, 4))
            colours[:, :3] = plt.matplotlib.colors.to_rgb(PERSON_COLOUR)
            colours[:, 3] = alpha
            add(ax.add_collection(EllipseCollection(
                widths, heights, angles, units="xy", offsets=np.column_stack((f["x"][rows],
                                                                               f["y"][rows])),
                offset_transform=ax.transData, facecolors="none", edgecolors=colours,
                linewidths=np.where(ks == 0, 1.3, 0.9), zorder=7.5)))
            agents = f["agent"][rows]
            lines = [np.column_stack((f["x"][rows][agents == a], f["y"][rows][agents == a]))
                     for a in np.unique(agents)]
            add(ax.add_collection(LineCollection(lines, colors=PERSON_COLOUR, linestyles=":",
                                                 linewidths=0.9, alpha=0.8, zorder=5)))

        p, rows = data["people"], data["people_rows"][i]
        trail = data["people_rows"][max(0, i - PEOPLE_TRAIL)].start
        if rows.stop > rows.start:
            past = slice(trail, rows.stop)
            lines = [np.column_stack((p["x"][past][p["agent"][past] == a],
                                      p["y"][past][p["agent"][past] == a]))
                     for a in np.unique(p["agent"][rows])]
            add(ax.add_collection(LineCollection(lines, colors=PERSON_COLOUR, linewidths=1.0,
                                                 alpha=0.35, zorder=6)))
            add(ax.add_collection(PatchCollection(
                [Circle((x, y), self.person_radius) for x, y in zip(p["x"][rows], p["y"][rows])],
                facecolor=PERSON_COLOUR, edgecolor="darkred", alpha=0.85, zorder=7)))

        way = np.array([plan_i[0] for plan_i, _, _ in data["trajectories"][:i + 1]])
        add(ax.plot(way[:, 0], way[:, 1], color=ROBOT_COLOUR, linewidth=1.5, zorder=7)[0])
        add(ax.add_patch(Circle(robot, self.robot_radius, facecolor=ROBOT_COLOUR,
                                edgecolor="black", zorder=8)))
        if self.follow:
            r = self.follow
            ax.set_xlim(robot[0] - r, robot[0] + r)
            ax.set_ylim(robot[1] - r, robot[1] + r)
        nearest = ""
        if rows.stop > rows.start:
            distance = np.hypot(p["x"][rows] - robot[0], p["y"][rows] - robot[1]).min()
            nearest = f", nearest person {distance:.2f} m"
        ax.set_title(f"{self.title}\nstep {i + 1}/{info['steps']}, t = {i * info['dt']:.2f} s"
                     f"{nearest}", fontsize="medium")


def main(argv):
    parser = argparse.ArgumentParser(
        prog=os.path.basename(argv[0]),
        description="Animates a sigmaplan episode written with sigmaplan-episode "
                    "--animation-data (a GIF; .mp4 with ffmpeg).")
    parser.add_argument("dir", metavar="DIR")
    parser.add_argument("--out", metavar="FILE", help="output file (default: DIR/episode.gif)")
    parser.add_argument("--every", metavar="N", type=int, default=1,
                        help="draw every Nth step (default: 1)")
    parser.add_argument("--fps", metavar="F", type=float, default=None,
                        help="frames per second (default: real time, 1 / (N dt))")
    parser.add_argument("--follow", metavar="R", type=float, default=None,
                        help="a window of R m either side of the robot (default: the whole "
                             "episode)")
    args = parser.parse_args(argv[1:])
    if not os.path.isdir(args.dir):
        die(f"{args.dir}: not a directory")
    if args.every < 1:
        die(f"--every must be at least 1, got {args.every}")
    if args.fps is not None and not (math.isfinite(args.fps) and args.fps > 0):
        die(f"--fps must be positive, got {args.fps}")
    if args.follow is not None and not (math.isfinite(args.follow) and args.follow > 0):
        die(f"--follow must be positive, got {args.follow}")
    out = args.out or os.path.join(args.dir, "episode.gif")
    extension = os.path.splitext(out)[1].lower()
    if extension not in (".gif", ".mp4"):
        die(f"{out}: the output must end in .gif or .mp4")
    if extension == ".mp4" and not animation.writers.is_available("ffmpeg"):
        die(f"{out}: an MP4 needs ffmpeg, which is not installed; write a .gif")

    data = load(args.dir)
    frames = range(0, data["info"]["steps"], args.every)
    fps = args.fps or 1.0 / (args.every * data["info"]["dt"])
    animator = Animator(data, args.follow)
    writer = (animation.PillowWriter(fps=fps) if extension == ".gif"
              else animation.FFMpegWriter(fps=fps))
    with writer.saving(animator.fig, out, dpi=DPI):
        for i in frames:
            animator.draw(i)
            writer.grab_frame()
    plt.close(animator.fig)
    print(f"wrote {out} ({len(frames)} frames)")


if __name__ == "__main__":
    main(sys.argv)
