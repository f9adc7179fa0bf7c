"""lumen-synth's tubes with their true centerlines, as `lumen synth` makes them.

>>> from lumen import synth
>>> v, f, truth = synth.y(triangles=40_000)
>>> len(truth), truth[1].parent
(3, 0)
"""

from __future__ import annotations

from typing import List, NamedTuple, Tuple

import numpy as np

from . import _lumen


class Truth(NamedTuple):
    """One branch's true centerline: its points (n, 3), radii (n,) and parent branch (-1
    for the root)."""

    points: np.ndarray
    radius: np.ndarray
    parent: int

    @property
    def length(self) -> float:
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())


Synth = Tuple[np.ndarray, np.ndarray, List[Truth]]


def _made(kind: str, triangles: int, seed: int, closed: bool = False) -> Synth:
    v, f, truth = _lumen.synth(kind, int(triangles), int(seed), closed)
    return v, f, [Truth(np.asarray(p), np.asarray(r), int(b)) for p, r, b in truth]


def helix(triangles: int = 100_000, seed: int = 1) -> Synth:
    """The paper's helix (a = 25, b = 12), an irregular CT-like mesh: ``(vertices, faces,
    truth)``."""
    return _made("helix", triangles, seed)


def colon(triangles: int = 100_000, seed: int = 1, closed: bool = False) -> Synth:
    """A colon-like tube with haustral folds, open or closed (capped)."""
    return _made("colon", triangles, seed, closed)


def y(triangles: int = 100_000, seed: int = 1, closed: bool = False) -> Synth:
    """A Y bifurcation: the trunk and two children."""
    return _made("y", triangles, seed, closed)
