//! The repairs that are safe to make without asking: for `lumen extract --repair`.

use std::collections::HashMap;

use crate::diagnosis::duplicate_faces;
use crate::{Components, Mesh, MeshError, VertexId};

/// What [`repair`] does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RepairOptions {
    /// Vertices closer than this are welded into one (0: only exact duplicates; so is one too
    /// small against the coordinates to make grid cells of).
    pub weld_tolerance: f32,
    /// Components with fewer faces than this fraction of the largest one's are dropped.
    pub tiny_component: f64,
}

impl Default for RepairOptions {
    fn default() -> Self {
        Self { weld_tolerance: 0.0, tiny_component: 0.01 }
    }
}

/// What [`repair`] changed.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RepairReport {
    /// Vertices merged into another within the tolerance.
    pub welded_vertices: usize,
    /// Faces dropped for a repeated vertex (after welding).
    pub degenerate_faces: usize,
    /// Faces dropped as repeats of an earlier face on the same three vertices.
    pub duplicate_faces: usize,
    /// Components dropped as tiny.
    pub tiny_components: usize,
    /// Faces of those components.
    pub tiny_component_faces: usize,
    /// Vertices left on no face, removed.
    pub unused_vertices: usize,
}

impl RepairReport {
    /// Whether nothing was changed.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// Welds vertices within the tolerance, drops the faces left with a repeated vertex and the
/// duplicated faces and tiny components, and removes the vertices left on no face. Never
/// moves a kept vertex. Zero-area faces with three distinct vertices are kept: inside a wall
/// they close it, and dropping one would open a hole.
pub fn repair(mesh: &Mesh, options: &RepairOptions) -> Result<(Mesh, RepairReport), MeshError> {
    mesh.validate()?;
    let mut report = RepairReport::default();
    let (mut remap, welded) = weld(&mesh.positions, options.weld_tolerance);
    report.welded_vertices = welded;
    let welded_triangles: Vec<[u32; 3]> =
        mesh.triangles.iter().map(|t| t.map(|v| remap[v as usize])).collect();
    let welded_mesh =
        Mesh { positions: mesh.positions.clone(), triangles: welded_triangles.into() };
    let mut keep: Vec<bool> =
        welded_mesh.triangles.iter().map(|&[a, b, c]| a != b && b != c && c != a).collect();
    report.degenerate_faces = keep.iter().filter(|&&k| !k).count();
    for f in duplicate_faces(&welded_mesh) {
        if keep[f.idx()] {
            keep[f.idx()] = false;
            report.duplicate_faces += 1;
        }
    }
    let kept_mesh = Mesh {
        positions: welded_mesh.positions.clone(),
        triangles: welded_mesh
            .triangles
            .iter()
            .zip(&keep)
            .filter(|(_, &k)| k)
            .map(|(t, _)| *t)
            .collect(),
    };
    // Tiny components, against the largest one's face count.
    let components = Components::build(&kept_mesh);
    let mut faces_of = vec![0usize; components.count()];
    for t in &kept_mesh.triangles {
        faces_of[components.of(VertexId(t[0])).expect("on a face") as usize] += 1;
    }
    let largest = faces_of.iter().copied().max().unwrap_or(0);
    let tiny = |c: usize| (faces_of[c] as f64) < options.tiny_component * largest as f64;
    report.tiny_components = (0..faces_of.len()).filter(|&c| tiny(c)).count();
    let triangles: Vec<[u32; 3]> = kept_mesh
        .triangles
        .iter()
        .filter(|t| !tiny(components.of(VertexId(t[0])).expect("on a face") as usize))
        .copied()
        .collect();
    report.tiny_component_faces = kept_mesh.triangles.len() - triangles.len();
    // Compact: keep the vertices on a face, in their order.
    let mut used = vec![false; mesh.vertex_count()];
    for &v in triangles.iter().flatten() {
        used[v as usize] = true;
    }
    let mut positions = Vec::new();
    for (v, &u) in used.iter().enumerate() {
        if u {
            remap[v] = positions.len() as u32;
            positions.push(mesh.positions[v]);
        }
    }
    // The welded-away vertices are on no face (faces refer to the vertices they were welded
    // to), so they are among the unused and are counted apart.
    report.unused_vertices = (mesh.vertex_count() - report.welded_vertices)
        .checked_sub(positions.len())
        .expect("welded vertices are on no face");
    let triangles = triangles.iter().map(|t| t.map(|v| remap[v as usize])).collect();
    Ok((Mesh::new(positions, triangles)?, report))
}

/// Each vertex mapped to an earlier kept vertex within `tolerance` of it, if any (the first
/// found in a grid of cells of that size; not chained: of A, B, C in a row B may join A and
/// C stay apart), and how many were merged away.
fn weld(positions: &[[f32; 3]], tolerance: f32) -> (Vec<u32>, usize) {
    let n = positions.len();
    let mut remap: Vec<u32> = (0..n as u32).collect();
    let extent = positions.iter().flatten().fold(0.0f32, |m, c| m.max(c.abs()));
    // A tolerance too small for the grid's cell indices to tell cells apart is no tolerance.
    if tolerance.is_nan() || tolerance <= 0.0 || (extent / tolerance) as f64 > 1e15 {
        // Exact duplicates only (-0 and 0 alike).
        let mut first: HashMap<[u32; 3], u32> = HashMap::new();
        let mut merged = 0;
        for (v, p) in positions.iter().enumerate() {
            let w = *first.entry(p.map(|c| (c + 0.0).to_bits())).or_insert(v as u32);
            if w != v as u32 {
                remap[v] = w;
                merged += 1;
            }
        }
        return (remap, merged);
    }
    let cell = tolerance as f64;
    let key = |p: [f32; 3]| p.map(|c| (c as f64 / cell).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut merged = 0;
    for (v, &p) in positions.iter().enumerate() {
        let k = key(p);
        let mut target = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(cands) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) else {
                        continue;
                    };
                    for &w in cands {
                        let q = positions[w as usize];
                        let d2: f32 = (0..3).map(|i| (p[i] - q[i]) * (p[i] - q[i])).sum();
                        if d2 <= tolerance * tolerance {
                            target = Some(w);
                            break 'search;
                        }
                    }
                }
            }
        }
        match target {
            Some(w) => {
                remap[v] = w;
                merged += 1;
            }
            None => grid.entry(k).or_default().push(v as u32),
        }
    }
    (remap, merged)
}
