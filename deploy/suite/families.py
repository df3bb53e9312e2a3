"""Scenario families of the benchmark suite: seeded random instances.

A family is a way of drawing a scenario (people, their flow, obstacles) from
a seed; a profile is the set of model and planner parameters it runs with.
Every instance is written as an ordinary scenario file
(idl/config/scenario.proto), so any one of them can be replayed with
sigmaplan-episode. The same seed gives the same file.

The robot always goes from START to GOAL (10 m along x). In most families
people walk in one shared direction per instance (the model's nominal
velocity), so a "flow" is head-on, crossing or overtaking; in the two-way
families each person walks a route of their own at a speed of their own
(scenario.proto Person), and only a planner that takes each person's
estimated velocity as their nominal one (prediction.nominal_from_belief)
predicts them in the right direction.
"""

import math
import random
from dataclasses import dataclass, field, fields, replace

START = (-5.0, 0.0)
GOAL = (5.0, 0.0)


@dataclass
class Profile:
    """Model and planner parameters shared by every family of a run."""
    name: str
    speed: tuple             # people's walking speed range [m/s] (drawn per instance)
    noise: str               # the agent model's noise block (scenario.proto Noise)
    gain: float              # potential-field gain g [m/s]
    agent_u_max: float       # people's per-axis velocity clip [m/s]
    robot_u_max: float       # robot's per-axis velocity bound [m/s]
    radius: float            # robot and person body radius [m] (in the cost)
    contact: float           # centre-to-centre distance counted as a collision [m]
    mppi_noise: float        # Sigma_eps = mppi_noise * I
    risk_discount: float     # cost.risk_discount
    target_ess: float        # mppi.target_ess (0: lambda with normalised costs)
    goal_weight: float
    seconds: float           # episode length [s]
    geodesic: bool           # cost.geodesic_goal: the goal distance around obstacles
    barrier_range: float     # cost.barrier_range [m]; 0: barriers of unbounded range
    margin: float            # [m] added to the people's radius in the planner's cost
    linear_goal: bool = False  # cost.linear_goal: Q_c = goal_weight * D
    nominal_from_belief: bool = False  # prediction.nominal_from_belief
    noise_correlation: float = 0.0     # mppi.noise_correlation (0: white noise)
    # Social-force instances: the predictor's gain fitted to how little
    # social-force people yield (social_force_gain) instead of `gain`.
    fit_social_force: bool = False
    # People's body radii [m] drawn per person from [min, max] (scenario.proto
    # Person.radius: their contacts, and the planner's risk term in sigmaplan-eval);
    # max 0: everybody `radius`. Not with margin > 0 (the planner measures each
    # person with their own radius, without the margin).
    person_radius_min: float = 0.0
    person_radius_max: float = 0.0
    # [m²] per axis: the position variance of every belief (agents.belief_variance;
    # docs/PLANNING.md, "The tracker's uncertainty").
    belief_variance: float = 0.05
    obstruction_weight: float = 0.0  # cost.obstruction_weight
    # [s] cost.standoff.time (its other fields their defaults): a robot that has
    # stood still that long beside someone held back gets out of people's way
    # (docs/PLANNING.md, "Standoffs"). 0: none.
    standoff_time: float = 0.0


