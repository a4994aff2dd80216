#!/usr/bin/env python3
"""Good runs of the vkinsitu binary: help, info, every output and input format, styles, the
graphics renderer and fast quality (harness and contract: cli_harness.py)."""

import json
import math
import os
import random
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_harness import (  # noqa: E402
    CliTestCase, f64, main, npy_bytes, png_size, read_npy, render, tree)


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
        for key in ["large_footprint", "splats", "occluded"]:
            self.assertIsInstance(out["particles"][key], int, key)
        for key in ["screen_binned", "occlusion_culled", "survivors_binned", "shared_tiles",
                    "deferred_shading", "pixels_batched"]:
            self.assertIsInstance(out[key], bool, key)
        self.assertIsNone(out["float32_input"])  # generated particles are float64

    def test_float32_far_from_the_origin_is_reported(self):
        p = self.assert_good(render("far4.npy", "--json", outs=["--out", "o.png"]), ["o.png"])
        r = json.loads(p.stdout)["float32_input"]
        self.assertEqual(r["position_step"], 0.0625)
        self.assertAlmostEqual(r["step_per_radius"], 6.25, places=5)
        self.assertTrue(r["degraded"])
        for word in ["warning", "far4.npy", "float32", "0.0625", "float64"]:
            self.assertIn(word, p.stderr)
        # Without --json the warning is the same.
        p = self.run_tool(render("far4.npy", outs=["--out", "p.png"]))
        self.assertEqual(p.returncode, 0, self.describe([], p))
        self.assertIn("warning", p.stderr)

    def test_float32_near_the_origin_is_not_flagged(self):
        p = self.assert_good(render("good4.npy", "--json", outs=["--out", "o.png"]), ["o.png"])
        r = json.loads(p.stdout)["float32_input"]
        self.assertFalse(r["degraded"])
        self.assertLess(r["step_per_radius"], 1e-5)
        self.assertNotIn("warning", p.stderr)
        p = self.assert_good(render("good5.npy", "--json", outs=["--out", "d.png"]),
                             ["o.png", "d.png"])
        self.assertIsNone(json.loads(p.stdout)["float32_input"])

    def test_float64_far_from_the_origin_renders_the_same(self):
        # The API test of far-from-origin scenes, through the .npy reader and the fitted camera.
        rng = random.Random(11)
        spheres = [(rng.random(), rng.random(), rng.random(), rng.uniform(0.01, 0.04))
                   for _ in range(400)]
        ids = {}
        for offset in [0.0, 1e4, 1e6, 1e8]:
            name = "at%g.npy" % offset
            values = [v for x, y, z, r in spheres for v in (x + offset, y + offset, z, r)]
            with open(self.path(name), "wb") as f:
                f.write(npy_bytes("<f8", (len(spheres), 4), f64(*values)))
            self.inputs = tree(self.dir)
            outs = ["--out", name + ".png", "--id-out", name + ".ids.npy"]
            p = self.assert_good(render(name, "--json", outs=outs, size=["--size", "64x64"]),
                                 [name + ".png", name + ".ids.npy"])
            self.assertIsNone(json.loads(p.stdout)["float32_input"])
            self.assertNotIn("warning", p.stderr)
            _, start, data = read_npy(self.path(name + ".ids.npy"))
            ids[offset] = struct.unpack("<4096q", data[start:])
        self.assertGreater(len(set(ids[0.0])), 100)  # not an empty image: >100 spheres seen
        for offset in [1e4, 1e6, 1e8]:
            differ = sum(a != b for a, b in zip(ids[0.0], ids[offset]))
            self.assertLess(differ / 4096, 0.001, "translated by %g" % offset)

    def test_coincident_particles_are_identical_across_processes(self):
        # The API test renders twice in one process; here two processes, each with its own
        # device and upload, must write the same bytes, and the smallest index wins every tie.
        with open(self.path("same.npy"), "wb") as f:
            f.write(npy_bytes("<f8", (300, 4), f64(*[0.4, 0.5, 0.6, 0.2] * 300)))
        self.inputs = tree(self.dir)
        outputs = {}
        for run in ["a", "b"]:
            names = [run + ".png", run + ".depth.npy", run + ".ids.npy"]
            outs = ["--out", names[0], "--depth-out", names[1], "--id-out", names[2]]
            self.assert_good(render("same.npy", outs=outs, size=["--size", "48x40"]), names)
            self.inputs = tree(self.dir)
            outputs[run] = []
            for name in names:
                with open(self.path(name), "rb") as f:
                    outputs[run].append(f.read())
        self.assertEqual(outputs["a"], outputs["b"])
        _, start, data = read_npy(self.path("a.ids.npy"))
        ids = struct.unpack("<1920q", data[start:])
        self.assertEqual(set(ids), {-1, 0})  # the sphere and the background, nothing else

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
                "--id-out", "i.npy", "--depth-out", "d.npy", "--json"]
        p = self.assert_good(args, ["d.npy", "i.npy", "o.png"])
        self.assertEqual(json.loads(p.stdout)["particles"]["input"], 0)
        # The background image: no particle, infinitely far, in every pixel.
        _, offset, data = read_npy(self.path("i.npy"))
        self.assertEqual(set(struct.unpack("<64q", data[offset:])), {-1})
        _, offset, data = read_npy(self.path("d.npy"))
        self.assertTrue(all(math.isinf(d) and d > 0 for d in struct.unpack("<64f", data[offset:])))

    def test_overwrites_existing_output(self):
        with open(self.path("o.png"), "wb") as f:
            f.write(b"old")
        self.inputs = tree(self.dir)
        args = ["render", "--particles", "random:5", "--out", "o.png", "--size", "8x6"]
        self.assert_good(args, [])
        self.assertEqual(png_size(self.path("o.png"))[:2], (8, 6))


if __name__ == "__main__":
    main()
