//! A closed surface as a label volume: 1 at the voxel centres inside it, 0 elsewhere, on an
//! axis-aligned grid two voxels beyond the surface's box, in the surface's own coordinates
//! (written as RAS to NIfTI). For checking the volume route against the mesh it came from
//! (docs/accuracy.md):
//!
//!     cargo run --release -p lumen-volume --example voxelize -- SURFACE OUT.nii.gz SPACING

use std::path::Path;

use lumen_test_fixtures::{grid_matrix, voxelize_surface};
use lumen_volume::{write_volume, Frame, Volume, VoxelData};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [surface, out, spacing] = args.as_slice() else {
        return Err("usage: voxelize SURFACE OUT.{nii,nii.gz,nrrd,mha} SPACING".into());
    };
    let spacing: f64 = spacing.parse()?;
    let mesh = lumen_io::read_mesh(Path::new(surface))?;
    let positions: Vec<[f64; 3]> = mesh.positions.iter().map(|p| p.map(f64::from)).collect();
    let (dims, origin, labels) = voxelize_surface(&positions, &mesh.triangles, spacing);
    let inside = labels.iter().filter(|&&l| l == 1).count();
    let volume = Volume {
        dims,
        index_to_world: grid_matrix(origin, spacing),
        frame: Frame::Ras,
        data: VoxelData::from_u8(labels),
        segments: Vec::new(),
    };
    write_volume(Path::new(out), &volume)?;
    println!("{out}: {dims:?} voxels, {inside} inside");
    Ok(())
}
