"""lumen: centerlines of tubular anatomy (colons, vessels, airways) from surface meshes and
CT segmentation volumes.

>>> import lumen
>>> v, f, truth = lumen.synth.helix(triangles=20_000)
>>> cl = lumen.extract((v, f))
>>> round(cl.length / truth[0].length, 2)
1.0

`extract` takes a path (.ply, .stl, .obj, .vtk, .vtp, also .gz; volumes .nii, .nii.gz,
.nrrd, .nhdr, .mha, .mhd), a ``(vertices, faces)`` pair of arrays, a ``trimesh.Trimesh``, a
``pyvista.PolyData`` or a ``meshio.Mesh``. Importing lumen imports none of those packages.
Bad input raises `MeshError` (also a ``ValueError``) with the message `lumen extract` prints.
The GIL is released while lumen works.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _lumen, distributed, synth
from ._input import as_input
from .centerline import Centerline, Junction
from .cohort import process_file
from .errors import LumenError, MeshError

__version__: str = _lumen.__version__
__all__ = [
    "Centerline",
    "Junction",
    "LumenError",
    "MeshError",
    "check",
    "extract",
    "process_file",
    "read_mesh",
    "set_num_threads",
    "synth",
]

Inlet = Union[int, Sequence[float], None]


def extract(
    mesh: Any,
    *,
    method: str = "planar",
    inlet: Inlet = None,
    reverse: bool = False,
    trunk: bool = False,
    largest: bool = False,
    chain: bool = False,
    step: Optional[float] = None,
    repair: bool = False,
    weld_tolerance: Optional[float] = None,
    label: Union[int, str, None] = None,
    iso: Optional[float] = None,
    inside: str = "below",
    frame: Optional[str] = None,
    smooth: bool = False,
    max_volume_gib: float = 4.0,
    threads: Optional[int] = None,
) -> Centerline:
    """The centerline of `mesh`, as `lumen extract` gives it; every option is the flag of
    the same name.

    - ``method``: ``"planar"`` (lumen's planar cuts) or ``"paper"`` (3D-MCE as published).
    - ``inlet``: a boundary loop number (as `lumen info` lists them) or a point (x, y, z):
      the end nearest it. ``reverse`` swaps inlet and outlet.
    - ``trunk``: only the path from the inlet to the farthest opening (or, with none, the
      farthest end). ``largest``: of a mesh in several pieces, only the largest; ``chain``:
      the pieces joined end to end.
    - ``step``: resample at this arc length. ``repair``: weld (``weld_tolerance``), drop
      degenerate and duplicated faces and tiny pieces first.
    - Volumes: ``label`` (a number, a .seg.nrrd segment or a TotalSegmentator class),
      ``iso`` and ``inside`` ("below" or "above") for a float volume, ``frame`` ("ras" or
      "lps"), ``smooth``, ``max_volume_gib``.
    - ``threads``: threads for this call (default: `set_num_threads`, else one per core).

    >>> import lumen
    >>> v, f, _ = lumen.synth.colon(triangles=30_000)
    >>> lumen.extract((v, f), step=1.0).arc_length[:3].round(3).tolist()
    [0.0, 1.0, 2.0]
    """
    options = _options(locals())
    source = as_input(mesh)
    if isinstance(source, str):
        native = _lumen.extract_path(source, options)
    else:
        native = _lumen.extract_arrays(source[0], source[1], options)
    return Centerline(native)


def read_mesh(
    path: "os.PathLike[str] | str",
    *,
    label: Union[int, str, None] = None,
    iso: Optional[float] = None,
    inside: str = "below",
    frame: Optional[str] = None,
    smooth: bool = False,
    max_volume_gib: float = 4.0,
) -> Tuple[np.ndarray, np.ndarray]:
    """A mesh file's ``(vertices, faces)``, float32 (n, 3) and uint32 (m, 3); a volume file
    is meshed as `extract` would mesh it."""
    v, f, _frame = _lumen.read_mesh(os.fspath(path), _options(locals()))
    return v, f


def check(mesh: Any, **volume_options: Any) -> Dict[str, Any]:
    """What `lumen check --json` reports of a mesh: ``problems`` (each with ``count`` and
    ``at``, the elements at fault), ``components``, ``summary`` (``clean``, ...)."""
    source = as_input(mesh)
    if isinstance(source, str):
        return json.loads(_lumen.check_path(source, _options(volume_options)))
    return json.loads(_lumen.check_arrays(source[0], source[1]))


def set_num_threads(threads: Optional[int]) -> None:
    """Threads for later calls that do not pass ``threads=`` (None: one per core)."""
    _lumen.set_num_threads(threads)


def _options(given: Dict[str, Any]) -> Dict[str, Any]:
    options = {k: v for k, v in given.items() if k != "mesh" and k != "path"}
    inlet = options.get("inlet")
    if inlet is not None and not isinstance(inlet, (int, np.integer)):
        options["inlet"] = [float(c) for c in inlet]
    label = options.get("label")
    if label is not None:
        options["label"] = str(label)
    return options
