"""Social-navigation metrics of one episode, and summary statistics over episodes.

Standard library only. Distances are in metres, times in seconds, speeds in m/s.
The metric definitions follow HuNavSim's (intimate / personal / social space bands,
measured centre to centre); see `episode_metrics` for each one.
"""

import csv
import math
import random
from dataclasses import dataclass
from statistics import NormalDist, mean

BANDS = (0.45, 1.2, 3.6)  # HuNavSim's intimate / personal / social space [m], centre to centre
FREEZE_SPEED = 0.05  # [m/s] a step slower than this counts as freezing

EVAL_CSV_HEADER = ("variant", "episode", "seed", "step", "t", "cum_cost", "cum_qc",
                   "min_agent_dist", "min_obstacle_dist", "planner_ms", "robot_x", "robot_y")
# Optional: read when present (CSVs written before it lack it).
EVAL_CSV_OPTIONAL_COLUMNS = ("min_agent_clearance",)
EVAL_CSV_TEXT_COLUMNS = ("variant",)
EVAL_CSV_INT_COLUMNS = ("episode", "seed", "step")

NAN = float("nan")


@dataclass
class Episode:
    """One episode of one variant; lists are indexed by step and have length N."""
    variant: str
    seed: int
    dt: float  # [s] step
    t: list[float]  # [s] time after each step
    robot: list[tuple[float, float]]  # [m] robot position after each step
    min_agent_dist: list[float]  # [m] centre to centre, to the nearest person (inf if nobody)
    start: tuple[float, float]  # [m] robot position before step 0
    goal: tuple[float, float]  # [m]
    goal_tolerance: float  # [m]
    contact_distance: float  # [m] robot radius + person radius: closer is a collision
    episode_time: float  # [s] the episode's length (timeout)
    # [m] per step, between the bodies: min over the people of the centre distance minus
    # the robot's and that person's radius (steps.csv min_agent_clearance; inf if nobody).
    # Given, a step is a collision where it is below contact_margin (each person with
    # their own radius) and contact_distance is unused; None (CSVs from before the
    # column): the centre-to-centre min_agent_dist < contact_distance.
    min_agent_clearance: list[float] | None = None
    contact_margin: float = 0.0  # [m] clearance below which the bodies count as touching


def goal_step(e: Episode) -> int | None:
    """Index of the first step with the robot within goal_tolerance of the goal, or None."""
    for i, position in enumerate(e.robot):
        if math.dist(position, e.goal) <= e.goal_tolerance:
            return i
    return None


def path_length(points: list[tuple[float, float]]) -> float:
    """[m] sum of the segment lengths of a polyline."""
    return sum(math.dist(p, q) for p, q in zip(points, points[1:]))


def rms_jerk(points: list[tuple[float, float]], dt: float) -> float:
    """[m/s^3] RMS of |third finite difference| / dt^3 of equally spaced points; nan if < 4."""
    if len(points) < 4:
        return NAN
    squares = []
    for p0, p1, p2, p3 in zip(points, points[1:], points[2:], points[3:]):
        dx = p3[0] - 3.0 * p2[0] + 3.0 * p1[0] - p0[0]
        dy = p3[1] - 3.0 * p2[1] + 3.0 * p1[1] - p0[1]
        squares.append((dx * dx + dy * dy) / dt ** 6)
    return math.sqrt(mean(squares))


def freezing_time(points: list[tuple[float, float]], dt: float) -> float:
    """[s] total duration of the segments travelled slower than FREEZE_SPEED."""
    frozen = sum(1 for p, q in zip(points, points[1:]) if math.dist(p, q) / dt < FREEZE_SPEED)
    return frozen * dt


def fraction_below(values: list[float], threshold: float) -> float:
    """Fraction of values strictly below threshold; nan if there are none."""
    if not values:
        return NAN
    return sum(1 for v in values if v < threshold) / len(values)


def episode_metrics(e: Episode) -> dict:
    """The metrics of one episode (floats or bools):

    success        goal reached and no collision at or before the goal step
    collision      some step with min_agent_clearance < contact_margin (each person's own
                   radius), or without clearances min_agent_dist < contact_distance
    timeout        neither success nor collision
    time_to_goal   [s] first t with the robot within goal_tolerance (nan if never)
    path_length    [m] start -> robot[0] -> ... up to the goal step if reached, else all
    jerk           [m/s^3] RMS of the third difference of position / dt^3 over that path
    freezing_time  [s] time with speed < FREEZE_SPEED over that path
    intrusion_<b>  fraction of the steps of that path with min_agent_dist < b [m], b in BANDS
    min_distance   [m] min of min_agent_dist over all steps
    """
    if not len(e.t) == len(e.robot) == len(e.min_agent_dist):
        raise ValueError("t, robot and min_agent_dist must have the same length")
    if e.min_agent_clearance is not None and len(e.min_agent_clearance) != len(e.t):
        raise ValueError("min_agent_clearance must have one value per step")
    reached = goal_step(e)
    last = len(e.robot) - 1 if reached is None else reached  # last step that counts
    path = [tuple(e.start)] + [tuple(p) for p in e.robot[:last + 1]]
    distances = e.min_agent_dist[:last + 1]

    if e.min_agent_clearance is None:
        touching = [d < e.contact_distance for d in e.min_agent_dist]
    else:
        touching = [c < e.contact_margin for c in e.min_agent_clearance]
    collision = any(touching)
    success = reached is not None and not any(touching[:last + 1])
    metrics = {
        "success": success,
        "collision": collision,
        "timeout": not success and not collision,
        "time_to_goal": NAN if reached is None else float(e.t[reached]),
        "path_length": path_length(path),
        "jerk": rms_jerk(path, e.dt),
        "freezing_time": freezing_time(path, e.dt),
    }
    for band in BANDS:
        metrics[f"intrusion_{band}"] = fraction_below(distances, band)
    metrics["min_distance"] = min(e.min_agent_dist, default=math.inf)
    return metrics


