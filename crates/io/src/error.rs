//! The one error type of reading and writing files, each variant saying where it went wrong.

use std::path::PathBuf;

use thiserror::Error;

/// The most a gzip-compressed input may inflate, relative to its compressed size (ASCII
/// meshes compress about 5 to 10 times; a bomb, thousands).
pub const GZIP_RATIO: u64 = 64;

/// What went wrong reading a mesh or writing a result, and where.
///
/// Bad input is always one of these, never a panic. Element and face indices count from 0
/// in file order; line numbers count from 1; byte offsets are from the start of the file.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum IoError {
    /// The operating system refused to open, read, write or rename a file.
    #[error("cannot read or write {}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The extension names no format this crate reads or writes.
    #[error(
        "{}: unknown format (expected .ply, .stl, .obj, .vtk or .vtp, each optionally .gz; \
         .csv, .ply, .json, .swc or .obj for centerlines)",
        path.display()
    )]
    UnknownFormat {
        /// The file concerned.
        path: PathBuf,
    },
    /// A gzip-compressed file inflates past the bound (a decompression bomb, or not a mesh).
    #[error("{}: decompresses to more than {limit} bytes, over {GZIP_RATIO} times its size", path.display())]
    Inflated {
        /// The file concerned.
        path: PathBuf,
        /// The bound it passed.
        limit: u64,
    },
    /// A PLY header line is malformed, or the header as a whole is inconsistent.
    #[error("PLY header line {line}: {message}")]
    Header {
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A line of a text format (ASCII PLY, ASCII STL, OBJ) cannot be parsed.
    #[error("line {line}: {message}")]
    Parse {
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// Binary data ends before the records the header declares.
    #[error("data ends inside {element} {index}, which starts at byte {offset}")]
    Truncated {
        /// The element (PLY element name, or "triangle" for STL).
        element: String,
        /// Index of the first incomplete record.
        index: u64,
        /// Byte offset where that record starts.
        offset: u64,
    },
    /// A declared count is more than the rest of the file could possibly hold, or more than
    /// u32 indices can address; refused before anything is allocated for it.
    #[error("{count} {element} records declared, but only {available_bytes} bytes of data remain")]
    CountTooLarge {
        /// The element.
        element: String,
        /// The count the header declares.
        count: u64,
        /// Bytes left in the file after the point where the records start.
        available_bytes: u64,
    },
    /// A face refers to a vertex that does not exist (negative or past the end).
    #[error("face {face} refers to vertex {vertex}, but there are {vertex_count} vertices")]
    IndexOutOfRange {
        /// Index of the face (polygon) in the file.
        face: u64,
        /// The index as written.
        vertex: i64,
        /// How many vertices the file declares.
        vertex_count: u64,
    },
    /// A coordinate is NaN or infinite.
    #[error("{element} {index} has a non-finite coordinate {value}")]
    NonFinite {
        /// "vertex" (PLY, OBJ) or "triangle" (STL, whose vertices are per triangle).
        element: &'static str,
        /// Index of the vertex or triangle.
        index: u64,
        /// The offending value.
        value: f32,
    },
    /// A polygon with fewer than three vertices.
    #[error("face {face} has {count} vertices; a polygon needs at least 3")]
    BadFace {
        /// Index of the face in the file.
        face: u64,
        /// The vertex count it declares.
        count: i64,
    },
    /// A negative length for a list property of an element other than faces.
    #[error("{element} {index} at byte {offset} has a list of negative length {count}")]
    BadListCount {
        /// The element.
        element: String,
        /// Index of the record.
        index: u64,
        /// Byte offset where the record starts.
        offset: u64,
        /// The length read.
        count: i64,
    },
    /// A VTK file (legacy or XML) is malformed: a bad keyword, attribute, number, tag or
    /// data array. The line counts newline bytes before the offset, binary data included.
    #[error("line {line} (byte {offset}): {message}")]
    Malformed {
        /// 1-based line number.
        line: u64,
        /// Byte offset of the offending token, tag or data.
        offset: u64,
        /// What is wrong.
        message: String,
    },
    /// A VTK cell refers to a point that does not exist (negative or past the end).
    #[error("{section} cell {cell} refers to point {point}, but there are {point_count} points")]
    CellOutOfRange {
        /// The cells' section as the file names it: `POLYGONS`, `TRIANGLE_STRIPS`, `LINES`,
        /// `VERTICES` or `CELLS` (legacy); `Polys`, `Strips`, `Lines` or `Verts` (XML).
        section: &'static str,
        /// Index of the cell in its section, counting on across XML pieces.
        cell: u64,
        /// The index as written (local to its piece in XML).
        point: i64,
        /// How many points the file (or piece) declares.
        point_count: u64,
    },
    /// Valid in its format, but a feature this reader does not handle.
    #[error("line {line}: unsupported: {feature}")]
    Unsupported {
        /// 1-based line number of the declaration.
        line: u64,
        /// What is not supported.
        feature: String,
    },
    /// The decoded buffers break a mesh invariant (for example more than u32 ids allow).
    #[error(transparent)]
    Mesh(#[from] lumen_mesh::MeshError),
}

impl IoError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io { path: path.into(), source }
    }

    pub(crate) fn parse(line: u64, message: impl Into<String>) -> Self {
        Self::Parse { line, message: message.into() }
    }

    pub(crate) fn header(line: u64, message: impl Into<String>) -> Self {
        Self::Header { line, message: message.into() }
    }

    /// A [`IoError::Malformed`] at `offset` in `bytes`, its line counted here: only errors pay
    /// for the count.
    pub(crate) fn malformed(bytes: &[u8], offset: usize, message: impl Into<String>) -> Self {
        Self::Malformed {
            line: crate::text::line_at(bytes, offset),
            offset: offset as u64,
            message: message.into(),
        }
    }

    /// A [`IoError::Unsupported`] for the line holding `offset` in `bytes`.
    pub(crate) fn unsupported(bytes: &[u8], offset: usize, feature: impl Into<String>) -> Self {
        Self::Unsupported { line: crate::text::line_at(bytes, offset), feature: feature.into() }
    }
}
