//! Volume files built byte by byte from the formats' specifications, apart from the crate's
//! writers: NIfTI headers field by field (offsets from nifti1.h and nifti2.h), values of every
//! type in either byte order, gzip and zlib streams.

use std::io::Write;

use lumen_volume::{Endian, ScalarType};

/// Every scalar type.
pub const SCALARS: [ScalarType; 10] = [
    ScalarType::U8,
    ScalarType::I8,
    ScalarType::U16,
    ScalarType::I16,
    ScalarType::U32,
    ScalarType::I32,
    ScalarType::U64,
    ScalarType::I64,
    ScalarType::F32,
    ScalarType::F64,
];

pub fn gzip(data: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(data).unwrap();
    e.finish().unwrap()
}

pub fn zlib(data: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(data).unwrap();
    e.finish().unwrap()
}

/// `n` values of `scalar` in `endian` order, the type's extremes first, and each as `f64`.
pub fn sample(scalar: ScalarType, endian: Endian, n: usize) -> (Vec<u8>, Vec<f64>) {
    let mut bytes = Vec::new();
    let mut values = Vec::new();
    macro_rules! fill {
        ($t:ty, $make:expr) => {{
            for i in 0..n {
                let v: $t = match i {
                    0 => <$t>::MIN,
                    1 => <$t>::MAX,
                    i => $make(i),
                };
                let b = match endian {
                    Endian::Little => v.to_le_bytes(),
                    Endian::Big => v.to_be_bytes(),
                };
                bytes.extend_from_slice(&b);
                values.push(v as f64);
            }
        }};
    }
    match scalar {
        ScalarType::U8 => fill!(u8, |i: usize| (i * 7 % 256) as u8),
        ScalarType::I8 => fill!(i8, |i: usize| (i as i64 * 7 % 256 - 128) as i8),
        ScalarType::U16 => fill!(u16, |i: usize| (i * 997) as u16),
        ScalarType::I16 => fill!(i16, |i: usize| (i as i64 * 997 - 30000) as i16),
        ScalarType::U32 => fill!(u32, |i: usize| (i as u32).wrapping_mul(2_654_435_761)),
        ScalarType::I32 => fill!(i32, |i: usize| (i as i32).wrapping_mul(-1_640_531_527)),
        ScalarType::U64 => fill!(u64, |i: usize| (i as u64) << 40),
        ScalarType::I64 => fill!(i64, |i: usize| -((i as i64) << 40)),
        ScalarType::F32 => fill!(f32, |i: usize| i as f32 * -0.37 + 0.125),
        ScalarType::F64 => fill!(f64, |i: usize| i as f64 * 1.0e-3 - 7.5),
    }
    (bytes, values)
}

/// The NIfTI datatype code of a scalar type.
pub fn nifti_code(scalar: ScalarType) -> i16 {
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

/// A NIfTI header's fields, to be laid out as NIfTI-1 or NIfTI-2.
#[derive(Clone, Debug)]
pub struct Nifti {
    pub two: bool,
    pub big: bool,
    pub datatype: i16,
    pub dim: [i64; 8],
    pub pixdim: [f64; 8],
    pub vox_offset: f64,
    pub scl_slope: f64,
    pub scl_inter: f64,
    pub qform_code: i16,
    pub sform_code: i16,
    pub quatern: [f64; 3],
    pub qoffset: [f64; 3],
    pub srow: [[f64; 4]; 3],
    pub magic: [u8; 4],
}

impl Nifti {
    /// A little-endian NIfTI-1 header of `dims` voxels of `datatype`, unit pixdim, no qform
    /// or sform, the data right after the 4 extension bytes.
    pub fn new(dims: [i64; 3], datatype: i16) -> Self {
        Self {
            two: false,
            big: false,
            datatype,
            dim: [3, dims[0], dims[1], dims[2], 1, 1, 1, 1],
            pixdim: [1.0; 8],
            vox_offset: 352.0,
            scl_slope: 0.0,
            scl_inter: 0.0,
            qform_code: 0,
            sform_code: 0,
            quatern: [0.0; 3],
            qoffset: [0.0; 3],
            srow: [[0.0; 4]; 3],
            magic: *b"n+1\0",
        }
    }

    /// The same as NIfTI-2.
    pub fn two(mut self) -> Self {
        self.two = true;
        self.vox_offset = 544.0;
        self.magic = *b"n+2\0";
        self
    }

    /// The header and its extension bytes, up to vox_offset (at least the header).
    pub fn header(&self) -> Vec<u8> {
        let size = if self.two { 540 } else { 348 };
        let len = (self.vox_offset.max(0.0) as usize).max(size);
        let mut b = vec![0u8; len];
        let big = self.big;
        let mut fields = Vec::new();
        let mut put = |at: usize, bytes: &[u8]| fields.push((at, bytes.to_vec()));
        put(0, &(size as i32).to_le_bytes());
        if self.two {
            put(12, &self.datatype.to_le_bytes());
            put(14, &(bits(self.datatype)).to_le_bytes());
            for i in 0..8 {
                put(16 + 8 * i, &self.dim[i].to_le_bytes());
                put(104 + 8 * i, &self.pixdim[i].to_le_bytes());
            }
            put(168, &(self.vox_offset as i64).to_le_bytes());
            put(176, &self.scl_slope.to_le_bytes());
            put(184, &self.scl_inter.to_le_bytes());
            put(344, &i32::from(self.qform_code).to_le_bytes());
            put(348, &i32::from(self.sform_code).to_le_bytes());
            for i in 0..3 {
                put(352 + 8 * i, &self.quatern[i].to_le_bytes());
                put(376 + 8 * i, &self.qoffset[i].to_le_bytes());
                for c in 0..4 {
                    put(400 + 32 * i + 8 * c, &self.srow[i][c].to_le_bytes());
                }
            }
            b[4..8].copy_from_slice(&self.magic);
            b[8..12].copy_from_slice(b"\r\n\x1a\n");
        } else {
            put(70, &self.datatype.to_le_bytes());
            put(72, &(bits(self.datatype)).to_le_bytes());
            for i in 0..8 {
                put(40 + 2 * i, &(self.dim[i] as i16).to_le_bytes());
                put(76 + 4 * i, &(self.pixdim[i] as f32).to_le_bytes());
            }
            put(108, &(self.vox_offset as f32).to_le_bytes());
            put(112, &(self.scl_slope as f32).to_le_bytes());
            put(116, &(self.scl_inter as f32).to_le_bytes());
            put(252, &self.qform_code.to_le_bytes());
            put(254, &self.sform_code.to_le_bytes());
            for i in 0..3 {
                put(256 + 4 * i, &(self.quatern[i] as f32).to_le_bytes());
                put(268 + 4 * i, &(self.qoffset[i] as f32).to_le_bytes());
                for c in 0..4 {
                    put(280 + 16 * i + 4 * c, &(self.srow[i][c] as f32).to_le_bytes());
                }
            }
            b[344..348].copy_from_slice(&self.magic);
        }
        for (at, mut v) in fields {
            if big {
                v.reverse();
            }
            b[at..at + v.len()].copy_from_slice(&v);
        }
        b
    }

    /// Header then `data`.
    pub fn file(&self, data: &[u8]) -> Vec<u8> {
        [self.header(), data.to_vec()].concat()
    }
}

fn bits(datatype: i16) -> i16 {
    match datatype {
        2 | 256 => 8,
        4 | 512 => 16,
        8 | 16 | 768 => 32,
        _ => 64,
    }
}
