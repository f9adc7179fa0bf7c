//! MetaImage (`.mha` with its data after `ElementDataFile = LOCAL`, `.mhd` with a detached
//! `.raw` or `.zraw`): `Key = Value` lines up to `ElementDataFile`, which ends the header.
//! World coordinates are LPS, ITK's.

use std::path::Path;

use lumen_io::FileBytes;

use crate::read::{
    affine_fault, data_path, in_file, lines, open, voxel_data, DataSpec, Encoding, Layout,
    ReadOptions,
};
use crate::{Endian, Frame, ScalarType, Volume, VolumeError};

/// MetaIO's own limit on the number of dimensions.
const MAX_DIMS: usize = 10;

/// A key's value and its line.
struct Entry {
    value: String,
    line: u64,
}

/// The header: keys (lower case) in file order, and where the data starts.
struct Header {
    entries: Vec<(String, Entry)>,
    /// Offset just past the `ElementDataFile` line.
    data_start: usize,
}

fn error(line: u64, message: impl Into<String>) -> VolumeError {
    VolumeError::Header { format: "MetaImage", line, message: message.into() }
}

/// The start of `s`, for an error message.
fn shown(s: &str) -> String {
    s.chars().take(40).collect()
}

impl Header {
    fn get(&self, key: &str) -> Option<&Entry> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, e)| e)
    }

    /// The first of `keys` given (MetaIO's synonyms, such as Offset, Origin and Position).
    fn any(&self, keys: &[&str]) -> Option<&Entry> {
        keys.iter().find_map(|k| self.get(k))
    }

    fn required(&self, key: &str, spelled: &str) -> Result<&Entry, VolumeError> {
        self.get(key).ok_or_else(|| {
            let last = self.entries.last().map_or(1, |(_, e)| e.line);
            error(last, format!("the required key `{spelled}` is missing"))
        })
    }

    /// `true` for a value starting with T, t or 1, as MetaIO reads booleans.
    fn flag(&self, keys: &[&str], default: bool) -> bool {
        self.any(keys)
            .map_or(default, |e| matches!(e.value.bytes().next(), Some(b'T' | b't' | b'1')))
    }
}

fn parse(bytes: &[u8]) -> Result<Header, VolumeError> {
    let mut entries: Vec<(String, Entry)> = Vec::new();
    let mut last = 0;
    for line in lines(bytes) {
        last = line.number;
        let text = line.text.trim();
        if text.is_empty() {
            continue;
        }
        let Some((key, value)) = text.split_once('=') else {
            return Err(error(line.number, format!("`{}` is not `Key = Value`", shown(text))));
        };
        let key = key.trim().to_ascii_lowercase();
        if let Some((_, first)) = entries.iter().find(|(k, _)| *k == key) {
            return Err(error(
                line.number,
                format!("`{}` given twice (first on line {})", shown(&key), first.line),
            ));
        }
        let done = key == "elementdatafile";
        entries.push((key, Entry { value: value.trim().to_string(), line: line.number }));
        if done {
            return Ok(Header { entries, data_start: line.end });
        }
    }
    Err(error(last + 1, "the header ends without `ElementDataFile`"))
}

/// Whitespace-separated numbers of the value of `e`, exactly `n` of them, all finite.
fn numbers<T: std::str::FromStr>(e: &Entry, n: usize, what: &str) -> Result<Vec<T>, VolumeError> {
    let v = e.value.split_whitespace().map(|s| s.parse::<T>().ok()).collect::<Option<Vec<T>>>();
    match v {
        Some(v) if v.len() == n => Ok(v),
        _ => Err(error(e.line, format!("`{}`: {what} must be {n} numbers", shown(&e.value)))),
    }
}

fn finite(e: &Entry, n: usize, what: &str) -> Result<Vec<f64>, VolumeError> {
    let v: Vec<f64> = numbers(e, n, what)?;
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(error(e.line, format!("{what}: {x} is not finite")));
    }
    Ok(v)
}

