#!/usr/bin/env python3
"""Faults of sort-last `vkinsitu render` under mpirun (python3 standard library only).

Usage: test_mpi_faults.py PATH_TO_VKINSITU [PATH_TO_MPIRUN] [unittest options]
How runs happen (fresh directories, validation on, timeouts): mpi_harness.py.

A rank's missing or malformed per-rank file, ranks that disagree on the frame (MPMD), bad flag
values, an impossible --radix, a rank that dies: non-zero exit (2, as without mpirun, where the
ranks agree on the error), a message naming the rank / flag / value, no output file, no hang.
"""
import os
import random
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpi_harness import (ALL_OUTS, MpiTestCase, csv_rows, main, render_args,  # noqa: E402
                         write_csv, write_npy)
from file_formats import tree  # noqa: E402


class FaultTest(MpiTestCase):
    def setUp(self):
        super().setUp()
        os.mkdir(self.path("in"))
        write_csv(self.path("in", "part_0.csv"), csv_rows(20, 1))
        write_csv(self.path("in", "part_1.csv"), csv_rows(20, 2))
        self.inputs = tree(self.dir)

    def assert_fails(self, result, keywords):
        """Non-zero exit (mpirun's), a message naming every keyword, no output of any kind."""
        info = result.describe()
        self.assertNotEqual(result.returncode, 0, "expected a non-zero exit status" + info)
        self.assertFalse(str(result.returncode).startswith("TIMEOUT"), "hung" + info)
        for word in keywords:
            self.assertIn(word.lower(), result.stderr.lower(),
                          "stderr should mention %r" % word + info)
        self.assertNotIn("wrote", result.stdout, "claims to have written output" + info)
        self.assertEqual(sorted(tree(self.dir) - self.inputs), [], "output left behind" + info)

    def per_rank(self, ranks, extra=()):
        return self.mpirun(ranks, render_args(os.path.join("in", "part_{rank}.csv"), "48x32",
                                              ALL_OUTS, extra))

    def test_missing_rank_file(self):
        self.assert_fails(self.per_rank(3), ["rank 2", "part_2.csv", "no such file"])

    def test_malformed_rank_file(self):
        with open(self.path("in", "part_2.csv"), "w") as f:
            f.write("x,y,z,radius,mass\n0.1,0.2,0.3,0.05,1\n0.5,abc,0.5,0.05,1\n")
        self.inputs = tree(self.dir)
        self.assert_fails(self.per_rank(3), ["rank 2", "part_2.csv:3", "abc"])

    def test_rank_file_without_scalar_column(self):
        write_csv(self.path("in", "part_2.csv"), csv_rows(20, 3), scalar=False)
        self.inputs = tree(self.dir)
        self.assert_fails(self.per_rank(3, ["--scalar-column", "mass"]),
                          ["rank 2", "part_2.csv", "mass"])

    def test_ranks_disagree_on_image_size(self):
        common = ["--particles", "random:200:3"] + [x for o in ALL_OUTS for x in o]
        r = self.mpmd([(1, ["render"] + common + ["--size", "64x64"]),
                       (1, ["render"] + common + ["--size", "32x32"])])
        self.assert_fails(r, ["disagree", "64x64", "32x32"])

    def test_ranks_disagree_on_view_or_shading(self):
        # The camera and the shading are part of the frame as much as its size: ranks that
        # render different views would composite into an image that is neither.
        common = ["--particles", "random:200:3", "--size", "32x32"] + \
            [x for o in ALL_OUTS for x in o]
        for flag, a, b in [("--view", "iso", "top"), ("--shading", "phong", "flat")]:
            with self.subTest(flag=flag):
                r = self.mpmd([(1, ["render"] + common + [flag, a]),
                               (1, ["render"] + common + [flag, b])])
                self.assert_fails(r, ["disagree"])

    def test_bad_flag_values(self):
        for flag, value, ranks in [("--codec", "zip", 2), ("--strategy", "fastest", 2),
                                   ("--partition", "cubes", 3), ("--gather", "all", 2),
                                   ("--combine", "gpu", 2), ("--radix", "4,x", 2),
                                   ("--placement", "0,0,1", 3), ("--placement", "1,0", 3),
                                   ("--placement", "auto", 2)]:
            keywords = [flag, "'x'" if flag == "--radix" else value]
            with self.subTest(flag=flag, value=value):
                r = self.mpirun(ranks, render_args("random:200:3", "32x32", ALL_OUTS,
                                                   [flag, value]))
                self.assert_fails(r, keywords)

    def test_bad_flag_on_one_rank_only(self):
        common = ["--particles", "random:200:3", "--size", "32x32"] + \
            [x for o in ALL_OUTS for x in o]
        r = self.mpmd([(2, ["render"] + common), (1, ["render"] + common + ["--codec", "zip"])])
        self.assert_fails(r, ["rank 2", "--codec", "zip"])

    def test_radix_factors_do_not_match_rank_count(self):
        r = self.mpirun(6, render_args("random:200:3", "32x32", ALL_OUTS,
                                       ["--strategy", "radix-k", "--radix", "4,2"]))
        self.assert_fails(r, ["--radix", "4,2", "8", "6"])

    def test_agreed_errors_exit_with_status_2(self):
        # A bad input is exit status 2 without mpirun (test_cli.py). Every rank agrees on the
        # error before any exchange, so every rank can end normally with that status instead
        # of calling MPI_Abort (whose status is 1).
        cases = [("missing rank file", self.per_rank(3)),
                 ("bad --codec", self.mpirun(2, render_args("random:200:3", "32x32", ALL_OUTS,
                                                            ["--codec", "zip"])))]
        for name, r in cases:
            with self.subTest(case=name):
                self.assertEqual(r.returncode, 2, "expected exit status 2 (bad input)" +
                                 r.describe())
                self.assertNotIn("MPI_ABORT", r.stderr, "aborted instead of ending normally" +
                                 r.describe())

    def test_ranks_whose_data_differ_in_having_a_scalar(self):
        # --color-by auto picks scalar colours for data with a scalar: rank 0's file has one
        # (5 columns), rank 1's not (4 columns). The ranks must agree on one colouring (or
        # refuse, saying why); they must not each pick their own and then fail somewhere else.
        rng = random.Random(5)
        write_npy(self.path("in", "p_0.npy"), [(rng.random(), rng.random(), rng.random(), 0.05,
                                                rng.random()) for _ in range(50)])
        write_npy(self.path("in", "p_1.npy"), [(rng.random(), rng.random(), rng.random(), 0.05)
                                               for _ in range(50)])
        self.inputs = tree(self.dir)
        r = self.mpirun(2, render_args(os.path.join("in", "p_{rank}.npy"), "32x32",
                                       [("--out", "o.png")], ["--color-by", "auto"]))
        if r.returncode == 0:
            self.assertEqual(sorted(tree(self.dir) - self.inputs), ["o.png"], r.describe())
        else:
            self.assert_fails(r, ["scalar"])
            self.assertNotIn("vulkan device", r.stderr.lower(),
                             "the error blames a step that did not fail" + r.describe())

    def test_rank_that_dies_is_no_hang(self):
        # Rank 1 is not vkinsitu at all and exits at once: the job must end, not hang.
        r = self.mpmd([(1, render_args("random:200:3", "32x32", ALL_OUTS)),
                       (1, ["-c", "exit 3"], "sh")])
        self.assert_fails(r, [])


if __name__ == "__main__":
    main()