PROFILES = {
    # People walk 1.0-1.5 m/s with modest, speed-dependent noise, step aside
    # gently (g = 1 m/s), bodies of 0.2-0.35 m (drawn per person; the robot's
    # 0.3 m); the robot is as fast as a person.
    # Planner: the risk of horizon step k weighs 0.8^k, the temperature
    # keeps 5 % of the samples effective, the goal cost is linear in the
    # distance around the obstacles (weight 20 per metre), every barrier
    # ends 2 m from its person or obstacle, and the sampling noise is
    # correlated over the horizon (rho = 0.95), and standing in a walking
    # person's way costs 10 per unit of the yield it forces on them (the
    # doorway's standoff). People seen without noise
    # get beliefs of a tracker sure of their position to sigma = 0.14 m
    # (0.02 m² per axis; the paper's 0.05 m² is sigma = 0.22 m)
    # (docs/PLANNING.md).
    "realistic": Profile("realistic", (1.0, 1.5), "state_dependent { alpha: 0.1 beta: 1.0 }",
                         1.0, 2.0, 1.2, 0.3, 0.6, 0.5, 0.8, 0.05, 20.0, 15.0, True, 2.0, 0.0,
                         linear_goal=True, fit_social_force=True, noise_correlation=0.95,
                         person_radius_min=0.2, person_radius_max=0.35, belief_variance=0.02,
                         obstruction_weight=10.0),
    # The paper's people (3 m/s nominal, alpha = 4/dt) and planner, with the
    # goal weight 2 of the pipeline scenario; point bodies, and a person
    # closer than 0.3 m counted as a collision.
    "paper": Profile("paper", (3.0, 3.0), "state_dependent { alpha: 80.0 beta: 1.0 }",
                     2.0, 4.0, 4.0, 0.0, 0.3, 4.0, 1.0, 0.0, 2.0, 6.0, False, 0.0, 0.0),
}


def contact_margin(profile):
    """[m] The body clearance (centre distance minus the robot's and the person's
    radius) below which the suite counts a collision: contact - 2 radius, 0 for bodies
    that touch (realistic: 0.6 m centre to centre for two bodies of 0.3 m), 0.3 m for
    the paper's point bodies."""
    return profile.contact - 2.0 * profile.radius


def collision_rule(profile):
    """The suite report's words for what counts as a collision under `profile`."""
    margin = contact_margin(profile)
    if profile.person_radius_max > 0:
        bodies = (f"bodies of {profile.person_radius_min}-{profile.person_radius_max} m "
                  f"(each person's own) and {profile.radius} m (the robot)")
    else:
        bodies = f"bodies of {profile.radius} m"
    if margin == 0:
        return f"the robot's body touches a person's ({bodies})"
    return (f"the bodies closer than {margin:g} m ({bodies}; {profile.contact} m centre to "
            f"centre at the profile's radius)")


def social_force_gain(tau=0.5, strength=2.1, sigma=0.3, near=0.5, far=1.5):
    """The potential-field gain g that best fits social-force people's
    reaction to the robot (scenario.proto SocialForce defaults).

    A social-force person near the robot settles at the velocity offset
    tau * (V0 / sigma) e^(-d / sigma) away from it; the model's attentive
    person moves g tanh(1 / d) away. The least-squares g over distances
    [near, far] (contact to well inside the 2 m attention zone) is 0.275:
    social-force people yield about a quarter as much as g = 1 says, and a
    planner that expects g = 1 lets them come too close."""
    ds = [near + (far - near) * i / 200 for i in range(201)]
    model = [math.tanh(1.0 / d) for d in ds]
    truth = [tau * strength / sigma * math.exp(-d / sigma) for d in ds]
    return sum(m * t for m, t in zip(model, truth)) / sum(m * m for m in model)


def override(profile, assignments):
    """`profile` with FIELD=VALUE assignments applied (each value parsed as
    its field's type); ValueError naming the field otherwise."""
    types = {f.name: f.type for f in fields(Profile)}
    changes = {}
    for text in assignments:
        name, sep, value = text.partition("=")
        if not sep or name not in types:
            raise ValueError(f"{text!r}: not FIELD=VALUE with FIELD one of {', '.join(types)}")
        kind = types[name]
        if kind is bool:
            if value.lower() not in ("true", "false", "1", "0"):
                raise ValueError(f"{name}: {value!r} is not true or false")
            changes[name] = value.lower() in ("true", "1")
        elif kind is float:
            changes[name] = float(value)
        else:
            raise ValueError(f"{name}: a {kind.__name__} field cannot be set from the command line")
    return replace(profile, **changes)


