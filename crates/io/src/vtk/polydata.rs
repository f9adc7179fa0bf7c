//! What a VTK file holds: points, four kinds of cells as flat groups, and point arrays; and
//! how the polygons and strips become a triangle mesh.

use lumen_mesh::{Csr, Mesh};

use crate::buffers::finish_mesh;
use crate::IoError;

/// The contents of a VTK polygonal dataset (or of an unstructured grid of 0-, 1- and 2-D
/// cells), as read by [`crate::read_polydata`].
///
/// Cells are [`Csr`] groups of point indices: cell `i` of `lines` is `lines.group(i)`. Every
/// index is checked against `points`. Coordinates are kept as written, NaN included;
/// [`PolyData::to_mesh`] rejects non-finite ones.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PolyData {
    /// Point coordinates.
    pub points: Vec<[f64; 3]>,
    /// Vertex cells (`VERTICES`, `Verts`): groups of points.
    pub verts: Csr<u32>,
    /// Polylines (`LINES`, `Lines`), such as centerline branches.
    pub lines: Csr<u32>,
    /// Polygons (`POLYGONS`, `Polys`).
    pub polys: Csr<u32>,
    /// Triangle strips (`TRIANGLE_STRIPS`, `Strips`).
    pub strips: Csr<u32>,
    /// Numeric point arrays (`POINT_DATA` attributes and fields, XML `PointData`), each with
    /// one tuple per point. String arrays are left out, and so are XML bit arrays; legacy bit
    /// arrays read as 0 and 1. Cell arrays are not read.
    pub point_data: Vec<DataArray>,
}

/// A named array of per-point tuples: `values[i * components..(i + 1) * components]` belongs
/// to point `i`.
#[derive(Clone, Debug, PartialEq)]
pub struct DataArray {
    /// The array's name (`MaximumInscribedSphereRadius`, `Normals`, ...).
    pub name: String,
    /// Values per tuple.
    pub components: usize,
    /// All tuples, flat.
    pub values: Vec<f64>,
}

impl DataArray {
    /// The tuples in point order.
    pub fn tuples(&self) -> std::slice::ChunksExact<'_, f64> {
        self.values.chunks_exact(self.components.max(1))
    }
}

impl PolyData {
    /// The point array called `name`, if there is one.
    pub fn point_array(&self, name: &str) -> Option<&DataArray> {
        self.point_data.iter().find(|a| a.name == name)
    }

    /// The polygons fan-triangulated (`[v0, v(k-1), vk]`), then the strips split as VTK
    /// does (every other triangle flipped to keep the strip's orientation). A polygon of
    /// fewer than three points is an [`IoError::BadFace`]; a strip that short has no
    /// triangles.
    pub fn triangles(&self) -> Result<Vec<[u32; 3]>, IoError> {
        let polys = self.polys.values().len().saturating_sub(2 * self.polys.len());
        let strips = self.strips.values().len().saturating_sub(2 * self.strips.len());
        let mut triangles = Vec::with_capacity(polys + strips);
        for (face, polygon) in self.polys.iter().enumerate() {
            let [first, rest @ ..] = polygon else {
                return Err(IoError::BadFace { face: face as u64, count: 0 });
            };
            if rest.len() < 2 {
                return Err(IoError::BadFace { face: face as u64, count: polygon.len() as i64 });
            }
            triangles.extend(rest.windows(2).map(|w| [*first, w[0], w[1]]));
        }
        for strip in self.strips.iter() {
            triangles.extend(strip.windows(3).enumerate().map(|(i, w)| {
                if i % 2 == 0 {
                    [w[0], w[1], w[2]]
                } else {
                    [w[1], w[0], w[2]]
                }
            }));
        }
        Ok(triangles)
    }

