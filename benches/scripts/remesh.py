"""Remeshes a surface isotropically at about FACTOR times its triangles (pymeshlab's explicit
isotropic remeshing, 6 iterations, vertices kept within a quarter of the old mean edge of
the surface): the same anatomy in another triangulation, not a subdivision of this one, as
a surface from another pipeline would be. For checking that a centerline does not follow
the triangulation.

Usage: python remesh.py MESH.ply OUT.ply FACTOR
(a .vtk first through `subdivide.py MESH.vtk MESH.ply 0`). Needs numpy, pymeshlab.
"""

import sys

import numpy as np
import pymeshlab

src, out, factor = sys.argv[1], sys.argv[2], float(sys.argv[3])
ms = pymeshlab.MeshSet()
ms.load_new_mesh(src)
m = ms.current_mesh()
v, t = m.vertex_matrix(), m.face_matrix()
edge = np.linalg.norm(v[t[:, [1, 2, 0]]] - v[t], axis=2).mean()
ms.meshing_isotropic_explicit_remeshing(
    iterations=6,
    targetlen=pymeshlab.PureValue(edge / np.sqrt(factor)),
    featuredeg=180,
    checksurfdist=True,
    maxsurfdist=pymeshlab.PureValue(edge / 4),
)
ms.save_current_mesh(out, binary=True, save_vertex_normal=False, save_vertex_color=False,
                     save_face_color=False)
print(out, ms.current_mesh().vertex_number(), ms.current_mesh().face_number())
