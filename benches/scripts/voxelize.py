#!/usr/bin/env python3
"""A closed surface as a NIfTI label volume: 1 at the voxel centres inside it, 0 elsewhere.

    benches/scripts/voxelize.py SURFACE.ply OUT.nii.gz SPACING

The grid is axis-aligned, SPACING mm a voxel, two voxels beyond the surface's bounding box,
its sform the surface's own coordinates (lumen reads them back as RAS, unchanged). For the
real intestines of ../shared: the volume's centerline against the mesh's, both scored by
../shared/tools/midline_coverage.py (docs/accuracy.md). Needs numpy, vtk and nibabel.
"""
import sys

import nibabel as nib
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def main(source, out, spacing):
    reader = vtk.vtkPLYReader()
    reader.SetFileName(source)
    reader.Update()
    surface = reader.GetOutput()
    bounds = surface.GetBounds()
    lo = np.array(bounds[0::2]) - 2 * spacing
    hi = np.array(bounds[1::2]) + 2 * spacing
    dims = np.ceil((hi - lo) / spacing).astype(int) + 1
    image = vtk.vtkImageData()
    image.SetSpacing(spacing, spacing, spacing)
    image.SetOrigin(*lo)
    image.SetDimensions(*dims)
    image.AllocateScalars(vtk.VTK_UNSIGNED_CHAR, 1)
    image.GetPointData().GetScalars().Fill(1)
    stencil = vtk.vtkPolyDataToImageStencil()
    stencil.SetInputData(surface)
    stencil.SetOutputOrigin(*lo)
    stencil.SetOutputSpacing(spacing, spacing, spacing)
    stencil.SetOutputWholeExtent(image.GetExtent())
    cut = vtk.vtkImageStencil()
    cut.SetInputData(image)
    cut.SetStencilConnection(stencil.GetOutputPort())
    cut.SetBackgroundValue(0)
    cut.Update()
    scalars = cut.GetOutput().GetPointData().GetScalars()
    labels = vtk_to_numpy(scalars).reshape(dims[::-1]).transpose(2, 1, 0)
    affine = np.diag([spacing, spacing, spacing, 1.0])
    affine[:3, 3] = lo
    volume = nib.Nifti1Image(labels.astype(np.uint8), affine)
    volume.set_sform(affine, 1)
    volume.set_qform(affine, 1)
    nib.save(volume, out)
    print(f"{out}: {dims.tolist()} voxels, {int(labels.sum())} inside")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]))
