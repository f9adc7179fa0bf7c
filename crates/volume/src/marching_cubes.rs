//! The case table of marching cubes, generated from two rules rather than typed in:
//!
//! - A face whose corners alternate inside, outside, inside, outside is decided from its own
//!   four values (the asymptotic decider: the inside corners are joined across it when the
//!   product of their values exceeds the outside pair's). The two cubes sharing the face see
//!   the same values, so they cut it the same way and the surface is watertight.
//! - The cuts on a cube's faces close into loops around its surface; each loop is filled as a
//!   disk (a fan from a corner of the loop, or from a vertex added at its centre where every
//!   fan would put an edge across a face that a neighbouring cube could put there too). Every
//!   mesh edge then bounds exactly two triangles and every vertex's triangles form one disk.
//!
//! Marching cubes gives about a third of the triangles of marching tetrahedra on the Kuhn
//! split of the same grid (0.52M against 1.55M for the benchmark colon), at the same vertex
//! interpolation along the grid's axes.
//!
//! Corner `c` of the unit cube is at `(c & 1, c >> 1 & 1, c >> 2)`; edge `4 a + i` runs along
//! axis `a` from the `i`-th corner (ascending) whose bit `a` is clear.

/// A vertex of a cube's patch: an edge (0..12) or the added centre of a loop (12 + its index).
pub(crate) type PatchVertex = u8;

/// What a cube's sign pattern gives, once its ambiguous faces are decided.
pub(crate) struct CubeTable {
    /// Per sign pattern (bit `c` set when corner `c` is inside), the faces (bit `f`) whose
    /// corners alternate.
    ambiguous: [u8; 256],
    /// Triangles of entry `pattern * 64 + decisions`, oriented as [`CubeTable::new`] says.
    start: Vec<u32>,
    triangles: Vec<[PatchVertex; 3]>,
    /// The loops whose centre is added, as masks of their edges, per entry.
    centre_start: Vec<u32>,
    centres: Vec<u16>,
}

/// Edge `e`'s start corner and axis.
pub(crate) const fn edge(e: usize) -> (u8, u8) {
    let axis = (e / 4) as u8;
    let i = (e % 4) as u8;
    // The i-th corner with bit `axis` clear: spread i's two bits around that bit.
    let low = i & ((1 << axis) - 1);
    let high = (i >> axis) << (axis + 1);
    (low | high, axis)
}

/// The edge between corners `a` and `b`, which differ in one bit.
fn edge_between(a: u8, b: u8) -> usize {
    let (start, axis) = (a.min(b), (a ^ b).trailing_zeros() as u8);
    (0..12).find(|&e| edge(e) == (start, axis)).expect("corners one bit apart")
}

/// Face `2 a + s` (axis `a`, side `s`): its corners in counter-clockwise order seen from the
/// `+a` side.
fn face_corners(f: usize) -> [u8; 4] {
    let (axis, side) = (f / 2, (f % 2) as u8);
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let base = side << axis;
    [base, base | 1 << u, base | 1 << u | 1 << v, base | 1 << v]
}

/// The faces (bit `f`) edge `e` lies on.
fn edge_faces(e: usize) -> u8 {
    let (start, axis) = edge(e);
    (0..6)
        .filter(|&f| f / 2 != axis as usize && (start >> (f / 2) & 1) as usize == f % 2)
        .fold(0, |m, f| m | 1 << f)
}

fn midpoint(e: usize) -> [f64; 3] {
    let (start, axis) = edge(e);
    [0, 1, 2].map(|a| if a == axis as usize { 0.5 } else { f64::from(start >> a & 1) })
}

fn corner_point(c: u8) -> [f64; 3] {
    [0, 1, 2].map(|a| f64::from(c >> a & 1))
}

impl CubeTable {
    /// Every entry. Each loop runs with the inside on its left seen from outside the cube; its
    /// triangles are wound against it, so they face from the inside corners to the outside.
    pub(crate) fn new() -> Self {
        let mut ambiguous = [0u8; 256];
        for (pattern, amb) in ambiguous.iter_mut().enumerate() {
            for f in 0..6 {
                let q = face_corners(f).map(|c| pattern >> c & 1);
                if q[0] == q[2] && q[1] == q[3] && q[0] != q[1] {
                    *amb |= 1 << f;
                }
            }
        }
        let mut table = Self {
            ambiguous,
            start: vec![0],
            triangles: Vec::new(),
            centre_start: vec![0],
            centres: Vec::new(),
        };
        for entry in 0..256 * 64 {
            let (pattern, decisions) = ((entry / 64) as u8, (entry % 64) as u8);
            // Only decisions on ambiguous faces are ever looked up.
            if decisions & !ambiguous[pattern as usize] == 0 {
                table.fill(pattern, decisions);
            }
            table.start.push(table.triangles.len() as u32);
            table.centre_start.push(table.centres.len() as u32);
        }
        table
    }

