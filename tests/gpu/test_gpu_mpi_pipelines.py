#!/usr/bin/env python3
"""`--pipeline ggg|gcg|gcc` under mpirun on the GPU (python3 standard library only).

Usage: test_gpu_mpi_pipelines.py PATH_TO_VKINSITU PATH_TO_MPIRUN

With a CUDA device (found by `vkinsitu info --json`), checks that:
  1. for P = 1..8 ranks sharing the GPU, every pipeline (gcc, gcg, ggg over cuda-ipc) writes a
     PNG and an ID array byte-identical to the single-rank render (no mpirun);
  2. ggg over nccl with one rank gives the same bytes, and nccl for two ranks that share the GPU
     is refused on every rank (exit 2, a message naming the ranks), never a hang;
  3. ggg over cuda-aware-mpi either gives the same bytes or, where MPI is not CUDA-aware, is
     refused with exit 2 and a message saying so.
Without one: gcc still matches the single-rank render for P = 1..4, --pipeline ggg and gcg exit
2 with a clear message (with and without mpirun), and the script exits 77 (ctest: skipped).
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
TIMEOUT_S = 120
SCENE = ["--particles", "random:20000:11", "--size", "160x96", "--color-by", "id"]
failures = []


def env(gpu):
    e = dict(os.environ)
    e["VKINSITU_VALIDATION"] = "1"
    e["VKINSITU_DEVICE"] = "gpu" if gpu else "cpu"
    e.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    e.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return e


def single_env(gpu):
    e = env(gpu)
    for name in list(e):
        if name.startswith(("OMPI_COMM_WORLD", "PMI_", "PMIX_")) or name == "MPI_LOCALNRANKS":
            del e[name]
    return e


def run(command, cwd, environment):
    try:
        p = subprocess.run(command, cwd=cwd, env=environment, capture_output=True, text=True,
                           timeout=TIMEOUT_S)
        return p.returncode, p.stdout + p.stderr
    except subprocess.TimeoutExpired as e:
        return "timeout", str(e.stdout) + str(e.stderr)


def outputs(directory):
    with open(os.path.join(directory, "o.png"), "rb") as a, \
            open(os.path.join(directory, "i.npy"), "rb") as b:
        return a.read(), b.read()


def check(condition, what, detail=""):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)
        print(detail[-3000:])


def render(vkinsitu, mpirun, work, name, ranks, extra, gpu):
    d = os.path.join(work, name)
    os.makedirs(d)
    args = [vkinsitu, "render"] + SCENE + ["--out", "o.png", "--id-out", "i.npy"] + extra
    if ranks is None:
        rc, log = run(args, d, single_env(gpu))
    else:
        rc, log = run([mpirun, "--oversubscribe", "-np", str(ranks)] + args, d, env(gpu))
    return rc, log, d


def cuda_present(vkinsitu):
    e = single_env(False)
    del e["VKINSITU_DEVICE"]  # info lists CUDA devices whatever Vulkan device is there
    rc, log = run([vkinsitu, "info", "--json"], None, e)
    try:
        return rc == 0 and len(json.loads(log[log.index("{"):log.rindex("}") + 1])
                               .get("cuda", {}).get("devices", [])) > 0
    except ValueError:
        return False


def main():
    vkinsitu, mpirun = sys.argv[1], sys.argv[2]
    gpu = cuda_present(vkinsitu)
    work = tempfile.mkdtemp(prefix="vkinsitu-gpu-mpi-")
    try:
        rc, log, d = render(vkinsitu, mpirun, work, "single", None, [], gpu)
        check(rc == 0, "single-rank reference render", log)
        if rc != 0:
            return 1
        reference = outputs(d)

        def same_as_reference(name, ranks, extra):
            rc, log, d = render(vkinsitu, mpirun, work, name, ranks, extra, gpu)
            check(rc == 0 and outputs(d) == reference,
                  "%s: P=%d byte-identical to one rank" % (" ".join(extra), ranks), log)

        if not gpu:
            for ranks in range(1, 5):
                same_as_reference("gcc%d" % ranks, ranks, ["--pipeline", "gcc"])
            for p in ["ggg", "gcg"]:
                for ranks in [None, 2]:
                    rc, log, _ = render(vkinsitu, mpirun, work, "%s-%s" % (p, ranks), ranks,
                                        ["--pipeline", p], gpu)
                    check(rc == 2 and "combines with CUDA" in log,
                          "--pipeline %s without a CUDA device exits 2 (%s)" %
                          (p, "one rank" if ranks is None else "mpirun"), log)
            print("SKIPPED: no CUDA device, so the GPU pipelines were not run")
            return SKIP if not failures else 1

        for ranks in range(1, 9):
            for pipeline in [["--pipeline", "gcc"], ["--pipeline", "gcg"],
                             ["--pipeline", "ggg", "--transport", "cuda-ipc"]]:
                same_as_reference("%s-%d" % (pipeline[1], ranks), ranks, pipeline)
        same_as_reference("nccl1", 1, ["--pipeline", "ggg", "--transport", "nccl"])
        rc, log, _ = render(vkinsitu, mpirun, work, "nccl2", 2,
                            ["--pipeline", "ggg", "--transport", "nccl"], gpu)
        check(rc == 2 and "share GPU" in log and "ranks 0 1" in log,
              "nccl for two ranks on one GPU is refused on every rank", log)
        rc, log, d = render(vkinsitu, mpirun, work, "cam", 2,
                            ["--pipeline", "ggg", "--transport", "cuda-aware-mpi"], gpu)
        if rc == 0:
            check(outputs(d) == reference, "cuda-aware-mpi: P=2 byte-identical to one rank", log)
        else:
            check(rc == 2 and "not CUDA-aware" in log,
                  "cuda-aware-mpi without a CUDA-aware MPI is refused on every rank", log)
        return 1 if failures else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