def percentile(sorted_values: list[float], q: float) -> float:
    """The q-quantile (0 <= q <= 1) of sorted values, linearly interpolated between ranks."""
    position = q * (len(sorted_values) - 1)
    below = math.floor(position)
    above = min(below + 1, len(sorted_values) - 1)
    fraction = position - below
    return sorted_values[below] + fraction * (sorted_values[above] - sorted_values[below])


def bootstrap_ci(values, stat=mean, level=0.95, resamples=2000, seed=1) -> tuple[float, float, float]:
    """(statistic, low, high): stat of the values and its percentile bootstrap interval.

    Resamples with random.Random(seed), so the result is deterministic; nan values are
    dropped first; (nan, nan, nan) if nothing is left. Units are those of stat(values).
    """
    sample = [float(v) for v in values if not math.isnan(v)]
    if not sample:
        return NAN, NAN, NAN
    rng = random.Random(seed)
    replicates = sorted(stat(rng.choices(sample, k=len(sample))) for _ in range(resamples))
    tail = (1.0 - level) / 2.0
    return stat(sample), percentile(replicates, tail), percentile(replicates, 1.0 - tail)


def rate_ci(flags, level=0.95) -> tuple[float, float, float]:
    """(rate, low, high) of booleans, as fractions in [0, 1]: the Wilson score interval.

    z is the standard normal quantile of (1 + level) / 2 (1.959964 for 95%);
    (nan, nan, nan) if there are no flags.
    """
    flags = list(flags)
    n = len(flags)
    if n == 0:
        return NAN, NAN, NAN
    rate = sum(1 for f in flags if f) / n
    z = NormalDist().inv_cdf((1.0 + level) / 2.0)
    denominator = 1.0 + z * z / n
    centre = (rate + z * z / (2.0 * n)) / denominator
    half_width = z * math.sqrt(rate * (1.0 - rate) / n + z * z / (4.0 * n * n)) / denominator
    return rate, max(0.0, centre - half_width), min(1.0, centre + half_width)


def paired_difference(a: dict[int, float], b: dict[int, float], resamples=2000,
                      seed=1) -> tuple[float, float, float, int]:
    """(mean, low, high, n) of a[s] - b[s] over the n seeds s present and finite in both.

    The interval is a 95% percentile bootstrap over those seeds (see bootstrap_ci);
    units are those of a and b. (nan, nan, nan, 0) if no seed is shared.
    """
    common = sorted(s for s in a.keys() & b.keys() if math.isfinite(a[s]) and math.isfinite(b[s]))
    differences = [a[s] - b[s] for s in common]
    average, low, high = bootstrap_ci(differences, resamples=resamples, seed=seed)
    return average, low, high, len(differences)


def convert_row(row: dict) -> dict:
    """One eval CSV row with its values converted: ints for episode, seed, step; floats else
    (an optional column only where the row has it)."""
    converted = {}
    for column in EVAL_CSV_HEADER + EVAL_CSV_OPTIONAL_COLUMNS:
        if column not in EVAL_CSV_HEADER and row.get(column) is None:
            continue
        text = row[column]
        if column in EVAL_CSV_TEXT_COLUMNS:
            converted[column] = text
        elif column in EVAL_CSV_INT_COLUMNS:
            converted[column] = int(text)
        else:
            converted[column] = float(text)  # also reads "inf", "-inf" and "nan"
    return converted


def read_eval_csv(path) -> dict[tuple[str, int], list[dict]]:
    """The rows of a `sigmaplan-eval --out-dir` CSV, grouped by (variant, seed), in step order.

    Units as written there: t [s], distances [m], planner_ms [ms], robot_x/y [m].
    Raises ValueError if a column of EVAL_CSV_HEADER is missing.
    """
    groups: dict[tuple[str, int], list[dict]] = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in EVAL_CSV_HEADER if c not in (reader.fieldnames or ())]
        if missing:
            raise ValueError(f"{path}: missing columns {', '.join(missing)}")
        for row in reader:
            converted = convert_row(row)
            groups.setdefault((converted["variant"], converted["seed"]), []).append(converted)
    for rows in groups.values():
        rows.sort(key=lambda r: r["step"])
    return groups
