//! Reading a volume: the format from the file name, the size limit, and what the three
//! readers share (the checked voxel count, the data in its encoding, header lines, the check
//! of the index-to-world matrix).

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use lumen_io::FileBytes;

use crate::inflate::inflate_exact;
use crate::{Endian, ScalarType, Volume, VolumeError, VoxelData};

/// A volume file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum VolumeFormat {
    /// NIfTI-1 or NIfTI-2, single file (`.nii`), optionally gzipped (`.nii.gz`).
    Nifti,
    /// NRRD with attached (`.nrrd`, Slicer's `.seg.nrrd`) or detached (`.nhdr`) data.
    Nrrd,
    /// MetaImage with attached (`.mha`) or detached (`.mhd`) data.
    MetaImage,
}

impl VolumeFormat {
    /// The format a file name's extension names, in any case: `.nii`, `.nii.gz`, `.nrrd`
    /// (so `.seg.nrrd`), `.nhdr`, `.mha`, `.mhd`.
    pub fn from_path(path: &Path) -> Option<Self> {
        let name = path.file_name()?.to_string_lossy().to_ascii_lowercase();
        let formats = [
            (".nii", Self::Nifti),
            (".nii.gz", Self::Nifti),
            (".nrrd", Self::Nrrd),
            (".nhdr", Self::Nrrd),
            (".mha", Self::MetaImage),
            (".mhd", Self::MetaImage),
        ];
        formats
            .into_iter()
            .find(|(ext, _)| name.len() > ext.len() && name.ends_with(ext))
            .map(|(_, format)| format)
    }
}

/// Limits on what a reader accepts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReadOptions {
    /// The most bytes of voxel data a file may declare (default
    /// [`DEFAULT_MAX_BYTES`](Self::DEFAULT_MAX_BYTES)); a larger one is refused with
    /// [`VolumeError::TooLarge`] before anything is mapped or inflated.
    pub max_bytes: u64,
}

impl ReadOptions {
    /// 4 GiB: a 1024 x 1024 x 1024 volume of `u32`, well past a CT's 512 x 512 x 1000 `i16`.
    pub const DEFAULT_MAX_BYTES: u64 = 4 << 30;
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self { max_bytes: Self::DEFAULT_MAX_BYTES }
    }
}

/// Reads a volume file, the format chosen by extension ([`VolumeFormat::from_path`]).
///
/// Uncompressed voxel data is memory-mapped and decoded in place; compressed data is
/// inflated once into a buffer of exactly its declared size. A detached data file (`.nhdr`,
/// `.mhd`) is found relative to the header. Errors other than the extension's are wrapped
/// in [`VolumeError::File`] naming the file.
pub fn read_volume(path: &Path, options: &ReadOptions) -> Result<Volume, VolumeError> {
    let format = VolumeFormat::from_path(path)
        .ok_or_else(|| VolumeError::UnknownFormat { path: path.into() })?;
    let bytes = open(path)?;
    let dir = path.parent().unwrap_or(Path::new(""));
    read_format(bytes, format, Some(dir), options).map_err(|e| in_file(path, e))
}

/// Reads a volume from the bytes of a file in `format`; the data must be attached (a header
/// naming a data file is [`VolumeError::DetachedData`]). The bytes are copied once.
pub fn read_volume_bytes(
    bytes: &[u8],
    format: VolumeFormat,
    options: &ReadOptions,
) -> Result<Volume, VolumeError> {
    read_format(FileBytes::Owned(bytes.to_vec()), format, None, options)
}

fn read_format(
    bytes: FileBytes,
    format: VolumeFormat,
    dir: Option<&Path>,
    options: &ReadOptions,
) -> Result<Volume, VolumeError> {
    match format {
        VolumeFormat::Nifti => crate::nifti::read_nifti(bytes, options),
        VolumeFormat::Nrrd => crate::nrrd::read_nrrd(bytes, dir, options),
        VolumeFormat::MetaImage => crate::metaimage::read_metaimage(bytes, dir, options),
    }
}

