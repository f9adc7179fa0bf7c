//! NRRD (`.nrrd`, `.seg.nrrd`, `.nhdr` with its data file): the header's fields checked and
//! turned into a grid, a matrix in the file's `space`, and Slicer's segments.
//!
//! A 3-D file has three spatial axes. A 4-D file reads only as Slicer's layered
//! segmentation: its first axis a `list` (or with a `none` direction) of layers, the
//! voxel's values, and three spatial axes after it.

mod header;
mod segments;

use std::path::Path;

use lumen_io::FileBytes;

use crate::read::{
    affine_fault, data_path, in_file, open, voxel_data, DataSpec, Encoding, Layout, ReadOptions,
};
use crate::{Endian, Frame, ScalarType, Volume, VolumeError};
use header::{error, shown, vectors, Entry, Header};

/// Reads a NRRD file's bytes; a detached data file is looked for in `dir` (none: an error).
pub(crate) fn read_nrrd(
    bytes: FileBytes,
    dir: Option<&Path>,
    options: &ReadOptions,
) -> Result<Volume, VolumeError> {
    let h = header::parse(&bytes)?;
    let dimension = dimension(&h)?;
    let sizes = sizes(&h, dimension)?;
    let (scalar, encoding) = (scalar(&h)?, encoding(&h)?);
    let endian = endian(&h, scalar, encoding)?;
    let axes = Axes::of(&h, &sizes)?;
    let (index_to_world, frame) = geometry(&h, &axes)?;
    let dims = axes.spatial.map(|a| sizes[a]);
    let layout = Layout::new(dims, axes.components, scalar, endian, options)?;
    let segments = segments::segments(&h.key_values, layout.components)?;
    let mut spec = data_spec(&h, encoding)?;
    let data = match h.get("data file") {
        None => {
            spec.start = h.data_start.ok_or_else(|| {
                error(h.lines + 1, "the header ends without the blank line that starts the data")
            })?;
            voxel_data(bytes, &spec, &layout)?
        }
        Some(Entry { value, line }) => {
            if value == "LIST" || (value.contains('%') && value.split_whitespace().count() >= 4) {
                return Err(error(*line, "data split over several files is not supported"));
            }
            let path = data_path(dir, value, "NRRD", *line)?;
            drop(bytes);
            open(&path)
                .and_then(|data| voxel_data(data, &spec, &layout))
                .map_err(|e| in_file(&path, e))?
        }
    };
    Ok(Volume { dims: layout.dims, index_to_world, frame, data, segments })
}

fn required<'a>(h: &'a Header, name: &str) -> Result<&'a Entry, VolumeError> {
    h.get(name).ok_or_else(|| error(h.lines + 1, format!("the required field `{name}` is missing")))
}

fn dimension(h: &Header) -> Result<usize, VolumeError> {
    let e = required(h, "dimension")?;
    let d: usize = e
        .value
        .parse()
        .map_err(|_| error(e.line, format!("`{}` is not a dimension", shown(&e.value))))?;
    match d {
        3 | 4 => Ok(d),
        0..=2 => Err(error(e.line, format!("a {d}-D image where a 3-D volume is meant"))),
        _ => Err(error(e.line, format!("{d}-D data where 3-D is meant"))),
    }
}

fn sizes(h: &Header, dimension: usize) -> Result<Vec<u64>, VolumeError> {
    let e = required(h, "sizes")?;
    let sizes = e
        .value
        .split_whitespace()
        .map(|s| s.parse::<u64>().ok().filter(|&n| n >= 1))
        .collect::<Option<Vec<u64>>>()
        .ok_or_else(|| {
            error(
                e.line,
                format!("`{}`: sizes must be whole numbers of at least 1", shown(&e.value)),
            )
        })?;
    if sizes.len() != dimension {
        return Err(error(e.line, format!("{} sizes for dimension {dimension}", sizes.len())));
    }
    Ok(sizes)
}

fn scalar(h: &Header) -> Result<ScalarType, VolumeError> {
    let e = required(h, "type")?;
    let name = e.value.split_whitespace().collect::<Vec<_>>().join(" ").to_ascii_lowercase();
    Ok(match name.as_str() {
        "signed char" | "int8" | "int8_t" => ScalarType::I8,
        "uchar" | "unsigned char" | "uint8" | "uint8_t" => ScalarType::U8,
        "short" | "short int" | "signed short" | "signed short int" | "int16" | "int16_t" => {
            ScalarType::I16
        }
        "ushort" | "unsigned short" | "unsigned short int" | "uint16" | "uint16_t" => {
            ScalarType::U16
        }
        "int" | "signed int" | "int32" | "int32_t" => ScalarType::I32,
        "uint" | "unsigned int" | "uint32" | "uint32_t" => ScalarType::U32,
        "longlong"
        | "long long"
        | "long long int"
        | "signed long long"
        | "signed long long int"
        | "int64"
        | "int64_t" => ScalarType::I64,
        "ulonglong" | "unsigned long long" | "unsigned long long int" | "uint64" | "uint64_t" => {
            ScalarType::U64
        }
        "float" => ScalarType::F32,
        "double" => ScalarType::F64,
        _ => return Err(error(e.line, format!("type `{}` is not supported", shown(&e.value)))),
    })
}