@dataclass
class Instance:
    """What a family draws: the world, independent of the profile."""
    people: list                      # start positions [(x, y)]
    direction: tuple                  # unit direction of the flow
    obstacles: list = field(default_factory=list)  # [(x, y, r)]
    speed_scale: float = 1.0          # multiplies the profile's speed
    field_of_view: bool = False       # attention needs the robot in front
    social_force: bool = False        # social-force truth, noisy sensor, Kalman tracker
    # Per person (two-way families): a route [(x, y), ...] each; their speeds
    # are drawn per person from the profile's range.
    routes: list = None
    enter: list = None       # per person: when they appear [s] (0: at the start)
    distracted: list = None  # per person: True = never attends to the robot
    walls: list = None       # [[(x, y), ...]]: polylines, 0.2 m thick (scenario.proto Wall)


def _scatter(rng, count, box, spacing, avoid=()):
    """`count` points uniform in box (x0, x1, y0, y1), at least `spacing`
    apart and from every circle in `avoid` [(x, y, r)]."""
    points = []
    for _ in range(10000 * count):
        if len(points) == count:
            break
        p = (rng.uniform(box[0], box[1]), rng.uniform(box[2], box[3]))
        if all(math.dist(p, q) >= spacing for q in points) and \
           all(math.dist(p, (x, y)) >= r + spacing for x, y, r in avoid):
            points.append(p)
    return points


def _random(rng):
    obstacles = []
    for _ in range(rng.randint(0, 3)):
        c = (rng.uniform(-3.0, 3.0), rng.uniform(-2.5, 2.5), rng.uniform(0.3, 0.8))
        if math.dist(c[:2], START) > c[2] + 1.0 and math.dist(c[:2], GOAL) > c[2] + 1.0:
            obstacles.append(c)
    angle = rng.uniform(0.0, 2.0 * math.pi)
    return Instance(_scatter(rng, rng.randint(5, 15), (-4, 4, -3, 3), 0.8, obstacles),
                    (math.cos(angle), math.sin(angle)), obstacles)


def _crowd(count, box):
    return lambda rng: Instance(_scatter(rng, count, box, 0.7), (-1.0, 0.0))


def _crossing(rng):
    return Instance(_scatter(rng, 15, (-3, 3, -6, -1), 0.8), (0.0, 1.0))


def _overtaking(rng):
    return Instance(_scatter(rng, 10, (-3, 3, -1.5, 1.5), 0.8), (1.0, 0.0), speed_scale=0.5)


def _corridor(rng):
    # Walls of touching circles along y = +-1.6 (a 2.6 m wide corridor).
    walls = [(x * 0.5, s * 1.9, 0.3) for x in range(-10, 11) for s in (-1, 1)]
    return Instance(_scatter(rng, 8, (-3, 4, -1.0, 1.0), 0.8, walls), (-1.0, 0.0), walls)


def _field_of_view(rng):
    i = _crowd(15, (-3, 3, -2.5, 2.5))(rng)
    i.field_of_view = True
    return i


def _social_force(rng):
    i = _crowd(15, (-3, 3, -2.5, 2.5))(rng)
    i.social_force = True
    return i


def _entering(rng, count, seconds, edge):
    """`count` people entering over `seconds` at a random place of `edge`
    (a function of the draw, returning (start, route)): their starts,
    routes and entry times."""
    starts, routes, times = [], [], []
    for _ in range(count):
        start, route = edge(rng)
        starts.append(start)
        routes.append(route)
        times.append(round(rng.uniform(0.5, seconds), 2))
    return starts, routes, times


def _two_way(rng):
    # Walking along the robot's line both ways: each person heads for a point
    # 12 m beyond the arena on their side; 8 more come in at the ends.
    people = _scatter(rng, 16, (-4, 4, -2.5, 2.5), 0.8)
    routes = [[(-12.0 if rng.random() < 0.5 else 12.0, y)] for _, y in people]

    def edge(r):
        side, y = r.choice((-1.0, 1.0)), r.uniform(-2.5, 2.5)
        return (6.5 * side, y), [(-12.0 * side, y)]
    starts, more, times = _entering(rng, 8, 10.0, edge)
    return Instance(people + starts, (-1.0, 0.0), routes=routes + more,
                    enter=[0.0] * len(people) + times)


