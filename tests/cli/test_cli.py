#!/usr/bin/env python3
"""Command-line contract tests for the vkinsitu binary (python3 standard library only).

Usage: test_cli.py [PATH_TO_VKINSITU] [unittest options]
       (or set VKINSITU_BIN instead of passing the path)

Every test runs the binary in a fresh temporary directory with VKINSITU_VALIDATION=1 (the Khronos
validation layer is on and the tool fails if it reports anything) and VKINSITU_DEVICE=cpu unless the caller set it.

Contract checked for every bad input: exit status 2, a message on stderr naming the flag or file
and the problem, and no output file left behind (neither --out, --depth-out, --id-out nor any
*.tmp-* file). Good runs exit 0 and write well-formed PNG / .npy files.
"""

import json
import math
import os
import resource
import shutil
import struct
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from file_formats import npy_header, tree  # noqa: E402

BIN = None  # set in main()
TIMEOUT_S = 120

# ---------------------------------------------------------------------------------------------
# Input fixtures, written into every test's temporary directory.


def npy_bytes(descr, shape, data=b"", fortran=False, version=(1, 0)):
    header = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (descr, fortran, shape)
    prefix_len = 10 if version[0] == 1 else 12
    header += " " * ((64 - (prefix_len + len(header) + 1) % 64) % 64) + "\n"
    length = struct.pack("<H" if version[0] == 1 else "<I", len(header))
    return b"\x93NUMPY" + bytes(version) + length + header.encode("latin1") + data


def f32(*values):
    return struct.pack("<%df" % len(values), *values)


def f64(*values):
    return struct.pack("<%dd" % len(values), *values)


DUMP_HEAD = ("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp pp\n"
             "0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius mass\n")

INPUTS = {
    # .npy
    "good4.npy": npy_bytes("<f4", (3, 4), f32(0.2, 0.2, 0.2, 0.1, 0.5, 0.5, 0.5, 0.1,
                                               0.8, 0.8, 0.8, 0.1)),
    "good5.npy": npy_bytes("<f8", (2, 5), f64(0.2, 0.2, 0.2, 0.1, 1.0, 0.8, 0.8, 0.8, 0.1, 2.0),
                           version=(2, 0)),
    "shape3.npy": npy_bytes("<f4", (2, 3), f32(0, 0, 0, 1, 1, 1)),
    "shape1d.npy": npy_bytes("<f4", (8,), f32(*range(8))),
    "int32.npy": npy_bytes("<i4", (2, 4), struct.pack("<8i", *range(8))),
    "bigendian.npy": npy_bytes(">f4", (2, 4), struct.pack(">8f", *range(8))),
    "fortran.npy": npy_bytes("<f4", (2, 4), f32(*range(8)), fortran=True),
    "truncated.npy": npy_bytes("<f4", (100, 4), f32(*range(8))),
    "notnpy.npy": b"this is not a numpy file\n",
    "empty.npy": b"",
    # CSV
    "good.csv": "x,y,z,radius,mass\n0,0,0,0.5,1\n1,1,1,0.5,2\n",
    "skipped.csv": ("# two of these four rows are invalid: NaN x and a negative radius\n"
                    "x,y,z,radius\n0,0,0,0.5\nnan,1,1,0.5\n1,1,1,-0.5\n1,0,1,0.5\n"),
    "shortrow.csv": "x,y,z,radius\n0,0,0,1\n1,1,1\n",
    "badnum.csv": "x,y,z,radius\n0,0,0,1\n1,abc,1,1\n",
    "nocolumn.csv": "x,y,radius\n0,0,1\n",
    "empty.csv": "",
    # LAMMPS
    "good.dump": DUMP_HEAD.format(n=2) + "1 0 0 0 0.1 1\n2 1 1 1 0.1 2\n",
    "short.dump": DUMP_HEAD.format(n=3) + "1 0 0 0 0.1 1\n",
    "badnum.lammpstrj": DUMP_HEAD.format(n=2) + "1 0 0 0 0.1 1\n2 1 zz 1 0.1 2\n",
    # other
    "notes.txt": "hello\n",
    "adir.png/": None,  # a directory named like an output file
    "particles_dir/": None,
}


