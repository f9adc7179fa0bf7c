#!/usr/bin/env python3
"""How closely centerlines of one organ at other densities follow each other.

    benches/scripts/trunk_agreement.py REFERENCE.csv OTHER.csv [OTHER.csv ...]

For each OTHER (say the trunk of the same surface with its triangles subdivided), prints the
fraction of its points within a quarter of their section radius of REFERENCE's polyline, and
the same the other way round, with the largest distance in radii. The lines' first and last
points (openings, far ends: no section radius) are left out. Needs numpy.
"""
import csv
import sys

import numpy as np


def read(path):
    rows = list(csv.DictReader(open(path)))
    points = np.array([[float(r[c]) for c in "xyz"] for r in rows])
    radii = np.array([float(r["section_radius"]) for r in rows])
    return points[1:-1], radii[1:-1], points


def distances(points, line):
    a, b = line[:-1], line[1:]
    d = b - a
    length2 = np.maximum((d * d).sum(1), 1e-30)
    out = np.empty(len(points))
    for i, p in enumerate(points):
        t = np.clip(((p - a) * d).sum(1) / length2, 0.0, 1.0)
        out[i] = np.linalg.norm(a + t[:, None] * d - p, axis=1).min()
    return out


def main(reference, others):
    ref_points, ref_radii, ref_line = read(reference)
    for other in others:
        points, radii, line = read(other)
        there = distances(points, ref_line) / radii
        back = distances(ref_points, line) / ref_radii
        print(
            "%s: within r/4 %.3f (max %.2f r), the reference within r/4 of it %.3f (max %.2f r)"
            % (other, (there <= 0.25).mean(), there.max(), (back <= 0.25).mean(), back.max())
        )


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