def _cross_flows(rng):
    # Two streams across the robot's line, one up and one down, interleaved;
    # 8 more come in at the top and the bottom.
    people = _scatter(rng, 16, (-3.5, 3.5, -4.5, 4.5), 0.8)
    routes = [[(x, 12.0 if rng.random() < 0.5 else -12.0)] for x, _ in people]

    def edge(r):
        side, x = r.choice((-1.0, 1.0)), r.uniform(-3.5, 3.5)
        return (x, 6.0 * side), [(x, -12.0 * side)]
    starts, more, times = _entering(rng, 8, 10.0, edge)
    return Instance(people + starts, (0.0, 1.0), routes=routes + more,
                    enter=[0.0] * len(people) + times)


def _distracted(rng):
    # A head-on crowd in which about a third never notice the robot (on the
    # phone): the planner does not know who.
    people = _scatter(rng, 20, (-3, 3, -2.5, 2.5), 0.7)
    routes = [[(-12.0, y)] for _, y in people]
    return Instance(people, (-1.0, 0.0), routes=routes,
                    distracted=[rng.random() < 0.35 for _ in people])


def _doorway(rng):
    # A wall across the way with one 1.6 m door: people come through it from
    # the goal's side, the robot must go through against them.
    door = rng.uniform(-1.0, 1.0)
    walls = [[(0.0, -8.0), (0.0, door - 0.8)], [(0.0, door + 0.8), (0.0, 8.0)]]
    people = _scatter(rng, 10, (0.8, 4.5, -3.0, 3.0), 0.8)
    routes = [[(0.0, door), (-12.0, y)] for _, y in people]
    return Instance(people, (-1.0, 0.0), routes=routes, walls=walls)


FAMILIES = {
    "random": _random,
    "crowd20": _crowd(20, (-3, 3, -2.5, 2.5)),
    "crowd40": _crowd(40, (-4, 4, -3.5, 3.5)),
    "crossing": _crossing,
    "overtaking": _overtaking,
    "corridor": _corridor,
    "field_of_view": _field_of_view,
    "social_force": _social_force,
    "two_way": _two_way,
    "cross_flows": _cross_flows,
    "distracted": _distracted,
    "doorway": _doorway,
}


def _model(profile, velocity, field_of_view, gain):
    zone = ("field_of_view { range: 2.0 half_angle_deg: 60 }" if field_of_view
            else "sensing_radius { range: 2.0 }")
    return f"""{{
  u_nominal {{ x: {velocity[0]:.6f} y: {velocity[1]:.6f} }}
  gain: {gain:.4f}
  influence_radius: 2.0
  u_max: {profile.agent_u_max}
  noise {{ {profile.noise} }}
  modes {{ name: "attentive" attentive: true activations {{ {zone} }} }}
  modes {{ name: "inattentive" attentive: false }}
}}"""


