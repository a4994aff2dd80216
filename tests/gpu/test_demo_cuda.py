"""`vkinsitu demo --backend cuda` smoke test: the CUDA DEM writes the zero-copy buffers the in situ
API allocated, and every visualized step becomes a decodable, non-blank PNG (steps 0, 50, ...,
200: five frames). Exits 77 (ctest: skipped) when the build or the machine has no CUDA device.

usage: test_demo_cuda.py VKINSITU
"""

import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from file_formats import read_png  # noqa: E402

SKIP = 77


def main():
    vkinsitu = sys.argv[1]
    with tempfile.TemporaryDirectory() as out:
        args = [vkinsitu, "demo", "--backend", "cuda", "--particles", "20000", "--steps", "200",
                "--every", "50", "--size", "256x256", "--no-video", "--out", out]
        r = subprocess.run(args, capture_output=True, text=True, timeout=280)
        if r.returncode != 0 and "--backend cuda: not available" in r.stderr:
            print("[  SKIPPED ] " + r.stderr.strip())
            return SKIP
        if r.returncode != 0:
            print("demo failed (exit %d)\nstdout:\n%s\nstderr:\n%s" % (r.returncode, r.stdout,
                                                                       r.stderr))
            return 1
        frames = sorted(f for f in os.listdir(out) if f.endswith(".png"))
        expected = ["frame_%06d.png" % s for s in range(0, 201, 50)]
        if frames != expected:
            print("frames %s, expected %s" % (frames, expected))
            return 1
        for name in frames:
            width, height, channels, rows = read_png(os.path.join(out, name))
            pixels = [row[x:x + channels] for row in rows for x in range(0, len(row), channels)]
            background = pixels[0]  # a corner: the bed view leaves margins
            covered = sum(1 for p in pixels if p != background)
            if covered < 0.05 * width * height:
                print("%s is (nearly) blank: %d of %d pixels differ from the background" %
                      (name, covered, width * height))
                return 1
    print("ok: %d non-blank frames" % len(frames))
    return 0


if __name__ == "__main__":
    sys.exit(main())
