//! VTK XML PolyData (`.vtp`): `<VTKFile type="PolyData">`, its `<Piece>`s concatenated.
//!
//! - [`document`]: the XML itself, just enough of it.
//! - [`base64`]: VTK's base64, runs padded apart.
//! - [`array`]: a `<DataArray>`'s values in any format, compressed or not.
//!
//! Each piece has `Points` (one array of three components), `Verts`, `Lines`, `Strips` and
//! `Polys` (each a `connectivity` and an `offsets` array, offsets ending each cell) and
//! `PointData`; a piece's indices count from its own first point.

mod array;
mod base64;
mod document;

use super::polydata::{CellsBuilder, DataArray, PolyData};
use super::Want;
use crate::IoError;
use array::{Label, Layout};
use document::{Document, Element};

/// Reads a VTP file from its bytes.
pub(crate) fn read(bytes: &[u8], want: Want) -> Result<PolyData, IoError> {
    let doc = document::parse(bytes)?;
    let root = doc.root();
    let bad = |e: &Element<'_>, message: String| IoError::malformed(bytes, e.offset, message);
    if root.name != "VTKFile" {
        return Err(bad(root, format!("not a VTK XML file: the root is <{}>", root.name)));
    }
    match root.attr("type") {
        Some("PolyData") => {}
        Some(other) => {
            let feature = format!("VTK XML type {other} (only PolyData)");
            return Err(IoError::unsupported(bytes, root.offset, feature));
        }
        None => return Err(bad(root, "<VTKFile> has no type".into())),
    }
    let big = match root.attr("byte_order") {
        None | Some("LittleEndian") => false,
        Some("BigEndian") => true,
        Some(other) => return Err(bad(root, format!("byte_order {other}"))),
    };
    let word = match root.attr("header_type") {
        None | Some("UInt32") => 4,
        Some("UInt64") => 8,
        Some(other) => return Err(bad(root, format!("header_type {other}"))),
    };
    let zlib = match root.attr("compressor") {
        None | Some("") => false,
        Some("vtkZLibDataCompressor") => true,
        Some(other) => {
            let feature = format!("compressor {other} (only vtkZLibDataCompressor)");
            return Err(IoError::unsupported(bytes, root.offset, feature));
        }
    };
    let appended = match doc.child(root, "AppendedData") {
        None => None,
        Some(e) => {
            let base64 = match e.attr("encoding") {
                Some("raw") => false,
                Some("base64") => true,
                other => return Err(bad(e, format!("AppendedData encoding {other:?}"))),
            };
            doc.appended.clone().map(|r| (r, base64))
        }
    };
    let layout = Layout { big, word, zlib, appended };
    let Some(poly) = doc.child(root, "PolyData") else {
        return Err(bad(root, "no <PolyData> element".into()));
    };
    let mut r =
        Reader { doc: &doc, layout, want, data: PolyData::default(), pieces_seen: Vec::new() };
    for (piece, e) in doc.children(poly, "Piece").enumerate() {
        r.piece(e, piece as u64)?;
    }
    // Arrays that some piece lacks would not line up with the points.
    let pieces = doc.children(poly, "Piece").count() as u64;
    let mut seen = r.pieces_seen.iter();
    r.data.point_data.retain(|_| seen.next() == Some(&pieces));
    Ok(r.data)
}

struct Reader<'d, 'a> {
    doc: &'d Document<'a>,
    layout: Layout,
    want: Want,
    data: PolyData,
    /// For each point array, how many pieces have contributed to it.
    pieces_seen: Vec<u64>,
}

impl Reader<'_, '_> {
    fn bad(&self, e: &Element<'_>, message: String) -> IoError {
        IoError::malformed(self.doc.bytes, e.offset, message)
    }

    /// A count attribute (0 when absent).
    fn count(&self, e: &Element<'_>, name: &str) -> Result<u64, IoError> {
        match e.attr(name) {
            None => Ok(0),
            Some(v) => {
                v.trim().parse().map_err(|_| self.bad(e, format!("{name}=\"{v}\" is not a count")))
            }
        }
    }