def write_inputs(directory):
    for name, content in INPUTS.items():
        path = os.path.join(directory, name)
        if name.endswith("/"):
            os.mkdir(path)
        elif isinstance(content, bytes):
            with open(path, "wb") as f:
                f.write(content)
        else:
            with open(path, "w") as f:
                f.write(content)


# ---------------------------------------------------------------------------------------------
# File format readers.


def png_size(path):
    with open(path, "rb") as f:
        data = f.read(33)
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "bad PNG signature %r" % data[:8]
    length, chunk = struct.unpack(">I4s", data[8:16])
    assert chunk == b"IHDR" and length == 13, "first chunk is %r (length %d)" % (chunk, length)
    width, height, depth, color_type = struct.unpack(">IIBB", data[16:26])
    return width, height, depth, color_type


def read_npy(path):
    """(header, data offset, file bytes), so tests can check the data's alignment too."""
    with open(path, "rb") as f:
        data = f.read()
    header, offset = npy_header(data, path)
    return header, offset, data


# ---------------------------------------------------------------------------------------------


class CliTestCase(unittest.TestCase):
    maxDiff = None

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="vkinsitu-cli-")
        write_inputs(self.dir)
        self.inputs = tree(self.dir)
        self.env = dict(os.environ)
        self.env["VKINSITU_VALIDATION"] = "1"
        self.env.setdefault("VKINSITU_DEVICE", "cpu")  # a GPU host sets gpu

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def run_tool(self, args, env=None, address_space=None):
        e = dict(self.env)
        if env:
            e.update(env)
        limit = None
        if address_space:
            def limit():
                resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))
        try:
            return subprocess.run([BIN] + list(args), cwd=self.dir, env=e, capture_output=True,
                                  text=True, timeout=TIMEOUT_S, preexec_fn=limit)
        except subprocess.TimeoutExpired:
            self.fail("timed out after %d s: vkinsitu %s" % (TIMEOUT_S, " ".join(args)))

    def describe(self, args, p):
        return "\ncommand: vkinsitu %s\nexit: %d\nstdout: %s\nstderr: %s" % (
            " ".join(repr(a) if (not a or " " in a) else a for a in args), p.returncode,
            p.stdout.strip()[:2000], p.stderr.strip()[:2000])

    def new_files(self):
        return sorted(tree(self.dir) - self.inputs)

    def assert_bad(self, args, keywords, env=None, address_space=None):
        p = self.run_tool(args, env, address_space)
        info = self.describe(args, p)
        self.assertEqual(p.returncode, 2, "expected exit status 2" + info)
        self.assertTrue(p.stderr.strip(), "expected a message on stderr" + info)
        for word in keywords:
            self.assertIn(word.lower(), p.stderr.lower(),
                          "stderr should mention %r" % word + info)
        self.assertNotIn("wrote", p.stdout, "claims to have written output" + info)
        self.assertEqual(self.new_files(), [], "output left behind" + info)
        return p

    def assert_good(self, args, expected_files, env=None):
        p = self.run_tool(args, env)
        info = self.describe(args, p)
        self.assertEqual(p.returncode, 0, "expected exit status 0" + info)
        self.assertNotIn("validation", p.stderr.lower(), "validation messages" + info)
        self.assertEqual(self.new_files(), sorted(expected_files),
                         "unexpected set of files written" + info)
        return p

    def path(self, name):
        return os.path.join(self.dir, name)


# Every output flag set to a valid path, so that "no output left behind" covers all three.
ALL_OUT = ["--out", "o.png", "--depth-out", "d.npy", "--id-out", "i.npy"]
SMALL = ["--size", "16x12"]
# Names the directory check accepts but whose temporary "NAME.tmp-PID" exceeds NAME_MAX (255), so
# the write itself fails: a failure after the earlier outputs have been written.
LONG_PNG = "a" * 248 + ".png"
LONG_NPY = "b" * 248 + ".npy"


def render(particles="random:20", *extra, outs=ALL_OUT, size=SMALL):
    return ["render", "--particles", particles] + list(outs) + list(size) + list(extra)


