"""`vkinsitu demo --backend cuda` smoke test: the CUDA DEM writes the zero-copy buffers the in situ
API allocated, and every visualized step becomes a decodable, non-blank PNG (steps 0, 50, ...,
200: five frames); the table reports the float32 rounding of those buffers. With MPIEXEC, the
same run on 3 ranks sharing the GPU (each stepping its slab, halos through the host) must give
those frames byte for byte: the CUDA DEM's trajectories do not depend on the rank count
(tests/dem/test_dem_mpi_cuda.cpp) and neither does compositing. Exits 77 (ctest: skipped) when
the build or the machine has no CUDA device.

usage: test_demo_cuda.py VKINSITU [MPIEXEC]
"""

import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from file_formats import read_png  # noqa: E402

SKIP = 77


def run_demo(launcher, vkinsitu, out):
    """The demo's exit status and output (status None: it ran out of time); frames in `out`."""
    args = launcher + [vkinsitu, "demo", "--backend", "cuda", "--particles", "20000", "--steps",
                       "200", "--every", "50", "--size", "256x256", "--no-video", "--out", out]
    try:
        return subprocess.run(args, capture_output=True, text=True, timeout=280)
    except subprocess.TimeoutExpired as e:
        return subprocess.CompletedProcess(args, None, e.stdout or "", e.stderr or "")


def check_frames(out):
    """None when the five frames are there, decode and are not blank; else why not."""
    frames = sorted(f for f in os.listdir(out) if f.endswith(".png"))
    expected = ["frame_%06d.png" % s for s in range(0, 201, 50)]
    if frames != expected:
        return "frames %s, expected %s" % (frames, expected)
    for name in frames:
        width, height, channels, rows = read_png(os.path.join(out, name))
        pixels = [row[x:x + channels] for row in rows for x in range(0, len(row), channels)]
        background = pixels[0]  # a corner: the bed view leaves margins
        covered = sum(1 for p in pixels if p != background)
        if covered < 0.05 * width * height:
            return "%s is (nearly) blank: %d of %d pixels differ from the background" % (
                name, covered, width * height)
    return None


def main():
    vkinsitu = sys.argv[1]
    launchers = [("1 rank", [])]
    if len(sys.argv) > 2:
        launchers.append(("3 ranks", [sys.argv[2], "--oversubscribe", "-np", "3"]))
    with tempfile.TemporaryDirectory() as work:
        outs = []
        for name, launcher in launchers:
            out = os.path.join(work, str(len(outs)))
            r = run_demo(launcher, vkinsitu, out)
            if r.returncode != 0 and "--backend cuda: not available" in r.stderr:
                print("[  SKIPPED ] " + r.stderr.strip())
                return SKIP
            if r.returncode is None:
                print("%s: the demo ran past 280 s" % name)
                return 1
            if r.returncode != 0:
                print("%s: demo failed (exit %d)\nstdout:\n%s\nstderr:\n%s" % (
                    name, r.returncode, r.stdout, r.stderr))
                return 1
            if "float32 positions: rounded to steps of" not in r.stdout:
                print("%s: the table does not report the float32 rounding\n%s" % (name, r.stdout))
                return 1
            # The DEM's box sits at the origin, its spheres far larger than float32's step there.
            if "not degraded (within 1%)" not in r.stdout:
                print("%s: the float32 rounding is not judged harmless\n%s" % (name, r.stdout))
                return 1
            problem = check_frames(out)
            if problem:
                print("%s: %s" % (name, problem))
                return 1
            outs.append(out)
        for frame in sorted(os.listdir(outs[0])):
            for (name, _), out in zip(launchers[1:], outs[1:]):
                with open(os.path.join(outs[0], frame), "rb") as a, \
                        open(os.path.join(out, frame), "rb") as b:
                    if a.read() != b.read():
                        print("%s: %s differs from one rank's" % (name, frame))
                        return 1
    print("ok: %s, non-blank frames%s" % (", ".join(n for n, _ in launchers),
                                          ", identical" if len(launchers) > 1 else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