/// A file's bytes, mapped when large.
pub(crate) fn open(path: &Path) -> Result<FileBytes, VolumeError> {
    FileBytes::open(path).map_err(|e| match e {
        lumen_io::IoError::Io { path, source } => VolumeError::Io { path, source },
        other => VolumeError::Write(other),
    })
}

/// `e`, said to have happened in `path`.
pub(crate) fn in_file(path: &Path, e: VolumeError) -> VolumeError {
    VolumeError::File { path: path.into(), source: Box::new(e) }
}

/// A detached data file named `name` in a header in `dir`, or the error saying it cannot be
/// read from bytes alone.
pub(crate) fn data_path(
    dir: Option<&Path>,
    name: &str,
    format: &'static str,
    line: u64,
) -> Result<PathBuf, VolumeError> {
    match dir {
        Some(dir) => Ok(dir.join(name)),
        None => Err(VolumeError::DetachedData { format, line, file: name.into() }),
    }
}

/// How the voxels are laid out: their type, order, values per voxel and grid.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    pub scalar: ScalarType,
    pub endian: Endian,
    pub components: usize,
    pub dims: [usize; 3],
    voxels: usize,
    bytes: u64,
}

impl Layout {
    /// The layout of `dims` voxels of `components` values, the counts checked: overflow is
    /// [`VolumeError::DimsOverflow`], a size past `max_bytes` [`VolumeError::TooLarge`].
    pub fn new(
        dims: [u64; 3],
        components: u64,
        scalar: ScalarType,
        endian: Endian,
        options: &ReadOptions,
    ) -> Result<Self, VolumeError> {
        let overflow = || VolumeError::DimsOverflow {
            dims: if components == 1 { dims.to_vec() } else { [&dims[..], &[components]].concat() },
        };
        let voxels = dims.iter().try_fold(1u64, |n, &d| n.checked_mul(d)).ok_or_else(overflow)?;
        let bytes = voxels
            .checked_mul(components)
            .and_then(|n| n.checked_mul(scalar.size() as u64))
            .ok_or_else(overflow)?;
        if bytes > options.max_bytes {
            return Err(VolumeError::TooLarge { declared: bytes, limit: options.max_bytes });
        }
        let usize_of = |n: u64| usize::try_from(n).map_err(|_| overflow());
        // `bytes` fits, so every factor does.
        usize_of(bytes)?;
        Ok(Self {
            scalar,
            endian,
            components: usize_of(components)?,
            dims: [usize_of(dims[0])?, usize_of(dims[1])?, usize_of(dims[2])?],
            voxels: usize_of(voxels)?,
            bytes,
        })
    }

    /// Bytes of voxel data.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The values at `offset` in `bytes`, which the caller has checked hold them.
    pub fn data(&self, bytes: FileBytes, offset: usize) -> VoxelData {
        VoxelData::new(bytes, offset, self.scalar, self.endian, self.components, self.voxels)
    }
}

/// How the voxel bytes are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Encoding {
    /// As they are.
    Raw,
    /// A gzip or zlib stream.
    Compressed,
    /// Numbers in text.
    Ascii,
}

/// Where the voxel data of a NRRD or MetaImage file is, and how to get at it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DataSpec {
    pub encoding: Encoding,
    /// Where the data (or the lines to skip first) start.
    pub start: usize,
    /// Lines to skip from `start`.
    pub line_skip: u64,
    /// Bytes to skip after the lines: in the file for raw and text data, in the inflated
    /// stream for compressed data. `None`: the data is the last bytes of the file (raw only).
    pub byte_skip: Option<u64>,
    /// Compressed bytes, when the header says (MetaImage's `CompressedDataSize`).
    pub compressed_len: Option<u64>,
}