# name -> (args, keywords that must appear in stderr[, extra env])
BAD_CASES = {
    # --- particle files ---
    "missing_csv": (render("missing.csv"), ["missing.csv", "no such file"]),
    "missing_npy": (render("nothere/missing.npy"), ["missing.npy", "no such file"]),
    "npy_wrong_shape": (render("shape3.npy"), ["shape3.npy", "shape", "(2, 3)"]),
    "npy_1d_shape": (render("shape1d.npy"), ["shape1d.npy", "shape"]),
    "npy_wrong_dtype_int32": (render("int32.npy"), ["int32.npy", "dtype", "<i4"]),
    "npy_wrong_dtype_big_endian": (render("bigendian.npy"), ["bigendian.npy", "dtype", ">f4"]),
    "npy_fortran_order": (render("fortran.npy"), ["fortran.npy", "fortran"]),
    "npy_truncated_data": (render("truncated.npy"), ["truncated.npy", "truncated"]),
    "npy_bad_magic": (render("notnpy.npy"), ["notnpy.npy", "magic"]),
    "npy_empty_file": (render("empty.npy"), ["empty.npy"]),
    "csv_row_wrong_field_count": (render("shortrow.csv"), ["shortrow.csv:3", "fields"]),
    "csv_bad_number": (render("badnum.csv"), ["badnum.csv:3", "abc", "not a number"]),
    "csv_missing_column": (render("nocolumn.csv"), ["nocolumn.csv", "'z'"]),
    "csv_empty_file": (render("empty.csv"), ["empty.csv"]),
    "csv_unknown_scalar_column": (render("good.csv", "--scalar-column", "nope"),
                                  ["good.csv", "nope"]),
    "lammps_unknown_scalar_column": (render("good.dump", "--scalar-column", "nope"),
                                     ["good.dump", "nope"]),
    "lammps_too_few_atoms": (render("short.dump"), ["short.dump", "atoms"]),
    "lammps_bad_number": (render("badnum.lammpstrj"), ["badnum.lammpstrj", "zz"]),
    "npy_with_scalar_column": (render("good4.npy", "--scalar-column", "mass"),
                               ["good4.npy", "mass"]),
    "generator_with_scalar_column": (render("sample", "--scalar-column", "mass"),
                                     ["sample", "mass"]),
    "color_by_scalar_without_scalar": (render("good4.npy", "--color-by", "scalar"),
                                       ["--color-by", "good4.npy"]),
    "unknown_file_type": (render("notes.txt"), ["notes.txt", ".txt"]),
    "particles_is_directory": (render("particles_dir"), ["particles_dir", "directory"]),
    # --- generator specs ---
    "random_not_a_number": (render("random:abc"), ["random:abc"]),
    "random_negative": (render("random:-5"), ["random:-5"]),
    "random_exponent": (render("random:1e3"), ["random:1e3"]),
    "random_bad_seed": (render("random:10:x"), ["random:10:x", "seed"]),
    "random_over_limit": (render("random:3000000000"), ["random:3000000000"]),
    "random_more_than_device_takes": (render("random:2000000000"), ["random:2000000000"]),
    "lattice_two_dims": (render("lattice:1,2"), ["lattice:1,2"]),
    "lattice_zero": (render("lattice:0,1,1"), ["lattice:0,1,1"]),
    "lattice_over_limit": (render("lattice:2000,2000,2000"), ["lattice:2000,2000,2000"]),
    # --- --size ---
    "size_zero_width": (render(size=["--size", "0x10"]), ["--size", "0x10"]),
    "size_zero_height": (render(size=["--size", "10x0"]), ["--size", "10x0"]),
    "size_width_too_large": (render(size=["--size", "70000x10"]), ["--size", "70000x10"]),
    "size_height_too_large": (render(size=["--size", "1x70000"]), ["--size", "1x70000"]),
    "size_too_big_for_device": (render(size=["--size", "60000x60000"]),
                                ["--size", "60000x60000"]),
    "size_no_x": (render(size=["--size", "abc"]), ["--size", "abc"]),
    "size_missing_height": (render(size=["--size", "10x"]), ["--size"]),
    "size_negative": (render(size=["--size", "-5x10"]), ["--size", "-5"]),
    "size_upper_case_x": (render(size=["--size", "16X12"]), ["--size", "16X12"]),
    "size_overflow": (render(size=["--size", "99999999999999999999999x10"]), ["--size"]),
    "size_empty": (render(size=["--size", ""]), ["--size"]),
    # --- --camera / --view ---
    "camera_eye_equals_target": (render("random:20", "--camera", "eye=1,1,1:target=1,1,1"),
                                 ["--camera", "eye", "target"]),
    "camera_up_parallel_to_view": (render("random:20", "--camera",
                                          "eye=0,0,5:target=0,0,0:up=0,0,1"),
                                   ["--camera", "up", "parallel"]),
    "camera_up_zero": (render("random:20", "--camera", "eye=0,0,5:target=0,0,0:up=0,0,0"),
                       ["--camera", "up"]),
    "camera_fov_zero": (render("random:20", "--camera", "eye=0,0,5:fov=0"),
                        ["--camera", "fov"]),
    "camera_fov_180": (render("random:20", "--camera", "eye=0,0,5:fov=180"),
                       ["--camera", "fov"]),
    "camera_fov_not_a_number": (render("random:20", "--camera", "eye=0,0,5:fov=abc"),
                                ["--camera", "fov", "abc"]),
    "camera_unknown_key": (render("random:20", "--camera", "eye=0,0,5:zoom=2"),
                           ["--camera", "zoom"]),
    "camera_no_eye": (render("random:20", "--camera", "target=0,0,0"), ["--camera", "eye"]),
    "camera_two_numbers": (render("random:20", "--camera", "eye=0,0"), ["--camera", "eye"]),
    "camera_infinite_eye": (render("random:20", "--camera", "eye=0,0,inf"),
                            ["--camera", "finite"]),
    "camera_not_key_value": (render("random:20", "--camera", "foo"), ["--camera", "foo"]),
    "camera_empty": (render("random:20", "--camera", ""), ["--camera"]),
    "camera_and_view": (render("random:20", "--camera", "eye=0,0,5", "--view", "top"),
                        ["--camera", "--view"]),
    "view_unknown": (render("random:20", "--view", "diagonal"), ["--view", "diagonal"]),
    "view_empty": (render("random:20", "--view", ""), ["--view"]),
    # --- style flags ---
    "shading_unknown": (render("random:20", "--shading", "toon"), ["--shading", "toon"]),
    "shading_empty": (render("random:20", "--shading", ""), ["--shading"]),
    "color_by_unknown": (render("random:20", "--color-by", "mass"), ["--color-by", "mass"]),
    "renderer_unknown": (render("random:20", "--renderer", "ray"), ["--renderer", "ray"]),
    "quality_unknown": (render("random:20", "--quality", "medium"), ["--quality", "medium"]),
    "splat_below_negative": (render("random:20", "--quality", "fast", "--splat-below", "-1"),
                             ["--splat-below"]),
    "splat_below_nan": (render("random:20", "--quality", "fast", "--splat-below", "nan"),
                        ["--splat-below"]),
    "background_two_values": (render("random:20", "--background", "1,2"),
                              ["--background", "1,2"]),
    "background_256": (render("random:20", "--background", "1,2,256"),
                       ["--background", "256"]),
    "background_letters": (render("random:20", "--background", "a,b,c"), ["--background"]),
    "background_negative": (render("random:20", "--background", "-1,2,3"),
                            ["--background", "-1"]),
    "background_empty": (render("random:20", "--background", ""), ["--background"]),
    "color_four_values": (render("random:20", "--color", "1,2,3,4"), ["--color", "1,2,3,4"]),
    "color_300": (render("random:20", "--color", "300,0,0"), ["--color", "300"]),
    "scalar_range_one_value": (render("random:20", "--scalar-range", "1"), ["--scalar-range"]),
    "scalar_range_reversed": (render("random:20", "--scalar-range", "2,1"),
                              ["--scalar-range", "2,1"]),
    "scalar_range_equal": (render("random:20", "--scalar-range", "1,1"),
                           ["--scalar-range", "1,1"]),
    "scalar_range_letters": (render("random:20", "--scalar-range", "a,1"),
                             ["--scalar-range", "a"]),
    "scalar_range_nan": (render("random:20", "--scalar-range", "nan,1"), ["--scalar-range"]),
    "scalar_range_empty": (render("random:20", "--scalar-range", ""), ["--scalar-range"]),
    # --- --device ---
    "device_unknown_word": (render("random:20", "--device", "banana"), ["--device", "banana"]),
    "device_index_out_of_range": (render("random:20", "--device", "7"), ["--device", "7"]),
    "device_index_huge": (render("random:20", "--device", "99999999999999999999999"),
                          ["--device"]),
    "device_negative": (render("random:20", "--device", "-1"), ["--device", "-1"]),
    "device_empty": (render("random:20", "--device", ""), ["--device"]),
    "device_env_unknown": (render("random:20"), ["banana"], {"VKINSITU_DEVICE": "banana"}),
    # --- output paths ---
    "out_nonexistent_dir": (render(outs=["--out", "nodir/o.png"]), ["--out", "nodir"]),
    "out_wrong_extension": (render(outs=["--out", "o.jpg"]), ["--out", "o.jpg", ".png"]),
    "out_no_extension": (render(outs=["--out", "o"]), ["--out", ".png"]),
    "out_is_directory": (render(outs=["--out", "adir.png"]), ["--out", "adir.png", "directory"]),
    "out_empty": (render(outs=["--out", ""]), ["--out"]),
    "depth_out_nonexistent_dir": (render(outs=["--out", "o.png", "--depth-out", "nodir/d.npy"]),
                                  ["--depth-out", "nodir"]),
    "depth_out_wrong_extension": (render(outs=["--out", "o.png", "--depth-out", "d.bin"]),
                                  ["--depth-out", "d.bin", ".npy"]),
    "depth_out_empty": (render(outs=["--out", "o.png", "--depth-out", ""]), ["--depth-out"]),
    "id_out_nonexistent_dir": (render(outs=["--out", "o.png", "--id-out", "nodir/i.npy"]),
                               ["--id-out", "nodir"]),
    "id_out_wrong_extension": (render(outs=["--out", "o.png", "--id-out", "i.txt"]),
                               ["--id-out", "i.txt", ".npy"]),
    "depth_and_id_same_file": (render(outs=["--out", "o.png", "--depth-out", "x.npy",
                                            "--id-out", "x.npy"]),
                               ["--depth-out", "--id-out"]),
    "out_write_fails": (render(outs=["--out", LONG_PNG, "--depth-out", "d.npy",
                                     "--id-out", "i.npy"]), [LONG_PNG, "too long"]),
    "depth_out_write_fails_after_out": (render(outs=["--out", "o.png", "--depth-out", LONG_NPY,
                                                     "--id-out", "i.npy"]),
                                        [LONG_NPY, "too long"]),
    "id_out_write_fails_after_out_and_depth": (render(outs=["--out", "o.png", "--depth-out",
                                                            "d.npy", "--id-out", LONG_NPY]),
                                               [LONG_NPY, "too long"]),
    "depth_and_id_same_file_other_spelling": (render(outs=["--out", "o.png", "--depth-out",
                                                           "x.npy", "--id-out", "./x.npy"]),
                                              ["--depth-out", "--id-out"]),
    # --- command line syntax ---
    "render_unknown_flag": (render("random:20", "--bogus"), ["--bogus"]),
    "render_extra_positional": (render("random:20", "extra"), ["extra"]),
    "render_missing_particles": (["render"] + ALL_OUT + SMALL, ["--particles"]),
    "render_missing_out": (["render", "--particles", "random:20"] + SMALL, ["--out"]),
    "render_flag_without_value": (["render", "--particles", "random:20", "--out", "o.png",
                                   "--size"], ["--size"]),
    "render_flag_twice": (render("random:20", "--size", "8x8"), ["--size"]),
    "no_subcommand": ([], ["subcommand"]),
    "top_level_unknown_flag": (["--bogus"], ["--bogus"]),
    "unknown_subcommand": (["frobnicate"], ["frobnicate"]),
    "info_unknown_flag": (["info", "--bogus"], ["--bogus"]),
    "info_unknown_device": (["info", "--device", "banana"], ["--device", "banana"]),
    "info_device_index_out_of_range": (["info", "--device", "5", "--json"], ["--device", "5"]),
}


