//! Writing a volume: the format chosen by extension, the file written atomically.
//!
//! - `.nii` / `.nii.gz`: NIfTI-1, RAS, the matrix as the sform (code 1, scanner) and its
//!   nearest rotation as the qform (code 1); the scaling, if any, as scl_slope/scl_inter.
//! - `.nrrd` (so `.seg.nrrd`): gzip encoding, `space` the volume's frame, space directions
//!   and origin, and the segments as Slicer's key-value pairs.
//! - `.mha`: zlib-compressed, LPS, ElementSpacing, TransformMatrix and Offset.
//!
//! Values are written in the volume's own type and byte order, straight from its bytes;
//! NRRD and MetaImage have no scaling, so a scaled volume goes to them as `f64`.

mod metaimage;
mod nifti;
mod nrrd;

use std::io::{self, Write};
use std::path::Path;

use crate::{Endian, Frame, ScalarType, Volume, VolumeError, VoxelData};

/// Writes `volume` to `path`, the format chosen by extension (`.nii`, `.nii.gz`, `.nrrd`,
/// `.mha`, any case). Only one value per voxel is written.
pub fn write_volume(path: &Path, volume: &Volume) -> Result<(), VolumeError> {
    let name =
        path.file_name().map(|n| n.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    let cannot =
        |reason: &str| VolumeError::CannotWrite { path: path.into(), reason: reason.into() };
    if volume.data.components() != 1 {
        return Err(cannot("only volumes of one value per voxel are written"));
    }
    if name.ends_with(".nhdr") || name.ends_with(".mhd") {
        return Err(cannot("detached headers are not written; use .nrrd or .mha"));
    }
    let result = if name.ends_with(".nii") || name.ends_with(".nii.gz") {
        nifti::check(volume).map_err(|r| cannot(&r))?;
        let gzip = name.ends_with(".gz");
        lumen_io::write_atomic(path, |w| nifti::write(w, volume, gzip))
    } else if name.ends_with(".nrrd") {
        lumen_io::write_atomic(path, |w| nrrd::write(w, volume))
    } else if name.ends_with(".mha") {
        lumen_io::write_atomic(path, |w| metaimage::write(w, volume))
    } else {
        return Err(VolumeError::UnknownFormat { path: path.into() });
    };
    result.map_err(VolumeError::Write)
}

/// The volume's matrix in `frame` (RAS and LPS differ by the sign of rows x and y).
fn matrix_in(volume: &Volume, frame: Frame) -> [[f64; 4]; 3] {
    let mut m = volume.index_to_world;
    if frame != volume.frame {
        for row in &mut m[..2] {
            row.iter_mut().for_each(|v| *v = -*v);
        }
    }
    m
}

/// How NRRD and MetaImage store the values: as they are, or as `f64` when scaled.
fn stored(data: &VoxelData) -> (ScalarType, Endian) {
    match data.scaling() {
        Some(_) => (ScalarType::F64, Endian::Little),
        None => (data.scalar(), data.endian()),
    }
}

/// Writes the values as [`stored`] says.
fn write_values(w: &mut dyn Write, data: &VoxelData) -> io::Result<()> {
    if data.scaling().is_none() {
        return w.write_all(data.raw());
    }
    let mut run = vec![0.0; 1 << 16];
    let mut bytes = Vec::with_capacity(run.len() * 8);
    let mut start = 0;
    while start < data.voxels() {
        let n = run.len().min(data.voxels() - start);
        data.decode(0, start, &mut run[..n]);
        bytes.clear();
        run[..n].iter().for_each(|v| bytes.extend_from_slice(&v.to_le_bytes()));
        w.write_all(&bytes)?;
        start += n;
    }
    Ok(())
}

/// Spacing (column lengths) and unit directions (columns over their lengths) of a matrix.
fn spacing_and_directions(m: &[[f64; 4]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let spacing: [f64; 3] =
        std::array::from_fn(|c| (0..3).map(|r| m[r][c] * m[r][c]).sum::<f64>().sqrt());
    // directions[c] is axis c's direction.
    let directions = std::array::from_fn(|c| {
        std::array::from_fn(|r| if spacing[c] > 0.0 { m[r][c] / spacing[c] } else { 0.0 })
    });
    (spacing, directions)
}

/// A number as the shortest text that reads back as the same `f64`.
fn num(v: f64) -> String {
    format!("{v:?}")
}