/// The voxel values `spec` locates in `bytes`: mapped (raw), inflated or parsed.
pub(crate) fn voxel_data(
    bytes: FileBytes,
    spec: &DataSpec,
    layout: &Layout,
) -> Result<VoxelData, VolumeError> {
    let declared = layout.bytes();
    let mut pos = spec.start.min(bytes.len());
    for skipped in 0..spec.line_skip {
        match bytes[pos..].iter().position(|&b| b == b'\n') {
            Some(n) => pos += n + 1,
            None => {
                return Err(VolumeError::Truncated {
                    what: format!("line {} of {} to skip", skipped + 1, spec.line_skip),
                    offset: pos as u64,
                    needed: 1,
                    available: (bytes.len() - pos) as u64,
                })
            }
        }
    }
    let rest = (bytes.len() - pos) as u64;
    match spec.encoding {
        Encoding::Raw => {
            let offset = match spec.byte_skip {
                Some(skip) => (pos as u64).saturating_add(skip),
                None => match (bytes.len() as u64).checked_sub(declared) {
                    Some(o) if o >= pos as u64 => o,
                    _ => {
                        return Err(VolumeError::Truncated {
                            what: "voxel data at the end of the file".into(),
                            offset: pos as u64,
                            needed: declared,
                            available: rest,
                        })
                    }
                },
            };
            let available = (bytes.len() as u64).saturating_sub(offset);
            if declared > available {
                return Err(VolumeError::Truncated {
                    what: "voxel data".into(),
                    offset,
                    needed: declared,
                    available,
                });
            }
            // offset + declared <= bytes.len(), so offset fits.
            Ok(layout.data(bytes, offset as usize))
        }
        Encoding::Compressed => {
            let len = match spec.compressed_len {
                Some(n) if n > rest => {
                    return Err(VolumeError::Truncated {
                        what: "compressed voxel data".into(),
                        offset: pos as u64,
                        needed: n,
                        available: rest,
                    })
                }
                Some(n) => n as usize,
                None => rest as usize,
            };
            let skip = spec.byte_skip.unwrap_or(0);
            let out = inflate_exact(&bytes[pos..pos + len], pos as u64, skip, declared as usize)?;
            Ok(layout.data(FileBytes::Owned(out), 0))
        }
        Encoding::Ascii => {
            let start = (pos as u64).saturating_add(spec.byte_skip.unwrap_or(0));
            let start = start.min(bytes.len() as u64) as usize;
            let values = parse_ascii(&bytes[start..], start, layout)?;
            Ok(layout.data(FileBytes::Owned(values), 0))
        }
    }
}

/// The values of `text` (whitespace- or comma-separated numbers, at byte `base` of the file)
/// as little-endian bytes of the layout's type.
fn parse_ascii(text: &[u8], base: usize, layout: &Layout) -> Result<Vec<u8>, VolumeError> {
    let size = layout.scalar.size();
    let count = layout.bytes() / size as u64;
    // Each value is a character and a separator, but the last: a count past that is refused
    // before its buffer is allocated.
    let most = (text.len() as u64).div_ceil(2);
    if count > most {
        return Err(VolumeError::Ascii {
            index: 0,
            offset: base as u64,
            message: format!(
                "{count} values declared, but {} bytes of text hold at most {most}",
                text.len()
            ),
        });
    }
    let mut out = Vec::with_capacity(layout.bytes() as usize);
    let mut pos = 0;
    for index in 0..count {
        while pos < text.len() && (text[pos].is_ascii_whitespace() || text[pos] == b',') {
            pos += 1;
        }
        let begin = pos;
        while pos < text.len() && !(text[pos].is_ascii_whitespace() || text[pos] == b',') {
            pos += 1;
        }
        let at = (base + begin) as u64;
        if begin == pos {
            return Err(VolumeError::Ascii {
                index,
                offset: at,
                message: format!("the data ends after {index} of {count} values"),
            });
        }
        let token = std::str::from_utf8(&text[begin..pos]).unwrap_or("");
        push_value(&mut out, token, layout.scalar).map_err(|message| VolumeError::Ascii {
            index,
            offset: at,
            message,
        })?;
    }
    Ok(out)
}

