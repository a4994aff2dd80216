#!/usr/bin/env python3
"""Bad input of every kind given to the vkinsitu binary: exit status 2, a message naming the
problem, nothing written, and earlier files kept (harness and contract: cli_harness.py)."""

import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import (ALL_OUT, LONG_NPY, LONG_PNG, SMALL, CliTestCase, main,  # noqa: E402
                         render, tree)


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
    "random_more_than_device_takes": (render("random:2000000000"),
                                      ["random:2000000000", "80000000000 bytes", "host memory"]),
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


if __name__ == "__main__":
    main()