    fn piece(&mut self, e: &Element<'_>, piece: u64) -> Result<(), IoError> {
        let doc = self.doc;
        let n = self.count(e, "NumberOfPoints")?;
        let base = self.data.points.len() as u64;
        if base.saturating_add(n) >= u64::from(u32::MAX) {
            let available_bytes = doc.bytes.len() as u64;
            return Err(IoError::CountTooLarge {
                element: "point".into(),
                count: n,
                available_bytes,
            });
        }
        if n > 0 {
            let array = doc.child(e, "Points").and_then(|p| doc.child(p, "DataArray"));
            let Some(array) = array else {
                return Err(
                    self.bad(e, format!("piece {piece} has {n} points but no Points array"))
                );
            };
            if self.count(array, "NumberOfComponents")? != 3 {
                return Err(self.bad(array, "Points need NumberOfComponents=\"3\"".into()));
            }
            let label = Label { name: array.attr("Name").unwrap_or("Points"), piece };
            let values = self.layout.values::<f64>(doc, array, 3 * n, label)?;
            self.data.points.extend(values.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        }
        let everything = self.want == super::Want::Everything;
        for (tag, count, section, keep) in [
            ("Verts", "NumberOfVerts", "Verts", everything),
            ("Lines", "NumberOfLines", "Lines", everything),
            ("Strips", "NumberOfStrips", "Strips", true),
            ("Polys", "NumberOfPolys", "Polys", true),
        ] {
            let cells = self.count(e, count)?;
            if cells == 0 || !keep {
                continue;
            }
            let Some(cells_element) = doc.child(e, tag) else {
                return Err(
                    self.bad(e, format!("piece {piece} has {count}=\"{cells}\" but no <{tag}>"))
                );
            };
            self.cells(cells_element, section, cells, n, piece)?;
        }
        if everything {
            if let Some(point_data) = doc.child(e, "PointData") {
                self.point_data(point_data, n, piece)?;
            }
        }
        Ok(())
    }

    /// Appends `cells` cells of the `<Verts>`, `<Lines>`, ... element `e`, whose indices
    /// refer to the piece's `points` points.
    fn cells(
        &mut self,
        e: &Element<'_>,
        section: &'static str,
        cells: u64,
        points: u64,
        piece: u64,
    ) -> Result<(), IoError> {
        let doc = self.doc;
        let named =
            |name: &str| doc.children(e, "DataArray").find(|a| a.attr("Name") == Some(name));
        let (Some(connectivity), Some(offsets)) = (named("connectivity"), named("offsets")) else {
            return Err(self.bad(e, format!("<{section}> needs connectivity and offsets arrays")));
        };
        let ends =
            self.layout.values::<i64>(doc, offsets, cells, Label { name: "offsets", piece })?;
        let mut last = 0;
        for (i, &end) in ends.iter().enumerate() {
            if end < last {
                let message =
                    format!("{section} offset {i} is {end}, below the one before ({last})");
                return Err(self.bad(offsets, message));
            }
            last = end;
        }
        let label = Label { name: "connectivity", piece };
        let indices = self.layout.values::<i64>(doc, connectivity, last as u64, label)?;
        let slot = match section {
            "Verts" => &mut self.data.verts,
            "Lines" => &mut self.data.lines,
            "Strips" => &mut self.data.strips,
            _ => &mut self.data.polys,
        };
        let first_cell = slot.len() as u64;
        let base = self.data.points.len() as u64 - points;
        let mut out = CellsBuilder { cells: std::mem::take(slot) };
        let mut start = 0;
        for (k, &end) in ends.iter().enumerate() {
            for &v in &indices[start..end as usize] {
                if v < 0 || v as u64 >= points {
                    let cell = first_cell + k as u64;
                    return Err(IoError::CellOutOfRange {
                        section,
                        cell,
                        point: v,
                        point_count: points,
                    });
                }
                if !out.push((base + v as u64) as u32) {
                    let available_bytes = doc.bytes.len() as u64;
                    return Err(IoError::CountTooLarge {
                        element: section.into(),
                        count: cells,
                        available_bytes,
                    });
                }
            }
            out.close();
            start = end as usize;
        }
        *slot = out.cells;
        Ok(())
    }

    fn point_data(&mut self, e: &Element<'_>, points: u64, piece: u64) -> Result<(), IoError> {
        let doc = self.doc;
        for array in doc.children(e, "DataArray") {
            // String and bit arrays have no place among numbers.
            if array.attr("type").and_then(super::scalar::Scalar::xml).is_none() {
                continue;
            }
            let name = array.attr("Name").unwrap_or_default();
            let components = self.count(array, "NumberOfComponents")?.max(1);
            let Some(count) = components.checked_mul(points) else {
                return Err(self.bad(array, format!("{components} components of {points} points")));
            };
            let values = self.layout.values::<f64>(doc, array, count, Label { name, piece })?;
            let components = components as usize;
            let slot = self.data.point_data.iter().zip(&self.pieces_seen).position(|(a, &seen)| {
                a.name == name && a.components == components && seen == piece
            });
            match slot {
                Some(i) => {
                    self.data.point_data[i].values.extend_from_slice(&values);
                    self.pieces_seen[i] += 1;
                }
                None if piece == 0 => {
                    self.data.point_data.push(DataArray {
                        name: name.to_owned(),
                        components,
                        values,
                    });
                    self.pieces_seen.push(1);
                }
                None => {}
            }
        }
        Ok(())
    }
}
