//! The one error type of lumen-volume: reading, writing and meshing volumes, each variant
//! saying what and where (the file, the header line or field, the byte offset, the voxel).

use std::path::PathBuf;

use thiserror::Error;

/// What went wrong with a volume, and where.
///
/// Bad input is always one of these, never a panic. Header lines count from 1, byte offsets
/// from the start of the file (or of the inflated data, where that is said), voxel indices
/// from 0.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum VolumeError {
    /// The operating system refused to open, read or write a file.
    #[error("cannot read or write {}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Writing failed (lumen-io's atomic writer).
    #[error(transparent)]
    Write(#[from] lumen_io::IoError),
    /// Nothing to mesh: no voxel is selected. `present` lists what the volume holds (labels
    /// with their voxel counts, or segment names, or the value range).
    #[error("{selection}: no voxel selected; the volume holds {present}")]
    EmptySelection {
        /// The selection, as the user gave it (`label 3`, `non-zero`, `iso 0.5`).
        selection: String,
        /// What there is instead.
        present: String,
    },
    /// Voxels are selected, but the surface holds nothing: a voxel under 1/2 in its 3 x 3 x 3
    /// neighbourhood is kept only with a selected face neighbour, and none has one (each is
    /// alone, or meets the others at edges or corners only). `lo` and `hi` are the selected
    /// voxels' box, as (i, j, k).
    #[error("{selection}: no two of its voxels (from voxel {lo:?} to {hi:?}) share a face, so it has no surface")]
    Scattered {
        /// The selection, as the user gave it.
        selection: String,
        /// The least voxel index of the selection along each axis.
        lo: [usize; 3],
        /// The largest.
        hi: [usize; 3],
    },
    /// A label name that is neither a segment of the file nor a known class name.
    #[error(
        "label `{name}`: not a segment of this file ({segments}) nor a TotalSegmentator class"
    )]
    UnknownLabel {
        /// The name asked for.
        name: String,
        /// The file's segment names, or `none`.
        segments: String,
    },
    /// A selection that does not fit the data (`--iso` on labels, a fractional label, ...).
    #[error("{0}")]
    BadSelection(String),
    /// A volume built in memory whose data does not fill its grid.
    #[error("{voxels} voxels of data for a grid of {dims:?}")]
    DataSize {
        /// The grid.
        dims: [usize; 3],
        /// Voxels the data holds.
        voxels: usize,
    },
    /// The surface would need more vertices than u32 indices address.
    #[error("the surface needs {vertices} vertices, more than a mesh can index")]
    TooManyVertices {
        /// Vertices it would need.
        vertices: u64,
    },
    /// The surface is not a valid mesh (a bug in meshing, reported rather than panicking).
    #[error(transparent)]
    Mesh(#[from] lumen_mesh::MeshError),
    /// The extension names no volume format (`.nii`, `.nii.gz`, `.nrrd`, `.nhdr`, `.mha`,
    /// `.mhd`).
    #[error(
        "{}: unknown volume format (expected .nii, .nii.gz, .nrrd, .seg.nrrd, .nhdr, .mha or .mhd)",
        path.display()
    )]
    UnknownFormat {
        /// The file concerned.
        path: PathBuf,
    },
    /// Something went wrong inside a file: `source` says what and where in it.
    #[error("reading {}", path.display())]
    File {
        /// The file: a header, or the data file it names.
        path: PathBuf,
        /// What went wrong there.
        #[source]
        source: Box<VolumeError>,
    },
    /// A NRRD or MetaImage header line is malformed, or the header as a whole does not
    /// describe a volume this crate reads (4-D data, a missing field, an unsupported type).
    #[error("{format} header line {line}: {message}")]
    Header {
        /// `NRRD` or `MetaImage`.
        format: &'static str,
        /// 1-based line number (one past the last line when the header ends early).
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A NIfTI header field holds a value that is invalid or not supported.
    #[error("NIfTI field {field} (byte {offset}): {message}")]
    NiftiField {
        /// The field as the standard names it (`dim[4]`, `pixdim[2]`, `srow_x`, `datatype`).
        field: String,
        /// Its byte offset in the header.
        offset: u64,
        /// What is wrong.
        message: String,
    },
    /// The header names a separate data file, but only the header's bytes were given
    /// ([`read_volume_bytes`](crate::read_volume_bytes)); read it by path instead.
    #[error("{format} header line {line}: the data is in a separate file `{file}`; read the header by its path")]
    DetachedData {
        /// `NRRD` or `MetaImage`.
        format: &'static str,
        /// 1-based line of the field naming the file.
        line: u64,
        /// The file as the header names it.
        file: String,
    },
    /// The file ends before the bytes the header declares.
    #[error(
        "{what} needs {needed} bytes from byte {offset}, but the data ends {available} bytes on"
    )]
    Truncated {
        /// What was being read (`NIfTI-1 header`, `voxel data`, ...).
        what: String,
        /// Byte offset where it starts (in the inflated stream for compressed data).
        offset: u64,
        /// Bytes it needs.
        needed: u64,
        /// Bytes there are from `offset` on.
        available: u64,
    },
    /// The voxel count of these dimensions (times the values per voxel and their size)
    /// overflows the integers that count it.
    #[error("dimensions {dims:?}: the voxel count overflows")]
    DimsOverflow {
        /// The dimensions as declared, the values per voxel last where there are several.
        dims: Vec<u64>,
    },
    /// The declared voxel data is larger than the reader's limit.
    #[error(
        "{declared} bytes of voxel data declared, more than the limit of {limit} bytes \
         (ReadOptions::max_bytes, 4 GiB by default); raise the limit to read this file"
    )]
    TooLarge {
        /// Bytes the header declares.
        declared: u64,
        /// The limit in force.
        limit: u64,
    },
    /// Compressed data declares more bytes than deflate can produce from it (at most 1032
    /// bytes per compressed byte): a corrupt or hostile header, refused before allocating.
    #[error(
        "{declared} bytes declared from {compressed} compressed bytes at byte {offset}: \
         deflate inflates at most 1032 times"
    )]
    Implausible {
        /// Bytes the header declares (voxel data plus any bytes skipped before it).
        declared: u64,
        /// Compressed bytes there are.
        compressed: u64,
        /// Where the compressed data starts in the file.
        offset: u64,
    },
    /// Compressed data inflates past the size the header declares.
    #[error("compressed data at byte {offset} inflates past the {declared} bytes declared")]
    InflateOverrun {
        /// Where the compressed data starts in the file.
        offset: u64,
        /// Bytes the header declares.
        declared: u64,
    },
    /// Compressed data ends before the size the header declares.
    #[error("compressed data at byte {offset} inflates to {inflated} bytes, short of the {declared} declared")]
    InflateShort {
        /// Where the compressed data starts in the file.
        offset: u64,
        /// Bytes the header declares.
        declared: u64,
        /// Bytes it gave.
        inflated: u64,
    },
    /// Compressed data is not a valid gzip or zlib stream.
    #[error(
        "compressed data at byte {offset} is corrupt after {inflated} inflated bytes: {message}"
    )]
    InflateCorrupt {
        /// Where the compressed data starts in the file.
        offset: u64,
        /// Bytes inflated before the fault.
        inflated: u64,
        /// The decoder's complaint.
        message: String,
    },
    /// An ASCII-encoded voxel value cannot be read, or the values run out.
    #[error("ASCII voxel value {index} (byte {offset}): {message}")]
    Ascii {
        /// 0-based index of the value.
        index: u64,
        /// Byte offset of the value, or of the end of the data when values run out.
        offset: u64,
        /// What is wrong.
        message: String,
    },
    /// The volume cannot be written to this format (more than one value per voxel, or
    /// dimensions past the format's integers).
    #[error("cannot write {}: {reason}", path.display())]
    CannotWrite {
        /// The file that was to be written.
        path: PathBuf,
        /// Why not.
        reason: String,
    },
}