/// Reads a MetaImage file's bytes; a detached data file is looked for in `dir` (none: an
/// error).
pub(crate) fn read_metaimage(
    bytes: FileBytes,
    dir: Option<&Path>,
    options: &ReadOptions,
) -> Result<Volume, VolumeError> {
    let h = parse(&bytes)?;
    let e = h.required("ndims", "NDims")?;
    let n: usize = e
        .value
        .parse()
        .map_err(|_| error(e.line, format!("NDims `{}`: a whole number", shown(&e.value))))?;
    if n < 3 {
        return Err(error(e.line, format!("a {n}-D image where a 3-D volume is meant")));
    }
    if n > MAX_DIMS {
        return Err(error(e.line, format!("NDims {n}: MetaImage has at most {MAX_DIMS}")));
    }
    let e = h.required("dimsize", "DimSize")?;
    let dims: Vec<u64> = numbers(e, n, "DimSize")?;
    if dims.contains(&0) {
        return Err(error(e.line, "DimSize: every size must be at least 1"));
    }
    if dims[3..].iter().any(|&d| d != 1) {
        let all: Vec<String> = dims.iter().map(|d| d.to_string()).collect();
        return Err(error(
            e.line,
            format!("{n}-D data where 3-D is meant: DimSize {}", all.join(" ")),
        ));
    }
    if let Some(e) = h.get("elementnumberofchannels") {
        if e.value != "1" {
            return Err(error(
                e.line,
                format!("{} channels per voxel: only one is supported", shown(&e.value)),
            ));
        }
    }
    let scalar = scalar(h.required("elementtype", "ElementType")?)?;
    let msb = h.flag(&["binarydatabyteordermsb", "elementbyteordermsb"], false);
    let endian = if msb { Endian::Big } else { Endian::Little };
    let index_to_world = geometry(&h, n)?;
    let layout = Layout::new([dims[0], dims[1], dims[2]], 1, scalar, endian, options)?;

    let compressed = h.flag(&["compresseddata"], false);
    // MetaIO's default for images is binary.
    let binary = h.flag(&["binarydata"], true);
    let encoding = match (compressed, binary) {
        (true, _) => Encoding::Compressed,
        (false, true) => Encoding::Raw,
        (false, false) => Encoding::Ascii,
    };
    let compressed_len = match h.get("compresseddatasize") {
        Some(e) if compressed => Some(numbers::<u64>(e, 1, "CompressedDataSize")?[0]),
        _ => None,
    };
    // MetaIO seeks to HeaderSize from the start of the stream it reads the data from (this
    // file for LOCAL), and -1 means the data is the last bytes of it.
    let header_size =
        match h.get("headersize") {
            Some(e) => match numbers::<i64>(e, 1, "HeaderSize")?[0] {
                -1 if encoding == Encoding::Raw => Some(None),
                -1 => return Err(error(
                    e.line,
                    "HeaderSize -1 (data at the end of the file) needs uncompressed binary data",
                )),
                s if s > 0 => Some(Some(s as u64)),
                0 => None,
                s => return Err(error(e.line, format!("HeaderSize {s}: a byte count, or -1"))),
            },
            None => None,
        };
    let file = h.required("elementdatafile", "ElementDataFile")?;
    if file.value.is_empty() {
        return Err(error(file.line, "ElementDataFile names no file (LOCAL: the data follows)"));
    }
    let local = file.value.eq_ignore_ascii_case("local");
    let mut spec = DataSpec {
        encoding,
        start: if local { h.data_start } else { 0 },
        line_skip: 0,
        byte_skip: Some(0),
        compressed_len,
    };
    if let Some(skip) = header_size {
        spec.start = 0;
        spec.byte_skip = skip;
    }
    let data = if local {
        voxel_data(bytes, &spec, &layout)?
    } else {
        let name = &file.value;
        if name.eq_ignore_ascii_case("list")
            || name.contains('%')
            || name.split_whitespace().count() > 1
        {
            return Err(error(file.line, "data split over several files is not supported"));
        }
        let path = data_path(dir, name, "MetaImage", file.line)?;
        drop(bytes);
        open(&path)
            .and_then(|data| voxel_data(data, &spec, &layout))
            .map_err(|e| in_file(&path, e))?
    };
    Ok(Volume { dims: layout.dims, index_to_world, frame: Frame::Lps, data, segments: Vec::new() })
}

fn scalar(e: &Entry) -> Result<ScalarType, VolumeError> {
    // MetaIO's sizes: MET_LONG and MET_ULONG are 4 bytes, whatever the platform's long.
    Ok(match e.value.as_str() {
        "MET_CHAR" => ScalarType::I8,
        "MET_UCHAR" => ScalarType::U8,
        "MET_SHORT" => ScalarType::I16,
        "MET_USHORT" => ScalarType::U16,
        "MET_INT" | "MET_LONG" => ScalarType::I32,
        "MET_UINT" | "MET_ULONG" => ScalarType::U32,
        "MET_LONG_LONG" => ScalarType::I64,
        "MET_ULONG_LONG" => ScalarType::U64,
        "MET_FLOAT" => ScalarType::F32,
        "MET_DOUBLE" => ScalarType::F64,
        _ => {
            return Err(error(
                e.line,
                format!("ElementType `{}` is not supported", shown(&e.value)),
            ))
        }
    })
}

/// Spacing, direction and offset as one matrix.
///
/// ITK's MetaImageIO gives axis `i` the direction `TransformMatrix[i*n .. i*n + n]`: the
/// numbers come axis by axis, so each run of three is a column of the direction matrix.
fn geometry(h: &Header, n: usize) -> Result<[[f64; 4]; 3], VolumeError> {
    let spacing = match h.any(&["elementspacing", "elementsize"]) {
        Some(e) => {
            let s = finite(e, n, "ElementSpacing")?;
            if let Some(x) = s.iter().find(|&&x| x <= 0.0) {
                return Err(error(
                    e.line,
                    format!("ElementSpacing: {x}; spacing must be positive"),
                ));
            }
            s
        }
        None => vec![1.0; n],
    };
    let offset = match h.any(&["offset", "origin", "position"]) {
        Some(e) => finite(e, n, "Offset")?,
        None => vec![0.0; n],
    };
    let transform = h.any(&["transformmatrix", "rotation", "orientation"]);
    let direction = match transform {
        Some(e) => finite(e, n * n, "TransformMatrix")?,
        None => (0..n * n).map(|i| if i % (n + 1) == 0 { 1.0 } else { 0.0 }).collect(),
    };
    let mut m = [[0.0; 4]; 3];
    for r in 0..3 {
        for c in 0..3 {
            m[r][c] = direction[c * n + r] * spacing[c];
        }
        m[r][3] = offset[r];
    }
    if let Some(fault) = affine_fault(&m) {
        let line = transform.map_or(1, |e| e.line);
        return Err(error(line, format!("TransformMatrix and ElementSpacing make {fault}")));
    }
    Ok(m)
}
