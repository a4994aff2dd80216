"""What the MPI tests of `vkinsitu` share (python3 standard library only): running the tool under a
launcher and alone, the test case base class, writers of input files, and main(), which reads
PATH_TO_VKINSITU [PATH_TO_MPIRUN] [unittest options] (mpirun defaults to `mpirun` on PATH;
VKINSITU_BIN / MPIEXEC may be set instead) and runs the tests of the calling script.

Every run happens in a fresh temporary directory with VKINSITU_VALIDATION=1 and VKINSITU_DEVICE=cpu
unless the caller set it. Open MPI's mpirun gets --oversubscribe (up to 8 ranks on a small host);
as root, OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM)=1 are set unless the caller set them. Every command has
a timeout, so a hang is a failure, not a stuck test.
"""
import json
import os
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
from file_formats import read_bytes, tree  # noqa: E402

BIN = None  # set in main()
MPIRUN = None
MPIRUN_FLAGS = []  # --oversubscribe for Open MPI
TIMEOUT_S = 60
RUNS = {"mpirun": 0, "single": 0}
DURATIONS = []  # (seconds, test id)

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
        """parts: [(ranks, args), ...] -> mpirun -np A vkinsitu ARGS : -np B vkinsitu ARGS ...;
        a part (ranks, args, program) runs another program on its ranks."""
        RUNS["mpirun"] += 1
        command = [MPIRUN] + MPIRUN_FLAGS
        for i, part in enumerate(parts):
            ranks, args, program = part if len(part) == 3 else part + (BIN,)
            command += ([":"] if i else []) + ["-np", str(ranks), program] + list(args)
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


def main():
    """Reads PATH_TO_VKINSITU [PATH_TO_MPIRUN] [unittest options], runs the tests of __main__."""
    global BIN, MPIRUN, MPIRUN_FLAGS
    script = os.path.basename(sys.argv[0])
    argv = sys.argv[1:]
    BIN = argv.pop(0) if argv and not argv[0].startswith("-") else os.environ.get("VKINSITU_BIN")
    # The launcher, if the next argument is one (an executable, not a test name).
    if argv and not argv[0].startswith("-") and shutil.which(argv[0]):
        MPIRUN = argv.pop(0)
    else:
        MPIRUN = os.environ.get("MPIEXEC") or shutil.which("mpirun")
    if not BIN or not MPIRUN:
        sys.exit("usage: %s PATH_TO_VKINSITU [PATH_TO_MPIRUN] [unittest options]" % script)
    BIN = os.path.abspath(BIN)
    if not os.access(BIN, os.X_OK):
        sys.exit("%s: %s is not an executable" % (script, BIN))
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
    print("%s: %d mpirun runs + %d single-rank runs in %.1f s" % (
        script, RUNS["mpirun"], RUNS["single"], time.monotonic() - start), file=sys.stderr)
    sys.exit(0 if program.result.wasSuccessful() else 1)
