"""The result of `lumen.extract`: a centerline tree as numpy arrays."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, NamedTuple, Optional, Tuple

import numpy as np

from . import _lumen

#: The per-point arrays, in the order of the CSV's columns.
POINT_ARRAYS = (
    "points",
    "radius",
    "arc_length",
    "section_radius",
    "tangent",
    "branch",
    "parent",
    "curvature",
    "torsion",
    "section_area",
)


class Junction(NamedTuple):
    """Where branch `parent` ends and each of `children` starts."""

    point: Tuple[float, float, float]
    parent: int
    children: List[int]


class Centerline:
    """A centerline tree: one row per point, branch after branch, from inlet to outlets.

    Per point (numpy arrays of length N): ``points`` and ``tangent`` (N, 3), ``radius``
    (the maximum inscribed sphere's), ``section_radius`` (the cross-section's equivalent),
    ``section_area``, ``arc_length`` (from the branch's start), ``curvature``, ``torsion``,
    ``branch`` and ``parent`` (the branch a point's branch leaves from, -1 for a root).

    Per tree: ``branches`` (each branch's ``range`` of point indices), ``junctions``,
    ``length``, ``summary`` (the JSON output's summary as a dict), ``notes`` (what
    `lumen extract` would print on stderr: repairs, handles, pieces).

    >>> import lumen
    >>> v, f, truth = lumen.synth.helix(triangles=20_000)
    >>> cl = lumen.extract((v, f))
    >>> len(cl.branches), cl.points.shape[1]
    (1, 3)
    """

    points: np.ndarray
    radius: np.ndarray
    section_radius: np.ndarray
    section_area: np.ndarray
    arc_length: np.ndarray
    tangent: np.ndarray
    curvature: np.ndarray
    torsion: np.ndarray
    branch: np.ndarray
    parent: np.ndarray

    def __init__(self, native: Dict[str, Any]):
        for name in POINT_ARRAYS:
            setattr(self, name, native[name])
        starts = list(native["starts"])
        self.branches: List[range] = [range(a, b) for a, b in zip(starts, starts[1:])]
        self.branch_parents: List[int] = [
            int(self.parent[r.start]) if len(r) else -1 for r in self.branches
        ]
        self.junctions: List[Junction] = [
            Junction(tuple(p), int(parent), list(children))
            for p, parent, children in native["junctions"]
        ]
        self.method: str = native["method"]
        self.cycles_cut: int = int(native["cycles_cut"])
        self._open_ends: List[bool] = list(native["open_ends"])
        self.summary: Dict[str, Any] = json.loads(native["summary"])
        self.notes: List[str] = list(native.get("notes", []))
        vertices, triangles, frame = native["input"]
        self._input = (int(vertices), int(triangles), frame)

    @property
    def length(self) -> float:
        """The summed length of the branches."""
        return float(self.summary["length"])

    @property
    def frame(self) -> Optional[str]:
        """``"RAS"`` or ``"LPS"`` for a volume's (or a file that names its frame), else None."""
        return self._input[2]

    def __len__(self) -> int:
        return len(self.points)

    def __repr__(self) -> str:
        return (
            f"<lumen.Centerline: {len(self.branches)} branch(es), {len(self)} points, "
            f"length {self.length:.3f}, method {self.method}>"
        )

    def _native(self) -> Dict[str, Any]:
        d: Dict[str, Any] = {name: getattr(self, name) for name in POINT_ARRAYS}
        d["starts"] = [r.start for r in self.branches] + [len(self)]
        d["branch_parents"] = self.branch_parents
        d["junctions"] = [(tuple(j.point), j.parent, list(j.children)) for j in self.junctions]
        d["method"] = self.method
        d["cycles_cut"] = self.cycles_cut
        d["open_ends"] = self._open_ends
        return d

    def save(self, path: "os.PathLike[str] | str") -> None:
        """Writes the centerline in the format its extension names (.csv, .ply, .json,
        .swc, .obj, .vtp, .mrk.json), as `lumen extract -o` does, atomically."""
        vertices, triangles, frame = self._input
        _lumen.write_centerline(os.fspath(path), self._native(), vertices, triangles, frame)

    def to_dict(self) -> Dict[str, Any]:
        """Plain Python data (lists), for JSON: the per-point arrays, ``branches`` as
        ``[start, stop]``, ``junctions``, ``summary``."""
        d: Dict[str, Any] = {name: getattr(self, name).tolist() for name in POINT_ARRAYS}
        d["branches"] = [[r.start, r.stop] for r in self.branches]
        d["junctions"] = [j._asdict() for j in self.junctions]
        d["summary"] = self.summary
        return d

    def to_pyvista(self) -> Any:
        """A ``pyvista.PolyData`` of one line per branch, with the arrays VMTK's centerlines
        carry: point data ``MaximumInscribedSphereRadius``, ``SectionRadius``,
        ``SectionArea``, ``Abscissas``, ``FrenetTangent``, ``Curvature``, ``Torsion``; cell
        data ``CenterlineIds``, ``ParentIds``, ``Length``, ``Tortuosity``."""
        import pyvista

        lines = np.concatenate(
            [np.r_[len(r), np.arange(r.start, r.stop)] for r in self.branches]
            or [np.zeros(0, dtype=np.int64)]
        )
        poly = pyvista.PolyData(self.points.copy(), lines=lines)
        poly.point_data["MaximumInscribedSphereRadius"] = self.radius
        poly.point_data["SectionRadius"] = self.section_radius
        poly.point_data["SectionArea"] = self.section_area
        poly.point_data["Abscissas"] = self.arc_length
        poly.point_data["FrenetTangent"] = self.tangent
        poly.point_data["Curvature"] = self.curvature
        poly.point_data["Torsion"] = self.torsion
        geometry = self.summary["branch_geometry"]
        poly.cell_data["CenterlineIds"] = np.arange(len(self.branches), dtype=np.int64)
        poly.cell_data["ParentIds"] = np.asarray(self.branch_parents, dtype=np.int64)
        poly.cell_data["Length"] = np.asarray([g["length"] for g in geometry])
        poly.cell_data["Tortuosity"] = np.asarray([g["tortuosity"] for g in geometry])
        return poly
