//! A legacy cell section (`POLYGONS`, `LINES`, `CELLS`, ...) in either of its layouts: the
//! classic `n i0 i1 ...` per cell, or VTK 5.1's `OFFSETS` and `CONNECTIVITY` arrays.

use lumen_mesh::Csr;

use super::cursor::{show, Cursor};
use crate::vtk::polydata::CellsBuilder;
use crate::vtk::scalar::Scalar;
use crate::IoError;

/// Reads the section whose keyword the cursor has just passed; `None` if `keep` is false, in
/// which case its data is only stepped over. `point_count` is for errors only: indices are
/// checked against the points once the whole file is read.
pub(super) fn read(
    c: &mut Cursor<'_>,
    section: &'static str,
    keyword_at: usize,
    keep: bool,
    point_count: u64,
) -> Result<Option<Csr<u32>>, IoError> {
    let a = c.count(&format!("{section} cell count"))?;
    let b = c.count(&format!("{section} size"))?;
    c.end_line();
    if c.at_keyword("OFFSETS") {
        modern(c, section, a, b, keep, point_count)
    } else {
        classic(c, section, keyword_at, a, b, keep, point_count)
    }
}

fn out_of_range(section: &'static str, cell: u64, point: i64, point_count: u64) -> IoError {
    IoError::CellOutOfRange { section, cell, point, point_count }
}

fn too_many(section: &str, count: u64, c: &Cursor<'_>) -> IoError {
    IoError::CountTooLarge {
        element: section.to_owned(),
        count,
        available_bytes: (c.bytes.len() - c.pos) as u64,
    }
}

/// `n` cells in `size` values, each cell its point count then its indices (int32 in binary
/// files).
fn classic(
    c: &mut Cursor<'_>,
    section: &'static str,
    keyword_at: usize,
    n: u64,
    size: u64,
    keep: bool,
    point_count: u64,
) -> Result<Option<Csr<u32>>, IoError> {
    if n > size {
        return Err(c.err(keyword_at, format!("{section}: {n} cells cannot fit in {size} values")));
    }
    // Data that stops early is reported at the cell it stops in, which takes a walk.
    let room = match c.check_room(size, Scalar::I32, section, 1) {
        Ok(room) => room,
        Err(IoError::Truncated { .. }) => (c.bytes.len() - c.pos) / 4,
        Err(e) => return Err(e),
    };
    if !keep && room as u64 == size {
        c.skip(size, Scalar::I32, section)?;
        return Ok(None);
    }
    let cells = n.min(room as u64);
    let mut out = CellsBuilder::with_capacity(cells, room as u64 - cells);
    let mut cell = 0u64;
    // Points still to read in the open cell, and where it started.
    let mut open: Option<(u64, usize)> = None;
    let bytes = c.bytes;
    let read = c.values::<i64>(size, Scalar::I32, section, |i, v, at| match open {
        None if cell == n => Err(IoError::malformed(
            bytes,
            at,
            format!("{section}: its {n} cells end after {i} of the {size} values declared"),
        )),
        None => {
            if v < 0 {
                let message = format!("{section} cell {cell} has {v} points");
                return Err(IoError::malformed(bytes, at, message));
            }
            open = Some((v as u64, at));
            if v == 0 {
                out.close();
                open = None;
                cell += 1;
            }
            Ok(())
        }
        Some((left, start)) => {
            if v < 0 || v >= i64::from(u32::MAX) {
                return Err(out_of_range(section, cell, v, point_count));
            }
            if keep && !out.push(v as u32) {
                return Err(IoError::CountTooLarge {
                    element: section.to_owned(),
                    count: size,
                    available_bytes: 0,
                });
            }
            if left == 1 {
                out.close();
                open = None;
                cell += 1;
            } else {
                open = Some((left - 1, start));
            }
            Ok(())
        }
    });
    let read = read?;
    if read < size {
        let offset = open.map_or(c.pos, |(_, start)| start) as u64;
        return Err(IoError::Truncated { element: section.to_owned(), index: cell, offset });
    }
    if cell < n || open.is_some() {
        let message = format!("{section}: {size} values hold {cell} whole cells, not {n}");
        return Err(c.err(keyword_at, message));
    }
    Ok(keep.then_some(out.cells))
}

/// `offsets` offsets (cells + 1, from 0 to `connectivity`) and `connectivity` indices.
fn modern(
    c: &mut Cursor<'_>,
    section: &'static str,
    offsets: u64,
    connectivity: u64,
    keep: bool,
    point_count: u64,
) -> Result<Option<Csr<u32>>, IoError> {
    let ty = array_header(c, "OFFSETS", section)?;
    let element = format!("{section} OFFSETS");
    let room = c.check_room(offsets, ty, &element, 1)?;
    if connectivity >= u64::from(u32::MAX) {
        return Err(too_many(section, connectivity, c));
    }
    let mut starts: Vec<u32> = Vec::with_capacity(if keep { room.max(1) } else { 0 });
    let mut last = 0i64;
    let bytes = c.bytes;
    let read = c.values::<i64>(offsets, ty, &element, |i, v, at| {
        let first_ok = i > 0 || v == 0;
        if !first_ok || v < last || v as u64 > connectivity {
            let message = format!(
                "{section} offset {i} is {v}: offsets rise from 0 to the {connectivity} indices"
            );
            return Err(IoError::malformed(bytes, at, message));
        }
        last = v;
        if keep {
            starts.push(v as u32);
        }
        Ok(())
    });
    let read = read?;
    if read < offsets {
        return Err(IoError::Truncated { element, index: read, offset: c.pos as u64 });
    }
    if last as u64 != connectivity {
        let message =
            format!("{section}: offsets end at {last}, not at the {connectivity} indices");
        return Err(c.err(c.pos, message));
    }
    let ty = array_header(c, "CONNECTIVITY", section)?;
    let element = format!("{section} CONNECTIVITY");
    let room = c.check_room(connectivity, ty, &element, 1)?;
    if !keep {
        c.skip(connectivity, ty, &element)?;
        return Ok(None);
    }
    if starts.is_empty() {
        starts.push(0);
    }
    let mut indices: Vec<u32> = Vec::with_capacity(room);
    let read = c.values::<i64>(connectivity, ty, &element, |i, v, _| {
        if v < 0 || v >= i64::from(u32::MAX) {
            let cell = starts.partition_point(|&o| u64::from(o) <= i) - 1;
            return Err(out_of_range(section, cell as u64, v, point_count));
        }
        indices.push(v as u32);
        Ok(())
    })?;
    if read < connectivity {
        return Err(IoError::Truncated { element, index: read, offset: c.pos as u64 });
    }
    Ok(Some(Csr::from_parts(starts, indices)))
}

/// The `OFFSETS type` or `CONNECTIVITY type` line before an array; an integer type.
fn array_header(c: &mut Cursor<'_>, keyword: &str, section: &str) -> Result<Scalar, IoError> {
    let (word, at) = c.word(keyword)?;
    if !word.eq_ignore_ascii_case(keyword) {
        return Err(c.err(at, format!("{section}: expected `{keyword}`, found `{}`", show(word))));
    }
    let (name, at) = c.word(&format!("{section} {keyword} type"))?;
    let Some(ty) = Scalar::legacy(name).filter(|t| t.is_integer() && *t != Scalar::Bit) else {
        let message = format!("{section} {keyword}: `{}` is not an integer type", show(name));
        return Err(c.err(at, message));
    };
    c.end_line();
    Ok(ty)
}
