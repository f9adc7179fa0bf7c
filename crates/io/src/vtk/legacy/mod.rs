//! Legacy VTK (`.vtk`), ASCII or big-endian binary: `POLYDATA`, and `UNSTRUCTURED_GRID` of
//! vertex, line, polygon and strip cells.
//!
//! - [`cursor`]: keyword tokens and values, ASCII or binary.
//! - [`cells`]: cell sections in the classic and the VTK 5.1 layout.
//! - [`attributes`]: `POINT_DATA` / `CELL_DATA` attributes and `FIELD` data.
//!
//! The file is a header (`# vtk DataFile Version`, a title line, `ASCII` or `BINARY`,
//! `DATASET type`), then sections, each a keyword line and its values, in any order.
//! `METADATA` blocks (VTK 8 and later, after an array) are stepped over wherever they are.

mod attributes;
mod cells;
mod cursor;

use lumen_mesh::Csr;

use super::polydata::{check_cells, PolyData};
use super::scalar::Scalar;
use super::Want;
use crate::IoError;
use attributes::Target;
use cursor::{show, Cursor};

/// Reads a legacy VTK file from its bytes.
pub(crate) fn read(bytes: &[u8], want: Want) -> Result<PolyData, IoError> {
    let mut c = Cursor::new(bytes);
    if !c.rest_of_line().starts_with(b"# vtk DataFile") {
        return Err(c.err(0, "not a legacy VTK file: no `# vtk DataFile Version` line"));
    }
    c.rest_of_line(); // the title: anything
    let (encoding, at) = c.word("ASCII or BINARY")?;
    c.binary = match encoding.to_ascii_uppercase().as_str() {
        "ASCII" => false,
        "BINARY" => true,
        _ => return Err(c.err(at, format!("expected ASCII or BINARY, found `{}`", show(encoding)))),
    };
    let (keyword, at) = c.word("DATASET")?;
    if !keyword.eq_ignore_ascii_case("DATASET") {
        return Err(c.err(at, format!("expected DATASET, found `{}`", show(keyword))));
    }
    let (kind, at) = c.word("dataset type")?;
    let grid = match kind.to_ascii_uppercase().as_str() {
        "POLYDATA" => false,
        "UNSTRUCTURED_GRID" => true,
        other => {
            let feature =
                format!("legacy VTK dataset {}: only POLYDATA and UNSTRUCTURED_GRID", show(other));
            return Err(IoError::unsupported(bytes, at, feature));
        }
    };
    c.end_line();
    let mut r = Reader {
        c,
        want,
        grid,
        data: PolyData::default(),
        points_seen: false,
        attributes: None,
        point_data_at: None,
        grid_cells: None,
    };
    r.sections()?;
    r.finish()
}

/// Passes over `METADATA` blocks (lines up to a blank one) to the next keyword.
fn keyword<'a>(c: &mut Cursor<'a>) -> Result<Option<(&'a str, usize)>, IoError> {
    loop {
        let Some((token, at)) = c.token() else { return Ok(None) };
        let Ok(word) = std::str::from_utf8(token) else {
            return Err(c.err(at, format!("`{}` is not a keyword", crate::text::show(token))));
        };
        if !word.eq_ignore_ascii_case("METADATA") {
            return Ok(Some((word, at)));
        }
        c.rest_of_line();
        while c.pos < c.bytes.len() && !c.rest_of_line().trim_ascii().is_empty() {}
    }
}

struct Reader<'a> {
    c: Cursor<'a>,
    want: Want,
    grid: bool,
    data: PolyData,
    points_seen: bool,
    /// The open `POINT_DATA` (true) or `CELL_DATA` section, and its tuple count.
    attributes: Option<(bool, u64)>,
    /// `POINT_DATA`'s tuple count and offset, to check against the points at the end.
    point_data_at: Option<(u64, usize)>,
    /// An unstructured grid's `CELLS`, until `CELL_TYPES` sorts them; and where it was.
    grid_cells: Option<(Csr<u32>, usize)>,
}