fn encoding(h: &Header) -> Result<Encoding, VolumeError> {
    let e = required(h, "encoding")?;
    Ok(match e.value.to_ascii_lowercase().as_str() {
        "raw" => Encoding::Raw,
        "gzip" | "gz" => Encoding::Compressed,
        "ascii" | "text" | "txt" => Encoding::Ascii,
        _ => {
            return Err(error(
                e.line,
                format!(
                    "encoding `{}` is not supported (raw, gzip and ascii are)",
                    shown(&e.value)
                ),
            ))
        }
    })
}

fn endian(h: &Header, scalar: ScalarType, encoding: Encoding) -> Result<Endian, VolumeError> {
    match h.get("endian") {
        Some(e) => match e.value.to_ascii_lowercase().as_str() {
            "little" => Ok(Endian::Little),
            "big" => Ok(Endian::Big),
            _ => Err(error(e.line, format!("endian `{}`: little or big", shown(&e.value)))),
        },
        // Text has no byte order, nor does a single byte.
        None if scalar.size() == 1 || encoding == Encoding::Ascii => Ok(Endian::Little),
        None => Err(error(
            required(h, "type")?.line,
            format!("{scalar:?} values need an `endian` field"),
        )),
    }
}

/// Which axes are the volume's i, j, k, and how many values each voxel holds.
/// A per-axis field `key` parsed, if present: one value for each of the `dimension` axes, or
/// an error at its line naming how many `what` it has.
fn per_axis<T>(
    h: &Header,
    key: &str,
    what: &str,
    dimension: usize,
    parse: impl Fn(&str, u64) -> Result<Vec<T>, VolumeError>,
) -> Result<Option<Vec<T>>, VolumeError> {
    let Some(e) = h.get(key) else { return Ok(None) };
    let v = parse(&e.value, e.line)?;
    if v.len() != dimension {
        return Err(error(e.line, format!("{} {what} for dimension {dimension}", v.len())));
    }
    Ok(Some(v))
}

struct Axes {
    spatial: [usize; 3],
    components: u64,
    dimension: usize,
}

impl Axes {
    fn of(h: &Header, sizes: &[u64]) -> Result<Self, VolumeError> {
        let directions = per_axis(h, "space directions", "directions", sizes.len(), vectors)?;
        let kinds = per_axis(h, "kinds", "kinds", sizes.len(), |value, _| {
            Ok(value.split_whitespace().map(|k| k.to_ascii_lowercase()).collect())
        })?;
        // An axis is spatial unless its direction is `none` or its kind a range kind
        // (list, vector, a colour, a matrix, ...).
        let spatial = |a: usize| {
            let none = directions.as_ref().is_some_and(|d| d[a].is_none());
            let range = kinds.as_ref().is_some_and(|k| {
                !matches!(k[a].as_str(), "domain" | "space" | "time" | "???" | "none")
            });
            !(none || range)
        };
        let line = |name: &str| h.get(name).map_or(h.lines + 1, |e| e.line);
        if sizes.len() == 3 {
            if let Some(a) = (0..3).find(|&a| !spatial(a)) {
                let at = if directions.as_ref().is_some_and(|d| d[a].is_none()) {
                    line("space directions")
                } else {
                    line("kinds")
                };
                return Err(error(at, format!("axis {a} is not spatial; a volume needs three")));
            }
            return Ok(Self { spatial: [0, 1, 2], components: 1, dimension: 3 });
        }
        if spatial(0) || !(1..4).all(spatial) {
            let s: Vec<String> = sizes.iter().map(|s| s.to_string()).collect();
            return Err(error(
                line("dimension"),
                format!(
                    "4-D data where 3-D is meant: sizes {} (only a layered segmentation, its \
                     first axis a list of layers, reads as 4-D)",
                    s.join(" ")
                ),
            ));
        }
        Ok(Self { spatial: [1, 2, 3], components: sizes[0], dimension: 4 })
    }
}

