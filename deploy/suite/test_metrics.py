"""Unit tests of metrics.py on hand-computed cases.

Run from the repository root:  python3 -m unittest deploy/suite/test_metrics.py -v
or directly:                   python3 deploy/suite/test_metrics.py
"""

import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import metrics  # noqa: E402  (needs the path above)
from metrics import (Episode, bootstrap_ci, episode_metrics, paired_difference,  # noqa: E402
                     rate_ci, read_eval_csv)

FLOAT_TOL = 1e-12  # for sums of binary-exact numbers that are computed in a different order
WILSON_TOL = 1e-4  # the reference intervals below are given to 4 decimals

DT = 0.25  # [s] binary exact, as are all positions below
STEP = 0.25  # [m] per step, i.e. 1 m/s
CONTACT = 0.25  # [m]
FAR = 10.0  # [m] a person too far away to matter


def make_episode(xs, distances, goal=(1.0, 0.0), dt=DT, start=(0.0, 0.0)):
    """An episode along the x axis: robot x after each step, nearest-person distances."""
    n = len(xs)
    return Episode(variant="test", seed=1, dt=dt, t=[dt * (i + 1) for i in range(n)],
                   robot=[(x, 0.0) for x in xs], min_agent_dist=list(distances),
                   start=start, goal=goal, goal_tolerance=0.1, contact_distance=CONTACT,
                   episode_time=dt * n)