class BadInputTest(CliTestCase):
    """One test per bad input: exit 2, a message naming the problem, nothing written."""

    has_gpu = None

    def test_device_gpu_when_there_is_none(self):
        if BadInputTest.has_gpu is None:
            p = self.run_tool(["info", "--json"])
            devices = json.loads(p.stdout)["devices"] if p.returncode == 0 else []
            BadInputTest.has_gpu = any(d["type"] != "cpu" and d["usable"] for d in devices)
        if BadInputTest.has_gpu:
            self.skipTest("a usable GPU is present")
        self.assert_bad(render("random:20", "--device", "gpu"), ["--device", "gpu"])


# random:2000000000 is within the generator limit (2^31 - 1) but is 15 times what lavapipe's 2 GiB
# buffers hold; generating it needs 64 GiB of host memory. The address space is capped so that the
# case stays quick and harmless on hosts with that much memory.
ADDRESS_SPACE = {"random_more_than_device_takes": 16 << 30}


def _make_bad_test(name, args, keywords, env=None):
    def test(self):
        self.assert_bad(args, keywords, env, ADDRESS_SPACE.get(name))
    return test


for _name, _case in BAD_CASES.items():
    setattr(BadInputTest, "test_" + _name, _make_bad_test(_name, *_case))


class FailedRunKeepsExistingFilesTest(CliTestCase):
    """A run that fails must not destroy the files its output flags name from an earlier run."""

    def check(self, args, keywords):
        for name in ["o.png", "d.npy"]:
            with open(self.path(name), "wb") as f:
                f.write(b"from an earlier run")
        self.inputs = tree(self.dir)
        self.assert_bad(args, keywords)
        for name in ["o.png", "d.npy"]:
            self.assertTrue(os.path.exists(self.path(name)), name + " was deleted")
            with open(self.path(name), "rb") as f:
                self.assertEqual(f.read(), b"from an earlier run", name + " was changed")

    def test_bad_input_keeps_existing_files(self):
        self.check(render("missing.csv", outs=["--out", "o.png", "--depth-out", "d.npy"]),
                   ["missing.csv"])

    def test_failed_write_keeps_existing_files(self):
        self.check(render("random:20", outs=["--out", "o.png", "--depth-out", "d.npy",
                                             "--id-out", LONG_NPY]), [LONG_NPY])


