//! A closed surface as a label volume: 1 at the voxel centres inside it, 0 elsewhere, on an
//! axis-aligned grid two voxels beyond the surface's box, in the surface's own coordinates
//! (written as RAS to NIfTI). For checking the volume route against the mesh it came from
//! (docs/accuracy.md):
//!
//!     cargo run --release -p lumen-volume --example voxelize -- SURFACE OUT.nii.gz SPACING

use std::path::Path;

use lumen_volume::write_volume;

#[path = "../tests/common/voxelized.rs"]
mod voxelized;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [surface, out, spacing] = args.as_slice() else {
        return Err("usage: voxelize SURFACE OUT.{nii,nii.gz,nrrd,mha} SPACING".into());
    };
    let spacing: f64 = spacing.parse()?;
    let mesh = lumen_io::read_mesh(Path::new(surface))?;
    let volume = voxelized::voxelized(&mesh, spacing);
    write_volume(Path::new(out), &volume)?;
    let inside = volume.data.raw().iter().filter(|&&l| l == 1).count();
    println!("{out}: {:?} voxels, {inside} inside", volume.dims);
    Ok(())
}
