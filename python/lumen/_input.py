"""Every kind of mesh `lumen.extract` takes, as a path or as `(vertices, faces)` arrays.

Duck-typed: nothing here imports trimesh, pyvista or meshio. Arrays are passed as they are
(float32 or float64 vertices, any integer faces, any strides): the native code reads them in
place and converts while copying into lumen's buffers.
"""

from __future__ import annotations

import os
from typing import Any, Tuple, Union

import numpy as np

from .errors import MeshError

Arrays = Tuple[np.ndarray, np.ndarray]


def as_input(mesh: Any) -> Union[str, Arrays]:
    """A path (str) for a file, else `(vertices, faces)` arrays."""
    if isinstance(mesh, (str, os.PathLike)):
        return os.fspath(mesh)
    if isinstance(mesh, (tuple, list)) and len(mesh) == 2:
        return _arrays(mesh[0], mesh[1])
    # pyvista.PolyData: points, and faces as a flat cell array [n, i0, .., in-1, ...].
    if hasattr(mesh, "points") and hasattr(mesh, "faces") and hasattr(mesh, "triangulate"):
        if not getattr(mesh, "is_all_triangles", False):
            mesh = mesh.triangulate()
        faces = np.asarray(mesh.faces)
        if faces.size % 4 or (faces.size and not np.all(faces[::4] == 3)):
            raise MeshError("pyvista mesh: its faces are not all triangles after triangulate()")
        return _arrays(mesh.points, faces.reshape(-1, 4)[:, 1:])
    # meshio.Mesh: points, and cells as blocks of one type each.
    if hasattr(mesh, "points") and hasattr(mesh, "cells"):
        blocks = []
        for block in mesh.cells:
            data = np.asarray(block.data)
            if block.type == "triangle":
                blocks.append(data)
            elif block.type == "quad":
                blocks.append(np.concatenate([data[:, [0, 1, 2]], data[:, [0, 2, 3]]]))
        if not blocks:
            kinds = sorted({b.type for b in mesh.cells})
            raise MeshError(f"meshio mesh: no triangle or quad cells (it has {kinds})")
        faces = blocks[0] if len(blocks) == 1 else np.concatenate(blocks)
        return _arrays(mesh.points, faces)
    # trimesh.Trimesh, and anything else with vertices and faces.
    if hasattr(mesh, "vertices") and hasattr(mesh, "faces"):
        return _arrays(mesh.vertices, mesh.faces)
    raise TypeError(
        "lumen: a mesh is a path, a (vertices, faces) pair, a trimesh.Trimesh, a "
        f"pyvista.PolyData or a meshio.Mesh, not {type(mesh).__name__}"
    )


def _arrays(vertices: Any, faces: Any) -> Arrays:
    # np.asarray is a view, not a copy, for arrays and their subclasses (trimesh's
    # TrackedArray); only other dtypes are converted.
    v = np.asarray(vertices)
    if v.dtype not in (np.float32, np.float64):
        if not np.issubdtype(v.dtype, np.number):
            raise MeshError(f"vertices must be numbers, not {v.dtype}")
        v = v.astype(np.float64)
    f = np.asarray(faces)
    if f.size == 0 and f.ndim == 1:
        f = f.reshape(0, 3)
    if not np.issubdtype(f.dtype, np.integer):
        if np.issubdtype(f.dtype, np.floating) and f.size and np.all(np.mod(f, 1) == 0):
            f = f.astype(np.int64)
        elif f.size:
            raise MeshError(f"faces must be integer vertex indices, not {f.dtype}")
        else:
            f = f.astype(np.int64)
    # The native reader takes aligned data in native byte order (a field of a packed record
    # array is neither): those are copied, everything else is read where it is.
    if not v.dtype.isnative:
        v = v.astype(v.dtype.newbyteorder("="))
    if not f.dtype.isnative:
        f = f.astype(f.dtype.newbyteorder("="))
    return np.require(v, requirements="A"), np.require(f, requirements="A")
