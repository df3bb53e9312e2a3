#!/usr/bin/env python3
"""Writes the hospital scenario (deploy/config/hospital.pbtxt) from the
data beside this file: the map (map.yaml), the people's waypoint routes
(humans_waypoints.yaml) and the robot starts (robots.yaml).

  deploy/config/hospital/make_scenario.py > deploy/config/hospital.pbtxt
  deploy/config/hospital/make_scenario.py --name hospital_robot2 --robot robot2 \
      --theta 3.1416 --goal 0 2.2 > deploy/config/hospital_robot2.pbtxt

Every person starts at the first waypoint of their route and walks it in a
loop (social-force people, the second case study's ground truth); the
planner's values are those of the authors' code for that case except
where the comments in the output say why not.
"""

import argparse
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


POINT = r"\[\s*([-+\d.eE]+)\s*,\s*([-+\d.eE]+)\s*\]"


def read_points(path, item, what):
    """{name: [(x, y), ...]} of a file of 'name:' lines, each followed by
    lines matching `item` (a regex around POINT); `what` names the item
    lines in the error."""
    points, name = {}, None
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.split("#", 1)[0].rstrip()
            if not line.strip():
                continue
            if re.fullmatch(r"[A-Za-z_][\w]*:", line):
                name = line[:-1]
                points[name] = []
                continue
            m = re.fullmatch(item, line)
            if m is None or name is None:
                sys.exit(f"{path}:{n}: expected 'name:' or {what!r}, got {line!r}")
            points[name].append((float(m.group(1)), float(m.group(2))))
    for name, found in points.items():
        if not found:
            sys.exit(f"{path}: {name} has no {what!r} line")
    return points


def read_routes(path):
    """{name: [(x, y), ...]} of humans_waypoints.yaml ('name:', then '  - [x, y]' lines)."""
    return read_points(path, r"\s+-\s*" + POINT, "  - [x, y]")


def read_starts(path):
    """{robot: (x, y)} of robots.yaml ('robotN:' then '  start: [x, y]')."""
    return {name: p[0] for name, p in
            read_points(path, r"\s+start:\s*" + POINT, "  start: [x, y]").items()}


def scenario(name, routes, start, theta, goal):
    people = "\n".join(
        f"  person {{  # {name}\n    start {{ x: {r[0][0]} y: {r[0][1]} }}\n"
        + "".join(f"    route {{ x: {x} y: {y} }}\n" for x, y in r[1:] + r[:1])
        + "    loop: true speed: 1.0\n  }"
        for name, r in routes.items())
    return f"""# The hospital (second case study): written by
# deploy/config/hospital/make_scenario.py from the map, the people's routes
# and the robot starts in deploy/config/hospital/ (regenerate, do not edit).
name: "{name}"
dt: 0.05
episode_steps: 1200            # 60 s
goal {{ x: {goal[0]} y: {goal[1]} }}
goal_tolerance: 0.5
world {{ map: "hospital/map.yaml" }}
robot {{
  kind: UNICYCLE
  start {{ x: {start[0]} y: {start[1]} theta: {theta} }}
  u_max {{ x: 1.0 y: 1.5 }}    # v [m/s], omega [rad/s]
}}
agents {{
{people}
}}
# People walk their routes as social-force agents at 1 m/s (at most 1.5x);
# the planner predicts the nearest four with the paper's model and each
# person's estimated velocity as their nominal one. Its gain is not the
# authors' 0.8 but 0.275, the least-squares fit of the model's yield
# g tanh(1/d) to a social-force person's over 0.5-1.5 m
# (deploy/suite/families.py social_force_gain): these people hardly step
# aside, and a planner expecting g = 0.8 lets them come into contact.
truth_social_force {{}}
sensor {{ position_std: 0.05 }}
tracker {{ kind: KALMAN measurement_std: 0.05 }}
prediction {{ nominal_from_belief: true max_predicted: 4 }}  # the nearest 4, as the paper
predictor_model {{
  gain: 0.275 influence_radius: 2.0 u_max: 1.5
  noise {{ state_dependent {{ alpha: 0.1 beta: 1.0 }} }}
}}
truth_model {{
  u_nominal {{ x: 1.0 y: 0.0 }}
  noise {{ state_dependent {{ alpha: 0.1 beta: 1.0 }} }}
}}
# Sampling noise sigma = 1 on v and omega: the authors' 4 I (sigma = 2)
# clipped to the bounds (1 m/s, 1.5 rad/s) leaves most draws at a bound,
# and the mean of the clipped draws held the robot to about 0.45 m/s; with
# sigma = 0.5 robot 2 no longer finds its way out of its room.
mppi {{
  samples: 500 horizon: 50 noise_variance: 1.0 lambda: 0.03 normalize_costs: true
  target_ess: 0.05 initial_control {{ x: 0.5 y: 0.0 }} seed: 1 threads: 1 precision: FLOAT
}}
cost {{
  goal_weight: 20.0 agent_weight: 6.0 obstacle_weight: 6.0 risk_alpha: 2.0 risk_form: MIN
  robot_radius: 0.3 agent_radius: 0.3 risk_discount: 0.8 barrier_range: 2.0
  geodesic_goal {{ resolution: 0.1 clearance: 0.1 }} linear_goal: true
}}
# A global path (the grid planner's, or a nav_msgs/Path on `plan`) followed
# with a local goal 2 m ahead; the geodesic goal above is used only if no
# path can be made.
path_following {{}}
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--name", default="hospital")
    parser.add_argument("--robot", default="robot1")
    parser.add_argument("--theta", default="-1.5708", help="the robot's start heading [rad]")
    parser.add_argument("--goal", type=float, nargs=2, default=(5.0, -20.0))
    args = parser.parse_args()
    routes = read_routes(os.path.join(HERE, "humans_waypoints.yaml"))
    starts = read_starts(os.path.join(HERE, "robots.yaml"))
    if args.robot not in starts:
        sys.exit(f"no robot {args.robot!r}; robots.yaml has {', '.join(starts)}")
    sys.stdout.write(scenario(args.name, routes, starts[args.robot], args.theta, args.goal))


if __name__ == "__main__":
    main()
