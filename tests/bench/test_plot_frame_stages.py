#!/usr/bin/env python3
"""bench/plot_frame_stages.py, checked: it draws the committed rows of docs/data into a PNG, and
refuses bad input (no rows, a line that is not JSON, a row without its stages, a floor that is
not DEVICE=MS) with a message naming it, a non-zero exit and no PNG written. Skipped (exit 77)
where this Python has no matplotlib (ci/install-deps.sh installs Debian's).
Usage: test_plot_frame_stages.py SOURCE_DIR."""
import importlib.util
import os
import subprocess
import sys
import tempfile
import unittest

SOURCE = None


def plot(rows_text, *flags):
    """Runs the script on rows_text; returns (exit status, stderr, whether the PNG exists and
    starts as a PNG does)."""
    with tempfile.TemporaryDirectory(prefix="plot-frame-stages-") as d:
        rows, out = os.path.join(d, "rows.jsonl"), os.path.join(d, "out.png")
        with open(rows, "w") as f:
            f.write(rows_text)
        p = subprocess.run([sys.executable, os.path.join(SOURCE, "bench", "plot_frame_stages.py"),
                            rows, out, *flags], capture_output=True, text=True, timeout=120)
        png = os.path.exists(out)
        if png:
            with open(out, "rb") as f:
                png = f.read(8) == b"\x89PNG\r\n\x1a\n"
        return p.returncode, p.stderr, png or os.path.exists(out)


class PlotFrameStagesTest(unittest.TestCase):
    def test_draws_the_committed_rows(self):
        with open(os.path.join(SOURCE, "docs", "data", "frame_stages_100M.jsonl")) as f:
            rows = f.read()
        code, err, png = plot(rows, "--floor", "NVIDIA H200=0.41")
        self.assertEqual(code, 0, err)
        self.assertTrue(png)

    def test_bad_input_is_refused_by_name(self):
        row = '{"device": "GPU", "median_ms": {"render": 1.0}}\n'
        for rows, flags, named in [("", [], "no rows"), ("{not json\n", [], ":1: not a JSON line"),
                                   ('{"device": "GPU"}\n', [], ":1: not a bench_render row"),
                                   (row, ["--floor", "GPU"], "expected DEVICE=MS"),
                                   (row, ["--floor", "GPU=fast"], "'fast' is not a number")]:
            with self.subTest(named=named):
                code, err, png = plot(rows, *flags)
                self.assertNotEqual(code, 0)
                self.assertIn(named, err)
                self.assertFalse(png)


if __name__ == "__main__":
    if importlib.util.find_spec("matplotlib") is None:
        print("skipped: this Python has no matplotlib")
        sys.exit(77)
    SOURCE = sys.argv.pop(1)
    unittest.main()
