#!/usr/bin/env python3
"""Which points and segments of a centerline leave its surface.

    benches/scripts/segments_inside.py SURFACE CENTERLINE.csv

Inside is judged by the generalized winding number of the surface's triangles (Jacobson et
al. 2013), which stays near 1 inside an open tube away from its openings, so it needs no
watertight mesh and no consistent orientation beyond the majority's; each opening is closed
by a lid (a fan from its vertices' mean), so that near an opening it is as firm as away from
one, and a segment through an opening leaves. Each segment within a branch is sampled at 0.1,
0.2, ..., 0.9 of its length. The line's first and last points lie on an opening or on the
wall, so they are listed but not judged. Prints one JSON object. Needs
numpy and meshio (reads what meshio reads; for a legacy VTK POLYDATA file, convert it first,
e.g. with subdivide.py K=0).
"""
import csv
import json
import sys

import meshio
import numpy as np


def winding_numbers(vertices, faces, queries):
    a0, b0, c0 = (vertices[faces[:, k]] for k in range(3))
    out = np.empty(len(queries))
    for i, q in enumerate(queries):
        a, b, c = a0 - q, b0 - q, c0 - q
        la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
        num = np.einsum("ij,ij->i", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("ij,ij->i", a, b) * lc
               + np.einsum("ij,ij->i", b, c) * la + np.einsum("ij,ij->i", c, a) * lb)
        out[i] = np.arctan2(num, den).sum() / (2 * np.pi)
    return out


def lids(vertices, faces):
    """A fan across each opening from its vertices' mean, wound as the faces beside it are:
    with them an open tube has an inside, so a point or segment beside or through an opening
    is judged as firmly as one away from it. Each directed edge that no face runs the other
    way round is on an opening; following them edge to edge gives the loops."""
    edges = {(int(a), int(b)) for f in faces for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    nxt = {}
    for a, b in edges:
        if (b, a) not in edges:
            nxt.setdefault(b, a)  # the lid runs each boundary edge the other way
    verts, tris = [], []
    while nxt:
        start, at = nxt.popitem()
        loop = [start]
        while at != start and at is not None:
            loop.append(at)
            at = nxt.pop(at, None)
        if len(loop) < 3:
            continue
        centre = len(vertices) + len(verts)
        verts.append(vertices[loop].mean(axis=0))
        tris += [[loop[k], loop[(k + 1) % len(loop)], centre] for k in range(len(loop))]
    if not tris:
        return vertices, faces
    return np.vstack([vertices, verts]), np.vstack([faces, np.array(tris)])


def main(surface, centerline):
    mesh = meshio.read(surface)
    vertices = mesh.points.astype(float)
    faces = np.concatenate([c.data for c in mesh.cells if c.type == "triangle"])
    vertices, faces = lids(vertices, faces)
    rows = list(csv.DictReader(open(centerline)))
    points = np.array([[float(r[c]) for c in "xyz"] for r in rows])
    branch = np.array([int(r.get("branch") or 0) for r in rows])
    w = winding_numbers(vertices, faces, points)
    sign = 1.0 if np.median(w) >= 0 else -1.0  # an inward-facing surface winds -1
    inner = np.arange(1, len(points) - 1)
    outside = [int(i) for i in inner if sign * w[i] <= 0.5]
    segments = [i for i in range(len(points) - 1) if branch[i] == branch[i + 1]]
    t = np.linspace(0.1, 0.9, 9)[:, None]
    samples = np.concatenate([points[i] + t * (points[i + 1] - points[i]) for i in segments])
    inside = (sign * winding_numbers(vertices, faces, samples) > 0.5).reshape(len(segments), 9)
    leaving = [
        {"segment": i, "length": round(float(np.linalg.norm(points[i + 1] - points[i])), 2)}
        for i, ok in zip(segments, inside) if not ok.all()
    ]
    print(json.dumps({
        "points": len(points), "inner_points_outside": outside,
        "segments": len(segments), "segments_leaving": leaving,
    }))


if __name__ == "__main__":
    main(*sys.argv[1:3])
