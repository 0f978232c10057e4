#!/usr/bin/env python3
"""Unit checks of the benchmark helpers (no DDS, no processes but usv_scenario).

usage: tests/bench/test_bench_tools.py [--build-dir DIR]

* swarm_scenario: layouts of 1..64 vessels from default.yaml are accepted by the loader
  (usv_scenario of --build-dir, default build/), keep their spacing, bounds and clearance,
  and are the same every time; 65 vessels, or more than fit, are refused with a message.
* benchlib: the parsers of the run folder (tick_timing.csv, usv-stats lines,
  tick_lateness_s) and the percentile.
"""

import argparse
import math
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchlib  # noqa: E402
import swarm_scenario  # noqa: E402

BUILD_DIR = os.path.join(swarm_scenario.SOURCE_DIR, "build")


class SwarmScenarioTest(unittest.TestCase):
    def setUp(self):
        self.base = swarm_scenario.load_yaml(swarm_scenario.DEFAULT_SCENARIO)
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_layouts_load_and_keep_their_distances(self):
        for n in (1, 3, 12, 24, 48, 64):
            s = swarm_scenario.make_swarm_scenario(self.base, n, time_limit_s=20, mode="realtime")
            path = os.path.join(self.tmp.name, f"s{n}.yaml")
            swarm_scenario.write_scenario(s, path, "test")
            ids = swarm_scenario.check_with_loader(path, BUILD_DIR)
            self.assertEqual(ids, [str(i) for i in range(1, n + 1)])
            self.assertEqual(s["simulation"]["time_limit_s"], 20.0)
            self.assertEqual(s["simulation"]["mode"], "realtime")
            starts = [tuple(v["start"]) for v in s["vessels"]]
            shapes = swarm_scenario.expanded_obstacles(s)
            target = tuple(s["target"]["start"])
            for i, p in enumerate(starts):
                self.assertGreaterEqual(swarm_scenario.distance_to_obstacles(p, shapes), 15.0)
                self.assertGreaterEqual(math.hypot(p[0] - target[0], p[1] - target[1]), 40.0)
                for q in starts[i + 1:]:
                    self.assertGreaterEqual(math.hypot(p[0] - q[0], p[1] - q[1]), 40.0)

    def test_the_shipped_fleet_comes_first_and_layouts_repeat(self):
        s = swarm_scenario.make_swarm_scenario(self.base, 3)
        self.assertEqual(s["vessels"], self.base["vessels"])
        again = swarm_scenario.make_swarm_scenario(self.base, 24)
        self.assertEqual(swarm_scenario.make_swarm_scenario(self.base, 24)["vessels"], again["vessels"])

    def test_impossible_fleets_are_refused(self):
        with self.assertRaisesRegex(swarm_scenario.LayoutError, "allowed 1..64"):
            swarm_scenario.make_swarm_scenario(self.base, 65)
        with self.assertRaisesRegex(swarm_scenario.LayoutError, "smaller --spacing"):
            swarm_scenario.make_swarm_scenario(self.base, 64, spacing_m=200)

    def test_the_loader_judges_a_vessel_on_an_island(self):
        s = swarm_scenario.make_swarm_scenario(self.base, 3)
        s["vessels"][0]["start"] = [-240.0, -10.0]  # west_island
        path = os.path.join(self.tmp.name, "bad.yaml")
        swarm_scenario.write_scenario(s, path)
        with self.assertRaisesRegex(swarm_scenario.LayoutError, "west_island"):
            swarm_scenario.check_with_loader(path, BUILD_DIR)


class BenchlibTest(unittest.TestCase):
    def test_percentile(self):
        self.assertIsNone(benchlib.percentile([], 99))
        self.assertEqual(benchlib.percentile([5.0], 99), 5.0)
        self.assertAlmostEqual(benchlib.percentile(list(range(101)), 99), 99.0)
        self.assertAlmostEqual(benchlib.percentile([1.0, 2.0, 3.0, 4.0], 50), 2.5)

    def test_lateness_forms(self):
        self.assertIsNone(benchlib.lateness_p99({}))
        self.assertEqual(benchlib.lateness_p99({"tick_lateness_s": 0.01}), 0.01)
        self.assertEqual(benchlib.lateness_p99({"tick_lateness_s": {"p99": 0.02}}), 0.02)
        self.assertAlmostEqual(benchlib.lateness_p99({"tick_lateness_s": [0.0] * 99 + [1.0]}), 0.01)

    def test_run_folder_parsers(self):
        with tempfile.TemporaryDirectory() as d:
            self.assertIsNone(benchlib.tick_timing_from_file(d))
            self.assertIsNone(benchlib.samples_per_tick(d, 100))
            with open(os.path.join(d, "tick_timing.csv"), "w") as f:
                f.write("tick,tick_wall_s\n1,0.002\n2,0.004\n")
            self.assertEqual(benchlib.tick_timing_from_file(d), [0.002, 0.004])
            for name, count in (("world", 300), ("agent_1", 600), ("agent_2", 1000), ("viewer", 5)):
                with open(os.path.join(d, f"{name}.log"), "w") as f:
                    f.write(f"starting\nusv-stats: samples_received={count}\n")
            s = benchlib.samples_per_tick(d, 100)
            self.assertEqual(s, {"world": 3.0, "agent": 8.0, "all_processes": 19.0})


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", default=BUILD_DIR)
    args, rest = ap.parse_known_args()
    BUILD_DIR = os.path.abspath(args.build_dir)
    unittest.main(argv=[sys.argv[0], *rest])
