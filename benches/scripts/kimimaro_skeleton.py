"""Times kimimaro's skeleton of a label volume, for `lumen bench --volume --kimimaro PYTHON`.

Usage: python kimimaro_skeleton.py MASK.nii[.gz] LABEL
Prints one JSON line: seconds to load the mask, to skeletonize it, and the skeleton's size.
Parameters are kimimaro's README ones with lengths in millimetres (the voxel spacing is the
anisotropy): scale 1.5, const 10 mm, one process.
"""

import json
import sys
import time

t0 = time.perf_counter()
import kimimaro  # noqa: E402
import nibabel  # noqa: E402
import numpy as np  # noqa: E402

path, label = sys.argv[1], int(sys.argv[2])
image = nibabel.load(path)
labels = np.asarray(image.dataobj, dtype=np.uint8)
spacing = tuple(float(s) for s in image.header.get_zooms()[:3])
t1 = time.perf_counter()
skeletons = kimimaro.skeletonize(
    labels,
    teasar_params={"scale": 1.5, "const": 10.0},
    object_ids=[label],
    dust_threshold=1000,
    anisotropy=spacing,
    fix_branching=True,
    fix_borders=True,
    progress=False,
    parallel=1,
)
t2 = time.perf_counter()
vertices = sum(len(s.vertices) for s in skeletons.values())
print(json.dumps({"load_s": t1 - t0, "skeletonize_s": t2 - t1, "vertices": vertices}))