class GoodRunTest(CliTestCase):
    def test_help(self):
        p = self.run_tool(["--help"])
        self.assertEqual(p.returncode, 0, self.describe(["--help"], p))
        self.assertIn("render", p.stdout)
        self.assertIn("info", p.stdout)
        self.assertEqual(self.new_files(), [])

    def test_render_help(self):
        p = self.run_tool(["render", "--help"])
        self.assertEqual(p.returncode, 0, self.describe(["render", "--help"], p))
        for flag in ["--particles", "--out", "--size", "--camera", "--depth-out", "--id-out",
                     "--json"]:
            self.assertIn(flag, p.stdout)
        self.assertEqual(self.new_files(), [])

    def test_info_help(self):
        p = self.run_tool(["info", "--help"])
        self.assertEqual(p.returncode, 0, self.describe(["info", "--help"], p))
        self.assertIn("--json", p.stdout)

    def test_info_json(self):
        p = self.run_tool(["info", "--json"])
        self.assertEqual(p.returncode, 0, self.describe(["info", "--json"], p))
        out = json.loads(p.stdout)
        self.assertIsInstance(out["devices"], list)
        self.assertGreaterEqual(len(out["devices"]), 1)
        self.assertTrue(any(d.get("usable") is True for d in out["devices"]), p.stdout)
        self.assertIsNotNone(out.get("chosen"), p.stdout)
        self.assertEqual(self.new_files(), [])

    def test_info_text(self):
        p = self.run_tool(["info"])
        self.assertEqual(p.returncode, 0, self.describe(["info"], p))
        self.assertIn("chosen", p.stdout)

    def test_sample_png(self):
        args = ["render", "--particles", "sample", "--out", "img.png", "--size", "64x48"]
        p = self.assert_good(args, ["img.png"])
        self.assertIn("img.png", p.stdout)
        width, height, depth, color_type = png_size(self.path("img.png"))
        self.assertEqual((width, height), (64, 48))
        self.assertEqual(depth, 8)
        self.assertEqual(color_type, 6)  # RGBA

    def test_depth_out(self):
        args = ["render", "--particles", "sample", "--out", "img.png", "--size", "64x48",
                "--depth-out", "depth.npy"]
        self.assert_good(args, ["img.png", "depth.npy"])
        header, offset, data = read_npy(self.path("depth.npy"))
        self.assertEqual(header["descr"], "<f4")
        self.assertEqual(header["fortran_order"], False)
        self.assertEqual(tuple(header["shape"]), (48, 64))
        self.assertEqual(offset % 64, 0, "data should start 64-byte aligned")
        self.assertEqual(len(data) - offset, 48 * 64 * 4)
        values = struct.unpack("<%df" % (48 * 64), data[offset:])
        self.assertTrue(any(math.isfinite(v) and v > 0 for v in values), "no particle hit")
        self.assertEqual(png_size(self.path("img.png"))[:2], (64, 48))

    def test_id_out(self):
        args = ["render", "--particles", "sample", "--out", "img.png", "--size", "64x48",
                "--id-out", "ids.npy"]
        self.assert_good(args, ["img.png", "ids.npy"])
        header, offset, data = read_npy(self.path("ids.npy"))
        self.assertEqual(header["descr"], "<i8")
        self.assertEqual(header["fortran_order"], False)
        self.assertEqual(tuple(header["shape"]), (48, 64))
        self.assertEqual(len(data) - offset, 48 * 64 * 8)
        ids = struct.unpack("<%dq" % (48 * 64), data[offset:])
        self.assertTrue(all(-1 <= i < 40000 for i in ids), "ids outside [-1, 40000)")
        self.assertTrue(any(i >= 0 for i in ids), "no particle visible")
        self.assertTrue(any(i == -1 for i in ids), "no background pixel")

    def test_json(self):
        args = ["render", "--particles", "sample", "--out", "img.png", "--size", "64x48",
                "--json"]
        p = self.assert_good(args, ["img.png"])
        out = json.loads(p.stdout)  # the whole of stdout is one JSON object
        self.assertIsInstance(out, dict)
        for key in ["device", "image", "particles", "timings_ms"]:
            self.assertIn(key, out)
        for key in ["input", "skipped", "culled", "in_view"]:
            self.assertIsInstance(out["particles"][key], int, key)
        for key in ["load", "upload", "render", "resolve", "readback", "encode", "total"]:
            self.assertIn(key, out["timings_ms"])
        self.assertEqual(out["particles"]["input"], 40000)
        self.assertEqual(out["particles"]["skipped"], 0)
        c = out["particles"]
        self.assertEqual(c["culled"] + c["in_view"] + c["skipped"], c["input"])
        self.assertEqual(out["image"]["width"], 64)
        self.assertEqual(out["image"]["height"], 48)

    def test_csv_invalid_rows_are_skipped(self):
        args = ["render", "--particles", "skipped.csv", "--out", "img.png", "--size", "32x24",
                "--json"]
        p = self.assert_good(args, ["img.png"])
        c = json.loads(p.stdout)["particles"]
        self.assertEqual(c["input"], 4)
        self.assertEqual(c["skipped"], 2)
        self.assertEqual(c["culled"] + c["in_view"], 2)

    def test_all_outputs_with_style_flags(self):
        args = ["render", "--particles", "random:50:7", "--out", "o.png", "--size", "24x16",
                "--depth-out", "d.npy", "--id-out", "i.npy", "--shading", "flat",
                "--color-by", "scalar", "--scalar-range", "0,1", "--background", "0,0,0",
                "--color", "255,255,255", "--view", "top",
                "--device", self.env["VKINSITU_DEVICE"]]
        self.assert_good(args, ["o.png", "d.npy", "i.npy"])
        self.assertEqual(png_size(self.path("o.png"))[:2], (24, 16))
        self.assertEqual(tuple(read_npy(self.path("d.npy"))[0]["shape"]), (16, 24))
        self.assertEqual(tuple(read_npy(self.path("i.npy"))[0]["shape"]), (16, 24))

    def test_fast_quality_reports_splats(self):
        args = ["render", "--particles", "random:5000:3", "--out", "o.png", "--size", "32x32",
                "--quality", "fast", "--splat-below", "100", "--json"]
        p = self.assert_good(args, ["o.png"])
        c = json.loads(p.stdout)["particles"]
        self.assertGreater(c["splats"], 0)
        self.assertEqual(c["splats"], c["in_view"])

    def test_graphics_renderer_matches_compute(self):
        base = ["render", "--particles", "random:3000:4", "--size", "40x30", "--id-out"]
        self.assert_good(base + ["c.npy", "--out", "c.png"], ["c.png", "c.npy"])
        self.inputs = tree(self.dir)
        self.assert_good(base + ["g.npy", "--out", "g.png", "--renderer", "graphics"],
                         ["g.png", "g.npy"])
        with open(self.path("c.npy"), "rb") as a, open(self.path("g.npy"), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def test_camera(self):
        args = ["render", "--particles", "lattice:3,3,3", "--out", "o.png", "--size", "16x16",
                "--camera", "eye=3,-3,3:target=0.5,0.5,0.5:up=0,0,1:fov=30"]
        self.assert_good(args, ["o.png"])

    def test_npy_inputs(self):
        for name, n in [("good4.npy", 3), ("good5.npy", 2)]:
            with self.subTest(name=name):
                args = ["render", "--particles", name, "--out", name + ".png", "--size",
                        "16x12", "--json"]
                p = self.run_tool(args)
                self.assertEqual(p.returncode, 0, self.describe(args, p))
                self.assertEqual(json.loads(p.stdout)["particles"]["input"], n)
                self.assertEqual(png_size(self.path(name + ".png"))[:2], (16, 12))

    def test_csv_and_lammps_with_scalar_column(self):
        for name in ["good.csv", "good.dump"]:
            with self.subTest(name=name):
                args = ["render", "--particles", name, "--out", name + ".png", "--size",
                        "16x12", "--scalar-column", "mass", "--color-by", "scalar", "--json"]
                p = self.run_tool(args)
                self.assertEqual(p.returncode, 0, self.describe(args, p))
                self.assertEqual(json.loads(p.stdout)["particles"]["input"], 2)
        self.assertEqual(self.new_files(), ["good.csv.png", "good.dump.png"])

    def test_no_particles(self):
        args = ["render", "--particles", "random:0", "--out", "o.png", "--size", "8x8",
                "--json"]
        p = self.assert_good(args, ["o.png"])
        self.assertEqual(json.loads(p.stdout)["particles"]["input"], 0)

    def test_overwrites_existing_output(self):
        with open(self.path("o.png"), "wb") as f:
            f.write(b"old")
        self.inputs = tree(self.dir)
        args = ["render", "--particles", "random:5", "--out", "o.png", "--size", "8x6"]
        self.assert_good(args, [])
        self.assertEqual(png_size(self.path("o.png"))[:2], (8, 6))


def main():
    global BIN
    argv = sys.argv[1:]
    if argv and not argv[0].startswith("-"):
        BIN = argv.pop(0)
    else:
        BIN = os.environ.get("VKINSITU_BIN")
    if not BIN:
        sys.exit("usage: test_cli.py PATH_TO_VKINSITU [unittest options] "
                 "(or set VKINSITU_BIN)")
    BIN = os.path.abspath(BIN)
    if not os.access(BIN, os.X_OK):
        sys.exit("test_cli.py: %s is not an executable" % BIN)
    unittest.main(argv=[sys.argv[0]] + argv, verbosity=2)


if __name__ == "__main__":
    main()