/// The index-to-world matrix of the spatial axes, and its frame.
fn geometry(h: &Header, axes: &Axes) -> Result<([[f64; 4]; 3], Frame), VolumeError> {
    let (frame, flip_x) = frame(h)?;
    let origin = match h.get("space origin") {
        Some(e) => match vectors(&e.value, e.line)?.as_slice() {
            [Some(o)] if o.len() == 3 && o.iter().all(|v| v.is_finite()) => [o[0], o[1], o[2]],
            _ => {
                return Err(error(
                    e.line,
                    format!("`{}`: the origin must be one finite (x,y,z)", shown(&e.value)),
                ))
            }
        },
        None => [0.0; 3],
    };
    let mut m = [[0.0; 4]; 3];
    for r in 0..3 {
        m[r][3] = origin[r];
    }
    if let Some(e) = h.get("space directions") {
        let v = vectors(&e.value, e.line)?;
        for (c, &a) in axes.spatial.iter().enumerate() {
            match &v[a] {
                Some(d) if d.len() == 3 => (0..3).for_each(|r| m[r][c] = d[r]),
                _ => {
                    return Err(error(e.line, format!("axis {a}: a direction needs 3 components")))
                }
            }
        }
        if let Some(fault) = affine_fault(&m) {
            return Err(error(e.line, format!("the space directions make {fault}")));
        }
    } else {
        let spacings = match h.get("spacings") {
            Some(e) => {
                let s = e
                    .value
                    .split_whitespace()
                    .map(|s| s.parse::<f64>().ok())
                    .collect::<Option<Vec<_>>>();
                match s {
                    Some(s) if s.len() == axes.dimension => Some((s, e.line)),
                    _ => {
                        return Err(error(
                            e.line,
                            format!("`{}`: one number (or nan) per axis", shown(&e.value)),
                        ))
                    }
                }
            }
            None => None,
        };
        for (c, &a) in axes.spatial.iter().enumerate() {
            let s = match &spacings {
                Some((s, line)) => {
                    let v = s[a];
                    // Negative spacing is a flipped axis; zero or unknown places nothing.
                    if !v.is_finite() || v == 0.0 {
                        return Err(error(
                            *line,
                            format!("axis {a}: spacing {v} must be finite and non-zero"),
                        ));
                    }
                    v
                }
                None => 1.0,
            };
            m[c][c] = s;
        }
        if let (Some(fault), Some((_, line))) = (affine_fault(&m), &spacings) {
            return Err(error(*line, format!("the spacings make {fault}")));
        }
    }
    if flip_x {
        m[0].iter_mut().for_each(|v| *v = -*v);
    }
    Ok((m, frame))
}

/// The frame of the `space` field, and whether x must be negated to reach it (left-anterior-
/// superior becomes RAS). Without a `space`, LPS, as ITK assumes.
fn frame(h: &Header) -> Result<(Frame, bool), VolumeError> {
    if let Some(e) = h.get("space dimension") {
        if e.value.trim() != "3" {
            return Err(error(
                e.line,
                format!("space dimension {}: only 3-D spaces are supported", shown(&e.value)),
            ));
        }
    }
    let Some(e) = h.get("space") else { return Ok((Frame::Lps, false)) };
    Ok(match e.value.to_ascii_lowercase().as_str() {
        "right-anterior-superior" | "ras" => (Frame::Ras, false),
        "left-posterior-superior" | "lps" => (Frame::Lps, false),
        "left-anterior-superior" | "las" => (Frame::Ras, true),
        // No anatomical meaning; ITK leaves it unconverted, which makes it LPS.
        "3d-right-handed" => (Frame::Lps, false),
        "scanner-xyz" => {
            return Err(error(
                e.line,
                "space scanner-xyz has no patient orientation; lumen needs RAS or LPS",
            ))
        }
        _ => {
            return Err(error(
                e.line,
                format!("space `{}` is not a 3-D patient space (RAS, LPS, LAS)", shown(&e.value)),
            ))
        }
    })
}

/// Where the data is: line and byte skips, checked.
fn data_spec(h: &Header, encoding: Encoding) -> Result<DataSpec, VolumeError> {
    let line_skip = match h.get("line skip") {
        Some(e) => e.value.parse::<u64>().map_err(|_| {
            error(e.line, format!("line skip `{}`: a whole number", shown(&e.value)))
        })?,
        None => 0,
    };
    let byte_skip = match h.get("byte skip") {
        Some(e) => match e.value.parse::<i64>() {
            Ok(-1) if encoding == Encoding::Raw => None,
            Ok(-1) => {
                return Err(error(
                    e.line,
                    "byte skip -1 (data at the end of the file) needs raw encoding",
                ))
            }
            Ok(n) if n >= 0 => Some(n as u64),
            _ => {
                return Err(error(
                    e.line,
                    format!("byte skip `{}`: a whole number, or -1", shown(&e.value)),
                ))
            }
        },
        None => Some(0),
    };
    Ok(DataSpec { encoding, start: 0, line_skip, byte_skip, compressed_len: None })
}
