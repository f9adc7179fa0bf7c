//! NIfTI-1 and NIfTI-2 single files (`.nii`, and `.nii.gz` told apart by content), either
//! byte order: the header's fields checked and turned into a grid, a matrix and a scaling.
//!
//! Geometry follows the standard's order: the sform when `sform_code > 0`, else the qform
//! when `qform_code > 0`, else pixdim alone. World coordinates are RAS.

pub(crate) mod header;
pub(crate) mod quaternion;

use lumen_io::FileBytes;

use crate::inflate::Inflater;
use crate::read::{affine_fault, Layout, ReadOptions};
use crate::{Endian, Frame, ScalarType, Volume, VolumeError};
use header::{detect, Field, Header, Version};
use quaternion::Qform;

/// Reads a `.nii` or `.nii.gz` file's bytes.
pub(crate) fn read_nifti(bytes: FileBytes, options: &ReadOptions) -> Result<Volume, VolumeError> {
    if bytes.starts_with(&[0x1f, 0x8b]) {
        return read_gzipped(bytes, options);
    }
    let first = bytes.get(..4).ok_or_else(|| truncated_header(None, bytes.len()))?;
    let (version, endian) = version_of(first.try_into().expect("4 bytes"))?;
    if bytes.len() < version.size() {
        return Err(truncated_header(Some(version), bytes.len()));
    }
    let header = Header::parse(&bytes, version, endian);
    let plan = plan(&header, options)?;
    if plan.offset > bytes.len() as u64 {
        return Err(field(
            &header,
            Field::VoxOffset,
            format!("{} is past the end of the {}-byte file", plan.offset, bytes.len()),
        ));
    }
    let available = bytes.len() as u64 - plan.offset;
    if plan.layout.bytes() > available {
        return Err(VolumeError::Truncated {
            what: "voxel data".into(),
            offset: plan.offset,
            needed: plan.layout.bytes(),
            available,
        });
    }
    let data = plan.layout.data(bytes, plan.offset as usize);
    Ok(plan.finish(data))
}

/// A gzipped file: the header inflated first, then exactly the voxels it declares.
fn read_gzipped(bytes: FileBytes, options: &ReadOptions) -> Result<Volume, VolumeError> {
    let mut inflater = Inflater::new(&bytes, 0);
    let mut head = [0u8; header::NIFTI2_SIZE];
    inflater.read_exact(&mut head[..4])?;
    let (version, endian) = version_of(head[..4].try_into().expect("4 bytes"))?;
    inflater.read_exact(&mut head[4..version.size()])?;
    let header = Header::parse(&head, version, endian);
    let plan = plan(&header, options)?;
    let size = plan.layout.bytes();
    inflater.expect(plan.offset.saturating_add(size))?;
    // Extensions lie between the header and vox_offset; lumen has no use for them.
    inflater.skip(plan.offset - version.size() as u64)?;
    let values = inflater.read_vec(size as usize)?;
    inflater.finish()?;
    Ok(plan.finish(plan.layout.data(FileBytes::Owned(values), 0)))
}

fn version_of(first: [u8; 4]) -> Result<(Version, Endian), VolumeError> {
    detect(first).ok_or_else(|| VolumeError::NiftiField {
        field: "sizeof_hdr".into(),
        offset: 0,
        message: format!(
            "{} (or {} byte-swapped): neither 348 (NIfTI-1) nor 540 (NIfTI-2); not a NIfTI file",
            i32::from_le_bytes(first),
            i32::from_be_bytes(first)
        ),
    })
}

fn truncated_header(version: Option<Version>, len: usize) -> VolumeError {
    let (what, needed) = match version {
        Some(v) => (format!("{} header", v.name()), v.size()),
        None => ("NIfTI header's sizeof_hdr".to_string(), 4),
    };
    VolumeError::Truncated { what, offset: 0, needed: needed as u64, available: len as u64 }
}

/// Everything the header says, checked: the layout, where the voxels start, the matrix and
/// the value scaling.
struct Plan {
    layout: Layout,
    offset: u64,
    index_to_world: [[f64; 4]; 3],
    scaling: Option<(f64, f64)>,
}

impl Plan {
    fn finish(&self, data: crate::VoxelData) -> Volume {
        let data = match self.scaling {
            Some((slope, intercept)) => data.with_scaling(slope, intercept),
            None => data,
        };
        Volume {
            dims: self.layout.dims,
            index_to_world: self.index_to_world,
            frame: Frame::Ras,
            data,
            segments: Vec::new(),
        }
    }
}

fn field(h: &Header, f: Field, message: impl Into<String>) -> VolumeError {
    VolumeError::NiftiField {
        field: f.name(),
        offset: f.offset(h.version),
        message: message.into(),
    }
}

fn plan(h: &Header, options: &ReadOptions) -> Result<Plan, VolumeError> {
    check_magic(h)?;
    let dims = dims(h)?;
    let scalar = scalar(h)?;
    let layout = Layout::new(dims, 1, scalar, h.endian, options)?;
    let size = h.version.size() as f64;
    let v = h.vox_offset;
    if !(v.is_finite() && v.fract() == 0.0 && v >= size && v < 2f64.powi(63)) {
        return Err(field(
            h,
            Field::VoxOffset,
            format!("{v}: must be a whole number of bytes, at least the header's {size}"),
        ));
    }
    Ok(Plan { layout, offset: v as u64, index_to_world: matrix(h)?, scaling: scaling(h)? })
}

