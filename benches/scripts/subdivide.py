"""Splits every triangle of a mesh into four at its edges' midpoints, K times: the same surface
at 4^K the triangles, for checking that a centerline does not depend on the triangulation.

Usage: python subdivide.py MESH OUT.ply K
MESH: a legacy ASCII .vtk (POINTS and POLYGONS, as the GCA files are) or a binary PLY of
float32 vertices and triangles. Needs numpy.
"""

import sys

import numpy as np


def read(path):
    if path.endswith(".vtk"):
        tok = open(path).read().split()
        i = tok.index("POINTS")
        n = int(tok[i + 1])
        v = np.array(tok[i + 3 : i + 3 + 3 * n], float).reshape(n, 3)
        i = tok.index("POLYGONS")
        m = int(tok[i + 1])
        f = np.array(tok[i + 3 : i + 3 + 4 * m], int).reshape(m, 4)
        return v, f[:, 1:]
    raw = open(path, "rb").read()
    head = raw[: raw.index(b"end_header\n") + 11]
    lines = head.decode().split("\n")
    nv = int(next(l for l in lines if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in lines if l.startswith("element face")).split()[2])
    v = np.frombuffer(raw, "<f4", 3 * nv, len(head)).reshape(nv, 3).astype(float)
    rec = np.frombuffer(raw, [("n", "u1"), ("i", "<i4", 3)], nf, len(head) + 12 * nv)
    return v, rec["i"].astype(np.int64)


def subdivide(v, f):
    e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    edges, at = np.unique(e, axis=0, return_inverse=True)
    ab, bc, ca = (at.reshape(3, -1) + len(v))
    v = np.concatenate([v, 0.5 * (v[edges[:, 0]] + v[edges[:, 1]])])
    a, b, c = f.T
    f = np.concatenate([np.stack(t, 1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return v, f


def write_ply(path, v, f):
    with open(path, "wb") as out:
        out.write(
            f"ply\nformat binary_little_endian 1.0\nelement vertex {len(v)}\n"
            "property float x\nproperty float y\nproperty float z\n"
            f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n".encode()
        )
        out.write(v.astype("<f4").tobytes())
        rec = np.zeros(len(f), [("n", "u1"), ("i", "<i4", 3)])
        rec["n"], rec["i"] = 3, f
        out.write(rec.tobytes())


if __name__ == "__main__":
    v, f = read(sys.argv[1])
    for _ in range(int(sys.argv[3])):
        v, f = subdivide(v, f)
    write_ply(sys.argv[2], v, f)
