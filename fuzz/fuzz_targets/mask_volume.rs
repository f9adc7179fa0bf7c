//! What the `mask` fuzz target builds from its input and checks of it, shared with the test
//! that replays its committed findings (`crates/volume/tests/hostile.rs`): any mask (labels,
//! or float values at a level, on a grid turned, flipped and stretched) gives a surface
//! `lumen check` finds clean, closed and outward, or an error; smoothing keeps it manifold
//! and finite; its centerline, if any, stays finite and in its box.

use lumen_centerline::{extract_with_topology, Options};
use lumen_mesh::{Diagnosis, Topology};
use lumen_test_fixtures::enclosed_volume;
use lumen_volume::{smooth, surface, Frame, Selection, Side, Smoothing, Volume, VoxelData};

/// Builds the volume of `data` and checks its surface and centerline.
pub fn check(data: &[u8]) {
    let Some((volume, selection)) = volume_from(data) else { return };
    let Ok(mesh) = surface(&volume, &selection) else { return };
    let topology = Topology::build(&mesh).expect("the surface's indices are its own");
    let d = Diagnosis::of(&mesh, &topology);
    assert!(d.is_clean(), "{d:?}");
    assert!(topology.boundary_loops().is_empty(), "a surface with an opening");
    assert!(enclosed_volume(&mesh.positions, &mesh.triangles) > 0.0, "inward normals");
    if let Ok(smoothed) = smooth(&mesh, &Smoothing::default()) {
        let t = Topology::build(&smoothed).expect("same faces");
        let d = Diagnosis::of(&smoothed, &t);
        assert!(d.non_manifold_edges.is_empty() && d.flipped_edges.is_empty(), "{d:?}");
        assert!(smoothed.positions.iter().flatten().all(|c| c.is_finite()));
    }
    let Some((lo, hi)) = mesh.bounding_box() else { return };
    let Ok(cl) = extract_with_topology(&mesh, &topology, &Options::default()) else { return };
    for (i, p) in cl.points.iter().enumerate() {
        for k in 0..3 {
            let slack = 1e-3 * (1.0 + (hi[k] - lo[k]) as f64);
            assert!(p[k].is_finite() && p[k] >= lo[k] as f64 - slack, "point {i}");
            assert!(p[k] <= hi[k] as f64 + slack, "point {i} outside the box");
        }
    }
}

/// A grid of 1 to 8 voxels a side (three bytes), turned, flipped and stretched (nine bytes of
/// matrix), holding labels 0-3 (two bits a voxel; the label meshed from a byte) or, with the
/// first byte odd, float values in eighths from -1 to 1 meshed at a level that can equal them.
pub fn volume_from(data: &[u8]) -> Option<(Volume, Selection)> {
    let (head, rest) = data.split_at_checked(13)?;
    let dims = [0, 1, 2].map(|a| 1 + usize::from(head[1 + a] % 8));
    // Each axis a column: a diagonal of 1 to 2.5 and one off-diagonal quarter from -0.75 to
    // 0.75, so that the determinant (the diagonal's product, at least 1, plus the
    // off-diagonals' product, at most 0.42 across) is never 0.
    let m = |b: u8| f64::from(b % 7) - 3.0;
    let mut cols = [[0.0; 3]; 3];
    for (a, col) in cols.iter_mut().enumerate() {
        for (r, c) in col.iter_mut().enumerate() {
            *c = if a == r { 1.0 + f64::from(head[4 + 3 * a + r] % 4) * 0.5 } else { 0.0 };
        }
        // An off-diagonal term and a flip from the same bytes.
        col[(a + 1) % 3] = m(head[4 + 3 * a + (a + 1) % 3]) * 0.25;
        if head[4 + 3 * a + (a + 2) % 3] % 2 == 1 {
            col.iter_mut().for_each(|c| *c = -*c);
        }
    }
    let index_to_world = [0, 1, 2].map(|r| [cols[0][r], cols[1][r], cols[2][r], 0.0]);
    let n: usize = dims.iter().product();
    let value = |i: usize| rest.get(i / 4).map_or(0, |b| (b >> (2 * (i % 4))) & 3);
    let (data, selection) = if head[0] % 2 == 0 {
        let labels: Vec<u8> = (0..n).map(value).collect();
        let selection = match head[0] / 2 % 4 {
            0 => Selection::NonZero,
            l => Selection::Label { value: u64::from(l), layer: 0 },
        };
        (VoxelData::from_u8(labels), selection)
    } else {
        let values: Vec<f32> =
            (0..n).map(|i| rest.get(i).map_or(1.0, |&b| f32::from(b % 17) / 8.0 - 1.0)).collect();
        let inside = if head[0] / 2 % 2 == 0 { Side::Below } else { Side::Above };
        let level = f64::from(head[0] / 4 % 17) / 8.0 - 1.0;
        (VoxelData::from_f32(&values), Selection::Iso { value: level, inside })
    };
    let volume = Volume { dims, index_to_world, frame: Frame::Ras, data, segments: Vec::new() };
    Some((volume, selection))
}
