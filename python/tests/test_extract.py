"""Every input kind gives the CLI's centerline on the same mesh."""

import pickle

import numpy as np
import pytest

import lumen
from conftest import read_csv, run


def same_as_cli(cl, csv, atol=1e-9):
    rows = read_csv(csv)
    assert rows.shape[0] == len(cl)
    scale = np.abs(rows[:, :3]).max()
    np.testing.assert_allclose(cl.points, rows[:, :3], rtol=0, atol=atol * scale)
    np.testing.assert_allclose(cl.radius, rows[:, 3], rtol=0, atol=atol * scale)
    np.testing.assert_array_equal(cl.branch, rows[:, 9])
    np.testing.assert_array_equal(cl.parent, rows[:, 10])


@pytest.fixture(scope="module")
def cli_csv(helix, lumen_bin, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "helix.csv"
    run(lumen_bin, "extract", helix[3], "-o", out, "--quiet")
    return out


def test_path_arrays_and_dtypes_match_the_cli(helix, cli_csv):
    v, f, _, path = helix
    same_as_cli(lumen.extract(path), cli_csv)
    same_as_cli(lumen.extract(str(path)), cli_csv)
    same_as_cli(lumen.extract((v, f)), cli_csv)
    same_as_cli(lumen.extract([v.astype(np.float64), f]), cli_csv)
    # float64 coordinates a rounding away from the file's float32 ones.
    nudged = v.astype(np.float64) * (1 + 1e-12)
    same_as_cli(lumen.extract((nudged, f)), cli_csv)
    for dtype in (np.int32, np.int64, np.uint32, np.uint64):
        same_as_cli(lumen.extract((v, f.astype(dtype))), cli_csv)


def test_non_contiguous_views_are_read_in_place(helix, cli_csv):
    v, f, _, _ = helix
    wide = np.zeros((len(v), 6), dtype=np.float64)
    wide[:, ::2] = v
    strided = wide[:, ::2]
    assert not strided.flags.c_contiguous
    fortran = np.asfortranarray(f.astype(np.int64))
    assert not fortran.flags.c_contiguous
    same_as_cli(lumen.extract((strided, fortran)), cli_csv)
    # Negative strides: the faces in reverse order give the same surface.
    backwards = f[::-1]
    assert backwards.strides[0] < 0
    np.testing.assert_array_equal(
        lumen.extract((v, backwards)).points, lumen.extract((v, backwards.copy())).points
    )
    # A field of a packed record array is misaligned: read through an aligned copy.
    packed = np.zeros(len(f), dtype=[("n", "u1"), ("i", "<u4", 3)])
    packed["i"] = f
    assert not packed["i"].flags.aligned
    same_as_cli(lumen.extract((v, packed["i"])), cli_csv)
    big_endian = v.astype(">f4")
    same_as_cli(lumen.extract((big_endian, f)), cli_csv)


def test_arrays_in_lumens_layout_are_not_copied(helix, cli_csv):
    v, f, _, _ = helix
    assert v.dtype == np.float32 and f.dtype == np.uint32

    def addresses(vertices, faces):
        # Through the same normalisation as lumen.extract.
        return lumen._lumen._mesh_addresses_for_test(*lumen._input.as_input((vertices, faces)))

    def address(a):
        return a.__array_interface__["data"][0]

    assert addresses(v, f) == (address(v), address(f))
    i32 = f.astype(np.int32)
    assert addresses(v, i32) == (address(v), address(i32))
    # Other dtypes and layouts are converted: not the caller's memory.
    i64 = f.astype(np.int64)
    assert addresses(v, i64)[1] != address(i64)
    f64 = v.astype(np.float64)
    assert addresses(f64, f)[0] != address(f64)
    wide = np.zeros((len(v), 6), dtype=np.float32)
    wide[:, ::2] = v
    assert addresses(wide[:, ::2], f)[0] != address(wide)
    # Read in place or converted, the centerline is the CLI's.
    same_as_cli(lumen.extract((v, i32)), cli_csv)
    same_as_cli(lumen.extract((wide[:, ::2], f)), cli_csv)


def test_small_integer_dtypes():
    # A tetrahedron: small enough for every integer dtype.
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=np.float32)
    f = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    for dtype in (np.int8, np.uint8, np.int16, np.uint16, np.int32, np.uint32, np.int64, np.uint64):
        report = lumen.check((v, f.astype(dtype)))
        assert report["summary"]["triangles"] == 4
        assert report["summary"]["clean"], report


def test_trimesh_pyvista_meshio(helix, cli_csv):
    trimesh = pytest.importorskip("trimesh")
    pyvista = pytest.importorskip("pyvista")
    meshio = pytest.importorskip("meshio")
    v, f, _, _ = helix
    tm = trimesh.Trimesh(v.astype(np.float64), f, process=False)
    same_as_cli(lumen.extract(tm), cli_csv)
    cells = np.hstack([np.full((len(f), 1), 3), f]).ravel()
    same_as_cli(lumen.extract(pyvista.PolyData(v, cells)), cli_csv)
    same_as_cli(lumen.extract(meshio.Mesh(v, [("triangle", f)])), cli_csv)


