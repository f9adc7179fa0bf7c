//! The NIfTI-1 (348-byte) and NIfTI-2 (540-byte) headers: where each field lumen uses lies,
//! read in either byte order, and the NIfTI-1 header written back.

use crate::Endian;

/// Bytes in a NIfTI-1 header.
pub(crate) const NIFTI1_SIZE: usize = 348;
/// Bytes in a NIfTI-2 header.
pub(crate) const NIFTI2_SIZE: usize = 540;

/// Which of the two headers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Version {
    One,
    Two,
}

impl Version {
    /// The header's size in bytes, which is also its `sizeof_hdr`.
    pub fn size(self) -> usize {
        match self {
            Version::One => NIFTI1_SIZE,
            Version::Two => NIFTI2_SIZE,
        }
    }

    /// `NIfTI-1` or `NIfTI-2`.
    pub fn name(self) -> &'static str {
        match self {
            Version::One => "NIfTI-1",
            Version::Two => "NIfTI-2",
        }
    }

    fn layout(self) -> &'static Layout {
        match self {
            Version::One => &V1,
            Version::Two => &V2,
        }
    }
}

/// The version and byte order that `sizeof_hdr`, the first four bytes, declares: the
/// standard's way of telling byte order (348 or 540 read one way round).
pub(crate) fn detect(first: [u8; 4]) -> Option<(Version, Endian)> {
    for (endian, n) in
        [(Endian::Little, i32::from_le_bytes(first)), (Endian::Big, i32::from_be_bytes(first))]
    {
        match n {
            348 => return Some((Version::One, endian)),
            540 => return Some((Version::Two, endian)),
            _ => {}
        }
    }
    None
}

/// Byte offsets of the fields, and the width of integers and floats, in one version.
struct Layout {
    int: usize,
    float: usize,
    datatype: usize,
    dim: usize,
    pixdim: usize,
    vox_offset: usize,
    scl_slope: usize,
    scl_inter: usize,
    qform_code: usize,
    sform_code: usize,
    quatern_b: usize,
    qoffset_x: usize,
    srow_x: usize,
    xyzt_units: usize,
    magic: usize,
}

/// nifti1.h: `dim` and codes are i16, the rest f32.
const V1: Layout = Layout {
    int: 2,
    float: 4,
    datatype: 70,
    dim: 40,
    pixdim: 76,
    vox_offset: 108,
    scl_slope: 112,
    scl_inter: 116,
    qform_code: 252,
    sform_code: 254,
    quatern_b: 256,
    qoffset_x: 268,
    srow_x: 280,
    xyzt_units: 123,
    magic: 344,
};

/// nifti2.h: `dim` and `vox_offset` are i64, codes i32, the rest f64.
const V2: Layout = Layout {
    int: 8,
    float: 8,
    datatype: 12,
    dim: 16,
    pixdim: 104,
    vox_offset: 168,
    scl_slope: 176,
    scl_inter: 184,
    qform_code: 344,
    sform_code: 348,
    quatern_b: 352,
    qoffset_x: 376,
    srow_x: 400,
    xyzt_units: 500,
    magic: 4,
};

/// The fields lumen reads or writes, widened to i64 and f64.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Header {
    pub version: Version,
    pub endian: Endian,
    pub datatype: i64,
    pub dim: [i64; 8],
    pub pixdim: [f64; 8],
    pub vox_offset: f64,
    pub scl_slope: f64,
    pub scl_inter: f64,
    pub qform_code: i64,
    pub sform_code: i64,
    /// quatern_b, quatern_c, quatern_d.
    pub quatern: [f64; 3],
    /// qoffset_x, qoffset_y, qoffset_z.
    pub qoffset: [f64; 3],
    /// srow_x, srow_y, srow_z.
    pub srow: [[f64; 4]; 3],
    pub magic: [u8; 4],
}

/// A named field's byte offset, for errors.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Field {
    Datatype,
    Dim(usize),
    Pixdim(usize),
    VoxOffset,
    SclInter,
    Quatern(usize),
    Qoffset(usize),
    Srow(usize),
    Magic,
}

