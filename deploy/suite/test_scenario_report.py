"""Unit tests of scenario_report.py: the facts read from a scenario file and
the metrics of its episodes, on hand-made files.

Run from the repository root:  python3 deploy/suite/test_scenario_report.py
"""

import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import metrics  # noqa: E402  (needs the path above)
import scenario_report  # noqa: E402

SCENARIO = """# a comment with goal { x: 9 y: 9 } in it
name: "t"
dt: 0.25
episode_steps: 8
goal { x: 1.0 y: -2.5 }
goal_tolerance: 0.5
agents {
  person { start { x: 7.0 y: 7.0 } }
}
robot {
  kind: UNICYCLE
  start { x: -1.5 y: 2.0 theta: 0.5 }
}
"""


class ScenarioFactsTest(unittest.TestCase):
    def test_reads_the_top_level_fields_and_the_robots_start(self):
        # The person's start (7, 7), before the robot's, and the commented goal must not be
        # taken.
        self.assertEqual(scenario_report.scenario_facts(SCENARIO),
                         ((-1.5, 2.0), (1.0, -2.5), 0.5, 0.25, 2.0))

    def test_absent_fields_take_the_schemas_defaults(self):
        text = SCENARIO
        for line in ("dt: 0.25\n", "episode_steps: 8\n", "goal_tolerance: 0.5\n"):
            text = text.replace(line, "")
        # dt 0.05 s, 70 steps, tolerance 0.2 m.
        self.assertEqual(scenario_report.scenario_facts(text)[2:], (0.2, 0.05, 70 * 0.05))

    def test_names_what_is_missing(self):
        for field, text in (("goal", SCENARIO.replace("goal { x: 1.0 y: -2.5 }\n", "")),
                            ("start", SCENARIO.replace("  start { x: -1.5 y: 2.0 theta: 0.5 }\n",
                                                       ""))):
            with self.assertRaisesRegex(ValueError, field):
                scenario_report.scenario_facts(text)


class EpisodeRowsTest(unittest.TestCase):
    def test_a_body_overlap_is_a_collision_and_seeds_pair(self):
        header = ",".join(metrics.EVAL_CSV_HEADER + ("min_agent_clearance",))
        lines = [header]

        def row(variant, seed, step, x, clearance):
            values = {c: "0" for c in metrics.EVAL_CSV_HEADER}
            values.update(variant=variant, seed=str(seed), step=str(step),
                          t=str(0.25 * (step + 1)), robot_x=str(x), robot_y="-2.5",
                          min_agent_dist="1", planner_ms="2")
            return ",".join(values[c] for c in metrics.EVAL_CSV_HEADER) + f",{clearance}"

        # Variant a reaches the goal (1, -2.5) at step 1 with nobody touched; b touches a
        # person (clearance -0.01) at step 0, before its goal.
        for variant, clearance in (("a", 0.2), ("b", -0.01)):
            for seed in (1, 2):
                lines += [row(variant, seed, 0, 0.0, clearance), row(variant, seed, 1, 1.0, 0.3)]
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "steps.csv")
            with open(path, "w") as f:
                f.write("\n".join(lines) + "\n")
            rows = scenario_report.episode_rows([path], ((-1.0, -2.5), (1.0, -2.5), 0.5, 0.25,
                                                         2.0))
        self.assertEqual(sorted(rows), ["a", "b"])
        self.assertEqual([m["seed"] for m in rows["a"]], [1, 2])
        for m in rows["a"]:
            self.assertTrue(m["success"])
            self.assertFalse(m["collision"])
            self.assertEqual(m["time_to_goal"], 0.5)
            self.assertEqual(m["path_length"], 2.0)  # (-1, -2.5) -> (0, -2.5) -> (1, -2.5)
            self.assertEqual(m["planner_ms"], 2.0)
        for m in rows["b"]:
            self.assertFalse(m["success"])
            self.assertTrue(m["collision"])


if __name__ == "__main__":
    unittest.main()
