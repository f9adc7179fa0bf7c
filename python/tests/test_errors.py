"""Bad input raises MeshError naming what and where; nothing crashes the interpreter."""

import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import lumen


def test_a_face_out_of_range_names_the_face(helix):
    v, f, _, _ = helix
    bad = f.copy()
    bad[123, 2] = len(v) + 7
    with pytest.raises(lumen.MeshError, match=r"face 123 refers to vertex \d+") as e:
        lumen.extract((v, bad))
    assert isinstance(e.value, ValueError) and isinstance(e.value, lumen.LumenError)
    negative = f.astype(np.int64)
    negative[45, 0] = -1
    with pytest.raises(lumen.MeshError, match="face 45 refers to vertex -1"):
        lumen.extract((v, negative))
    # int32 faces are read in place, and checked there.
    with pytest.raises(lumen.MeshError, match="face 45 refers to vertex -1"):
        lumen.extract((v, negative.astype(np.int32)))


def test_bad_arrays_and_files(helix, tmp_path):
    v, f, _, _ = helix
    nan = v.copy()
    nan[9, 1] = np.nan
    with pytest.raises(lumen.MeshError, match="vertex 9"):
        lumen.extract((nan, f))
    with pytest.raises(lumen.MeshError, match="shape"):
        lumen.extract((v[:, :2], f))
    with pytest.raises(lumen.MeshError, match="integer"):
        lumen.extract((v, f + 0.5))
    with pytest.raises(lumen.MeshError, match="No such file"):
        lumen.extract(tmp_path / "missing.ply")
    broken = tmp_path / "broken.ply"
    broken.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n0 0\n")
    with pytest.raises(lumen.MeshError, match="broken.ply|line|property"):
        lumen.extract(broken)
    with pytest.raises(TypeError):
        lumen.extract(42)


def test_a_panic_is_a_lumen_error_not_a_crash():
    with pytest.raises(lumen.LumenError, match="bug in lumen") as e:
        lumen._lumen._panic_for_test()
    assert not isinstance(e.value, lumen.MeshError)


def test_hostile_inputs_never_crash_the_interpreter(tmp_path):
    # In a child process, so that a crash fails this test instead of ending the run.
    script = textwrap.dedent(
        f"""
        import numpy as np, lumen
        rng = np.random.default_rng(7)
        for i in range(300):
            n = int(rng.integers(0, 40))
            v = rng.normal(size=(n, 3)) * 10.0 ** rng.integers(-3, 30)
            f = rng.integers(-3, n + 3, size=(int(rng.integers(0, 60)), 3))
            if i % 7 == 0:
                v[rng.integers(0, max(n, 1)) % max(n, 1):] = np.inf
            try:
                lumen.extract((v, f))
            except lumen.MeshError:
                pass
            data = rng.integers(0, 256, size=int(rng.integers(0, 400)), dtype=np.uint8).tobytes()
            for ext, head in (("ply", b"ply\\nformat binary_little_endian 1.0\\n"), ("stl", b""),
                              ("obj", b"v 0 0 0\\n"), ("vtk", b"# vtk DataFile Version 3.0\\n"),
                              ("nii", b""), ("nrrd", b"NRRD0004\\n"), ("mha", b"ObjectType = Image\\n")):
                p = r"{tmp_path}" + f"/x{{i}}.{{ext}}"
                open(p, "wb").write(head + data)
                try:
                    lumen.extract(p)
                except lumen.MeshError:
                    pass
        print("survived")
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert out.returncode == 0 and "survived" in out.stdout, out.stderr[-2000:]


def test_voxels_meeting_at_corners_only_are_refused_naming_their_box(tmp_path):
    mask = np.zeros((4, 4, 4), np.uint8)
    mask[1, 1, 1] = mask[2, 2, 2] = 1
    header = b"ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\n"
    path = tmp_path / "corners.mha"
    path.write_bytes(header + b"ElementDataFile = LOCAL\n" + mask.tobytes())
    with pytest.raises(lumen.MeshError, match=r"from voxel \[1, 1, 1\] to \[2, 2, 2\]\) share a face"):
        lumen.extract(str(path))


def test_importing_lumen_imports_no_mesh_library():
    code = "import sys, lumen; print([m for m in ('trimesh', 'pyvista', 'meshio', 'vtk', 'dask', 'ray') if m in sys.modules])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_gil_is_released_while_lumen_works():
    v, f, _ = lumen.synth.colon(triangles=300_000, seed=1)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())

    counter = threading.Thread(target=count)
    counter.start()
    try:
        start = time.perf_counter()
        lumen.extract((v, f), threads=1)
        end = time.perf_counter()
    finally:
        done.set()
        counter.join()
    # With the GIL held for the whole extraction the counter would stall; released, it
    # ticks throughout (the interpreter hands it the GIL every 5 ms at most).
    during = [t for t in ticks if start < t < end]
    gaps = np.diff([start, *during, end])
    assert len(during) > 1000 and gaps.max() < 0.5 * (end - start), (len(during), gaps.max(), end - start)


def test_faces_written_during_a_call_never_crash_the_interpreter():
    # Another thread rewrites the faces lumen reads in place (the GIL is released while it
    # works): a result, a MeshError or a LumenError, never a crash. In a child process.
    script = textwrap.dedent(
        """
        import threading, numpy as np, lumen
        v, f, _ = lumen.synth.helix(triangles=20_000, seed=3)
        f = np.ascontiguousarray(f, dtype=np.uint32)
        done = threading.Event()
        def scribble():
            rng = np.random.default_rng(1)
            while not done.is_set():
                # Now and then past the last vertex, as a bug in the writer would.
                f[rng.integers(len(f)), rng.integers(3)] = rng.integers(len(v) + 50)
        t = threading.Thread(target=scribble)
        t.start()
        outcomes = {}
        try:
            for _ in range(40):
                try:
                    lumen.extract((v, f), threads=1)
                    kind = "result"
                except lumen.LumenError as e:
                    kind = type(e).__name__
                outcomes[kind] = outcomes.get(kind, 0) + 1
        finally:
            done.set()
            t.join()
        print("survived", outcomes)
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert out.returncode == 0 and "survived" in out.stdout, out.stderr[-2000:]