impl Field {
    /// The field as the standard names it.
    pub fn name(self) -> String {
        const XYZ: [&str; 3] = ["x", "y", "z"];
        const BCD: [&str; 3] = ["b", "c", "d"];
        match self {
            Field::Datatype => "datatype".into(),
            Field::Dim(i) => format!("dim[{i}]"),
            Field::Pixdim(i) => format!("pixdim[{i}]"),
            Field::VoxOffset => "vox_offset".into(),
            Field::SclInter => "scl_inter".into(),
            Field::Quatern(i) => format!("quatern_{}", BCD[i]),
            Field::Qoffset(i) => format!("qoffset_{}", XYZ[i]),
            Field::Srow(i) => format!("srow_{}", XYZ[i]),
            Field::Magic => "magic".into(),
        }
    }

    /// Its byte offset in a header of `version`.
    pub fn offset(self, version: Version) -> u64 {
        let l = version.layout();
        (match self {
            Field::Datatype => l.datatype,
            Field::Dim(i) => l.dim + i * l.int,
            Field::Pixdim(i) => l.pixdim + i * l.float,
            Field::VoxOffset => l.vox_offset,
            Field::SclInter => l.scl_inter,
            Field::Quatern(i) => l.quatern_b + i * l.float,
            Field::Qoffset(i) => l.qoffset_x + i * l.float,
            Field::Srow(i) => l.srow_x + 4 * i * l.float,
            Field::Magic => l.magic,
        }) as u64
    }
}

/// Reads fixed-width values at offsets, in one byte order.
struct Reader<'a> {
    bytes: &'a [u8],
    endian: Endian,
}

impl Reader<'_> {
    fn take<const N: usize>(&self, at: usize) -> [u8; N] {
        let mut b: [u8; N] = self.bytes[at..at + N].try_into().expect("N bytes");
        if self.endian == Endian::Big {
            b.reverse();
        }
        b
    }

    /// A signed integer `width` bytes wide (2, 4 or 8).
    fn int(&self, at: usize, width: usize) -> i64 {
        match width {
            2 => i16::from_le_bytes(self.take(at)).into(),
            4 => i32::from_le_bytes(self.take(at)).into(),
            _ => i64::from_le_bytes(self.take(at)),
        }
    }

    /// A float `width` bytes wide (4 or 8).
    fn float(&self, at: usize, width: usize) -> f64 {
        match width {
            4 => f32::from_le_bytes(self.take(at)).into(),
            _ => f64::from_le_bytes(self.take(at)),
        }
    }
}

impl Header {
    /// Parses the header at the start of `bytes`, which holds at least `version.size()`.
    pub fn parse(bytes: &[u8], version: Version, endian: Endian) -> Self {
        let l = version.layout();
        let r = Reader { bytes, endian };
        let codes = if version == Version::One { 2 } else { 4 };
        let float = |at: usize| r.float(at, l.float);
        let floats = |at: usize| std::array::from_fn::<f64, 3, _>(|i| float(at + i * l.float));
        let vox_offset = match version {
            Version::One => float(l.vox_offset),
            // i64 in NIfTI-2; a float holds every offset a file can have exactly enough to
            // compare with its length.
            Version::Two => r.int(l.vox_offset, 8) as f64,
        };
        Self {
            version,
            endian,
            datatype: r.int(l.datatype, 2),
            dim: std::array::from_fn(|i| r.int(l.dim + i * l.int, l.int)),
            pixdim: std::array::from_fn(|i| float(l.pixdim + i * l.float)),
            vox_offset,
            scl_slope: float(l.scl_slope),
            scl_inter: float(l.scl_inter),
            qform_code: r.int(l.qform_code, codes),
            sform_code: r.int(l.sform_code, codes),
            quatern: floats(l.quatern_b),
            qoffset: floats(l.qoffset_x),
            srow: std::array::from_fn(|row| {
                std::array::from_fn(|c| float(l.srow_x + (4 * row + c) * l.float))
            }),
            magic: bytes[l.magic..l.magic + 4].try_into().expect("4 bytes"),
        }
    }

