//! The attributes after `POINT_DATA n` or `CELL_DATA n` (`SCALARS`, `VECTORS`, `FIELD`, ...)
//! and dataset `FIELD` data: read into arrays when wanted, stepped over otherwise.

use super::cursor::{show, Cursor};
use crate::vtk::polydata::DataArray;
use crate::vtk::scalar::Scalar;
use crate::IoError;

/// Where attributes go: the tuple count of the open `POINT_DATA` or `CELL_DATA` section, and
/// whether its arrays are kept.
pub(super) struct Target<'o> {
    pub(super) tuples: u64,
    pub(super) keep: Option<&'o mut Vec<DataArray>>,
}

/// Reads the attribute whose keyword (upper case) the cursor has just passed; false if
/// `keyword` is not an attribute keyword.
pub(super) fn read(c: &mut Cursor<'_>, keyword: &str, t: &mut Target<'_>) -> Result<bool, IoError> {
    let n = t.tuples;
    match keyword {
        "SCALARS" => {
            let name = name(c, keyword)?;
            let ty = c.word("SCALARS type")?;
            // The component count is optional, so the rest of the line decides.
            let rest = c.rest_of_line();
            let components = match rest.split(u8::is_ascii_whitespace).find(|w| !w.is_empty()) {
                Some(w) => {
                    std::str::from_utf8(w).ok().and_then(|w| w.parse().ok()).ok_or_else(|| {
                        c.err(c.pos - 1, format!("SCALARS {name}: bad component count"))
                    })?
                }
                None => 1,
            };
            if c.at_keyword("LOOKUP_TABLE") {
                c.token();
                c.word("lookup table name")?;
                c.end_line();
            }
            array(c, &name, components, n, ty, t)?;
        }
        "COLOR_SCALARS" => {
            let name = name(c, keyword)?;
            let m = c.count("COLOR_SCALARS component count")?;
            c.end_line();
            // Floats in [0, 1] in ASCII files, bytes in binary ones.
            let ty = if c.binary { "unsigned_char" } else { "float" };
            let at = c.pos;
            let before = t.keep.as_deref().map_or(0, Vec::len);
            array(c, &name, m, n, (ty, at), t)?;
            let added = t.keep.as_deref_mut().filter(|k| k.len() > before);
            if let Some(a) = added.and_then(|k| k.last_mut()).filter(|_| c.binary) {
                a.values.iter_mut().for_each(|v| *v /= 255.0);
            }
        }
        "LOOKUP_TABLE" => {
            name(c, keyword)?;
            let size = c.count("LOOKUP_TABLE size")?;
            c.end_line();
            let ty = if c.binary { Scalar::U8 } else { Scalar::F32 };
            c.skip(size.saturating_mul(4), ty, "LOOKUP_TABLE")?;
        }
        "VECTORS" | "NORMALS" | "TENSORS" | "TENSORS6" => {
            let name = name(c, keyword)?;
            let ty = c.word(&format!("{keyword} type"))?;
            c.end_line();
            let components = match keyword {
                "TENSORS" => 9,
                "TENSORS6" => 6,
                _ => 3,
            };
            array(c, &name, components, n, ty, t)?;
        }
        "TEXTURE_COORDINATES" => {
            let name = name(c, keyword)?;
            let dim = c.count("TEXTURE_COORDINATES dimension")?;
            let ty = c.word("TEXTURE_COORDINATES type")?;
            c.end_line();
            array(c, &name, dim, n, ty, t)?;
        }
        "GLOBAL_IDS" | "PEDIGREE_IDS" | "EDGE_FLAGS" => {
            let name = name(c, keyword)?;
            let ty = c.word(&format!("{keyword} type"))?;
            c.end_line();
            array(c, &name, 1, n, ty, t)?;
        }
        "FIELD" => field(c, t)?,
        _ => return Ok(false),
    }
    Ok(true)
}

/// `FIELD name count`, then `count` arrays of `name components tuples type` and values.
pub(super) fn field(c: &mut Cursor<'_>, t: &mut Target<'_>) -> Result<(), IoError> {
    name(c, "FIELD")?;
    let arrays = c.count("FIELD array count")?;
    c.end_line();
    for _ in 0..arrays {
        let Some((word, at)) = super::keyword(c)? else {
            return Err(c.err(c.pos, "file ends inside FIELD data"));
        };
        if word.eq_ignore_ascii_case("NULL_ARRAY") {
            continue;
        }
        let name = decode_name(word, c, at)?;
        let components = c.count(&format!("FIELD array {name} component count"))?;
        let tuples = c.count(&format!("FIELD array {name} tuple count"))?;
        let ty = c.word(&format!("FIELD array {name} type"))?;
        c.end_line();
        array(c, &name, components, tuples, ty, t)?;
    }
    Ok(())
}

fn name(c: &mut Cursor<'_>, keyword: &str) -> Result<String, IoError> {
    let (word, at) = c.word(&format!("{keyword} name"))?;
    decode_name(word, c, at)
}

/// VTK writes names with `%XX` escapes (`%20` for a space).
fn decode_name(word: &str, c: &Cursor<'_>, at: usize) -> Result<String, IoError> {
    let b = word.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            if let Some(v) = hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8(out).map_err(|_| c.err(at, format!("name `{}` is not UTF-8", show(word))))
}

/// One array of `tuples` tuples of `components` values of type `ty` (a name and where it
/// is): kept if the target keeps arrays and the tuples are one per point, else skipped.
fn array(
    c: &mut Cursor<'_>,
    name: &str,
    components: u64,
    tuples: u64,
    (ty, at): (&str, usize),
    t: &mut Target<'_>,
) -> Result<(), IoError> {
    let lower = ty.to_ascii_lowercase();
    if components == 0 {
        return Err(c.err(at, format!("array {name} has no components")));
    }
    let element = format!("array {name}");
    let Some(count) = components.checked_mul(tuples) else {
        return Err(IoError::CountTooLarge {
            element,
            count: tuples,
            available_bytes: (c.bytes.len() - c.pos) as u64,
        });
    };
    if lower == "string" || lower == "utf8_string" {
        if c.binary {
            return Err(IoError::unsupported(c.bytes, at, "string arrays in binary legacy VTK"));
        }
        // One value per line, after the end of the type's line; each line takes a byte, so
        // the loop ends with the file.
        c.rest_of_line();
        for _ in 0..count {
            if c.pos >= c.bytes.len() {
                return Err(c.err(c.pos, format!("file ends inside string {element}")));
            }
            c.rest_of_line();
        }
        return Ok(());
    }
    let Some(ty) = Scalar::legacy(ty) else {
        return Err(c.err(at, format!("{element}: unknown data type `{}`", show(ty))));
    };
    let Some(keep) = t.keep.as_deref_mut().filter(|_| tuples == t.tuples) else {
        return c.skip(count, ty, &element);
    };
    let room = c.check_room(count, ty, &element, components)?;
    let mut values = Vec::with_capacity(room);
    let mut start = c.pos;
    let read = c.values::<f64>(count, ty, &element, |i, v, at| {
        if i % components == 0 {
            start = at;
        }
        values.push(v);
        Ok(())
    })?;
    if read < count {
        let offset = if read % components == 0 { c.pos } else { start };
        let index = read / components;
        return Err(IoError::Truncated { element, index, offset: offset as u64 });
    }
    keep.push(DataArray { name: name.to_owned(), components: components as usize, values });
    Ok(())
}
