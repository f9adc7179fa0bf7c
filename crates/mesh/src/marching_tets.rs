//! The case table of marching tetrahedra on the Kuhn (Freudenthal) subdivision of a cube,
//! shared by lumen-synth's iso-surfaces and lumen-volume's label surfaces.
//!
//! Each cube is split into 6 tetrahedra along its main diagonal, one per ordering of the axes.
//! Neighbouring cubes then split their shared faces the same way, so the extracted surface is
//! watertight; every tetrahedron edge runs from a corner to a corner with more bits set, so an
//! edge is named by its start corner and a direction in `{0,1}³` (a 3-bit mask). Where no
//! grid value equals the iso-level, the surface is the level set of a piecewise-linear
//! function at a regular value: a closed 2-manifold, every patch oriented from the inside
//! (negative) corners to the outside ones.

type DVec3 = [f64; 3];

impl Default for TetTable {
    fn default() -> Self {
        Self::new()
    }
}

fn sub(a: DVec3, b: DVec3) -> DVec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: DVec3, b: DVec3) -> DVec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// A tetrahedron edge inside the unit cube: from corner `start` along direction `dir`
/// (both bit masks: bit 0 = x, bit 1 = y, bit 2 = z).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CubeEdge {
    /// The corner it starts from.
    pub start: u8,
    /// Its direction: the bits it adds to `start`.
    pub dir: u8,
}

/// The surface piece inside one tetrahedron for one sign pattern, oriented so its normal points
/// from the inside (negative) vertices to the outside ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Patch {
    /// All four vertices on one side.
    None,
    /// One vertex apart from the others.
    Tri([CubeEdge; 3]),
    /// Two and two: a quad in cyclic order, to be split along a diagonal.
    Quad([CubeEdge; 4]),
}

/// Corners (bit masks) of the 6 Kuhn tetrahedra and their 16 sign cases each.
pub struct TetTable {
    /// `cases[tet][inside_mask]`, bit `i` of the mask set when tet vertex `i` is inside.
    pub cases: [[Patch; 16]; 6],
}

/// The unit cube's corner with bit mask `mask` (bit 0 = x, bit 1 = y, bit 2 = z).
pub fn corner(mask: u8) -> DVec3 {
    [(mask & 1) as f64, ((mask >> 1) & 1) as f64, ((mask >> 2) & 1) as f64]
}

fn edge(a: u8, b: u8) -> CubeEdge {
    let (lo, hi) = if a.count_ones() < b.count_ones() { (a, b) } else { (b, a) };
    debug_assert_eq!(lo & hi, lo, "Kuhn edges join nested corners");
    CubeEdge { start: lo, dir: hi ^ lo }
}

fn midpoint(e: CubeEdge) -> DVec3 {
    add(corner(e.start), corner(e.dir).map(|c| 0.5 * c))
}

impl TetTable {
    /// Builds the table. Orientation is fixed geometrically at edge midpoints; it is the same
    /// wherever on its edges each surface vertex lies, since the patch always separates the
    /// inside vertices from the outside ones.
    pub fn new() -> Self {
        let mut cases = [[Patch::None; 16]; 6];
        for (tet, verts) in Self::tets().iter().enumerate() {
            for (mask, case) in cases[tet].iter_mut().enumerate() {
                let inside: Vec<u8> =
                    (0..4).filter(|i| mask >> i & 1 == 1).map(|i| verts[i]).collect();
                let outside: Vec<u8> =
                    (0..4).filter(|i| mask >> i & 1 == 0).map(|i| verts[i]).collect();
                let centroid = |vs: &[u8]| {
                    let sum = vs.iter().fold([0.0; 3], |s, &v| add(s, corner(v)));
                    sum.map(|c| c / vs.len() as f64)
                };
                let towards_out = sub(centroid(&outside), centroid(&inside));
                *case = match inside.len() {
                    0 | 4 => Patch::None,
                    1 | 3 => {
                        let (apex, others) = if inside.len() == 1 {
                            (inside[0], &outside)
                        } else {
                            (outside[0], &inside)
                        };
                        let mut es =
                            [edge(apex, others[0]), edge(apex, others[1]), edge(apex, others[2])];
                        if !faces(&[midpoint(es[0]), midpoint(es[1]), midpoint(es[2])], towards_out)
                        {
                            es.swap(1, 2);
                        }
                        Patch::Tri(es)
                    }
                    _ => {
                        let (i, j, k, l) = (inside[0], inside[1], outside[0], outside[1]);
                        let mut es = [edge(i, k), edge(i, l), edge(j, l), edge(j, k)];
                        if !faces(&[midpoint(es[0]), midpoint(es[1]), midpoint(es[2])], towards_out)
                        {
                            es.reverse();
                        }
                        Patch::Quad(es)
                    }
                };
            }
        }
        Self { cases }
    }

    /// The tetrahedra's corner masks, in the order of `cases`: one per ordering of the axes,
    /// walking from corner 0 to corner 7 along one axis at a time.
    pub fn tets() -> [[u8; 4]; 6] {
        let perms: [[u8; 3]; 6] =
            [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
        perms.map(|p| {
            let v1 = 1u8 << p[0];
            [0, v1, v1 | 1u8 << p[1], 7]
        })
    }
}

fn cross(u: DVec3, w: DVec3) -> DVec3 {
    [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
}

fn dot(u: DVec3, w: DVec3) -> f64 {
    u[0] * w[0] + u[1] * w[1] + u[2] * w[2]
}

fn faces(tri: &[DVec3; 3], dir: DVec3) -> bool {
    dot(cross(sub(tri[1], tri[0]), sub(tri[2], tri[0])), dir) > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tets_fill_the_cube() {
        let vol: f64 = TetTable::tets()
            .iter()
            .map(|t| {
                let [a, b, c, d] = t.map(corner);
                (dot(cross(sub(b, a), sub(c, a)), sub(d, a)) / 6.0).abs()
            })
            .sum();
        assert!((vol - 1.0).abs() < 1e-12);
    }

    #[test]
    fn complementary_cases_are_reversed() {
        let table = TetTable::new();
        for tet in &table.cases {
            for mask in 0..16 {
                match (tet[mask], tet[15 - mask]) {
                    (Patch::None, Patch::None) => {}
                    (Patch::Tri(a), Patch::Tri(b)) => {
                        assert!(a[0] == b[0] && a[1] == b[2] && a[2] == b[1])
                    }
                    (Patch::Quad(a), Patch::Quad(b)) => {
                        let n = |q: [CubeEdge; 4]| {
                            let m = q.map(midpoint);
                            cross(sub(m[1], m[0]), sub(m[2], m[0]))
                        };
                        assert!(dot(n(a), n(b)) < 0.0);
                    }
                    other => panic!("mismatched cases {other:?}"),
                }
            }
        }
    }
}
