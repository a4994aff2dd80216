#!/usr/bin/env python3
"""Sort-last `vkinsitu render` under mpirun (python3 standard library only).

Usage: test_mpi_render.py PATH_TO_VKINSITU [PATH_TO_MPIRUN] [unittest options]
       (mpirun defaults to `mpirun` on PATH; VKINSITU_BIN / MPIEXEC may be set instead)

How runs happen (fresh directories, validation on, timeouts): mpi_harness.py. Faults under mpirun:
test_mpi_faults.py.

What is checked:
  1. Invariant: for P = 1..8 the PNG, --depth-out and --id-out files written under mpirun are
     byte-identical to a single-rank render (no mpirun) of the same scene, for every strategy,
     codecs exact and sparse, every partition and both --combine backends across the cases.
  2. --codec compact (lossy: RGB565 colour, 16-bit depth): against exact, every channel is within
     COMPACT_MAX_CHANNEL_ERROR on at least COMPACT_MIN_CLOSE_FRACTION of the pixels; IDs (which
     travel sparse) are exact; the image and depth are byte-identical across strategies.
  3. --gather none: each rank writes OUT.rows<B>-<E>.png (and depth / id tiles) holding rows
     [B, E); the tiles, in row order, are the single-rank image; ranks with no rows write nothing.
  4. Per-rank inputs (--particles DIR/part_{rank}.csv) give the image of their union.
"""
import json
import os
import re
import shutil
import struct
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpi_harness import (ALL_OUTS, OUT_FILES, MpiTestCase, csv_rows, main,  # noqa: E402
                         render_args, write_csv, write_npy)
from file_formats import parse_npy, parse_png, read_bytes, read_npy, read_png, tree  # noqa: E402

STRATEGIES = ["direct-send", "binary-tree", "binary-swap", "radix-k"]
PARTITIONS = ["slab-x", "slab-y", "slab-z", "interleaved", "random"]
SCENES = [("random:3000:7", "96x64"), ("sample", "80x80")]

# compact carries RGB565: rounding to 5/6 bits and expanding back is off by at most 4 per channel.
# Its 16-bit depth may also reorder two nearly touching particles, so a few pixels can show the
# other particle: at least 99% of the pixels must be within 4 on every channel.
COMPACT_MAX_CHANNEL_ERROR = 4
COMPACT_MIN_CLOSE_FRACTION = 0.99

# ---------------------------------------------------------------------------------------------
# 1. Byte-identical to one rank.


