#!/usr/bin/env python3
"""End-to-end tests of `vkinsitu demo` (python3 standard library only).

Usage: test_demo.py PATH_TO_VKINSITU single|flags
       test_demo.py PATH_TO_VKINSITU mpi PATH_TO_MPIRUN RANKS

single: one rank, synchronous and --async: the frames of every K-th step are written, decode, are
        not blank, show the particles moving, and --async renders exactly the same frames; the
        progress lines and --json report are well formed.
flags:  every bad flag exits 2 naming the flag, and nothing is written; a failing DEM step
        (VKINSITU_DEMO_FAIL) exits 1 naming it.
video:  with ffmpeg on PATH (else skipped), demo.mp4 is an MP4 made of this run's frames only.
mpi:    mpirun -np RANKS, synchronous and --async, gives frames identical to one rank's (the DEM
        is bit-identical across rank counts and compositing by min across partitions); ranks
        that disagree on the run fail together, and a DEM step failing on one rank stops all.

Runs with VKINSITU_VALIDATION=1 and VKINSITU_DEVICE=cpu unless the caller set the device. A suite
whose every test is skipped (no ffmpeg; an MPI without MPI_THREAD_MULTIPLE) prints "[  SKIPPED ]".
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from file_formats import read_png, tree  # noqa: E402

BIN = MPIRUN = None
RANKS = 3
TIMEOUT_S = 120
BACKGROUND = bytes((26, 26, 26))
# Small enough for lavapipe in a few seconds, long enough for the jets to move the bed.
# --no-video: the frames are all a run writes, whether ffmpeg is installed or not.
# The CPU DEM everywhere: the tests compare runs bit for bit (sync and async, 1 and 3 ranks),
# and a CUDA machine's default for one synchronous rank is the CUDA DEM, whose rounding differs.
SMALL = ["--particles", "2000", "--steps", "1500", "--every", "300", "--size", "200x160",
         "--threads", "1", "--no-video", "--backend", "cpu"]
FRAMES = ["frame_%06d.png" % s for s in range(0, 1501, 300)]


def environment():
    env = dict(os.environ, VKINSITU_VALIDATION="1", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    env.setdefault("VKINSITU_DEVICE", "cpu")
    return env


def run(command, cwd, **env):
    return subprocess.run(command, cwd=cwd, env=dict(environment(), **env), capture_output=True,
                          text=True, timeout=TIMEOUT_S)


def describe(result):
    return "\n$ %s\nexit %d\nstdout:\n%s\nstderr:\n%s" % (
        " ".join(result.args), result.returncode, result.stdout[-3000:], result.stderr[-3000:])


def pixels(path):
    """(width, height, list of RGB triples as bytes)."""
    width, height, channels, rows = read_png(path)
    return width, height, [row[i:i + 3] for row in rows for i in range(0, len(row), channels)]


class DemoTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="vkinsitu-demo-")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def demo(self, out, extra=(), ranks=None, **env):
        launcher = [MPIRUN, "-np", str(ranks)] if ranks else []
        return run(launcher + [BIN, "demo", "--out", out, "--json"] + SMALL + list(extra),
                   self.dir, **env)

    def assert_failed_at_450(self, result, out, words):
        """The run failed (VKINSITU_DEMO_FAIL at step 450) with `words` in its errors, and left
        only the frames before it, whole (a frame being written when MPI_Abort came may leave its
        temporary file, never a frame under its own name)."""
        info = describe(result)
        self.assertNotIn(result.returncode, (0, 2), info)
        for word in words:
            self.assertIn(word, result.stderr, info)
        frames = sorted(f for f in tree(os.path.join(self.dir, out)) if ".tmp-" not in f)
        self.assertEqual(frames, FRAMES[:len(frames)], info)
        self.assertLessEqual(len(frames), 2, info)
        for name in frames:
            pixels(os.path.join(self.dir, out, name))

    def assert_run(self, result, out):
        """The run succeeded: its report, and exactly the expected frames (no video here)."""
        info = describe(result)
        if "MPI_THREAD_MULTIPLE" in result.stderr:
            self.skipTest("[  SKIPPED ] this MPI lacks MPI_THREAD_MULTIPLE" + info)
        self.assertEqual(result.returncode, 0, info)
        self.assertNotIn("validation", result.stderr.lower(), info)
        self.assertEqual(sorted(tree(os.path.join(self.dir, out))), FRAMES, info)
        report = json.loads(result.stdout)
        self.assertEqual(report["frames"], len(FRAMES), info)
        self.assertEqual(report["particles"], 2000)
        self.assertEqual(report["video"], "skipped (--no-video)")
        self.assertIsNone(report["float32"], "the DEM hands float64 positions")
        for key in ("wall", "simulation", "visualization", "render", "hidden"):
            self.assertGreaterEqual(report["ms"][key], 0, key)
        self.assertGreater(report["ms"]["simulation"], 0)
        self.assertLessEqual(report["ms"]["simulation"], report["ms"]["wall"])
        return report

    def frames(self, out):
        return [pixels(os.path.join(self.dir, out, name)) for name in FRAMES]

    def assert_same_frames(self, out_a, out_b):
        for name, a, b in zip(FRAMES, self.frames(out_a), self.frames(out_b)):
            self.assertEqual(a, b, "%s differs between %s and %s" % (name, out_a, out_b))


class Single(DemoTest):
    def test_frames_show_the_bed_moving(self):
        r = self.demo("out")
        report = self.assert_run(r, "out")
        self.assertEqual(report["ranks"], 1)
        self.assertFalse(report["async"])
        self.assertEqual(report["ms"]["hidden"], 0)
        frames = self.frames("out")
        covered = []
        for name, (width, height, rgb) in zip(FRAMES, frames):
            self.assertEqual((width, height), (200, 160), name)
            mask = [p != BACKGROUND for p in rgb]
            self.assertGreater(sum(mask), 0.05 * len(mask), "%s is (nearly) blank" % name)
            covered.append(mask)
        # Motion, not only recolouring: the silhouette itself changes from frame to frame.
        for i in range(1, len(covered)):
            changed = sum(a != b for a, b in zip(covered[i - 1], covered[i]))
            self.assertGreater(changed, 0.001 * len(covered[i]),
                               "%s and %s have the same silhouette" % (FRAMES[i - 1], FRAMES[i]))
        changed = sum(a != b for a, b in zip(covered[0], covered[-1]))
        self.assertGreater(changed, 0.01 * len(covered[0]), "the bed hardly moved")
        # Non-TTY progress: about one line per tenth of the run.
        progress = [line for line in r.stderr.splitlines() if "steps/s" in line]
        self.assertTrue(5 <= len(progress) <= 11, describe(r))
        self.assertIn("step 1500/1500", progress[-1])

    def test_async_renders_the_same_frames(self):
        self.assert_run(self.demo("sync"), "sync")
        report = self.assert_run(self.demo("async", ["--async"]), "async")
        self.assertTrue(report["async"])
        ms = report["ms"]
        self.assertAlmostEqual(ms["hidden"], max(0.0, ms["visualize"] - ms["waited"]), places=6)
        self.assert_same_frames("sync", "async")

    def test_table_without_json(self):
        r = run([BIN, "demo", "--out", "t"] + SMALL, self.dir)
        self.assertEqual(r.returncode, 0, describe(r))
        for needle in ("simulation (DEM steps)", "render", "composite", "write PNG",
                       "visualization is", "of the total", "video: skipped (--no-video)"):
            self.assertIn(needle, r.stdout, describe(r))


class Flags(DemoTest):
    BAD = [
        (["--particles", "0"], "--particles"),
        (["--particles", "many"], "--particles"),
        (["--particles", "200000000"], "--particles"),
        (["--steps", "0"], "--steps"),
        (["--steps", "-5"], "--steps"),
        (["--every", "0"], "--every"),
        (["--size", "0x100"], "--size"),
        (["--size", "640"], "--size"),
        (["--threads", "0"], "--threads"),
        (["--device", "bogus"], "bogus"),
        (["--device", "99"], "99"),
        (["--backend", "gpu"], "--backend"),
        (["--view", "diagonal"], "--view"),
        (["--view", "iso", "--camera", "eye=1,1,1"], "--camera and --view"),
        (["--camera", "eye=1,1"], "--camera"),
        (["--camera", "eye=0.08,0.02,0.06:target=0.08,0.02,0.06"], "camera"),
        (["--shading", "glossy"], "--shading"),
        (["--scalar-range", "1,0"], "--scalar-range"),
        (["--scalar-range", "x"], "--scalar-range"),
        (["--strategy", "ring"], "--strategy"),
        (["--codec", "jpeg"], "--codec"),
        (["--pipeline", "fast"], "--pipeline"),
        (["--out", ""], "--out"),
        (["--bogus"], "--bogus"),
    ]

    def test_bad_flags_exit_2_naming_the_flag_and_write_nothing(self):
        for args, needle in self.BAD:
            with self.subTest(args=args):
                d = tempfile.mkdtemp(dir=self.dir)
                r = run([BIN, "demo", "--out", "never"] + args, d)
                self.assertEqual(r.returncode, 2, describe(r))
                self.assertIn(needle, r.stderr, describe(r))
                self.assertEqual(tree(d), set(), describe(r))

    def test_failure_hook(self):
        """VKINSITU_DEMO_FAIL=RANK:STEP, the hook of the ranks' failure test: a bad value is an
        error naming it; on one rank the failing step exits 1 naming it, keeping earlier frames."""
        r = run([BIN, "demo", "--out", "never"] + SMALL, self.dir, VKINSITU_DEMO_FAIL="1")
        self.assertEqual(r.returncode, 2, describe(r))
        self.assertIn("VKINSITU_DEMO_FAIL: '1' is not RANK:STEP", r.stderr, describe(r))
        self.assertEqual(tree(self.dir), set(), describe(r))
        r = self.demo("f", VKINSITU_DEMO_FAIL="0:450")
        self.assert_failed_at_450(r, "f", ["failed: the DEM failed at step 450"])

    def test_out_that_is_a_file(self):
        with open(os.path.join(self.dir, "taken"), "w") as f:
            f.write("keep me")
        r = run([BIN, "demo", "--out", "taken"] + SMALL, self.dir)
        self.assertEqual(r.returncode, 2, describe(r))
        self.assertIn("--out taken: exists and is not a directory", r.stderr)
        self.assertEqual(tree(self.dir), {"taken"})


class Video(DemoTest):
    def test_mp4_of_this_runs_frames(self):
        if not shutil.which("ffmpeg"):
            self.skipTest("[  SKIPPED ] ffmpeg is not on PATH")
        os.makedirs(os.path.join(self.dir, "v"))
        stale = os.path.join(self.dir, "v", "frame_999999.png")
        shutil.copy(__file__, stale)  # an older run's leftover, not a PNG: must not be encoded
        odd_size = SMALL[:SMALL.index("--size")] + ["--size", "201x161"]  # yuv420p wants even
        r = run([BIN, "demo", "--out", "v"] + odd_size, self.dir)
        self.assertEqual(r.returncode, 0, describe(r))
        self.assertEqual(tree(os.path.join(self.dir, "v")),
                         set(FRAMES) | {"frame_999999.png", "demo.mp4"}, describe(r))
        with open(os.path.join(self.dir, "v", "demo.mp4"), "rb") as f:
            self.assertEqual(f.read(12)[4:8], b"ftyp", "demo.mp4 is not an MP4 file")
        self.assertIn("demo.mp4 (", r.stdout)


class Mpi(DemoTest):
    def test_ranks_render_what_one_rank_renders(self):
        self.assert_run(self.demo("one"), "one")
        for mode in ([], ["--async"]):
            with self.subTest(mode=mode):
                out = "np%d%s" % (RANKS, "-async" if mode else "")
                report = self.assert_run(self.demo(out, mode, ranks=RANKS), out)
                self.assertEqual(report["ranks"], RANKS)
                self.assert_same_frames("one", out)

    def test_ggg_renders_what_gcg_renders_or_is_refused_without_cuda(self):
        """GGG (CUDA combine over cuda-ipc) gives gcg's frames bit for bit; without a CUDA build
        and device it is a flag error that says so, and writes nothing."""
        r = self.demo("ggg", ["--pipeline", "ggg"], ranks=RANKS)
        if r.returncode == 2 and "--pipeline ggg combines with CUDA" in r.stderr:
            self.assertFalse(os.path.exists(os.path.join(self.dir, "ggg")), describe(r))
            return
        report = self.assert_run(r, "ggg")
        self.assertEqual(report["ranks"], RANKS)
        # GGG renders on the CUDA GPU whatever VKINSITU_DEVICE says: so must the comparison.
        gcg = self.demo("gcg", ["--pipeline", "gcg", "--device", "gpu"], ranks=RANKS)
        self.assert_run(gcg, "gcg")
        self.assert_same_frames("gcg", "ggg")


    def test_a_rank_failing_in_a_dem_step_stops_them_all(self):
        """A DEM step that throws on one rank only (the VKINSITU_DEMO_FAIL hook) ends every rank
        at once, naming the rank, instead of leaving the others in the next halo exchange."""
        r = self.demo("f", ranks=RANKS, VKINSITU_DEMO_FAIL="1:450")
        self.assert_failed_at_450(r, "f", ["rank 1 of %d" % RANKS, "failed at step 450",
                                           "stopping every rank"])

    def test_ranks_that_disagree_fail_together(self):
        """An MPMD launch whose ranks mean different runs, or where one rank's flag is bad: every
        rank exits 2 naming the difference, at once (no rank left in the DEM's exchanges), and
        nothing is written."""
        common = [BIN, "demo", "--out", "o", "--no-video"] + SMALL
        for flag, value, words in (("--steps", "8", ["disagree", "8 steps"]),
                                   ("--every", "-1", ["rank 1", "--every"])):
            with self.subTest(flag=flag):
                other = list(common)
                other[other.index(flag) + 1] = value
                r = run([MPIRUN, "-np", "1"] + common + [":", "-np", "1"] + other, self.dir)
                info = describe(r)
                self.assertNotEqual(r.returncode, 0, info)
                for word in words:
                    self.assertIn(word, r.stderr, info)
                self.assertEqual(tree(self.dir), set(), info)


def main():
    global BIN, MPIRUN, RANKS
    if len(sys.argv) < 3 or sys.argv[2] not in ("single", "flags", "video", "mpi"):
        sys.exit(__doc__)
    BIN = os.path.abspath(sys.argv[1])
    suite = {"single": Single, "flags": Flags, "video": Video, "mpi": Mpi}[sys.argv[2]]
    if suite is Mpi:
        MPIRUN, RANKS = sys.argv[3], int(sys.argv[4])
    tests = unittest.defaultTestLoader.loadTestsFromTestCase(suite)
    result = unittest.TextTestRunner(verbosity=2).run(tests)
    if result.testsRun and len(result.skipped) == result.testsRun:
        print("[  SKIPPED ] %s" % result.skipped[0][1].splitlines()[0])
    sys.exit(0 if result.wasSuccessful() else 1)


if __name__ == "__main__":
    main()