fn check_magic(h: &Header) -> Result<(), VolumeError> {
    let (single, pair) = match h.version {
        Version::One => (b"n+1\0", b"ni1\0"),
        Version::Two => (b"n+2\0", b"ni2\0"),
    };
    if &h.magic == single {
        return Ok(());
    }
    let message = if &h.magic == pair {
        "the header of a .hdr/.img pair: its voxels are in the .img file; save it as .nii".into()
    } else {
        format!(
            "{:?}: not a single-file {} header",
            String::from_utf8_lossy(&h.magic),
            h.version.name()
        )
    };
    Err(field(h, Field::Magic, message))
}

/// The three dimensions; `dim[0]` past 3 only with every further dimension 1.
fn dims(h: &Header) -> Result<[u64; 3], VolumeError> {
    let n = h.dim[0];
    if !(1..=7).contains(&n) {
        return Err(field(
            h,
            Field::Dim(0),
            format!("{n}: the number of dimensions must be 1 to 7"),
        ));
    }
    let n = n as usize;
    if n < 3 {
        return Err(field(h, Field::Dim(0), format!("a {n}-D image where a 3-D volume is meant")));
    }
    for i in 1..=n {
        let d = h.dim[i];
        if d < 1 {
            return Err(field(h, Field::Dim(i), format!("{d}: a dimension must be at least 1")));
        }
        if i > 3 && d != 1 {
            let all: Vec<String> = h.dim[1..=n].iter().map(|d| d.to_string()).collect();
            return Err(field(
                h,
                Field::Dim(i),
                format!("{n}-D data where 3-D is meant: dims {}", all.join(" x ")),
            ));
        }
    }
    Ok([h.dim[1] as u64, h.dim[2] as u64, h.dim[3] as u64])
}

fn scalar(h: &Header) -> Result<ScalarType, VolumeError> {
    Ok(match h.datatype {
        2 => ScalarType::U8,
        4 => ScalarType::I16,
        8 => ScalarType::I32,
        16 => ScalarType::F32,
        64 => ScalarType::F64,
        256 => ScalarType::I8,
        512 => ScalarType::U16,
        768 => ScalarType::U32,
        1024 => ScalarType::I64,
        1280 => ScalarType::U64,
        code => {
            let name = match code {
                1 => "binary",
                32 => "complex64",
                128 => "RGB24",
                1536 => "float128",
                1792 => "complex128",
                2048 => "complex256",
                2304 => "RGBA32",
                _ => "unknown",
            };
            return Err(field(
                h,
                Field::Datatype,
                format!("datatype {code} ({name}) is not supported: a volume holds one integer or float per voxel"),
            ));
        }
    })
}

/// The sform, else the qform, else pixdim's diagonal.
fn matrix(h: &Header) -> Result<[[f64; 4]; 3], VolumeError> {
    if h.sform_code > 0 {
        for (row, values) in h.srow.iter().enumerate() {
            if let Some(v) = values.iter().find(|v| !v.is_finite()) {
                return Err(field(h, Field::Srow(row), format!("{v}: the sform must be finite")));
            }
        }
        if let Some(fault) = affine_fault(&h.srow) {
            return Err(field(h, Field::Srow(0), format!("srow_x, srow_y, srow_z make {fault}")));
        }
        return Ok(h.srow);
    }
    let spacing = spacing(h)?;
    if h.qform_code > 0 {
        for i in 0..3 {
            if !h.quatern[i].is_finite() {
                return Err(field(
                    h,
                    Field::Quatern(i),
                    format!("{}: must be finite", h.quatern[i]),
                ));
            }
            if !h.qoffset[i].is_finite() {
                return Err(field(
                    h,
                    Field::Qoffset(i),
                    format!("{}: must be finite", h.qoffset[i]),
                ));
            }
        }
        let qfac = if h.pixdim[0] < 0.0 { -1.0 } else { 1.0 };
        let q = Qform { quatern: h.quatern, qfac, spacing, offset: h.qoffset };
        return placing(h, q.to_affine());
    }
    placing(
        h,
        [[spacing[0], 0.0, 0.0, 0.0], [0.0, spacing[1], 0.0, 0.0], [0.0, 0.0, spacing[2], 0.0]],
    )
}

/// `m` if it places voxels: spacings each valid can still multiply to nothing (1e-200 mm
/// voxels underflow the determinant), which is pixdim's fault.
fn placing(h: &Header, m: [[f64; 4]; 3]) -> Result<[[f64; 4]; 3], VolumeError> {
    match affine_fault(&m) {
        Some(fault) => Err(field(h, Field::Pixdim(1), format!("pixdim[1..3] make {fault}"))),
        None => Ok(m),
    }
}

/// pixdim[1..=3], which must be finite and non-zero. A negative one is taken by its
/// absolute value, as ITK and nibabel do: the qform's qfac, not the sign, flips an axis.
fn spacing(h: &Header) -> Result<[f64; 3], VolumeError> {
    let mut s = [0.0; 3];
    for (i, out) in s.iter_mut().enumerate() {
        let p = h.pixdim[i + 1];
        if !p.is_finite() || p == 0.0 {
            return Err(field(
                h,
                Field::Pixdim(i + 1),
                format!("{p}: a voxel size must be finite and non-zero"),
            ));
        }
        *out = p.abs();
    }
    Ok(s)
}

/// value * scl_slope + scl_inter, when the slope is finite and non-zero and the pair is not
/// the identity.
fn scaling(h: &Header) -> Result<Option<(f64, f64)>, VolumeError> {
    let (slope, inter) = (h.scl_slope, h.scl_inter);
    if !slope.is_finite() || slope == 0.0 {
        return Ok(None);
    }
    // A valid slope with a NaN intercept is ambiguous; nibabel refuses it too.
    if !inter.is_finite() {
        return Err(field(
            h,
            Field::SclInter,
            format!("{inter} with scl_slope {slope}: must be finite"),
        ));
    }
    Ok(if (slope, inter) == (1.0, 0.0) { None } else { Some((slope, inter)) })
}
