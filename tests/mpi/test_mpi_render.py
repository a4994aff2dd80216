#!/usr/bin/env python3
"""Sort-last `vkinsitu render` under mpirun (python3 standard library only).

Usage: test_mpi_render.py PATH_TO_VKINSITU [PATH_TO_MPIRUN] [unittest options]
       (mpirun defaults to `mpirun` on PATH; VKINSITU_BIN / MPIEXEC may be set instead)

Every run happens in a fresh temporary directory with VKINSITU_VALIDATION=1 and VKINSITU_DEVICE=cpu
unless the caller set it. Open MPI's mpirun gets --oversubscribe (up to 8 ranks on a small host);
as root, OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM)=1 are set unless the caller set them. Every command has
a timeout, so a hang is a failure, not a stuck test.

What is checked:
  1. Invariant: for P = 1..8 the PNG, --depth-out and --id-out files written under mpirun are
     byte-identical to a single-rank render (no mpirun) of the same scene, for every strategy,
     codecs exact and sparse, every partition and both --combine backends across the cases.
  2. --codec compact (lossy: RGB565 colour, 16-bit depth): against exact, every channel is within
     COMPACT_MAX_CHANNEL_ERROR on at least COMPACT_MIN_CLOSE_FRACTION of the pixels; IDs (which
     travel sparse) are exact; the image and depth are byte-identical across strategies.
  3. --gather none: each rank writes OUT.rows<B>-<E>.png (and depth / id tiles) holding rows
     [B, E); the tiles, in row order, are the single-rank image; ranks with no rows write nothing.
  4. Faults: a rank's missing or malformed per-rank file, ranks that disagree on the frame
     (MPMD), bad flag values, impossible --radix: non-zero exit (2, as without mpirun), a message
     naming the rank / flag / value, no output file; more ranks than rows works.
  5. Per-rank inputs (--particles DIR/part_{rank}.csv) give the image of their union.
"""

import json
import os
import re
import random
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from file_formats import parse_npy, parse_png, read_bytes, read_npy, read_png, tree  # noqa: E402

BIN = None  # set in main()
MPIRUN = None
MPIRUN_FLAGS = []  # --oversubscribe for Open MPI
TIMEOUT_S = 60
RUNS = {"mpirun": 0, "single": 0}
DURATIONS = []  # (seconds, test id)

STRATEGIES = ["direct-send", "binary-tree", "binary-swap", "radix-k"]
PARTITIONS = ["slab-x", "slab-y", "slab-z", "interleaved", "random"]
SCENES = [("random:3000:7", "96x64"), ("sample", "80x80")]

# compact carries RGB565: rounding to 5/6 bits and expanding back is off by at most 4 per channel.
# Its 16-bit depth may also reorder two nearly touching particles, so a few pixels can show the
# other particle: at least 99% of the pixels must be within 4 on every channel.
COMPACT_MAX_CHANNEL_ERROR = 4
COMPACT_MIN_CLOSE_FRACTION = 0.99

# ---------------------------------------------------------------------------------------------
# File formats.


def write_csv(path, rows, scalar=True):
    with open(path, "w") as f:
        f.write("x,y,z,radius,mass\n" if scalar else "x,y,z,radius\n")
        for row in rows:
            f.write(",".join("%.6g" % v for v in (row if scalar else row[:4])) + "\n")


def write_npy(path, rows):
    columns = len(rows[0])
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': (%d, %d), }" % (len(rows),
                                                                              columns)
    header += " " * ((64 - (10 + len(header) + 1) % 64) % 64) + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode("latin1"))
        for row in rows:
            f.write(struct.pack("<%df" % columns, *row))


def csv_rows(count, seed):
    rng = random.Random(seed)
    return [(rng.random(), rng.random(), rng.random(), rng.uniform(0.02, 0.06),
             rng.uniform(0.0, 10.0)) for _ in range(count)]


# ---------------------------------------------------------------------------------------------
# Running the tool.


def base_env():
    env = dict(os.environ)
    env["VKINSITU_VALIDATION"] = "1"
    env.setdefault("VKINSITU_DEVICE", "cpu")  # a GPU host sets gpu
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def single_env():
    """The environment of a plain (one-rank) run: nothing that makes the tool think it is an MPI
    rank, even when this script itself runs under a launcher."""
    env = base_env()
    for name in list(env):
        if name.startswith(("OMPI_COMM_WORLD", "PMI_", "PMIX_")) or name == "MPI_LOCALNRANKS":
            del env[name]
    return env


class Result:
    def __init__(self, command, returncode, stdout, stderr, seconds):
        self.command, self.returncode = command, returncode
        self.stdout, self.stderr, self.seconds = stdout, stderr, seconds

    def describe(self):
        shown = " ".join(repr(a) if (not a or " " in a) else a for a in self.command)
        return "\ncommand: %s\nexit: %s\nstdout: %s\nstderr: %s" % (
            shown, self.returncode, self.stdout.strip()[-2000:], self.stderr.strip()[-3000:])