    /// The triangle mesh of the polygons and strips ([`PolyData::triangles`]), coordinates
    /// narrowed to `f32`; vertex and line cells are left out. A coordinate that is not finite,
    /// or not once narrowed, is an [`IoError::NonFinite`] naming the point.
    pub fn to_mesh(&self) -> Result<Mesh, IoError> {
        let triangles = self.triangles()?;
        let positions = self.points.iter().map(|p| p.map(|c| c as f32)).collect();
        finish_mesh(positions, triangles)
    }
}

impl From<Mesh> for PolyData {
    /// The mesh's vertices as points and its triangles as polygons.
    fn from(mesh: Mesh) -> Self {
        let mut polys = Csr::with_capacity(mesh.triangles.len(), 3 * mesh.triangles.len());
        for t in &mesh.triangles {
            t.iter().for_each(|&v| polys.push_value(v));
            polys.close_group();
        }
        let points = mesh.positions.iter().map(|p| p.map(f64::from)).collect();
        Self { points, polys, ..Self::default() }
    }
}

/// Builds one kind of cells, refusing more indices than u32 offsets can address.
pub(crate) struct CellsBuilder {
    pub(crate) cells: Csr<u32>,
}

impl CellsBuilder {
    /// Room for `cells` cells of `indices` indices in all, both already checked against the
    /// bytes left.
    pub(crate) fn with_capacity(cells: u64, indices: u64) -> Self {
        Self { cells: Csr::with_capacity(cells as usize, indices as usize) }
    }

    /// Appends an index to the open cell; false once the u32 offsets are full.
    #[inline]
    pub(crate) fn push(&mut self, v: u32) -> bool {
        if self.cells.values().len() >= u32::MAX as usize {
            return false;
        }
        self.cells.push_value(v);
        true
    }

    #[inline]
    pub(crate) fn close(&mut self) {
        self.cells.close_group();
    }
}

/// Checks every index of `cells` against `point_count`, naming the first bad one's cell.
pub(crate) fn check_cells(
    cells: &Csr<u32>,
    point_count: usize,
    section: &'static str,
    first_cell: u64,
) -> Result<(), IoError> {
    let Some(at) = cells.values().iter().position(|&v| v as usize >= point_count) else {
        return Ok(());
    };
    // Only on error: the cell holding value `at`.
    let cell = cells.offsets().partition_point(|&o| o as usize <= at) - 1;
    Err(IoError::CellOutOfRange {
        section,
        cell: first_cell + cell as u64,
        point: i64::from(cells.values()[at]),
        point_count: point_count as u64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csr(groups: &[&[u32]]) -> Csr<u32> {
        let mut c = Csr::default();
        for g in groups {
            g.iter().for_each(|&v| c.push_value(v));
            c.close_group();
        }
        c
    }

    #[test]
    fn fans_and_strips() {
        let data = PolyData {
            points: vec![[0.0; 3]; 6],
            polys: csr(&[&[0, 1, 2, 3], &[3, 4, 5]]),
            strips: csr(&[&[0, 1, 2, 3, 4], &[1, 2]]),
            ..PolyData::default()
        };
        assert_eq!(
            data.triangles().unwrap(),
            vec![[0, 1, 2], [0, 2, 3], [3, 4, 5], [0, 1, 2], [2, 1, 3], [2, 3, 4]]
        );
        let bad = PolyData { polys: csr(&[&[0, 1, 2], &[1, 2]]), ..data.clone() };
        assert!(matches!(bad.triangles(), Err(IoError::BadFace { face: 1, count: 2 })));
    }

    #[test]
    fn bad_index_names_its_cell() {
        let cells = csr(&[&[0, 1], &[], &[2, 9, 1]]);
        match check_cells(&cells, 3, "LINES", 10) {
            Err(IoError::CellOutOfRange {
                section: "LINES",
                cell: 12,
                point: 9,
                point_count: 3,
            }) => {}
            other => panic!("{other:?}"),
        }
        assert!(check_cells(&cells, 10, "LINES", 0).is_ok());
    }
}