/// Appends `token` as a little-endian value of `scalar`.
fn push_value(out: &mut Vec<u8>, token: &str, scalar: ScalarType) -> Result<(), String> {
    let bad =
        || format!("`{}` is not a {scalar:?} value", token.chars().take(40).collect::<String>());
    if scalar.is_float() {
        let v: f64 = token.parse().map_err(|_| bad())?;
        match scalar {
            ScalarType::F32 => out.extend_from_slice(&(v as f32).to_le_bytes()),
            _ => out.extend_from_slice(&v.to_le_bytes()),
        }
        return Ok(());
    }
    let v: i128 = match token.parse() {
        Ok(v) => v,
        // `3.0` for an integer type: accepted when it is a whole number.
        Err(_) => match token.parse::<f64>() {
            Ok(f) if f.fract() == 0.0 && f.abs() < 1.8e19 => f as i128,
            _ => return Err(bad()),
        },
    };
    let range = || format!("{v} is out of range for {scalar:?}");
    macro_rules! put {
        ($t:ty) => {
            out.extend_from_slice(&<$t>::try_from(v).map_err(|_| range())?.to_le_bytes())
        };
    }
    match scalar {
        ScalarType::U8 => put!(u8),
        ScalarType::I8 => put!(i8),
        ScalarType::U16 => put!(u16),
        ScalarType::I16 => put!(i16),
        ScalarType::U32 => put!(u32),
        ScalarType::I32 => put!(i32),
        ScalarType::U64 => put!(u64),
        ScalarType::I64 => put!(i64),
        ScalarType::F32 | ScalarType::F64 => unreachable!("floats handled above"),
    }
    Ok(())
}

/// One line of a text header.
pub(crate) struct Line<'a> {
    /// 1-based.
    pub number: u64,
    /// The line without its `\n` or `\r\n`, lossily decoded: a header is ASCII, and binary
    /// data read as text fails as the field it is not.
    pub text: Cow<'a, str>,
    /// Byte offset just past the line's end.
    pub end: usize,
}

/// The most of a header line that is decoded (Slicer's longest key-value pairs are a few KiB).
const MAX_LINE: usize = 1 << 20;

/// The lines of `bytes`, the last one with or without its newline.
pub(crate) fn lines(bytes: &[u8]) -> impl Iterator<Item = Line<'_>> {
    let mut pos = 0;
    let mut number = 0;
    std::iter::from_fn(move || {
        if pos >= bytes.len() {
            return None;
        }
        number += 1;
        let (raw, end) = match bytes[pos..].iter().position(|&b| b == b'\n') {
            Some(n) => (&bytes[pos..pos + n], pos + n + 1),
            None => (&bytes[pos..], bytes.len()),
        };
        pos = end;
        let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
        // A header line is short; binary data read as a line is decoded no further than this.
        let raw = &raw[..raw.len().min(MAX_LINE)];
        Some(Line { number, text: String::from_utf8_lossy(raw), end })
    })
}