impl Reader<'_> {
    fn everything(&self) -> bool {
        self.want == Want::Everything
    }

    fn point_count(&self) -> u64 {
        self.data.points.len() as u64
    }

    fn sections(&mut self) -> Result<(), IoError> {
        while let Some((word, at)) = keyword(&mut self.c)? {
            let upper = word.to_ascii_uppercase();
            match upper.as_str() {
                "POINTS" => self.points(at)?,
                "POLYGONS" | "TRIANGLE_STRIPS" | "LINES" | "VERTICES" if !self.grid => {
                    self.poly_cells(&upper, at)?;
                }
                "CELLS" if self.grid => self.cells(at)?,
                "CELL_TYPES" if self.grid => self.cell_types(at)?,
                "POINT_DATA" | "CELL_DATA" => {
                    let n = self.c.count(&format!("{upper} count"))?;
                    self.c.end_line();
                    let point = upper == "POINT_DATA";
                    if point {
                        if self.point_data_at.is_some() {
                            return Err(self.c.err(at, "second POINT_DATA section"));
                        }
                        self.point_data_at = Some((n, at));
                    }
                    self.attributes = Some((point, n));
                }
                "FIELD" if self.attributes.is_none() => {
                    // Field data of the dataset itself, not of its points.
                    attributes::field(&mut self.c, &mut Target { tuples: 0, keep: None })?;
                }
                _ => {
                    let recognised = match self.attributes {
                        Some((point, tuples)) => {
                            let keep =
                                (point && self.everything()).then_some(&mut self.data.point_data);
                            attributes::read(&mut self.c, &upper, &mut Target { tuples, keep })?
                        }
                        None => false,
                    };
                    if !recognised {
                        let kind = if self.grid { "UNSTRUCTURED_GRID" } else { "POLYDATA" };
                        let message = format!("unknown keyword `{}` in a {kind} file", show(word));
                        return Err(self.c.err(at, message));
                    }
                }
            }
        }
        Ok(())
    }

    fn points(&mut self, at: usize) -> Result<(), IoError> {
        if self.points_seen {
            return Err(self.c.err(at, "second POINTS section"));
        }
        self.points_seen = true;
        let c = &mut self.c;
        let n = c.count("POINTS count")?;
        let (name, ty_at) = c.word("POINTS type")?;
        let Some(ty) = Scalar::legacy(name).filter(|&t| t != Scalar::Bit) else {
            return Err(c.err(ty_at, format!("POINTS: unknown data type `{}`", show(name))));
        };
        c.end_line();
        if n >= u64::from(u32::MAX) {
            let available_bytes = (c.bytes.len() - c.pos) as u64;
            return Err(IoError::CountTooLarge {
                element: "POINTS".into(),
                count: n,
                available_bytes,
            });
        }
        let room = c.check_room(3 * n, ty, "POINTS", 3)?;
        let mut points = Vec::with_capacity(room / 3);
        let mut p = [0f64; 3];
        let mut start = c.pos;
        let read = c.values::<f64>(3 * n, ty, "POINTS", |i, v, at| {
            let k = (i % 3) as usize;
            if k == 0 {
                start = at;
            }
            p[k] = v;
            if k == 2 {
                points.push(p);
            }
            Ok(())
        })?;
        if read < 3 * n {
            let offset = if read % 3 == 0 { c.pos } else { start } as u64;
            return Err(IoError::Truncated { element: "POINTS".into(), index: read / 3, offset });
        }
        self.data.points = points;
        Ok(())
    }

    fn poly_cells(&mut self, section: &str, at: usize) -> Result<(), IoError> {
        let (section, keep): (&'static str, bool) = match section {
            "POLYGONS" => ("POLYGONS", true),
            "TRIANGLE_STRIPS" => ("TRIANGLE_STRIPS", true),
            "LINES" => ("LINES", self.everything()),
            _ => ("VERTICES", self.everything()),
        };
        let point_count = self.point_count();
        let Some(cells) = cells::read(&mut self.c, section, at, keep, point_count)? else {
            return Ok(());
        };
        let slot = match section {
            "POLYGONS" => &mut self.data.polys,
            "TRIANGLE_STRIPS" => &mut self.data.strips,
            "LINES" => &mut self.data.lines,
            _ => &mut self.data.verts,
        };
        if !slot.is_empty() {
            return Err(self.c.err(at, format!("second {section} section")));
        }
        *slot = cells;
        Ok(())
    }

    fn cells(&mut self, at: usize) -> Result<(), IoError> {
        if self.grid_cells.is_some() {
            return Err(self.c.err(at, "second CELLS section"));
        }
        let point_count = self.point_count();
        let cells = cells::read(&mut self.c, "CELLS", at, true, point_count)?;
        self.grid_cells = cells.map(|c| (c, at));
        Ok(())
    }

    /// Sorts the grid's cells by type into vertices, lines, polygons and strips.
    fn cell_types(&mut self, at: usize) -> Result<(), IoError> {
        let Some((cells, _)) = self.grid_cells.take() else {
            return Err(self.c.err(at, "CELL_TYPES before CELLS"));
        };
        // Named by their place in CELLS while that is still known.
        check_cells(&cells, self.data.points.len(), "CELLS", 0)?;
        let c = &mut self.c;
        let n = c.count("CELL_TYPES count")?;
        c.end_line();
        if n != cells.len() as u64 {
            let message = format!("CELL_TYPES has {n} types for {} cells", cells.len());
            return Err(c.err(at, message));
        }
        c.check_room(n, Scalar::I32, "CELL_TYPES", 1)?;
        let everything = self.want == Want::Everything;
        let bytes = c.bytes;
        let d = &mut self.data;
        let mut groups = cells.iter();
        let read = c.values::<i64>(n, Scalar::I32, "CELL_TYPES", |i, ty, at| {
            let cell = groups.next().unwrap_or_default();
            let wrong = |what: &str| {
                let message = format!("cell {i} is a {what} of {} points", cell.len());
                IoError::malformed(bytes, at, message)
            };
            let (slot, keep) = match ty {
                0 => return Ok(()), // VTK_EMPTY_CELL
                1 if cell.len() != 1 => return Err(wrong("vertex")),
                3 if cell.len() != 2 => return Err(wrong("line")),
                5 if cell.len() != 3 => return Err(wrong("triangle")),
                8 | 9 if cell.len() != 4 => return Err(wrong("quad or pixel")),
                1 | 2 => (&mut d.verts, everything),
                3 | 4 => (&mut d.lines, everything),
                5 | 7 | 9 => (&mut d.polys, true),
                8 => {
                    // A pixel's corners go across, not around.
                    [0, 1, 3, 2].iter().for_each(|&k| d.polys.push_value(cell[k]));
                    d.polys.close_group();
                    return Ok(());
                }
                6 => (&mut d.strips, true),
                other => {
                    let feature = format!("cell {i} of type {other} (only 0-, 1- and 2-D cells)");
                    return Err(IoError::unsupported(bytes, at, feature));
                }
            };
            if keep {
                cell.iter().for_each(|&v| slot.push_value(v));
                slot.close_group();
            }
            Ok(())
        })?;
        if read < n {
            let offset = c.pos as u64;
            return Err(IoError::Truncated { element: "CELL_TYPES".into(), index: read, offset });
        }
        Ok(())
    }

    fn finish(mut self) -> Result<PolyData, IoError> {
        if let Some((_, at)) = self.grid_cells {
            return Err(self.c.err(at, "CELLS without CELL_TYPES"));
        }
        let n = self.data.points.len();
        let d = &self.data;
        check_cells(&d.polys, n, if self.grid { "CELLS" } else { "POLYGONS" }, 0)?;
        check_cells(&d.strips, n, if self.grid { "CELLS" } else { "TRIANGLE_STRIPS" }, 0)?;
        check_cells(&d.lines, n, if self.grid { "CELLS" } else { "LINES" }, 0)?;
        check_cells(&d.verts, n, if self.grid { "CELLS" } else { "VERTICES" }, 0)?;
        if let Some((tuples, at)) = self.point_data_at.filter(|&(t, _)| t != n as u64) {
            if self.everything() {
                let message = format!("POINT_DATA has {tuples} tuples for {n} points");
                return Err(self.c.err(at, message));
            }
        }
        self.data.point_data.shrink_to_fit();
        Ok(self.data)
    }
}