class EpisodeMetricsTest(unittest.TestCase):
    def test_straight_line_reaching_the_goal(self):
        # 1 m/s from (0,0) to the goal (1,0): x = 0.25, 0.5, 0.75, 1.0 at t = 0.25 .. 1.0,
        # then one more step standing at the goal (after the goal: must not count).
        e = make_episode([0.25, 0.5, 0.75, 1.0, 1.0], [4.0, 3.0, 1.0, 0.4, 0.3])
        m = episode_metrics(e)
        self.assertTrue(m["success"])
        self.assertFalse(m["collision"])  # 0.3 >= CONTACT = 0.25
        self.assertFalse(m["timeout"])
        self.assertEqual(m["time_to_goal"], 1.0)  # step 3 is the first within 0.1 of x = 1
        self.assertEqual(m["path_length"], 1.0)  # 4 segments of 0.25 m
        self.assertEqual(m["jerk"], 0.0)  # equal steps: every third difference is 0
        self.assertEqual(m["freezing_time"], 0.0)  # 1 m/s throughout; the step after is cut
        # Steps 0..3 count (distances 4.0, 3.0, 1.0, 0.4):
        self.assertEqual(m["intrusion_0.45"], 0.25)  # 0.4 -> 1 of 4
        self.assertEqual(m["intrusion_1.2"], 0.5)  # 1.0, 0.4 -> 2 of 4
        self.assertEqual(m["intrusion_3.6"], 0.75)  # 3.0, 1.0, 0.4 -> 3 of 4
        self.assertEqual(m["min_distance"], 0.3)  # over all steps, the one after the goal too

    def test_collision_before_the_goal(self):
        # Same path; at step 1 a person is 0.2 m < CONTACT away: the goal reached later
        # does not make it a success.
        e = make_episode([0.25, 0.5, 0.75, 1.0], [4.0, 0.2, 1.0, 2.0])
        m = episode_metrics(e)
        self.assertFalse(m["success"])
        self.assertTrue(m["collision"])
        self.assertFalse(m["timeout"])
        self.assertEqual(m["time_to_goal"], 1.0)
        self.assertEqual(m["min_distance"], 0.2)

    def test_contact_exactly_at_contact_distance_is_no_collision(self):
        # "closer than" contact_distance: 0.25 is not < 0.25.
        e = make_episode([0.25, 0.5, 0.75, 1.0], [FAR, CONTACT, FAR, FAR])
        m = episode_metrics(e)
        self.assertTrue(m["success"])
        self.assertFalse(m["collision"])

    def test_collision_with_each_persons_radius(self):
        # Per-person bodies (steps.csv min_agent_clearance), by hand: robot radius 0.3.
        # Step 1: the nearest person is 0.5 m away centre to centre (not closer than
        # CONTACT = 0.25) but has a radius of 0.25: clearance 0.5 - (0.3 + 0.25) = -0.05
        # < 0, a collision the centre distance misses.
        e = make_episode([0.25, 0.5, 0.75, 1.0], [FAR, 0.5, FAR, FAR])
        self.assertFalse(episode_metrics(e)["collision"])  # centre to centre: 0.5 >= 0.25
        e.min_agent_clearance = [FAR, 0.5 - (0.3 + 0.25), FAR, FAR]
        m = episode_metrics(e)
        self.assertTrue(m["collision"])
        self.assertFalse(m["success"])
        self.assertFalse(m["timeout"])
        # A small person instead (radius 0.125): 0.5 - 0.425 = 0.075 m apart, no contact,
        # though 0.5 m is closer than the 0.6 m of two bodies of 0.3 m.
        e.min_agent_clearance = [FAR, 0.5 - (0.3 + 0.125), FAR, FAR]
        e.contact_distance = 0.6
        m = episode_metrics(e)
        self.assertFalse(m["collision"])
        self.assertTrue(m["success"])
        # Exactly touching is no collision ("closer than"); a margin moves the line.
        e.min_agent_clearance = [FAR, 0.0, FAR, FAR]
        self.assertFalse(episode_metrics(e)["collision"])
        e.contact_margin = 0.25
        self.assertTrue(episode_metrics(e)["collision"])
        e.min_agent_clearance = [FAR]
        with self.assertRaises(ValueError):
            episode_metrics(e)

    def test_collision_after_the_goal_keeps_the_success(self):
        # The goal is reached at step 3; the contact at step 4 comes after it.
        e = make_episode([0.25, 0.5, 0.75, 1.0, 1.0], [FAR, FAR, FAR, FAR, 0.1])
        m = episode_metrics(e)
        self.assertTrue(m["success"])
        self.assertTrue(m["collision"])
        self.assertFalse(m["timeout"])

    def test_timeout(self):
        # Goal at x = 5 is never within 0.1; no contact. Everything over all 3 steps.
        e = make_episode([0.25, 0.5, 0.75], [3.0, 1.0, 0.5], goal=(5.0, 0.0))
        m = episode_metrics(e)
        self.assertFalse(m["success"])
        self.assertFalse(m["collision"])
        self.assertTrue(m["timeout"])
        self.assertTrue(math.isnan(m["time_to_goal"]))
        self.assertEqual(m["path_length"], 0.75)  # 3 segments of 0.25 m
        self.assertEqual(m["jerk"], 0.0)  # 4 equally spaced positions
        self.assertEqual(m["intrusion_0.45"], 0.0)  # none of 3.0, 1.0, 0.5
        self.assertAlmostEqual(m["intrusion_1.2"], 2 / 3, delta=FLOAT_TOL)  # 1.0, 0.5
        self.assertEqual(m["intrusion_3.6"], 1.0)  # all three
        self.assertEqual(m["min_distance"], 0.5)

    def test_standing_still_counts_as_freezing(self):
        # Moves 0.25 m, stands for k = 3 steps, moves on; goal never reached.
        # Frozen segments: 3 of 0 m / 0.25 s = 0 m/s -> freezing_time = 3 * 0.25 = 0.75 s.
        k = 3
        xs = [0.25] + [0.25] * k + [0.5, 0.75]
        e = make_episode(xs, [FAR] * len(xs), goal=(5.0, 0.0))
        m = episode_metrics(e)
        self.assertEqual(m["freezing_time"], k * DT)
        self.assertEqual(m["path_length"], 0.75)  # standing adds nothing

    def test_slow_step_counts_as_freezing(self):
        # 0.01 m in 0.25 s = 0.04 m/s < FREEZE_SPEED = 0.05 m/s: one frozen step of 0.25 s.
        e = make_episode([0.25, 0.26, 0.5], [FAR] * 3, goal=(5.0, 0.0))
        self.assertLess(0.01 / DT, metrics.FREEZE_SPEED)
        self.assertEqual(episode_metrics(e)["freezing_time"], DT)

    def test_jerk_of_a_cubic(self):
        # x = c t^3 with c = 0.5 m/s^3 and dt = 0.5 s: x_k = c (k dt)^3 = k^3 / 16, exact.
        # Third difference of a cubic: 6 c dt^3, so |d3 x| / dt^3 = 6 c = 3 m/s^3 at every
        # point, and the RMS is exactly 3.
        c, dt = 0.5, 0.5
        xs = [c * (k * dt) ** 3 for k in range(1, 6)]  # 0.0625, 0.5, 1.6875, 4.0, 7.8125
        e = make_episode(xs, [FAR] * len(xs), goal=(100.0, 0.0), dt=dt)
        self.assertEqual(episode_metrics(e)["jerk"], 6.0 * c)

    def test_jerk_needs_four_positions(self):
        # start + 2 steps = 3 positions: no third difference.
        e = make_episode([0.25, 0.5], [FAR, FAR], goal=(5.0, 0.0))
        self.assertTrue(math.isnan(episode_metrics(e)["jerk"]))

    def test_mismatched_lengths_are_rejected(self):
        e = make_episode([0.25, 0.5], [FAR], goal=(5.0, 0.0))
        with self.assertRaises(ValueError):
            episode_metrics(e)