def invariant_cases():
    """(ranks, strategy, codec, partition, combine, (particles, size), style flags, other flags):
    all P x all explicit strategies, auto at some P; the codec alternates, the partition,
    backend and scene rotate so that every strategy meets both codecs, both backends, both
    scenes and every partition, and every partition meets both codecs and both backends.
    invariant_extras() adds explicit radix-k factors, --partition none, id and scalar colours."""
    cases = []
    for ranks in range(1, 9):
        strategies = STRATEGIES + (["auto"] if ranks in (1, 3, 6, 8) else [])
        for j, strategy in enumerate(strategies):
            codec = ("exact", "sparse")[(ranks + j) % 2]
            partition = PARTITIONS[(ranks + 2 * j) % 5]
            combine = ("vulkan", "cpu")[(ranks // 2 + j) % 2]
            scene = SCENES[((ranks + 1) // 2 + j) % 2]
            cases.append((ranks, strategy, codec, partition, combine, scene, (), ()))
    return cases


def invariant_extras():
    return [
        (8, "radix-k", "sparse", "interleaved", "vulkan", SCENES[1], (), ("--radix", "4,2")),
        (6, "radix-k", "exact", "slab-y", "cpu", SCENES[0], (), ("--radix", "3,2")),
        (4, "direct-send", "exact", "none", "vulkan", SCENES[0], (), ()),
        (3, "binary-swap", "sparse", "random", "cpu", SCENES[1],
         ("--color-by", "id", "--view", "top"), ()),
        (5, "binary-tree", "exact", "slab-z", "vulkan", ("scalar.csv", "72x56"),
         ("--scalar-column", "mass", "--color-by", "scalar", "--shading", "flat"), ()),
    ]


class InvariantTest(MpiTestCase):
    def test_case_matrix_covers_everything(self):
        cases = invariant_cases()
        multi = [c for c in cases if c[0] > 1]
        for strategy in STRATEGIES:
            mine = [c for c in multi if c[1] == strategy]
            self.assertEqual({c[2] for c in mine}, {"exact", "sparse"}, strategy)
            self.assertEqual({c[3] for c in mine}, set(PARTITIONS), strategy)
            self.assertEqual({c[4] for c in mine}, {"vulkan", "cpu"}, strategy)
            self.assertEqual({c[5] for c in mine}, set(SCENES), strategy)
        for partition in PARTITIONS:
            mine = [c for c in multi if c[3] == partition]
            self.assertEqual({c[2] for c in mine}, {"exact", "sparse"}, partition)
            self.assertEqual({c[4] for c in mine}, {"vulkan", "cpu"}, partition)
        self.assertEqual({c[0] for c in cases}, set(range(1, 9)))

    def test_every_rank_count_strategy_codec_partition_backend(self):
        write_csv(self.path("scalar.csv"), csv_rows(600, 11))
        references = {}
        checked, failures = 0, []
        for ranks, strategy, codec, partition, combine, (particles, size), style, other in \
                invariant_cases() + invariant_extras():
            spec = self.path(particles) if particles.endswith(".csv") else particles
            key = (spec, size, style)
            if key not in references:
                references[key] = self.reference(spec, size, style)
            ref = references[key]
            flags = list(style) + list(other) + [
                "--strategy", strategy, "--codec", codec, "--partition", partition,
                "--combine", combine, "--json"]
            name = "P=%d %s %s %s %s %s %s %s" % (ranks, strategy, codec, partition, combine,
                                                  particles, size, " ".join(style + other))
            d = tempfile.mkdtemp(dir=self.dir, prefix="case-")
            r = self.mpirun(ranks, render_args(spec, size, ALL_OUTS, flags), cwd=d)
            with self.subTest(case=name):
                self.assert_ok(r, d, OUT_FILES)
                differ = [out for out in OUT_FILES
                          if read_bytes(os.path.join(d, out)) != ref[out]]
                if differ:
                    failures.append("%s: %s differ" % (name, ", ".join(differ)))
                self.assertEqual(differ, [], "differ from the single-rank render" + r.describe())
                j = json.loads(r.stdout)  # rank 0 prints one JSON object, the others nothing
                self.assertEqual(j["composite"]["ranks"], ranks, r.stdout)
                self.assertEqual(j["composite"]["strategy"], strategy, r.stdout)
                # host-mpi is not latency-bound: auto runs radix-k (executor.hpp).
                self.assertEqual(j["composite"]["strategy_run"],
                                 "radix-k" if strategy == "auto" else strategy, r.stdout)
                self.assertEqual(j["composite"]["codec"], codec, r.stdout)
                # --partition none: every rank renders (and counts) every particle.
                copies = ranks if partition == "none" else 1
                self.assertEqual(j["particles"]["input"],
                                 copies * ref["json"]["particles"]["input"], r.stdout)
                self.assertEqual(len(j["composite"]["per_rank"]), ranks, r.stdout)
                checked += 1
            shutil.rmtree(d, ignore_errors=True)
        print("\n  invariant: %d of %d mpirun renders checked byte-identical to one rank "
              "(PNG, depth, ids)" % (checked, len(invariant_cases() + invariant_extras())),
              file=sys.stderr)
        for f in failures:
            print("    NOT IDENTICAL: " + f, file=sys.stderr)

    def test_placement_changes_nothing_in_the_image(self):
        # Schedule rank 0 (which writes the image) lands on another process: same bytes.
        ref = self.reference("random:3000:5", "40x28")
        for ranks, placement, strategy in [(3, "2,0,1", "binary-swap"),
                                           (4, "3,1,0,2", "radix-k")]:
            with self.subTest(ranks=ranks, placement=placement):
                d = tempfile.mkdtemp(dir=self.dir, prefix="case-")
                r = self.mpirun(ranks, render_args("random:3000:5", "40x28", ALL_OUTS,
                                                   ["--strategy", strategy,
                                                    "--placement", placement]), cwd=d)
                self.assert_ok(r, d, OUT_FILES)
                for out in OUT_FILES:
                    self.assertTrue(read_bytes(os.path.join(d, out)) == ref[out],
                                    out + " differs from the single-rank render" + r.describe())

    def test_more_ranks_than_rows(self):
        # A 4x3 image on 7 or 8 ranks (some own no rows): works, same bytes as one rank.
        ref = self.reference("random:300:7", "4x3")
        for ranks, strategy, codec in [(8, "direct-send", "exact"), (7, "radix-k", "sparse")]:
            with self.subTest(ranks=ranks, strategy=strategy, codec=codec):
                d = tempfile.mkdtemp(dir=self.dir, prefix="case-")
                r = self.mpirun(ranks, render_args("random:300:7", "4x3", ALL_OUTS,
                                                   ["--strategy", strategy, "--codec", codec]),
                                cwd=d)
                self.assert_ok(r, d, OUT_FILES)
                for out in OUT_FILES:
                    self.assertTrue(read_bytes(os.path.join(d, out)) == ref[out],
                                    out + " differs from the single-rank render" + r.describe())


# ---------------------------------------------------------------------------------------------
# 2. compact.


class CompactTest(MpiTestCase):
    def test_compact_close_to_exact_and_same_for_every_strategy(self):
        particles, size = "sample", "80x80"
        ref = self.reference(particles, size)
        _, _, channels, ref_rows = parse_png(ref["o.png"])
        outputs = {}
        combines = ["cpu", "vulkan"]
        # The partition stays the same: compact's depth lattice spans the depths the ranks
        # rendered, which depend on who holds which particles (not on the strategy).
        for i, strategy in enumerate(STRATEGIES + ["auto"]):
            d = tempfile.mkdtemp(dir=self.dir, prefix="compact-")
            r = self.mpirun(4, render_args(particles, size, ALL_OUTS,
                                           ["--codec", "compact", "--strategy", strategy,
                                            "--combine", combines[i % 2]]), cwd=d)
            self.assert_ok(r, d, OUT_FILES)
            outputs[strategy] = {n: read_bytes(os.path.join(d, n)) for n in OUT_FILES}
            outputs[strategy]["rows"] = read_png(os.path.join(d, "o.png"))[3]
        first = outputs["direct-send"]
        for strategy, out in outputs.items():
            for name in ["o.png", "d.npy"]:
                self.assertTrue(out[name] == first[name],
                                "compact %s differs between direct-send and %s" % (name, strategy))
            # IDs never travel compact (sparse instead): exact.
            self.assertTrue(out["i.npy"] == ref["i.npy"],
                            "compact run (%s): --id-out differs from the exact render" % strategy)
        pixels = close = 0
        worst = 0
        for got_row, ref_row in zip(first["rows"], ref_rows):
            for x in range(0, len(ref_row), channels):
                diff = max(abs(a - b) for a, b in zip(got_row[x:x + channels],
                                                      ref_row[x:x + channels]))
                worst = max(worst, diff)
                pixels += 1
                close += diff <= COMPACT_MAX_CHANNEL_ERROR
        print("\n  compact vs exact: %d of %d pixels within %d per channel (%.3f%%), "
              "largest difference %d" % (close, pixels, COMPACT_MAX_CHANNEL_ERROR,
                                         100.0 * close / pixels, worst), file=sys.stderr)
        self.assertGreaterEqual(close, COMPACT_MIN_CLOSE_FRACTION * pixels,
                                "compact is further from exact than documented")
        # Depth: quantized to 65535 levels over the scene's depth range; coverage is the same.
        _, ref_depth = parse_npy(ref["d.npy"])
        _, got_depth = parse_npy(first["d.npy"])
        a = struct.unpack("<%df" % (len(ref_depth) // 4), ref_depth)
        b = struct.unpack("<%df" % (len(got_depth) // 4), got_depth)
        finite = [v for v in a if v == v and v not in (float("inf"), float("-inf"))]
        span = max(finite) - min(finite)
        same_coverage = sum((x == float("inf")) == (y == float("inf")) for x, y in zip(a, b))
        self.assertEqual(same_coverage, len(a), "compact changes which pixels are covered")
        near = sum(abs(x - y) <= 2 * span / 65534 + 1e-6 for x, y in zip(a, b)
                   if x != float("inf"))
        self.assertGreaterEqual(near, COMPACT_MIN_CLOSE_FRACTION * len(finite),
                                "compact depth further than 2 levels from exact")


# ---------------------------------------------------------------------------------------------
# 3. --gather none.


class GatherNoneTest(MpiTestCase):
    def check_tiles(self, ranks, particles, size, flags):
        ref = self.reference(particles, size)
        width, height, _, ref_rows = parse_png(ref["o.png"])
        d = tempfile.mkdtemp(dir=self.dir, prefix="tiles-")
        r = self.mpirun(ranks, render_args(particles, size, ALL_OUTS,
                                           ["--gather", "none"] + flags), cwd=d)
        info = r.describe()
        self.assertEqual(r.returncode, 0, "expected exit status 0" + info)
        self.assertNotIn("validation", r.stderr.lower(), info)
        files = tree(d)
        # Tiles are named by the rows they hold, [begin, end): o.rows<begin>-<end>.png.
        tiles = sorted((int(m.group(1)), int(m.group(2)))
                       for m in (re.fullmatch(r"o\.rows(\d+)-(\d+)\.png", f) for f in files) if m)
        writers = ["%d-%d" % t for t in tiles]
        expected = {"%s.rows%d-%d.%s" % (stem, b, e, ext) for b, e in tiles
                    for stem, ext in [("o", "png"), ("d", "npy"), ("i", "npy")]}
        self.assertEqual(sorted(files), sorted(expected),
                         "each writing rank writes exactly its three tiles, nothing else" + info)
        self.assertTrue(writers, "no rank wrote a tile" + info)
        rows, depth, ids = [], b"", b""
        next_row = 0
        for begin, end in tiles:
            self.assertEqual(begin, next_row, "tiles must cover the rows without gaps" + info)
            next_row = end
            w, h, _, tile_rows = read_png(os.path.join(d, "o.rows%d-%d.png" % (begin, end)))
            self.assertEqual(w, width, "tile %d-%d: width" % (begin, end))
            self.assertEqual(h, end - begin, "tile %d-%d: height" % (begin, end))
            rows += tile_rows
            for name, dtype, size_of in [("d", "<f4", 4), ("i", "<i8", 8)]:
                header, data = read_npy(os.path.join(d, "%s.rows%d-%d.npy" % (name, begin, end)))
                self.assertEqual(header["descr"], dtype)
                self.assertEqual(tuple(header["shape"]), (h, width),
                                 "%s.rows%d-%d.npy shape" % (name, begin, end))
                self.assertEqual(len(data), h * width * size_of)
                if name == "d":
                    depth += data
                else:
                    ids += data
        self.assertLessEqual(len(writers), height, "more tiles than rows" + info)
        self.assertEqual(len(rows), height, "tiles hold %d rows, the image %d (writers %s)%s" % (
            len(rows), height, writers, info))
        self.assertTrue(rows == ref_rows, "tiles in row order differ from the single-rank "
                        "image" + info)
        self.assertTrue(depth == parse_npy(ref["d.npy"])[1], "depth tiles differ" + info)
        self.assertTrue(ids == parse_npy(ref["i.npy"])[1], "id tiles differ" + info)
        return writers

    def test_tiles_reproduce_the_image(self):
        for ranks, flags in [
                (4, ["--strategy", "direct-send", "--codec", "exact"]),
                (6, ["--strategy", "radix-k", "--codec", "sparse", "--combine", "cpu",
                     "--partition", "interleaved"]),
                (4, ["--strategy", "binary-swap", "--codec", "sparse", "--partition", "slab-y"]),
                (3, ["--strategy", "binary-tree", "--codec", "exact", "--combine", "cpu"])]:
            with self.subTest(ranks=ranks, flags=" ".join(flags)):
                writers = self.check_tiles(ranks, "random:3000:7", "96x64", flags)
                if "binary-tree" not in flags:
                    self.assertEqual(len(writers), ranks, "every rank owns rows")
                else:
                    self.assertEqual(writers, ["0-64"], "binary-tree: the root owns every row")

    def test_more_ranks_than_rows_write_nothing(self):
        for strategy in ["direct-send", "binary-swap", "radix-k"]:
            with self.subTest(strategy=strategy):
                writers = self.check_tiles(8, "random:300:7", "4x3", ["--strategy", strategy])
                self.assertLessEqual(len(writers), 3)


# ---------------------------------------------------------------------------------------------
# 4. Per-rank inputs.


class PerRankFilesTest(MpiTestCase):
    def check_union(self, parts, flags, extra_ref=()):
        os.mkdir(self.path("in"))
        union = []
        for rank, rows in enumerate(parts):
            write_csv(self.path("in", "part_%d.csv" % rank), rows)
            union += rows  # IDs are numbered rank after rank
        write_csv(self.path("union.csv"), union)
        ref = self.reference(self.path("union.csv"), "64x48", list(extra_ref) + list(flags))
        d = tempfile.mkdtemp(dir=self.dir, prefix="ranks-")
        r = self.mpirun(len(parts), render_args(self.path("in", "part_{rank}.csv"), "64x48",
                                                ALL_OUTS, list(flags) + ["--json"]), cwd=d)
        self.assert_ok(r, d, OUT_FILES)
        for out in OUT_FILES:
            self.assertTrue(read_bytes(os.path.join(d, out)) == ref[out],
                            out + " differs from the single-rank render of the union" +
                            r.describe())
        j = json.loads(r.stdout)
        self.assertEqual(j["particles"]["input"], len(union), r.stdout)
        self.assertEqual([p["input"] for p in j["composite"]["per_rank"]],
                         [len(rows) for rows in parts], r.stdout)

    def test_union_of_rank_files_with_scalar_colours(self):
        # The colour map range must be the union's, not each rank's.
        self.check_union([csv_rows(120, 21), csv_rows(80, 22), csv_rows(150, 23)],
                         ["--strategy", "direct-send", "--codec", "exact", "--scalar-column",
                          "mass", "--color-by", "scalar"])

    def test_union_with_an_empty_rank(self):
        # Rank 1's file has the header and no particles: a rank whose domain is empty.
        self.check_union([csv_rows(150, 31), [], csv_rows(150, 33)],
                         ["--strategy", "binary-swap", "--codec", "sparse", "--combine", "cpu"])

    def test_scalar_colours_with_an_empty_rank(self):
        # As above with scalar colours: the column is in every file (rank 1's has no rows), so
        # colouring by it is well defined for the union.
        self.check_union([csv_rows(150, 41), [], csv_rows(150, 43)],
                         ["--strategy", "radix-k", "--codec", "exact", "--scalar-column", "mass",
                          "--color-by", "scalar"])

    def test_scalar_column_with_an_empty_rank(self):
        # The same with --color-by auto, which picks the scalar when the data have one.
        self.check_union([csv_rows(150, 51), [], csv_rows(150, 53)],
                         ["--strategy", "direct-send", "--codec", "sparse", "--scalar-column",
                          "mass"])

    def test_float32_report_is_the_coarsest_ranks(self):
        # Rank 0's float32 spheres lie near the origin, rank 1's 10^6 away (a step of 1/16,
        # 2.5 times their radius): rank 1 warns, and the JSON reports its rounding.
        os.mkdir(self.path("in"))
        write_npy(self.path("in", "part_0.npy"), [r[:4] for r in csv_rows(50, 61)])
        write_npy(self.path("in", "part_1.npy"),
                  [(1e6 + r[0], 1e6 + r[1], 1e6 + r[2], 0.025) for r in csv_rows(50, 62)])
        d = tempfile.mkdtemp(dir=self.dir, prefix="float32-")
        r = self.mpirun(2, render_args(self.path("in", "part_{rank}.npy"), "32x24",
                                       [("--out", "o.png")], ["--json"]), cwd=d)
        self.assert_ok(r, d, ["o.png"])
        report = json.loads(r.stdout)["float32_input"]
        self.assertEqual(report["position_step"], 0.0625, r.stdout)
        self.assertTrue(report["degraded"], r.stdout)
        self.assertIn("part_1.npy", r.stderr, r.describe())
        self.assertNotIn("part_0.npy", r.stderr, r.describe())


# ---------------------------------------------------------------------------------------------


if __name__ == "__main__":
    main()
