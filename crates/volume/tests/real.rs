//! The real segmentation in `../shared/data/real/volumes/`: VMTK's level set of an aorta
//! bifurcation, against the surface and centerline VMTK made of it (skipped out loud where the
//! files are absent).

use lumen_centerline::{extract_tree, Options};
use lumen_mesh::{Diagnosis, Topology};
use lumen_test_fixtures::{mean_offset_in_radii, nearest_on, real_file, SurfaceDistance};
use lumen_volume::{read_volume, surface, ReadOptions, Selection, Side};

#[path = "common/voxelized.rs"]
mod voxelized;
use voxelized::voxelized;

/// VMTK meshed the grid without its direction matrix (`TransformMatrix = -1 0 0 0 -1 0 0 0
/// 1`), so its surface and centerline are ours with x and y negated.
fn negate_xy(p: [f64; 3]) -> [f64; 3] {
    [-p[0], -p[1], p[2]]
}

#[test]
fn vmtk_level_set_meshes_as_vmtks_surface_and_centerline() {
    let (Some(mha), Some(ply), Some(vtp)) = (
        real_file("volumes/vmtk_aorta_levelset.mha"),
        real_file("vmtk_aorta_bifurcation_closed.ply"),
        real_file("reference_centerlines/vmtk_aorta-centerline.vtp"),
    ) else {
        return;
    };
    let volume = read_volume(&mha, &ReadOptions::default()).unwrap();
    let voxel = volume.spacing().into_iter().fold(f64::INFINITY, f64::min);
    let mesh = surface(&volume, &Selection::Iso { value: 0.0, inside: Side::Below }).unwrap();
    let topology = Topology::build(&mesh).unwrap();
    let diagnosis = Diagnosis::of(&mesh, &topology);
    assert!(diagnosis.is_clean(), "{diagnosis:?}");
    assert_eq!(diagnosis.components.len(), 1);

    // Every vertex on VMTK's marching-cubes surface: within half a voxel, a tenth on average
    // (measured: 0.35 and 0.003 of the 0.879 mm voxel; the vertices on grid edges are VMTK's).
    let vmtk = lumen_io::read_mesh(&ply).unwrap();
    let positions: Vec<[f64; 3]> =
        vmtk.positions.iter().map(|p| negate_xy(p.map(f64::from))).collect();
    let wall = SurfaceDistance::new(&positions, &vmtk.triangles);
    let distances: Vec<f64> =
        mesh.positions.iter().map(|p| wall.distance(p.map(f64::from))).collect();
    let max = distances.iter().copied().fold(0.0, f64::max);
    let mean = distances.iter().sum::<f64>() / distances.len() as f64;
    assert!(max <= 0.5 * voxel && mean <= 0.1 * voxel, "max {max}, mean {mean}, voxel {voxel}");

    // Three branches and a junction, near VMTK's centerline away from the junction and from
    // the ends of VMTK's lines (which stop short of the caps): measured 2.2% of its radius
    // on average (the mesh VMTK made of it: 6.1%, crates/cli/tests/real.rs).
    let tree = extract_tree(&mesh, &Options::default()).unwrap();
    assert_eq!((tree.len(), tree.junctions.len()), (3, 1));
    let reference = lumen_io::read_polydata(&vtp).unwrap();
    let radius = &reference.point_array("MaximumInscribedSphereRadius").unwrap().values;
    let lines: Vec<Vec<([f64; 3], f64)>> = reference
        .lines
        .iter()
        .map(|l| {
            l.iter()
                .map(|&i| (negate_xy(reference.points[i as usize]), radius[i as usize]))
                .collect()
        })
        .collect();
    let points = tree.branches.iter().flat_map(|b| b.points.iter().copied());
    let (mean, count) = mean_offset_in_radii(&lines, points, tree.junctions[0].point);
    assert!(count > 20 && mean <= 0.10, "mean {mean} of VMTK's radius over {count} points");
}

/// The GCA intestines voxelized at 1 mm (their inside sampled at the voxel centres): the
/// centerline tree from the volume runs along the mesh's trunk.
///
/// Measured, 94% and 97% of the mesh's trunk lie within half a radius of the volume's tree
/// (92% and 90% before each voxel's side was kept), so 90% is a regression bound. The
/// volume's surface has 20 to 30 times the mesh's triangles, and where loops touch, voxels
/// join their walls (the small intestine's surface has 16 handles at 1 mm): the trunk's
/// dependence on the triangulation is issue 16's.
#[test]
fn voxelized_intestines_follow_the_mesh_centerline() {
    for name in ["gca00090_large_intestine_20k.ply", "gca00090_small_intestine_20k.ply"] {
        let Some(path) = real_file(name) else { continue };
        let mesh = lumen_io::read_mesh(&path).unwrap();
        let tree = extract_tree(&mesh, &Options::default()).unwrap().trunks();
        let trunk = &tree.branches[0];
        let volume = voxelized(&mesh, 1.0);
        let surface = surface(&volume, &Selection::NonZero).unwrap();
        let lines: Vec<Vec<([f64; 3], f64)>> = extract_tree(&surface, &Options::default())
            .unwrap()
            .branches
            .iter()
            .map(|cl| cl.points.iter().copied().zip(cl.radii.iter().copied()).collect())
            .collect();
        // The mesh's trunk, by length, within half its local section radius of the tree.
        let (mut near, mut total) = (0.0, 0.0);
        for i in 1..trunk.len() {
            let (a, b) = (trunk.points[i - 1], trunk.points[i]);
            let p = [0, 1, 2].map(|k| 0.5 * (a[k] + b[k]));
            let len = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
            let (d, _, _) = nearest_on(&lines, p);
            total += len;
            if d <= 0.25 * (trunk.section_radii[i - 1] + trunk.section_radii[i]) {
                near += len;
            }
        }
        assert!(near / total >= 0.9, "{name}: {} of the mesh's trunk followed", near / total);
    }
}