    /// The header as a NIfTI-1 file writes it: 348 bytes, then the four zero bytes that say
    /// no extensions follow, in `self.endian`. Units are millimetres.
    pub fn to_nifti1(&self) -> Vec<u8> {
        let l = &V1;
        let mut out = vec![0u8; NIFTI1_SIZE + 4];
        let big = self.endian == Endian::Big;
        let mut put = |at: usize, bytes: &[u8]| {
            let dst = &mut out[at..at + bytes.len()];
            dst.copy_from_slice(bytes);
            if big {
                dst.reverse();
            }
        };
        put(0, &(NIFTI1_SIZE as i32).to_le_bytes());
        put(l.datatype, &(self.datatype as i16).to_le_bytes());
        put(l.datatype + 2, &(bitpix(self.datatype) as i16).to_le_bytes());
        for (i, &d) in self.dim.iter().enumerate() {
            put(l.dim + 2 * i, &(d as i16).to_le_bytes());
        }
        for (i, &p) in self.pixdim.iter().enumerate() {
            put(l.pixdim + 4 * i, &(p as f32).to_le_bytes());
        }
        put(l.vox_offset, &(self.vox_offset as f32).to_le_bytes());
        put(l.scl_slope, &(self.scl_slope as f32).to_le_bytes());
        put(l.scl_inter, &(self.scl_inter as f32).to_le_bytes());
        put(l.qform_code, &(self.qform_code as i16).to_le_bytes());
        put(l.sform_code, &(self.sform_code as i16).to_le_bytes());
        for i in 0..3 {
            put(l.quatern_b + 4 * i, &(self.quatern[i] as f32).to_le_bytes());
            put(l.qoffset_x + 4 * i, &(self.qoffset[i] as f32).to_le_bytes());
        }
        for (row, values) in self.srow.iter().enumerate() {
            for (c, &v) in values.iter().enumerate() {
                put(l.srow_x + 4 * (4 * row + c), &(v as f32).to_le_bytes());
            }
        }
        // NIFTI_UNITS_MM, NIFTI_UNITS_SEC: a single byte, so no byte order.
        out[l.xyzt_units] = 2 | 8;
        out[l.magic..l.magic + 4].copy_from_slice(&self.magic);
        out
    }
}

/// Bits per value of a datatype code (0 for codes lumen does not write).
fn bitpix(datatype: i64) -> i64 {
    match datatype {
        2 | 256 => 8,
        4 | 512 => 16,
        8 | 16 | 768 => 32,
        64 | 1024 | 1280 => 64,
        _ => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizeof_hdr_tells_version_and_byte_order() {
        assert_eq!(detect(348i32.to_le_bytes()), Some((Version::One, Endian::Little)));
        assert_eq!(detect(348i32.to_be_bytes()), Some((Version::One, Endian::Big)));
        assert_eq!(detect(540i32.to_be_bytes()), Some((Version::Two, Endian::Big)));
        assert_eq!(detect(*b"NRRD"), None);
    }

    #[test]
    fn written_headers_parse_back_in_both_byte_orders() {
        for endian in [Endian::Little, Endian::Big] {
            let h = Header {
                version: Version::One,
                endian,
                datatype: 4,
                dim: [3, 5, 6, 7, 1, 1, 1, 1],
                pixdim: [-1.0, 0.5, 0.75, 2.0, 0., 0., 0., 0.],
                vox_offset: 352.0,
                scl_slope: 2.0,
                scl_inter: -1.0,
                qform_code: 1,
                sform_code: 2,
                quatern: [0.25, -0.5, 0.125],
                qoffset: [1.5, 2.5, -3.5],
                srow: [[1., 2., 3., 4.], [5., 6., 7., 8.], [9., 10., 11., 12.]],
                magic: *b"n+1\0",
            };
            let bytes = h.to_nifti1();
            assert_eq!(bytes.len(), 352);
            assert_eq!(detect(bytes[..4].try_into().unwrap()), Some((Version::One, endian)));
            assert_eq!(Header::parse(&bytes, Version::One, endian), h);
        }
    }

    #[test]
    fn field_offsets_follow_the_standard() {
        assert_eq!(Field::Dim(4).offset(Version::One), 48);
        assert_eq!(Field::Srow(2).offset(Version::One), 312);
        assert_eq!(Field::Srow(2).offset(Version::Two), 464);
        assert_eq!(Field::Quatern(2).offset(Version::Two), 368);
        assert_eq!(Field::Pixdim(3).offset(Version::Two), 128);
        assert_eq!(Field::Srow(1).name(), "srow_y");
    }
}