def scenario_text(family, profile, seed, precision="FLOAT"):
    """The scenario file of instance `seed` of `family` under `profile` (a
    Profile); precision of the rollouts FLOAT or DOUBLE (ecut-mean needs it)."""
    rng = random.Random(f"{family}/{seed}")
    inst = FAMILIES[family](rng)
    speed = rng.uniform(*profile.speed) * inst.speed_scale
    velocity = (speed * inst.direction[0], speed * inst.direction[1])
    steps = int(round(profile.seconds / 0.05))
    options = "\n  geodesic_goal {}" if profile.geodesic else ""
    if profile.linear_goal:
        options += "\n  linear_goal: true"
    if profile.barrier_range > 0:
        options += f"\n  barrier_range: {profile.barrier_range}"
    if profile.standoff_time > 0:
        options += f"\n  standoff {{ time: {profile.standoff_time} }}"
    prediction = ("prediction { nominal_from_belief: true }\n" if profile.nominal_from_belief
                  else "")
    sampler = (f" noise_correlation: {profile.noise_correlation}"
               if profile.noise_correlation > 0 else "")
    model = _model(profile, velocity, inst.field_of_view, profile.gain)
    predictor = model
    if inst.social_force and profile.fit_social_force:
        predictor = _model(profile, velocity, inst.field_of_view, social_force_gain())
    obstacles = "\n".join(
        [f"  obstacles {{ center {{ x: {x:.4f} y: {y:.4f} }} radius: {r:.4f} }}"
         for x, y, r in inst.obstacles]
        + ["  walls { " + "".join(f"points {{ x: {x:.4f} y: {y:.4f} }} " for x, y in wall)
           + "thickness: 0.2 }" for wall in inst.walls or []])
    radii = [""] * len(inst.people)
    if profile.person_radius_max > 0:
        if profile.margin > 0:
            raise ValueError("margin > 0 needs person_radius_max=0: the planner measures each "
                             "person with their own radius")
        # Their own generator: the rest of the instance is what it is without radii.
        draw = random.Random(f"{family}/{seed}/radius")
        radii = [f" radius: {draw.uniform(profile.person_radius_min, profile.person_radius_max):.4f}"
                 for _ in inst.people]
    if inst.routes is None and profile.person_radius_max <= 0:
        people = "\n".join(f"  start {{ x: {x:.4f} y: {y:.4f} }}" for x, y in inst.people)
    elif inst.routes is None:
        people = "\n".join(f"  person {{ start {{ x: {x:.4f} y: {y:.4f} }}{r} }}"
                            for (x, y), r in zip(inst.people, radii))
    else:
        enter = inst.enter or [0.0] * len(inst.people)
        distracted = inst.distracted or [False] * len(inst.people)
        people = "\n".join(
            f"  person {{ start {{ x: {x:.4f} y: {y:.4f} }} "
            + "".join(f"route {{ x: {wx:.4f} y: {wy:.4f} }} " for wx, wy in route)
            + f"speed: {rng.uniform(*profile.speed) * inst.speed_scale:.4f}"
            + (f" enter_time: {t}" if t > 0 else "")
            + (' modes { name: "distracted" attentive: false }' if away else "") + r + " }"
            for (x, y), route, t, away, r in zip(inst.people, inst.routes, enter, distracted,
                                                 radii))
    perception = ("sensor { position_std: 0.05 }\ntracker { kind: KALMAN measurement_std: 0.05 "
                  "max_agents: 256 }\ntruth_social_force {}" if inst.social_force
                  else "tracker { kind: DIRECT max_agents: 256 }")
    return f"""# Benchmark suite: family {family}, profile {profile.name}, instance {seed}
# (deploy/suite/families.py; regenerate rather than edit).
name: "{family}_{profile.name}_{seed}"
dt: 0.05
episode_steps: {steps}
goal {{ x: {GOAL[0]} y: {GOAL[1]} }}
goal_tolerance: 0.3
world {{
{obstacles}
}}
robot {{
  kind: SINGLE_INTEGRATOR
  start {{ x: {START[0]} y: {START[1]} }}
  u_max {{ x: {profile.robot_u_max} y: {profile.robot_u_max} }}
}}
agents {{
{people}
  belief_variance: {profile.belief_variance}
}}
{perception}
{prediction}predictor_model {predictor}
truth_model {model}
mppi {{
  samples: 500 horizon: 40 noise_variance: {profile.mppi_noise}
  lambda: 0.03 normalize_costs: true target_ess: {profile.target_ess}
  initial_control {{ x: 1.0 y: 0.0 }} seed: 1 threads: 1 precision: {precision}{sampler}
}}
cost {{
  goal_weight: {profile.goal_weight} agent_weight: 10 obstacle_weight: 10
  risk_alpha: 1.96 risk_form: MIN risk_discount: {profile.risk_discount}
  obstruction_weight: {profile.obstruction_weight}
  robot_radius: {profile.radius} agent_radius: {profile.radius + profile.margin}{options}
}}
"""