def run_command(command, cwd, env):
    start = time.monotonic()
    # A session of its own, so that on a timeout mpirun and every rank it started can be killed.
    p = subprocess.Popen(command, cwd=cwd, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        stdout, stderr = p.communicate(timeout=TIMEOUT_S)
        return Result(command, p.returncode, stdout, stderr, time.monotonic() - start)
    except subprocess.TimeoutExpired:
        for sig in (signal.SIGTERM, signal.SIGKILL):
            try:
                os.killpg(p.pid, sig)
            except ProcessLookupError:
                pass
            try:
                stdout, stderr = p.communicate(timeout=5)
                break
            except subprocess.TimeoutExpired:
                stdout, stderr = "", ""
        return Result(command, "TIMEOUT after %d s" % TIMEOUT_S, stdout or "", stderr or "",
                      time.monotonic() - start)


def render_args(particles, size, outs, extra=()):
    args = ["render", "--particles", particles, "--size", size]
    for flag, name in outs:
        args += [flag, name]
    return args + list(extra)


ALL_OUTS = [("--out", "o.png"), ("--depth-out", "d.npy"), ("--id-out", "i.npy")]
OUT_FILES = ["o.png", "d.npy", "i.npy"]


class MpiTestCase(unittest.TestCase):
    maxDiff = None

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="vkinsitu-mpi-")
        self.env = base_env()
        self.started = time.monotonic()

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)
        DURATIONS.append((time.monotonic() - self.started, self.id().split(".", 1)[1]))

    def path(self, *names):
        return os.path.join(self.dir, *names)

    def single(self, args, cwd=None):
        RUNS["single"] += 1
        return run_command([BIN] + list(args), cwd or self.dir, single_env())

    def mpirun(self, ranks, args, cwd=None):
        RUNS["mpirun"] += 1
        return run_command([MPIRUN] + MPIRUN_FLAGS + ["-np", str(ranks), BIN] + list(args),
                           cwd or self.dir, self.env)

    def mpmd(self, parts, cwd=None):
        """parts: [(ranks, args), ...] -> mpirun -np A vkinsitu ARGS : -np B vkinsitu ARGS ..."""
        RUNS["mpirun"] += 1
        command = [MPIRUN] + MPIRUN_FLAGS
        for i, (ranks, args) in enumerate(parts):
            command += ([":"] if i else []) + ["-np", str(ranks), BIN] + list(args)
        return run_command(command, cwd or self.dir, self.env)

    def assert_ok(self, result, directory, expected_files):
        info = result.describe()
        self.assertEqual(result.returncode, 0, "expected exit status 0" + info)
        self.assertNotIn("validation", result.stderr.lower(), "validation messages" + info)
        self.assertEqual(sorted(tree(directory)), sorted(expected_files),
                         "unexpected set of files in %s" % directory + info)

    def reference(self, particles, size, extra=(), cwd=None):
        """Single-rank render with all three outputs: {name: bytes} plus 'json'."""
        d = tempfile.mkdtemp(dir=cwd or self.dir, prefix="ref-")
        r = self.single(render_args(particles, size, ALL_OUTS, list(extra) + ["--json"]), cwd=d)
        self.assert_ok(r, d, OUT_FILES)
        out = {name: read_bytes(os.path.join(d, name)) for name in OUT_FILES}
        out["json"] = json.loads(r.stdout)
        shutil.rmtree(d)
        return out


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
# 4. Faults.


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
        r = run_command([MPIRUN] + MPIRUN_FLAGS + ["-np", "1", BIN] +
                        render_args("random:200:3", "32x32", ALL_OUTS) +
                        [":", "-np", "1", "sh", "-c", "exit 3"], self.dir, self.env)
        RUNS["mpirun"] += 1
        self.assert_fails(r, [])


# ---------------------------------------------------------------------------------------------
# 5. Per-rank inputs.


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


# ---------------------------------------------------------------------------------------------


def main():
    global BIN, MPIRUN, MPIRUN_FLAGS
    argv = sys.argv[1:]
    BIN = argv.pop(0) if argv and not argv[0].startswith("-") else os.environ.get("VKINSITU_BIN")
    # The launcher, if the next argument is one (an executable, not a test name).
    if argv and not argv[0].startswith("-") and shutil.which(argv[0]):
        MPIRUN = argv.pop(0)
    else:
        MPIRUN = os.environ.get("MPIEXEC") or shutil.which("mpirun")
    if not BIN or not MPIRUN:
        sys.exit("usage: test_mpi_render.py PATH_TO_VKINSITU [PATH_TO_MPIRUN] "
                 "[unittest options]")
    BIN = os.path.abspath(BIN)
    if not os.access(BIN, os.X_OK):
        sys.exit("test_mpi_render.py: %s is not an executable" % BIN)
    if os.sep in MPIRUN:
        MPIRUN = os.path.abspath(MPIRUN)
    version = subprocess.run([MPIRUN, "--version"], capture_output=True, text=True,
                             timeout=TIMEOUT_S)
    if any(name in (version.stdout + version.stderr).lower() for name in ("open mpi", "openrte")):
        MPIRUN_FLAGS = ["--oversubscribe"]
    start = time.monotonic()
    program = unittest.main(argv=[sys.argv[0]] + argv, verbosity=2, exit=False)
    for seconds, name in sorted(DURATIONS, reverse=True):
        print("  %6.1f s  %s" % (seconds, name), file=sys.stderr)
    print("test_mpi_render: %d mpirun runs + %d single-rank runs in %.1f s" % (
        RUNS["mpirun"], RUNS["single"], time.monotonic() - start), file=sys.stderr)
    sys.exit(0 if program.result.wasSuccessful() else 1)


if __name__ == "__main__":
    main()