/// Why `m` cannot take voxel indices to the world: a non-finite entry, or axes that span no
/// volume (a zero column, or columns in one plane).
pub(crate) fn affine_fault(m: &[[f64; 4]; 3]) -> Option<&'static str> {
    if m.iter().flatten().any(|v| !v.is_finite()) {
        return Some("a non-finite value");
    }
    let col = |c: usize| [m[0][c], m[1][c], m[2][c]];
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let (a, b, c) = (col(0), col(1), col(2));
    let scale = norm(a) * norm(b) * norm(c);
    let det = crate::volume::det3([a, b, c]);
    if !scale.is_finite() || !det.is_finite() {
        return Some("axes too long to measure");
    }
    // Relative to the axes' lengths, so sub-millimetre voxels are not mistaken for singular;
    // lengths whose product underflows are singular too.
    if scale == 0.0 || det.abs() <= 1e-9 * scale {
        return Some("a singular matrix (a zero or repeated axis)");
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        let f = |p: &str| VolumeFormat::from_path(Path::new(p));
        assert_eq!(f("a/ct.nii"), Some(VolumeFormat::Nifti));
        assert_eq!(f("CT.NII.GZ"), Some(VolumeFormat::Nifti));
        assert_eq!(f("x.seg.nrrd"), Some(VolumeFormat::Nrrd));
        assert_eq!(f("x.Nhdr"), Some(VolumeFormat::Nrrd));
        assert_eq!(f("x.mha"), Some(VolumeFormat::MetaImage));
        assert_eq!(f("x.MHD"), Some(VolumeFormat::MetaImage));
        assert_eq!(f("x.gz"), None);
        assert_eq!(f("x.raw"), None);
        assert_eq!(f(".nii"), None);
        let e = read_volume(Path::new("x.dcm"), &ReadOptions::default()).unwrap_err();
        assert!(matches!(e, VolumeError::UnknownFormat { .. }));
    }

    #[test]
    fn voxel_counts_are_checked() {
        let o = ReadOptions::default();
        let e =
            Layout::new([1 << 32, 1 << 32, 2], 1, ScalarType::U8, Endian::Little, &o).unwrap_err();
        assert!(
            matches!(e, VolumeError::DimsOverflow { ref dims } if dims == &[1 << 32, 1 << 32, 2])
        );
        let e =
            Layout::new([1024, 1024, 1025], 1, ScalarType::U32, Endian::Little, &o).unwrap_err();
        assert!(
            matches!(e, VolumeError::TooLarge { declared, limit } if declared == 4 * 1024 * 1024 * 1025 && limit == 4 << 30)
        );
        assert!(Layout::new([1024, 1024, 1024], 1, ScalarType::U32, Endian::Little, &o).is_ok());
    }

    #[test]
    fn ascii_values_in_every_type() {
        let o = ReadOptions::default();
        let l = Layout::new([3, 1, 1], 1, ScalarType::I16, Endian::Little, &o).unwrap();
        assert_eq!(parse_ascii(b" -3,4\n5.0 ", 0, &l).unwrap(), [253, 255, 4, 0, 5, 0]);
        let e = parse_ascii(b"1 2 70000", 10, &l).unwrap_err();
        assert!(matches!(e, VolumeError::Ascii { index: 2, offset: 14, .. }), "{e:?}");
        let e = parse_ascii(b"1 x 3", 0, &l).unwrap_err();
        assert!(matches!(e, VolumeError::Ascii { index: 1, offset: 2, .. }), "{e:?}");
        let e = parse_ascii(b"1 2        ", 0, &l).unwrap_err();
        assert!(matches!(e, VolumeError::Ascii { index: 2, offset: 11, .. }), "{e:?}");
        let e = parse_ascii(b"12", 0, &l).unwrap_err();
        assert!(matches!(e, VolumeError::Ascii { index: 0, .. }), "{e:?}");
        let l = Layout::new([2, 1, 1], 1, ScalarType::F32, Endian::Little, &o).unwrap();
        let v = parse_ascii(b"0.5 -1e3", 0, &l).unwrap();
        assert_eq!(v, [0.5f32.to_le_bytes(), (-1000f32).to_le_bytes()].concat());
    }

    #[test]
    fn singular_and_non_finite_matrices_are_faults() {
        let mut m = [[0.7, 0., 0., 1.], [0., 0.9, 0., 2.], [0., 0., 1.3, 3.]];
        assert_eq!(affine_fault(&m), None);
        m[2][2] = 0.0;
        assert!(affine_fault(&m).unwrap().contains("singular"));
        m[2][2] = f64::NAN;
        assert!(affine_fault(&m).unwrap().contains("non-finite"));
        let tiny = [[1e-3, 0., 0., 0.], [0., 1e-3, 0., 0.], [0., 0., 1e-3, 0.]];
        assert_eq!(affine_fault(&tiny), None);
        let flat = [[1., 2., 3., 0.], [1., 2., 3., 0.], [0., 0., 1., 0.]];
        assert!(affine_fault(&flat).is_some());
    }
}