    /// Bit `f` set where ambiguous face `f` joins its inside corners, from the cube's corner
    /// values (negative inside).
    pub(crate) fn decide(&self, pattern: u8, values: &[f32; 8]) -> u8 {
        let mut decisions = 0;
        let mut faces = self.ambiguous[pattern as usize];
        while faces != 0 {
            let f = faces.trailing_zeros() as usize;
            faces &= faces - 1;
            let q = face_corners(f).map(|c| f64::from(values[c as usize]));
            // Exact in f64, and the same from either cube: the diagonals are the face's own.
            let (even, odd) = (q[0] * q[2], q[1] * q[3]);
            let even_inside = q[0] < 0.0;
            let joined = if even_inside { even > odd } else { odd > even };
            decisions |= u8::from(joined) << f;
        }
        decisions
    }

    /// The triangles of a pattern with its decisions, and the edge masks of its added centres.
    pub(crate) fn entry(&self, pattern: u8, decisions: u8) -> (&[[PatchVertex; 3]], &[u16]) {
        let i = pattern as usize * 64 + decisions as usize;
        (
            &self.triangles[self.start[i] as usize..self.start[i + 1] as usize],
            &self.centres[self.centre_start[i] as usize..self.centre_start[i + 1] as usize],
        )
    }

    fn fill(&mut self, pattern: u8, decisions: u8) {
        let inside = |c: u8| pattern >> c & 1 == 1;
        // The cut leaving each edge's vertex, and the face it runs on.
        let mut next = [usize::MAX; 12];
        let mut face_of = [0usize; 12];
        for f in 0..6 {
            let q = face_corners(f);
            let e = [0, 1, 2, 3].map(|i| edge_between(q[i], q[(i + 1) % 4]));
            let cuts: Vec<(usize, usize, u8)> = if self.ambiguous[pattern as usize] >> f & 1 == 1 {
                // Cut off the corners that are not joined: the outside pair when the inside
                // pair is joined, else the inside pair.
                let joined = decisions >> f & 1 == 1;
                (0..4)
                    .filter(|&i| inside(q[i]) != joined)
                    .map(|i| (e[(i + 3) % 4], e[i], q[i]))
                    .collect()
            } else {
                let crossed: Vec<usize> =
                    (0..4).filter(|&i| inside(q[i]) != inside(q[(i + 1) % 4])).collect();
                match crossed[..] {
                    [] => Vec::new(),
                    [i, j] => {
                        let c = *q.iter().find(|&&c| inside(c)).expect("a crossed face");
                        vec![(e[i], e[j], c)]
                    }
                    _ => unreachable!("a face is crossed twice or four times"),
                }
            };
            // In the face's own axes (u, v), counter-clockwise seen from +a: seen from
            // outside the cube, the other way round on the face at side 0.
            let (u, v) = ((f / 2 + 1) % 3, (f / 2 + 2) % 3);
            for (a, b, c) in cuts {
                let (p, r, k) = (midpoint(a), midpoint(b), corner_point(c));
                let turn = (r[u] - p[u]) * (k[v] - p[v]) - (r[v] - p[v]) * (k[u] - p[u]);
                let on_left = (turn > 0.0) == (f % 2 == 1);
                // Corner `c` is on the cut's inside side when it is an inside corner.
                let (from, to) = if on_left == inside(c) { (a, b) } else { (b, a) };
                next[from] = to;
                face_of[from] = f;
            }
        }
        let mut seen = [false; 12];
        for first in 0..12 {
            if next[first] == usize::MAX || seen[first] {
                continue;
            }
            let mut ring = Vec::new();
            let mut e = first;
            while !seen[e] {
                seen[e] = true;
                ring.push(e);
                e = next[e];
            }
            self.fill_loop(&ring, &face_of);
        }
    }