def test_pyvista_quads_are_triangulated():
    pyvista = pytest.importorskip("pyvista")
    around, along, radius, length = 40, 120, 5.0, 60.0
    t = np.linspace(0, 2 * np.pi, around, endpoint=False)
    z = np.linspace(0, length, along)
    points = np.array([[radius * np.cos(a), radius * np.sin(a), h] for h in z for a in t])
    quads = [
        [4, k * around + i, k * around + (i + 1) % around, (k + 1) * around + (i + 1) % around, (k + 1) * around + i]
        for k in range(along - 1)
        for i in range(around)
    ]
    surface = pyvista.PolyData(points, np.array(quads).ravel())
    assert not surface.is_all_triangles
    cl = lumen.extract(surface)
    assert len(cl.branches) == 1
    assert cl.length == pytest.approx(length, rel=0.02)
    assert np.abs(cl.points[:, :2]).max() < 0.02 * radius


def test_volume_file_matches_the_cli(lumen_bin, tmp_path):
    volume = tmp_path / "helix.nii.gz"
    run(lumen_bin, "synth", "helix", "--volume", volume, "--spacing", "1,1,1.2")
    csv = tmp_path / "cli.csv"
    run(lumen_bin, "extract", volume, "-o", csv, "--quiet")
    cl = lumen.extract(volume)
    same_as_cli(cl, csv)
    assert cl.frame == "RAS"
    v, f = lumen.read_mesh(volume)
    assert v.dtype == np.float32 and f.dtype == np.uint32 and f.shape[1] == 3
    assert lumen.check(volume)["summary"]["clean"]


def test_the_centerline_follows_the_truth():
    v, f, truth = lumen.synth.y(triangles=60_000, seed=2)
    cl = lumen.extract((v, f))
    assert len(cl.branches) == 3 and len(cl.junctions) == 1
    assert cl.junctions[0].children == [1, 2]
    true_points = np.concatenate([t.points for t in truth])
    radius = float(truth[0].radius.mean())
    core = [i for r in cl.branches for i in r if 2 * radius < cl.arc_length[i] < cl.arc_length[r.stop - 1] - 2 * radius]
    d = np.linalg.norm(cl.points[core, None, :] - true_points[None, :, :], axis=2).min(axis=1)
    assert d.mean() < 0.05 * radius, d.mean() / radius


def test_options_reach_the_pipeline(helix):
    v, f, _, _ = helix
    plain = lumen.extract((v, f))
    flipped = lumen.extract((v, f), reverse=True)
    np.testing.assert_allclose(flipped.points[0], plain.points[-1], atol=1e-6)
    stepped = lumen.extract((v, f), step=2.0)
    assert np.allclose(np.diff(stepped.arc_length)[:-1], 2.0, rtol=0.01)
    paper = lumen.extract((v, f), method="paper")
    assert paper.method == "paper" and paper.summary["method"] == "paper"
    one = lumen.extract((v, f), threads=1)
    np.testing.assert_array_equal(one.points, plain.points)
    lumen.set_num_threads(1)
    try:
        np.testing.assert_array_equal(lumen.extract((v, f)).points, plain.points)
    finally:
        lumen.set_num_threads(None)
    with pytest.raises(lumen.MeshError, match="method"):
        lumen.extract((v, f), method="vmtk")
    with pytest.raises(lumen.MeshError, match="step"):
        lumen.extract((v, f), step=-1.0)
    with pytest.raises(lumen.MeshError, match="volume"):
        lumen.extract((v, f), label=3)


def test_the_result_saves_pickles_and_converts(helix, cli_csv, tmp_path, lumen_bin):
    cl = lumen.extract(helix[3])
    out = tmp_path / "py.csv"
    cl.save(out)
    assert out.read_bytes() == cli_csv.read_bytes()
    for ext in ("ply", "json", "swc", "obj", "vtp", "mrk.json"):
        py_out, cli_out = tmp_path / f"py.{ext}", tmp_path / f"cli.{ext}"
        cl.save(py_out)
        run(lumen_bin, "extract", helix[3], "-o", cli_out, "--quiet")
        assert py_out.read_bytes() == cli_out.read_bytes(), ext
    back = pickle.loads(pickle.dumps(cl))
    for name in ("points", "radius", "tangent", "curvature", "branch"):
        np.testing.assert_array_equal(getattr(back, name), getattr(cl, name))
    assert back.summary == cl.summary and back.branches == cl.branches
    d = cl.to_dict()
    assert len(d["points"]) == len(cl) and d["branches"] == [[0, len(cl)]]
    pyvista = pytest.importorskip("pyvista")
    poly = cl.to_pyvista()
    assert isinstance(poly, pyvista.PolyData) and poly.n_points == len(cl) and poly.n_lines == 1
    np.testing.assert_array_equal(poly.point_data["MaximumInscribedSphereRadius"], cl.radius)
    assert list(poly.cell_data["CenterlineIds"]) == [0]
    assert poly.cell_data["Length"][0] == pytest.approx(cl.length)
