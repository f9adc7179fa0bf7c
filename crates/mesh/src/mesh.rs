//! The triangle mesh as two flat buffers.

use std::borrow::Cow;

use rayon::prelude::*;

use crate::{Buffer, FaceId, MeshError, VertexId};

/// A triangle mesh: vertex positions and triangles as flat, u32-indexed buffers.
///
/// The buffers are public so readers can fill them without copies; [`Mesh::new`] checks them.
/// [`Mesh::with_borrowed`] reads the caller's buffers where they are.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// One `[x, y, z]` per vertex.
    pub positions: Buffer<[f32; 3]>,
    /// Three vertex indices per triangle.
    pub triangles: Buffer<[u32; 3]>,
}

impl Mesh {
    /// Builds a mesh, checking that every index is in range and every coordinate finite.
    pub fn new(positions: Vec<[f32; 3]>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let mesh = Self { positions: positions.into(), triangles: triangles.into() };
        mesh.validate()?;
        Ok(mesh)
    }

    /// Runs `f` on the mesh of these buffers, checked as [`Mesh::new`] checks, reading
    /// borrowed ones in place: the mesh lives only for the call, and what `f` copies out of
    /// it (a clone, a repair) is owned.
    ///
    /// ```
    /// use std::borrow::Cow;
    /// use lumen_mesh::Mesh;
    ///
    /// let positions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    /// let faces = vec![[0, 1, 2]];
    /// let faces = Mesh::with_borrowed(Cow::Borrowed(&positions[..]), Cow::Owned(faces), |m| {
    ///     assert!(m.positions.is_borrowed() && !m.triangles.is_borrowed());
    ///     m.face_count()
    /// })?;
    /// assert_eq!(faces, 1);
    /// # Ok::<(), lumen_mesh::MeshError>(())
    /// ```
    pub fn with_borrowed<R>(
        positions: Cow<'_, [[f32; 3]]>,
        triangles: Cow<'_, [[u32; 3]]>,
        f: impl FnOnce(&Mesh) -> R,
    ) -> Result<R, MeshError> {
        // SAFETY: the mesh is a local, dropped before this returns (and so before the
        // borrows end), and `f` sees it only through a shared reference, from which the
        // buffers come out as slices bounded by that reference or as owned copies.
        let mesh = unsafe {
            Self { positions: Buffer::lend(positions), triangles: Buffer::lend(triangles) }
        };
        mesh.validate()?;
        Ok(f(&mesh))
    }

    /// Checks the invariants [`Mesh::new`] promises: ids fit in u32, indices in range,
    /// finite coordinates.
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.positions.len() >= u32::MAX as usize {
            return Err(MeshError::TooLarge { what: "vertex", count: self.positions.len() });
        }
        // Half-edge ids are 3 * face + corner, so faces must fit in a third of u32.
        if self.triangles.len() >= (u32::MAX / 3) as usize {
            return Err(MeshError::TooLarge { what: "face", count: self.triangles.len() });
        }
        let n = self.positions.len() as u32;
        if let Some(f) = first_where(&self.triangles, |t| t.iter().any(|&v| v >= n)) {
            let vertex = *self.triangles[f].iter().find(|&&v| v >= n).expect("just found");
            return Err(MeshError::IndexOutOfRange { face: f as u32, vertex, vertex_count: n });
        }
        if let Some(v) = first_where(&self.positions, |p| !p.iter().all(|c| c.is_finite())) {
            let value = *self.positions[v].iter().find(|c| !c.is_finite()).expect("just found");
            return Err(MeshError::NonFiniteVertex { vertex: v as u32, value });
        }
        Ok(())
    }

    /// Number of vertices.
    #[inline]
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    #[inline]
    pub fn face_count(&self) -> usize {
        self.triangles.len()
    }

    /// The position of a vertex.
    #[inline]
    pub fn position(&self, v: VertexId) -> [f32; 3] {
        self.positions[v.idx()]
    }

    /// The three vertices of a triangle.
    #[inline]
    pub fn triangle(&self, f: FaceId) -> [VertexId; 3] {
        let [a, b, c] = self.triangles[f.idx()];
        [VertexId(a), VertexId(b), VertexId(c)]
    }

    /// Axis-aligned bounding box `(min, max)`, or `None` for a mesh with no vertices.
    pub fn bounding_box(&self) -> Option<([f32; 3], [f32; 3])> {
        let first = *self.positions.first()?;
        Some(self.positions.iter().fold((first, first), |(mut lo, mut hi), p| {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            (lo, hi)
        }))
    }
}

/// The index of the first item that is `bad`, scanning large chunks in parallel (a rayon
/// search item by item costs more than it saves).
pub fn first_where<T: Sync>(items: &[T], bad: impl Fn(&T) -> bool + Sync) -> Option<usize> {
    const CHUNK: usize = 1 << 16;
    items
        .par_chunks(CHUNK)
        .enumerate()
        .find_map_first(|(c, chunk)| chunk.iter().position(&bad).map(|i| c * CHUNK + i))
}
