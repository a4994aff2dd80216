"""The harness of the vkinsitu binary's command-line contract tests (python3 standard library
only): input fixtures, file readers, the test base class and main(). The tests are
test_cli.py (good runs) and test_cli_bad_input.py (bad input of every kind).

Usage: test_cli*.py [PATH_TO_VKINSITU] [unittest options]
       (or set VKINSITU_BIN instead of passing the path)

Every test runs the binary in a fresh temporary directory with VKINSITU_VALIDATION=1 (the Khronos
validation layer is on and the tool fails if it reports anything) and VKINSITU_DEVICE=cpu unless the caller set it.

Contract checked for every bad input: exit status 2, a message on stderr naming the flag or file
and the problem, and no output file left behind (neither --out, --depth-out, --id-out nor any
*.tmp-* file). Good runs exit 0 and write well-formed PNG / .npy files.
"""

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
    # float32 10^6 from the origin, where its values lie 1/16 apart: 6 times these radii.
    "far4.npy": npy_bytes("<f4", (2, 4), f32(1e6, 1e6, 1e6, 0.01, 1e6 + 1, 1e6, 1e6, 0.01)),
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


def main():
    global BIN
    argv = sys.argv[1:]
    if argv and not argv[0].startswith("-"):
        BIN = argv.pop(0)
    else:
        BIN = os.environ.get("VKINSITU_BIN")
    if not BIN:
        sys.exit("usage: %s PATH_TO_VKINSITU [unittest options] (or set VKINSITU_BIN)"
                 % os.path.basename(sys.argv[0]))
    BIN = os.path.abspath(BIN)
    if not os.access(BIN, os.X_OK):
        sys.exit("%s: %s is not an executable" % (os.path.basename(sys.argv[0]), BIN))
    unittest.main(argv=[sys.argv[0]] + argv, verbosity=2)
