"""The scenario generator: deterministic per seed, different across seeds,
and its draws within the family's constraints."""

import math
import os
import random
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import families  # noqa: E402

SEEDS = range(1, 21)


class FamiliesTest(unittest.TestCase):
    def test_same_seed_same_file_other_seed_other_file(self):
        for name in families.FAMILIES:
            for profile in families.PROFILES.values():
                a = families.scenario_text(name, profile, 7)
                self.assertEqual(a, families.scenario_text(name, profile, 7), name)
                self.assertNotEqual(a, families.scenario_text(name, profile, 8), name)

    def test_people_keep_their_spacing_and_clear_of_obstacles(self):
        for name, draw in families.FAMILIES.items():
            for seed in SEEDS:
                inst = draw(random.Random(f"{name}/{seed}"))
                self.assertGreater(len(inst.people), 0, name)
                # Those there from the start (others enter one at a time).
                first = [p for i, p in enumerate(inst.people)
                         if not inst.enter or inst.enter[i] == 0.0]
                for i, p in enumerate(first):
                    for q in first[:i]:
                        self.assertGreaterEqual(math.dist(p, q), 0.7, (name, seed))
                for p in inst.people:
                    for x, y, r in inst.obstacles:
                        self.assertGreater(math.dist(p, (x, y)), r, (name, seed))
                self.assertAlmostEqual(math.hypot(*inst.direction), 1.0, places=12)

    def test_people_of_their_own_way(self):
        for name in ("two_way", "cross_flows", "distracted"):
            for seed in SEEDS:
                inst = families.FAMILIES[name](random.Random(f"{name}/{seed}"))
                self.assertEqual(len(inst.routes), len(inst.people), name)
                for route in inst.routes:
                    self.assertEqual(len(route), 1)
                    self.assertGreaterEqual(max(abs(route[0][0]), abs(route[0][1])), 12.0)
        inst = families.FAMILIES["two_way"](random.Random("two_way/1"))
        self.assertEqual(sum(t > 0 for t in inst.enter), 8)
        self.assertTrue(all(0.5 <= t <= 10.0 for t in inst.enter if t > 0))
        away = sum(sum(families.FAMILIES["distracted"](random.Random(f"distracted/{s}")).distracted)
                   for s in SEEDS)
        self.assertTrue(0.2 * 20 * len(SEEDS) < away < 0.5 * 20 * len(SEEDS), away)
        text = families.scenario_text("two_way", families.PROFILES["realistic"], 1)
        self.assertEqual(text.count("enter_time:"), 8)
        self.assertIn('modes { name: "distracted" attentive: false }',
                      families.scenario_text("distracted", families.PROFILES["realistic"], 1))

    def test_doorway_has_one_door_the_people_walk_through(self):
        for seed in SEEDS:
            inst = families.FAMILIES["doorway"](random.Random(f"doorway/{seed}"))
            (lower, upper) = inst.walls
            self.assertAlmostEqual(upper[0][1] - lower[1][1], 1.6)  # the door
            door = 0.5 * (upper[0][1] + lower[1][1])
            for (x, _), route in zip(inst.people, inst.routes):
                self.assertGreater(x, 0.5)  # on the goal's side
                self.assertEqual(route[0], (0.0, door))
        text = families.scenario_text("doorway", families.PROFILES["realistic"], 1)
        self.assertEqual(text.count("walls {"), 2)
        self.assertEqual(text.count("thickness: 0.2"), 2)

    def test_obstacles_leave_start_and_goal_free(self):
        for seed in SEEDS:
            inst = families.FAMILIES["random"](random.Random(f"random/{seed}"))
            for x, y, r in inst.obstacles:
                self.assertGreater(math.dist((x, y), families.START), r + 0.5)
                self.assertGreater(math.dist((x, y), families.GOAL), r + 0.5)

    def test_profile_values_reach_the_file(self):
        text = families.scenario_text("crowd20", families.PROFILES["realistic"], 3)
        self.assertIn("risk_discount: 0.8", text)
        self.assertIn("target_ess: 0.05", text)
        self.assertIn("robot_radius: 0.3", text)
        self.assertIn("episode_steps: 300", text)
        self.assertIn("geodesic_goal {}", text)
        self.assertIn("barrier_range: 2.0", text)
        self.assertIn("linear_goal: true", text)
        self.assertIn("goal_weight: 20.0", text)
        paper = families.scenario_text("crowd20", families.PROFILES["paper"], 3)
        self.assertNotIn("geodesic_goal", paper)
        self.assertNotIn("barrier_range", paper)
        self.assertNotIn("linear_goal", paper)
        self.assertNotIn("standoff", text)  # off unless asked for
        standoff = families.override(families.PROFILES["realistic"], ["standoff_time=1"])
        self.assertIn("standoff { time: 1.0 }",
                      families.scenario_text("crowd20", standoff, 3))

    def test_realistic_people_have_radii_of_their_own(self):
        realistic = families.PROFILES["realistic"]
        plain = families.override(realistic, ["person_radius_max=0"])
        for name in families.FAMILIES:
            text = families.scenario_text(name, realistic, 4)
            agents = text.split("agents {")[1].split("belief_variance")[0]
            self.assertNotIn("  start {", agents, name)  # everybody a person, with a radius
            radii = re.findall(r"person \{.* radius: ([0-9.]+) \}", agents)
            self.assertEqual(len(radii), agents.count("person {"), name)
            self.assertGreater(len(radii), 0, name)
            for r in map(float, radii):
                self.assertTrue(0.2 <= r <= 0.35, (name, r))
            self.assertGreater(len(set(radii)), 1, name)
            # The same instance otherwise: only the radii (and start -> person) differ.
            base = families.scenario_text(name, plain, 4)
            strip = lambda t: re.sub(r"person \{ (.*?) radius: [0-9.]+ \}", r"person { \1 }", t)
            unwrap = lambda t: re.sub(r"\n  start \{ (.*?) \}", r"\n  person { start { \1 } }", t)
            self.assertEqual(strip(text), unwrap(base).replace(
                "\n  person { start { x: -5.0 y: 0.0 } }", "\n  start { x: -5.0 y: 0.0 }"), name)
        self.assertEqual(families.contact_margin(realistic), 0.0)
        self.assertAlmostEqual(families.contact_margin(families.PROFILES["paper"]), 0.3)
        with self.assertRaises(ValueError):
            families.scenario_text("crowd20", families.override(realistic, ["margin=0.1"]), 1)
        self.assertNotIn("radius: 0.", families.scenario_text(
            "crowd20", families.PROFILES["paper"], 1).split("cost {")[0].split("agents {")[1])

    def test_override_parses_each_field_type_and_names_bad_ones(self):
        base = families.PROFILES["realistic"]
        p = families.override(base, ["geodesic=false", "risk_discount=1", "margin=0.1"])
        self.assertEqual((p.geodesic, p.risk_discount, p.margin), (False, 1.0, 0.1))
        self.assertEqual(families.override(base, []), base)
        for bad in (["nosuch=1"], ["geodesic"], ["geodesic=maybe"], ["noise=x"],
                    ["risk_discount=fast"]):
            with self.assertRaises(ValueError, msg=bad):
                families.override(base, bad)


if __name__ == "__main__":
    unittest.main()