    /// A loop's disk: a fan from a vertex none of whose diagonals lie along a face the loop
    /// crosses twice (a neighbour could fan across that face to the same two vertices), else
    /// a fan from an added centre.
    fn fill_loop(&mut self, ring: &[usize], face_of: &[usize; 12]) {
        let n = ring.len();
        let mut twice = 0u8;
        let mut once = 0u8;
        for &e in ring {
            let bit = 1 << face_of[e];
            twice |= once & bit;
            once |= bit;
        }
        let corner = |i: usize| ring[i % n] as PatchVertex;
        match (0..n).find(|&i| edge_faces(ring[i]) & twice == 0) {
            Some(apex) => {
                for i in 1..n - 1 {
                    self.triangles.push([corner(apex), corner(apex + i + 1), corner(apex + i)]);
                }
            }
            None => {
                // This entry's centres start where the last entry's ended.
                let centre = 12
                    + (self.centres.len()
                        - *self.centre_start.last().expect("starts at 0") as usize)
                        as PatchVertex;
                self.centres.push(ring.iter().fold(0u16, |m, &e| m | 1 << e));
                for i in 0..n {
                    self.triangles.push([centre, corner(i + 1), corner(i)]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every entry is a set of disks: each crossed edge's vertex in one loop, each cut along a
    /// face in one triangle (its other side is the neighbour's), every other mesh edge in two
    /// with opposite directions; and the added centres are used.
    #[test]
    fn every_entry_is_a_set_of_oriented_disks() {
        let table = CubeTable::new();
        let mut with_centres = 0;
        for pattern in 1..255u8 {
            let amb = table.ambiguous[pattern as usize];
            for decisions in (0..64u8).filter(|d| d & !amb == 0) {
                let (tris, centres) = table.entry(pattern, decisions);
                with_centres += usize::from(!centres.is_empty());
                assert!(tris
                    .iter()
                    .flatten()
                    .all(|&v| v < 12 || ((v - 12) as usize) < centres.len()));
                let mut directed: Vec<(u8, u8)> =
                    tris.iter().flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]).collect();
                directed.sort();
                assert!(directed.windows(2).all(|w| w[0] != w[1]), "{pattern:#x} {decisions}");
                let on_a_face = |a: u8, b: u8| {
                    a < 12 && b < 12 && edge_faces(a as usize) & edge_faces(b as usize) != 0
                };
                for &(a, b) in &directed {
                    let back = directed.binary_search(&(b, a)).is_ok();
                    assert_eq!(back, !on_a_face(a, b), "{pattern:#x} {decisions}: {a}-{b}");
                }
                for e in 0..12 {
                    let (s, axis) = edge(e);
                    let crossed = (pattern >> s & 1) != (pattern >> (s | 1 << axis) & 1);
                    let used = tris.iter().flatten().any(|&c| c as usize == e);
                    assert_eq!(crossed, used, "{pattern:#x} {decisions}: edge {e}");
                }
            }
        }
        assert!(with_centres > 0);
    }

    /// Two cubes stacked along z cut their shared face alike: the cuts the lower cube makes on
    /// its top face are the upper cube's on its bottom face, run the other way. Random values,
    /// many with the face's corners alternating.
    #[test]
    fn a_shared_face_is_cut_alike_from_both_cubes() {
        let table = CubeTable::new();
        let mut state = 3u32;
        let mut next = move || {
            state = state.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            (state >> 8) as f32 / (1 << 24) as f32 - 0.5
        };
        let mut ambiguous = 0;
        for _ in 0..50_000 {
            // Grid values at (x, y, z), z in 0..3; the shared face is z = 1.
            let mut grid: [f32; 12] = std::array::from_fn(|_| next());
            if next() > 0.0 {
                // Alternate the shared face's signs: (0,0) and (1,1) one side, the rest the other.
                for (c, sign) in [(4, 1.0), (5, -1.0), (7, 1.0), (6, -1.0)] {
                    grid[c] = sign * grid[c].abs().max(1e-3);
                }
            }
            let cube = |z0: usize| -> [f32; 8] { std::array::from_fn(|c| grid[c + 4 * z0]) };
            // The face's cuts as pairs of grid edges (start corner on the grid, axis).
            let cuts = |z0: usize, face: usize| {
                let values = cube(z0);
                let pattern = (0..8).fold(0u8, |m, c| m | u8::from(values[c] < 0.0) << c);
                let (tris, _) = table.entry(pattern, table.decide(pattern, &values));
                let on_face = |v: u8| v < 12 && edge_faces(v as usize) >> face & 1 == 1;
                let global = |v: u8| {
                    let (s, axis) = edge(v as usize);
                    (s as usize + 4 * z0, axis)
                };
                let mut out: Vec<_> = tris
                    .iter()
                    .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
                    .filter(|&(a, b)| on_face(a) && on_face(b))
                    .map(|(a, b)| (global(a), global(b)))
                    .collect();
                out.sort();
                (out, table.ambiguous[pattern as usize] >> face & 1 == 1)
            };
            let (below, amb) = cuts(0, 5);
            let (above, _) = cuts(1, 4);
            let mut back: Vec<_> = above.iter().map(|&(a, b)| (b, a)).collect();
            back.sort();
            assert_eq!(below, back, "{grid:?}");
            ambiguous += usize::from(amb);
        }
        assert!(ambiguous > 10_000, "{ambiguous}");
    }
}
