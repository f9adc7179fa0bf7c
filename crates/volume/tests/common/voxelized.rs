//! A closed surface as a label volume: 1 at the voxel centres inside it, 0 elsewhere, on
//! [`voxelize_surface`]'s axis-aligned grid, in the surface's own coordinates (RAS). Shared by
//! `tests/real.rs` and `examples/voxelize.rs`, each including this file by path.

use lumen_mesh::Mesh;
use lumen_test_fixtures::{grid_matrix, voxelize_surface};
use lumen_volume::{Frame, Volume, VoxelData};

pub fn voxelized(mesh: &Mesh, spacing: f64) -> Volume {
    let positions: Vec<[f64; 3]> = mesh.positions.iter().map(|p| p.map(f64::from)).collect();
    let (dims, origin, labels) = voxelize_surface(&positions, &mesh.triangles, spacing);
    Volume {
        dims,
        index_to_world: grid_matrix(origin, spacing),
        frame: Frame::Ras,
        data: VoxelData::from_u8(labels),
        segments: Vec::new(),
    }
}