class RateCiTest(unittest.TestCase):
    def test_wilson_8_of_10(self):
        # Wilson score interval, n = 10, p = 0.8, z = 1.959964, z^2 = 3.841459:
        #   denominator = 1 + z^2/n = 1.3841459
        #   centre = (p + z^2/(2n)) / denominator = 0.9920729 / 1.3841459 = 0.7167379
        #   half = z sqrt(p(1-p)/n + z^2/(4n^2)) / denominator
        #        = 1.959964 * sqrt(0.016 + 0.0096036) / 1.3841459 = 0.2265810
        #   -> (0.8, 0.4902, 0.9433)
        rate, low, high = rate_ci([True] * 8 + [False] * 2)
        self.assertEqual(rate, 0.8)
        self.assertAlmostEqual(low, 0.4902, delta=WILSON_TOL)
        self.assertAlmostEqual(high, 0.9433, delta=WILSON_TOL)

    def test_wilson_0_of_10(self):
        # p = 0: centre = half = (z^2/(2n)) / (1 + z^2/n), so low = 0 and
        # high = z^2 / (n + z^2) = 3.841459 / 13.841459 = 0.2775.
        rate, low, high = rate_ci([False] * 10)
        self.assertEqual(rate, 0.0)
        self.assertAlmostEqual(low, 0.0, delta=WILSON_TOL)
        self.assertAlmostEqual(high, 0.2775, delta=WILSON_TOL)

    def test_empty(self):
        self.assertTrue(all(math.isnan(v) for v in rate_ci([])))


class BootstrapCiTest(unittest.TestCase):
    SAMPLE = [1.0, 2.0, 2.5, 4.0, 7.0, 3.0, 0.5, 5.0]  # mean 25 / 8 = 3.125

    def test_deterministic_for_a_seed(self):
        self.assertEqual(bootstrap_ci(self.SAMPLE, seed=7), bootstrap_ci(self.SAMPLE, seed=7))

    def test_contains_the_mean(self):
        statistic, low, high = bootstrap_ci(self.SAMPLE)
        self.assertEqual(statistic, 3.125)
        self.assertLess(low, statistic)
        self.assertLess(statistic, high)
        self.assertGreaterEqual(low, min(self.SAMPLE))
        self.assertLessEqual(high, max(self.SAMPLE))

    def test_constant_values_give_a_point(self):
        # Every resample of [c, c, c, c] has mean c (statistics.mean is exact).
        c = 0.3
        self.assertEqual(bootstrap_ci([c] * 4), (c, c, c))

    def test_nan_dropped(self):
        statistic, _, _ = bootstrap_ci([1.0, math.nan, 3.0])  # mean of 1 and 3
        self.assertEqual(statistic, 2.0)

    def test_empty(self):
        self.assertTrue(all(math.isnan(v) for v in bootstrap_ci([])))
        self.assertTrue(all(math.isnan(v) for v in bootstrap_ci([math.nan])))


