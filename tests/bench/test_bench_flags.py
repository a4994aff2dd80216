#!/usr/bin/env python3
"""The benchmarks' command lines, checked: --help exits 0, and an unknown flag or a value outside
a flag's set exits 2 (the status of every usage error: util/exit_status.hpp) with CLI11's message
naming it, before any device is opened. Usage: test_bench_flags.py BENCH [BENCH ...]."""
import os
import subprocess
import sys
import unittest

BENCHES = []


def run(bench, *args):
    return subprocess.run([bench, *args], capture_output=True, text=True, timeout=60)


class BenchFlagsTest(unittest.TestCase):
    def test_help_exits_0_and_an_unknown_flag_2_naming_it(self):
        for bench in BENCHES:
            for flag, status in [("--help", 0), ("--no-such-flag", 2)]:
                with self.subTest(bench=os.path.basename(bench), flag=flag):
                    p = run(bench, flag)
                    self.assertEqual(p.returncode, status, p.stderr)
                    self.assertIn(flag, p.stdout if status == 0 else p.stderr)

    def test_value_outside_its_set_exits_2_naming_it(self):
        render = next(b for b in BENCHES if os.path.basename(b) == "bench_render")
        p = run(render, "--occluder-history", "sometimes")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--occluder-history", p.stderr)
        self.assertIn("sometimes", p.stderr)


if __name__ == "__main__":
    BENCHES = sys.argv[1:]
    del sys.argv[1:]
    unittest.main()
