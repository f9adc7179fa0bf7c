"""Fixtures: lumen-synth meshes written to files, and the `lumen` binary to compare with."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import lumen

ROOT = Path(__file__).resolve().parents[2]


def find_lumen_bin():
    given = os.environ.get("LUMEN_BIN")
    if given:
        return given
    for profile in ("release", "debug"):
        candidate = ROOT / "target" / profile / "lumen"
        if candidate.exists():
            return str(candidate)
    return shutil.which("lumen")


@pytest.fixture(scope="session")
def lumen_bin():
    path = find_lumen_bin()
    if not path or not os.path.exists(path):
        if os.environ.get("LUMEN_BIN"):
            pytest.fail(f"LUMEN_BIN={path} does not exist")
        pytest.skip("no lumen binary (cargo build -p lumen-cli, or set LUMEN_BIN)")
    return path


def run(cli, *args, check=True):
    out = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    if check and out.returncode != 0:
        raise AssertionError(f"lumen {' '.join(map(str, args))}: {out.stderr}")
    return out


def write_ply(path, vertices, faces):
    """A binary little-endian PLY, float32 vertices, as lumen's writers make them."""
    vertices = np.asarray(vertices, dtype="<f4")
    faces = np.asarray(faces, dtype="<u4")
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\nproperty list uchar uint vertex_indices\nend_header\n"
    )
    rows = np.zeros(len(faces), dtype=[("n", "u1"), ("i", "<u4", 3)])
    rows["n"] = 3
    rows["i"] = faces
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(vertices.tobytes())
        f.write(rows.tobytes())


@pytest.fixture(scope="session")
def helix(tmp_path_factory):
    """An irregular CT-like helix of 20k triangles: (vertices, faces, truth, path)."""
    v, f, truth = lumen.synth.helix(triangles=20_000, seed=3)
    path = tmp_path_factory.mktemp("mesh") / "helix.ply"
    write_ply(path, v, f)
    return v, f, truth, path


def read_csv(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
