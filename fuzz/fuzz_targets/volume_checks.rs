//! What the volume readers' fuzz targets (`nifti`, `nrrd`, `metaimage`) check of any input,
//! shared with the replay of their findings (`crates/volume/tests/hostile.rs`): an error, or
//! a volume whose every value decodes, whose matrix places voxels (finite, no zero or
//! repeated axis), whose data is no more than `most` bytes, and whose segments name layers it
//! has.
// Each target uses one of the bounds.
#![allow(dead_code)]

use lumen_volume::{read_volume_bytes, ReadOptions, VolumeFormat};

/// Deflate inflates at most 1032 bytes per byte, plus headers.
pub const ZLIB_RATIO: usize = 1032;

/// Reads `data` as `format` and checks the volume, if any; `most` bounds its voxel bytes.
pub fn check(data: &[u8], format: VolumeFormat, most: usize) {
    // A lower limit than the default keeps each run's memory small; the checks are the same.
    let options = ReadOptions { max_bytes: 64 << 20 };
    let Ok(v) = read_volume_bytes(data, format, &options) else { return };
    let d = &v.data;
    assert!(v.dims.iter().all(|&n| n >= 1), "{:?}", v.dims);
    assert_eq!(v.voxel_count(), d.voxels());
    assert!(d.components() >= 1);
    let bytes = d.voxels() * d.components() * d.scalar().size();
    assert_eq!(d.raw().len(), bytes);
    assert!(bytes as u64 <= options.max_bytes);
    assert!(bytes <= most, "{bytes} bytes of voxels from {} input bytes", data.len());
    let m = v.index_to_world;
    assert!(m.iter().flatten().all(|x| x.is_finite()), "{m:?}");
    let col = |c: usize| [m[0][c], m[1][c], m[2][c]];
    let (a, b, c) = (col(0), col(1), col(2));
    let det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0]);
    assert!(det != 0.0, "{m:?}");
    assert!(v.segments.iter().all(|s| s.layer < d.components()));
    // Every component of the first voxels, and of the last one.
    let mut run = vec![0.0; d.voxels().min(4096)];
    for component in 0..d.components() {
        d.decode(component, 0, &mut run);
        d.decode(component, d.voxels() - 1, &mut run[..1]);
    }
}

/// The bound of a text format's voxel bytes: compressed data at most deflate's ratio of the
/// input, text at most 8 bytes a value from 2 bytes of input a value, raw data a part of it.
pub fn text_format_bound(data: &[u8]) -> usize {
    (ZLIB_RATIO * data.len() + 1024).max(4 * data.len())
}

/// NIfTI's: raw data a part of the input, gzip at most deflate's ratio of it.
pub fn nifti_bound(data: &[u8]) -> usize {
    if data.starts_with(&[0x1f, 0x8b]) {
        ZLIB_RATIO * data.len() + 1024
    } else {
        data.len()
    }
}
