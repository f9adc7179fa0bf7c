//! NIfTI-1 `.nii` and `.nii.gz`: the header (sform and qform from the matrix, in RAS) and
//! the values as they are stored.

use std::io::{self, Write};

use flate2::write::GzEncoder;

use super::matrix_in;
use crate::nifti::header::{Header, Version, NIFTI1_SIZE};
use crate::nifti::quaternion::Qform;
use crate::{Frame, ScalarType, Volume};

/// Why `volume` cannot be NIfTI-1, if it cannot: its dims are i16.
pub(super) fn check(volume: &Volume) -> Result<(), String> {
    match volume.dims.iter().find(|&&d| d > i16::MAX as usize) {
        Some(d) => Err(format!("a dimension of {d} voxels is past NIfTI-1's {}", i16::MAX)),
        None => Ok(()),
    }
}

pub(super) fn write(w: &mut dyn Write, volume: &Volume, gzip: bool) -> io::Result<()> {
    let header = header(volume).to_nifti1();
    if gzip {
        let mut z = GzEncoder::new(w, flate2::Compression::default());
        z.write_all(&header)?;
        z.write_all(volume.data.raw())?;
        z.finish()?;
        Ok(())
    } else {
        w.write_all(&header)?;
        w.write_all(volume.data.raw())
    }
}

fn header(volume: &Volume) -> Header {
    let m = matrix_in(volume, Frame::Ras);
    let q = Qform::from_affine(&m);
    let [nx, ny, nz] = volume.dims.map(|d| d as i64);
    let (slope, inter) = volume.data.scaling().unwrap_or((1.0, 0.0));
    Header {
        version: Version::One,
        endian: volume.data.endian(),
        datatype: datatype(volume.data.scalar()),
        dim: [3, nx, ny, nz, 1, 1, 1, 1],
        pixdim: [q.qfac, q.spacing[0], q.spacing[1], q.spacing[2], 0.0, 0.0, 0.0, 0.0],
        vox_offset: (NIFTI1_SIZE + 4) as f64,
        scl_slope: slope,
        scl_inter: inter,
        // NIFTI_XFORM_SCANNER_ANAT for both: the matrix is the scanner's.
        qform_code: 1,
        sform_code: 1,
        quatern: q.quatern,
        qoffset: q.offset,
        srow: m,
        magic: *b"n+1\0",
    }
}

fn datatype(scalar: ScalarType) -> i64 {
    match scalar {
        ScalarType::U8 => 2,
        ScalarType::I16 => 4,
        ScalarType::I32 => 8,
        ScalarType::F32 => 16,
        ScalarType::F64 => 64,
        ScalarType::I8 => 256,
        ScalarType::U16 => 512,
        ScalarType::U32 => 768,
        ScalarType::I64 => 1024,
        ScalarType::U64 => 1280,
    }
}
