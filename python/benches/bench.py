"""The Python package's speed figures, as interleaved medians on one machine.

    python python/benches/bench.py MESH.ply --lumen target/release/lumen --runs 7

- overhead: ``lumen.extract(trimesh_mesh)`` (the mesh already in memory) against the CLI's
  whole process on the same file (``lumen extract MESH -o out.csv``); issue target <= 1.1.
- in place: ``lumen.extract((vertices, faces))`` with float32 vertices and uint32 faces,
  which lumen reads where they are (trimesh's float64 / int64 arrays are converted once).
- threads: two Python threads each extracting the mesh with ``threads=1``, against the same
  two extractions one after the other; target <= 0.65 on two cores.

A mesh to run it on: ``lumen synth colon --triangles 1000000 --seed 1 -o colon1m.ply``.
"""

import argparse
import statistics
import subprocess
import tempfile
import threading
import time

import numpy as np
import trimesh

import lumen


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("mesh")
    p.add_argument("--lumen", default="target/release/lumen")
    p.add_argument("--runs", type=int, default=7)
    a = p.parse_args()
    tm = trimesh.load(a.mesh, process=False)
    print(f"{a.mesh}: {len(tm.vertices)} vertices, {len(tm.faces)} triangles "
          f"({tm.vertices.dtype}, {tm.faces.dtype})")
    out = tempfile.mktemp(suffix=".csv")
    cli = [a.lumen, "extract", a.mesh, "-o", out, "--quiet"]
    # The same centerline both ways.
    subprocess.run(cli, check=True)
    rows = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)
    assert np.allclose(lumen.extract(tm).points, rows[:, :3], rtol=0, atol=1e-9 * np.abs(rows).max())

    native = (np.asarray(tm.vertices, dtype=np.float32), np.asarray(tm.faces, dtype=np.uint32))

    def two_threads():
        ts = [threading.Thread(target=lumen.extract, args=(tm,), kwargs={"threads": 1}) for _ in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    def serial():
        lumen.extract(tm, threads=1)
        lumen.extract(tm, threads=1)

    times = {k: [] for k in ("cli", "python", "native", "serial", "threads")}
    for _ in range(a.runs):
        times["cli"].append(timed(lambda: subprocess.run(cli, check=True)))
        times["python"].append(timed(lambda: lumen.extract(tm)))
        times["native"].append(timed(lambda: lumen.extract(native)))
        times["serial"].append(timed(serial))
        times["threads"].append(timed(two_threads))
    med = {k: statistics.median(v) * 1e3 for k, v in times.items()}
    print(f"| measure ({a.runs} interleaved runs, medians) | ms |")
    print("|---|---|")
    for k, label in (("cli", "CLI whole process"), ("python", "lumen.extract(trimesh)"),
                     ("native", "lumen.extract((float32, uint32)), read in place"),
                     ("serial", "2 extractions one after the other, threads=1"),
                     ("threads", "2 extractions in 2 Python threads, threads=1")):
        print(f"| {label} | {med[k]:.0f} |")
    print(f"| **Python / CLI** | **{med['python'] / med['cli']:.2f}** (target <= 1.1) |")
    print(f"| **in place / CLI** | **{med['native'] / med['cli']:.2f}** |")
    print(f"| **threads / serial** | **{med['threads'] / med['serial']:.2f}** (target <= 0.65) |")


if __name__ == "__main__":
    main()