class PairedDifferenceTest(unittest.TestCase):
    def test_only_common_finite_seeds(self):
        # Seeds 1, 2: differences 0.5 and 1.0 -> mean 0.75, n = 2.
        # Seed 3 is nan in a, seed 4 inf in b, seeds 5 and 6 are in one dict only.
        a = {1: 1.0, 2: 2.0, 3: math.nan, 4: 5.0, 5: 9.0}
        b = {1: 0.5, 2: 1.0, 3: 1.0, 4: math.inf, 6: 9.0}
        mean, low, high, n = paired_difference(a, b)
        self.assertEqual(n, 2)
        self.assertEqual(mean, 0.75)
        self.assertLessEqual(0.5, low)  # resampled means lie between the two differences
        self.assertLessEqual(high, 1.0)

    def test_no_common_seed(self):
        mean, low, high, n = paired_difference({1: 1.0}, {2: 1.0})
        self.assertEqual(n, 0)
        self.assertTrue(math.isnan(mean) and math.isnan(low) and math.isnan(high))


def convert_row_of(text):
    """The first data row of CSV text, converted (metrics.convert_row)."""
    import csv
    import io
    return metrics.convert_row(next(csv.DictReader(io.StringIO(text))))


class ReadEvalCsvTest(unittest.TestCase):
    CSV = """\
variant,episode,seed,step,t,cum_cost,cum_qc,min_agent_dist,min_obstacle_dist,planner_ms,robot_x,robot_y
ecut-aware,0,3,1,0.2,2.5,0.25,inf,1.5,3.25,0.5,0
ecut-aware,0,3,0,0.1,1,0,2.75,1.5,3,0.25,0
mc-20,1,3,0,0.1,1.5,0.5,0.75,-0.25,12,0.25,0.125
"""

    def setUp(self):
        with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
            f.write(self.CSV)
            self.path = f.name

    def tearDown(self):
        os.remove(self.path)

    def test_grouped_in_step_order_with_inf(self):
        groups = read_eval_csv(self.path)
        self.assertEqual(set(groups), {("ecut-aware", 3), ("mc-20", 3)})
        aware = groups[("ecut-aware", 3)]
        self.assertEqual([r["step"] for r in aware], [0, 1])  # written 1, 0
        self.assertEqual(aware[1]["min_agent_dist"], math.inf)
        self.assertEqual(aware[0]["robot_x"], 0.25)
        self.assertIsInstance(aware[0]["seed"], int)
        self.assertIsInstance(aware[0]["episode"], int)
        self.assertIsInstance(aware[0]["cum_cost"], float)
        self.assertEqual(groups[("mc-20", 3)][0]["min_obstacle_dist"], -0.25)

    def test_optional_clearance_column(self):
        with open(self.path, "w") as f:
            f.write(self.CSV.replace("robot_y\n", "robot_y,min_agent_clearance\n", 1)
                    .replace("0.5,0\n", "0.5,0,inf\n").replace("0.25,0\n", "0.25,0,2.25\n")
                    .replace("0.25,0.125\n", "0.25,0.125,-0.125\n"))
        groups = read_eval_csv(self.path)
        aware = groups[("ecut-aware", 3)]
        self.assertEqual([r["min_agent_clearance"] for r in aware], [2.25, math.inf])
        self.assertEqual(groups[("mc-20", 3)][0]["min_agent_clearance"], -0.125)
        self.assertNotIn("min_agent_clearance", convert_row_of(self.CSV))

    def test_missing_column_is_rejected(self):
        with open(self.path, "w") as f:
            f.write("variant,episode,seed\nx,0,1\n")
        with self.assertRaises(ValueError):
            read_eval_csv(self.path)


if __name__ == "__main__":
    unittest.main()
