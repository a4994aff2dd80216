#!/usr/bin/env python3
"""bench_accuracy --quick, checked: every renderer x quality row of every scene is there and
measured, exact quality matches the double-precision reference within the tolerances the
renderer tests assert, both renderers agree (they write the same key image), and fast quality
splats more as its threshold rises. Usage: test_bench_accuracy.py PATH_TO_BENCH_ACCURACY."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BENCH = None
QUALITIES = [("exact", None), ("fast", 0.25), ("fast", 0.5), ("fast", 1.0), ("fast", 2.0)]


class BenchAccuracyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with tempfile.TemporaryDirectory(prefix="bench-accuracy-") as d:
            out = os.path.join(d, "rows.json")
            env = dict(os.environ, VKINSITU_VALIDATION="1")
            p = subprocess.run([BENCH, "--quick", "--repeat", "1", "--json-out", out], env=env,
                               capture_output=True, text=True, timeout=600)
            cls.run_info = "\nexit %d\nstderr: %s" % (p.returncode, p.stderr[-2000:])
            cls.returncode, cls.table = p.returncode, p.stdout
            cls.rows = []
            if os.path.exists(out):
                with open(out) as f:
                    cls.rows = json.load(f)

    def test_runs_and_writes_every_row(self):
        self.assertEqual(self.returncode, 0, self.run_info)
        scenes = sorted({r["scene"] for r in self.rows})
        self.assertEqual(len(scenes), 3, scenes)
        for scene in scenes:
            for renderer in ["compute", "graphics"]:
                got = [(r["quality"], r["splat_below"]) for r in self.rows
                       if r["scene"] == scene and r["renderer"] == renderer]
                self.assertEqual(got, QUALITIES, (scene, renderer))
        # The markdown table on stdout: a header, its rule, one line a row.
        lines = [line for line in self.table.splitlines() if line.startswith("|")]
        self.assertEqual(len(lines), 2 + len(self.rows), self.table)

    def test_every_row_is_measured(self):
        for r in self.rows:
            self.assertNotIn("unavailable", r, r)
            self.assertEqual(r["frames"], 1, r)
            self.assertGreater(r["time_ms"], 0, r)
            self.assertGreater(r["in_view"], 0, r)
            self.assertLessEqual(r["splats"], r["in_view"], r)
            self.assertTrue(0 <= r["id_mismatch_pct"] <= 100, r)

    def test_exact_quality_matches_the_reference(self):
        exact = [r for r in self.rows if r["quality"] == "exact"]
        self.assertEqual(len(exact), 6)
        for r in exact:
            self.assertEqual(r["splats"], 0, r)
            self.assertLess(r["id_mismatch_pct"], 0.1, r)
            self.assertLess(r["max_rel_depth_err"], 1e-5, r)
            self.assertTrue(r["psnr_db"] is None or r["psnr_db"] > 40, r)

    def test_both_renderers_give_the_same_errors(self):
        def key(r):
            return (r["scene"], r["quality"], r["splat_below"])
        compute = {key(r): r for r in self.rows if r["renderer"] == "compute"}
        for g in (r for r in self.rows if r["renderer"] == "graphics"):
            c = compute[key(g)]
            for field in ["splats", "in_view", "id_mismatch_pct"]:
                self.assertEqual(g[field], c[field], (key(g), field))

    def test_splats_grow_with_the_threshold(self):
        for scene in {r["scene"] for r in self.rows}:
            fast = [r["splats"] for r in self.rows
                    if r["scene"] == scene and r["renderer"] == "compute" and
                    r["quality"] == "fast"]
            self.assertEqual(fast, sorted(fast), scene)
        # The sub-pixel cloud: at 2 px every sphere is a splat, and that costs accuracy.
        cloud = [r for r in self.rows if "radii" in r["scene"] and r["splat_below"] == 2.0]
        self.assertTrue(cloud, "no sub-pixel scene")
        for r in cloud:
            self.assertEqual(r["splats"], r["in_view"], r)
            self.assertGreater(r["id_mismatch_pct"], 1, r)


if __name__ == "__main__":
    BENCH = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
