//! The selected voxels' surface: marching cubes on the voxel-centre grid (the case table in
//! [`crate::marching_cubes`]), streamed by slabs of planes in parallel, visiting only the
//! selection's bounding box, and in each plane only each row's span of it (label bytes
//! searched eight at a time).
//!
//! A label is meshed as the 1/2 level of its indicator averaged over each voxel's 3 x 3 x 3
//! neighbourhood: the average (a multiple of 1/27) never equals 1/2, so no grid value lies
//! on the level, and with the table's faces decided alike from both sides the surface is a
//! closed, consistently oriented 2-manifold; and its vertices sit between the
//! voxel centres where the neighbourhood says, not at edge midpoints, which would leave the
//! staircase of the voxels in the wall. Where the average puts a voxel on the other side of
//! 1/2 than the label does (a strand a voxel or two thick, a gap that narrow between two
//! walls) and a face neighbour is on the voxel's own side, the average is reflected about
//! 1/2 (27 - n of 27 for n): the label's side, the same margin. The surface then keeps thin
//! vessels and the gaps between touching loops, as the voxels have them.
//!
//! A level set (`--iso`) is meshed as it is, each vertex interpolated linearly along its grid
//! edge (kept 1% of the edge from its ends, so no triangle is degenerate). Outside the grid
//! every voxel is outside, so a label touching the border is closed there.

use lumen_mesh::Mesh;
use rayon::prelude::*;

use crate::marching_cubes::{edge, CubeTable, PatchVertex};
use crate::select::{Selection, Side};
use crate::volume::det3;
use crate::{ScalarType, Volume, VolumeError};

/// Grid planes per slab: enough slabs for the threads to share, few enough that the planes
/// one slab recomputes at its edges cost little.
const SLAB: usize = 8;

/// The surface of the voxels `selection` picks, in the volume's world coordinates, oriented
/// with outward normals whatever the handedness of its index-to-world matrix.
pub fn surface(volume: &Volume, selection: &Selection) -> Result<Mesh, VolumeError> {
    if volume.voxel_count() != volume.data.voxels() {
        return Err(VolumeError::DataSize { dims: volume.dims, voxels: volume.data.voxels() });
    }
    selection.check(volume)?;
    let sampler = Sampler { volume, selection };
    let Some((lo, hi)) = sampler.bounding_box() else {
        return Err(VolumeError::EmptySelection {
            selection: selection.describe(),
            present: present(volume),
        });
    };
    // Grid vertices are voxel centres, one voxel beyond the selection on every side: there a
    // label's average takes at most 9 of 27 voxels, so the grid's faces are outside.
    let origin = [0, 1, 2].map(|a| lo[a] as i64 - 1);
    let n = [0, 1, 2].map(|a| hi[a] - lo[a] + 3);
    let grid = Grid { origin, n };
    let table = CubeTable::new();
    let m = &volume.index_to_world;
    let flip = det3([0, 1, 2].map(|r| [m[r][0], m[r][1], m[r][2]])) < 0.0;
    let slabs: Vec<(usize, usize)> =
        (0..n[2]).step_by(SLAB).map(|a| (a, (a + SLAB).min(n[2]))).collect();
    let outs: Vec<SlabOut> =
        slabs.par_iter().map(|&(a, b)| slab(&sampler, &grid, &table, flip, a, b)).collect();

    let mut start = Vec::with_capacity(outs.len());
    let (mut nv, mut nt) = (0usize, 0usize);
    for o in &outs {
        start.push(nv);
        nv += o.keys.len() + o.centres.len();
        nt += o.triangles.len();
    }
    if nv > u32::MAX as usize || nt > (u32::MAX / 3) as usize {
        return Err(VolumeError::TooManyVertices { vertices: nv as u64 });
    }
    if nt == 0 {
        return Err(VolumeError::Scattered { selection: selection.describe(), lo, hi });
    }
    let (row, plane) = (8 * n[0] as u64, 8 * (n[0] * n[1]) as u64);
    let resolve = |s: usize, key: u64| -> u32 {
        if key & CENTRE != 0 {
            return (start[s] + outs[s].keys.len() + (key & !CENTRE) as usize) as u32;
        }
        let z = (key / plane) as usize;
        let (s, r) = (z / SLAB, (z % SLAB) * n[1] + (key % plane / row) as usize);
        let o = &outs[s];
        let within = &o.keys[o.rows[r] as usize..o.rows[r + 1] as usize];
        let i = within.binary_search(&key).expect("every crossed edge has its vertex");
        (start[s] + o.rows[r] as usize + i) as u32
    };
    let triangles: Vec<[u32; 3]> = outs
        .par_iter()
        .enumerate()
        .flat_map_iter(|(s, o)| o.triangles.iter().map(move |t| t.map(|k| resolve(s, k))))
        .collect();
    let positions: Vec<[f32; 3]> =
        outs.into_iter().flat_map(|o| o.positions.into_iter().chain(o.centres)).collect();
    Ok(Mesh::new(positions, triangles)?)
}

/// The padded grid of voxel centres: vertex `(x, y, z)` is voxel `origin + (x, y, z)`.
struct Grid {
    origin: [i64; 3],
    n: [usize; 3],
}

impl Grid {
    /// Key of the edge from vertex `(x, y, z)` along direction mask `dir`: sorted by plane,
    /// row, vertex, direction.
    fn key(&self, x: usize, y: usize, z: usize, dir: u8) -> u64 {
        (((z * self.n[1] + y) * self.n[0] + x) as u64) << 3 | dir as u64
    }
}

/// Marks a triangle's key as the index of a loop centre in its slab's `centres`.
const CENTRE: u64 = 1 << 63;

/// One slab's vertices (keys ascending, with their positions), the centres added to loops
/// (after them), and triangles (by key).
struct SlabOut {
    keys: Vec<u64>,
    /// Where each grid row's keys start (plane by plane, then one past the last).
    rows: Vec<u32>,
    positions: Vec<[f32; 3]>,
    centres: Vec<[f32; 3]>,
    triangles: Vec<[u64; 3]>,
}

/// The vertices on edges starting in grid planes `a..b` and the triangles of the cubes
/// between planes `a..b` and the next.
fn slab(
    sampler: &Sampler,
    grid: &Grid,
    table: &CubeTable,
    flip: bool,
    a: usize,
    b: usize,
) -> SlabOut {
    let [nx, ny, nz] = grid.n;
    let mut field = Field::new(sampler, grid);
    let mut out = SlabOut {
        keys: Vec::new(),
        rows: Vec::new(),
        positions: Vec::new(),
        centres: Vec::new(),
        triangles: Vec::new(),
    };
    let m = &sampler.volume.index_to_world;
    let world = |p: [f64; 3]| -> [f32; 3] {
        let q = [0, 1, 2].map(|a| p[a] + grid.origin[a] as f64);
        [0, 1, 2].map(|r| (m[r][0] * q[0] + m[r][1] * q[1] + m[r][2] * q[2] + m[r][3]) as f32)
    };
    let mut below = field.plane(a as i64);
    for z in a..b {
        let above = if z + 1 < nz {
            field.plane(z as i64 + 1)
        } else {
            Plane {
                values: vec![1.0; nx * ny],
                spans: vec![(nx, 0); ny],
                touched: vec![(0, nx); ny],
            }
        };
        let planes = [&below, &above];
        let value = |x: usize, y: usize, dz: usize| planes[dz].values[y * nx + x];
        // Where rows y and y + 1 of both planes hold an inside vertex, widened by one: no
        // edge or cube elsewhere in the row crosses the surface.
        let reach = |y: usize| {
            let rows = [(0, y), (1, y), (0, y + 1), (1, y + 1)];
            let (first, end) = rows
                .iter()
                .filter(|&&(_, r)| r < ny)
                .map(|&(dz, r)| planes[dz].spans[r])
                .fold((nx, 0), |(f, e), (f2, e2)| (f.min(f2), e.max(e2)));
            (first.saturating_sub(1), end.min(nx))
        };
        // Vertices, in key order.
        for y in 0..ny {
            out.rows.push(out.keys.len() as u32);
            let (first, end) = reach(y);
            for x in first..end {
                let f0 = value(x, y, 0);
                for dir in [1u8, 2, 4] {
                    let (dx, dy, dz) =
                        ((dir & 1) as usize, (dir >> 1 & 1) as usize, (dir >> 2) as usize);
                    if x + dx >= nx || y + dy >= ny || z + dz >= nz {
                        continue;
                    }
                    let f1 = value(x + dx, y + dy, dz);
                    if (f0 < 0.0) == (f1 < 0.0) {
                        continue;
                    }
                    let t = crossing(f0, f1);
                    let p = [
                        x as f64 + t * dx as f64,
                        y as f64 + t * dy as f64,
                        (z as f64) + t * dz as f64,
                    ];
                    out.keys.push(grid.key(x, y, z, dir));
                    out.positions.push(world(p));
                }
            }
        }
        // Triangles of the cubes between planes z and z + 1.
        if z + 1 < nz {
            for y in 0..ny - 1 {
                let (first, end) = reach(y);
                for x in first..end.min(nx - 1) {
                    let values: [f32; 8] =
                        std::array::from_fn(|c| value(x + (c & 1), y + (c >> 1 & 1), c >> 2));
                    let pattern = (0..8).fold(0u8, |m, c| m | u8::from(values[c] < 0.0) << c);
                    if pattern == 0 || pattern == 0xff {
                        continue;
                    }
                    let (tris, centres) = table.entry(pattern, table.decide(pattern, &values));
                    let first_centre = out.centres.len() as u64;
                    // A loop filled from its centre: the mean of its vertices.
                    for &mask in centres {
                        let (mut sum, mut n) = ([0.0f64; 3], 0.0);
                        for e in (0..12).filter(|&e| mask >> e & 1 == 1) {
                            let (s, axis) = edge(e);
                            let c = [0, 1, 2].map(|a| (s >> a & 1) as usize);
                            let t = crossing(values[s as usize], values[(s | 1 << axis) as usize]);
                            let p = [(x + c[0]) as f64, (y + c[1]) as f64, (z + c[2]) as f64];
                            for a in 0..3 {
                                sum[a] += p[a] + if a == axis as usize { t } else { 0.0 };
                            }
                            n += 1.0;
                        }
                        out.centres.push(world(sum.map(|v| v / n)));
                    }
                    let key = |c: PatchVertex| match c {
                        0..12 => {
                            let (s, axis) = edge(c as usize);
                            let s = s as usize;
                            grid.key(x + (s & 1), y + (s >> 1 & 1), z + (s >> 2), 1 << axis)
                        }
                        _ => CENTRE | (first_centre + u64::from(c - 12)),
                    };
                    for t in tris {
                        let k = t.map(key);
                        out.triangles.push(if flip { [k[0], k[2], k[1]] } else { k });
                    }
                }
            }
        }
        field.recycle(std::mem::replace(&mut below, above));
    }
    out.rows.push(out.keys.len() as u32);
    out
}

/// Where the field crosses zero along an edge from value `f0` to `f1`, as a fraction of the
/// edge kept 1% from its ends.
fn crossing(f0: f32, f1: f32) -> f64 {
    // In f64: the difference of two large f32 values may overflow.
    (f0 as f64 / (f0 as f64 - f1 as f64)).clamp(0.01, 0.99)
}

/// One grid plane's field values and, per row, the half-open range of x holding its inside
/// vertices (empty: `(n, 0)`).
struct Plane {
    values: Vec<f32>,
    spans: Vec<(usize, usize)>,
    /// Per row, the range outside which the values are the fill.
    touched: Vec<(usize, usize)>,
}

impl Plane {
    /// `values`, whose inside lies within `candidates` (per row).
    fn new(values: Vec<f32>, candidates: Vec<(usize, usize)>, nx: usize) -> Self {
        let spans = candidates
            .iter()
            .enumerate()
            .map(|(y, &(first, end))| {
                let row = &values[y * nx + first.min(end)..y * nx + end];
                match row.iter().position(|&v| v < 0.0) {
                    None => (nx, 0),
                    Some(i) => {
                        let last = row.len()
                            - 1
                            - row.iter().rev().position(|&v| v < 0.0).expect("found one");
                        (first + i, first + last + 1)
                    }
                }
            })
            .collect();
        Self { values, spans, touched: candidates }
    }
}

/// The field on the grid's planes, negative inside.
struct Field<'a> {
    sampler: &'a Sampler<'a>,
    grid: &'a Grid,
    /// Label mode: the 3 x 3 in-plane sums of the indicator of the last volume planes asked
    /// for, with their plane index (each is needed by three consecutive grid planes).
    sums: Vec<(i64, Spanned)>,
    scratch: Scratch,
    /// Buffers kept zero between planes (cleared where they were set): fresh ones would cost
    /// a page fault per page of every plane.
    indicator: Vec<f32>,
    rows: Vec<f32>,
    total: Vec<f32>,
    /// Planes done with, whose buffers are reused.
    spare: Vec<Plane>,
}

/// A plane of values, rows of `width`, with each row's half-open range of x outside which
/// its values are zero (empty: `(width, 0)`): work on a plane follows the selection's
/// cross-section, not the box's.
struct Spanned {
    values: Vec<f32>,
    spans: Vec<(usize, usize)>,
    /// Whether each grid vertex's own voxel is selected (within `spans`): u8, not f32, a
    /// quarter of the fresh pages each slab's planes fault in.
    own: Vec<u8>,
}

/// The union of two ranges (either may be empty).
fn union(a: (usize, usize), b: (usize, usize)) -> (usize, usize) {
    match (a.0 < a.1, b.0 < b.1) {
        (false, _) => b,
        (_, false) => a,
        _ => (a.0.min(b.0), a.1.max(b.1)),
    }
}

impl<'a> Field<'a> {
    fn new(sampler: &'a Sampler<'a>, grid: &'a Grid) -> Self {
        let [nx, ny, _] = grid.n;
        Self {
            sampler,
            grid,
            sums: Vec::new(),
            scratch: Scratch::default(),
            indicator: vec![0.0; (nx + 2) * (ny + 2)],
            rows: vec![0.0; nx * (ny + 2)],
            total: vec![0.0; nx * ny],
            spare: Vec::new(),
        }
    }

    /// Takes back a plane that is done with, to reuse its buffer.
    fn recycle(&mut self, plane: Plane) {
        self.spare.push(plane);
    }

    /// A buffer of `n[0] * n[1]` copies of `fill`, reused where one is spare.
    fn buffer(&mut self, fill: f32) -> Vec<f32> {
        let [nx, ny, _] = self.grid.n;
        match self.spare.pop() {
            Some(Plane { mut values, touched, .. }) if self.sampler.blurred() => {
                for (y, &(first, end)) in touched.iter().enumerate() {
                    values[y * nx + first.min(end)..y * nx + end].fill(fill);
                }
                values
            }
            Some(Plane { mut values, .. }) => {
                values.fill(fill);
                values
            }
            None => vec![fill; nx * ny],
        }
    }

    /// Grid plane `z`: `n[0] * n[1]` values, x fastest.
    fn plane(&mut self, z: i64) -> Plane {
        let [nx, ny, _] = self.grid.n;
        let k = self.grid.origin[2] + z;
        if !self.sampler.blurred() {
            let mut values = self.buffer(1.0);
            self.samples(k, 0, &mut values, &mut []);
            return Plane::new(values, vec![(0, nx); ny], nx);
        }
        let mut total = std::mem::take(&mut self.total);
        let mut spans = vec![(nx, 0); ny];
        for dk in -1..=1 {
            let sums = self.in_plane_sums(k + dk);
            for (y, span) in spans.iter_mut().enumerate() {
                let (first, end) = sums.spans[y];
                let row = y * nx;
                for x in first..end {
                    total[row + x] += sums.values[row + x];
                }
                *span = union(*span, (first, end));
            }
        }
        let mut values = self.buffer(0.5);
        let cached_own = |dk: i64| {
            let cached = self.sums.iter().find(|(kk, _)| *kk == k + dk);
            &cached.expect("planes k - 1 to k + 1 were just cached").1.own
        };
        let (own, below, above) = (cached_own(0), cached_own(-1), cached_own(1));
        for (y, &(first, end)) in spans.iter().enumerate() {
            for x in y * nx + first.min(end)..y * nx + end {
                // The voxel's side where the average disagrees (see the module's note), if a
                // face neighbour shares it: not for a voxel touching the rest at a corner
                // only, which would be a piece of its own, nor for a hole of one voxel, a
                // bubble.
                let inside = own[x] > 0;
                let mut count = total[x];
                if inside != (count > 13.5) {
                    let side = |v: u8| (v > 0) == inside;
                    let (i, j) = (x % nx, x / nx);
                    let joined = (i > 0 && side(own[x - 1]))
                        || (i + 1 < nx && side(own[x + 1]))
                        || (j > 0 && side(own[x - nx]))
                        || (j + 1 < ny && side(own[x + nx]))
                        || side(below[x])
                        || side(above[x]);
                    if joined {
                        count = 27.0 - count;
                    }
                }
                values[x] = 0.5 - count / 27.0;
                total[x] = 0.0;
            }
        }
        self.total = total;
        Plane::new(values, spans, nx)
    }

    /// The indicator of volume plane `k` summed over each grid vertex's 3 x 3 neighbours in
    /// the plane, and each vertex's own voxel (cached: three grid planes in a row ask for it).
    fn in_plane_sums(&mut self, k: i64) -> &Spanned {
        if let Some(i) = self.sums.iter().position(|(kk, _)| *kk == k) {
            return &self.sums[i].1;
        }
        let [nx, ny, _] = self.grid.n;
        let (wx, wy) = (nx + 2, ny + 2);
        let mut indicator = std::mem::take(&mut self.indicator);
        let mut written = vec![(wx, 0); wy];
        self.samples(k, 1, &mut indicator, &mut written);
        // The oldest of the three cached planes gives its buffer, cleared where it was set.
        let mut sums = if self.sums.len() == 3 {
            let (_, mut old) = self.sums.remove(0);
            for (y, &(first, end)) in old.spans.iter().enumerate() {
                old.values[y * nx + first.min(end)..y * nx + end].fill(0.0);
                old.own[y * nx + first.min(end)..y * nx + end].fill(0);
            }
            old
        } else {
            let (values, own) = (vec![0.0f32; nx * ny], vec![0u8; nx * ny]);
            Spanned { values, spans: vec![(nx, 0); ny], own }
        };
        // Sums along x of each widened row, where its indicator reaches.
        let mut rows = std::mem::take(&mut self.rows);
        let mut row_spans = vec![(nx, 0); wy];
        for (y, span) in row_spans.iter_mut().enumerate() {
            let (first, end) = written[y];
            if first >= end {
                continue;
            }
            let r = &indicator[y * wx..(y + 1) * wx];
            *span = (first.saturating_sub(2), end.min(nx));
            for x in span.0..span.1 {
                rows[y * nx + x] = r[x] + r[x + 1] + r[x + 2];
            }
            // Each grid vertex's own voxel is the middle of its widened row's three.
            let (a, b) = (first.max(1), end.min(nx + 1));
            if (1..=ny).contains(&y) && a < b {
                let own = &mut sums.own[(y - 1) * nx + a - 1..(y - 1) * nx + b - 1];
                for (o, &v) in own.iter_mut().zip(&r[a..b]) {
                    *o = u8::from(v > 0.0);
                }
            }
            indicator[y * wx + first..y * wx + end].fill(0.0);
        }
        for y in 0..ny {
            let span = union(union(row_spans[y], row_spans[y + 1]), row_spans[y + 2]);
            for x in span.0..span.1 {
                sums.values[y * nx + x] =
                    rows[y * nx + x] + rows[(y + 1) * nx + x] + rows[(y + 2) * nx + x];
            }
            sums.spans[y] = span;
        }
        for (y, &(first, end)) in row_spans.iter().enumerate() {
            rows[y * nx + first.min(end)..y * nx + end].fill(0.0);
        }
        (self.indicator, self.rows) = (indicator, rows);
        self.sums.push((k, sums));
        &self.sums.last().expect("just pushed").1
    }

    /// Volume plane `k` over the grid's rows widened by `margin` on each side, into `out`
    /// (rows of `n[0] + 2 margin` values); voxels outside the volume keep `out`'s value. An
    /// indicator is written only where its row selects something, and `written` (if not
    /// empty) gets each row's range of those values.
    fn samples(&mut self, k: i64, margin: i64, out: &mut [f32], written: &mut [(usize, usize)]) {
        let dims = self.sampler.volume.dims;
        let [nx, ny, _] = self.grid.n;
        let width = nx + 2 * margin as usize;
        if k < 0 || k >= dims[2] as i64 {
            return;
        }
        let i0 = self.grid.origin[0] - margin;
        let lo = i0.max(0);
        let hi = (i0 + width as i64).min(dims[0] as i64);
        if lo >= hi {
            return;
        }
        for y in 0..ny + 2 * margin as usize {
            let j = self.grid.origin[1] - margin + y as i64;
            if j < 0 || j >= dims[1] as i64 {
                continue;
            }
            let at = (lo - i0) as usize;
            let (j, k) = (j as usize, k as usize);
            if self.sampler.blurred() {
                let len = (hi - lo) as usize;
                let Some((first, last)) =
                    self.sampler.row_span(j, k, lo as usize, len, &mut self.scratch)
                else {
                    continue;
                };
                let row = &mut self.scratch.row;
                row.resize(last + 1 - first, 0.0);
                self.sampler.row(j, k, lo as usize + first, &mut self.scratch.decoded, row);
                out[y * width + at + first..y * width + at + last + 1].copy_from_slice(row);
                if let Some(w) = written.get_mut(y) {
                    *w = (at + first, at + last + 1);
                }
            } else {
                let row = &mut self.scratch.row;
                row.resize((hi - lo) as usize, 0.0);
                self.sampler.row(j, k, lo as usize, &mut self.scratch.decoded, row);
                out[y * width + at..y * width + at + row.len()].copy_from_slice(row);
            }
        }
    }
}

/// A label test on stored bytes: `byte == b` (or `!=`), run eight bytes at a time where a
/// row is searched for its first and last selected voxel.
#[derive(Clone, Copy)]
struct ByteTest {
    byte: u8,
    equal: bool,
}

impl ByteTest {
    fn passes(self, b: u8) -> bool {
        (b == self.byte) == self.equal
    }

    /// Whether any byte of `word` passes.
    fn any(self, word: u64) -> bool {
        let x = word ^ (u64::from(self.byte) * 0x0101_0101_0101_0101);
        if self.equal {
            // A zero byte in x (Mycroft's test).
            x.wrapping_sub(0x0101_0101_0101_0101) & !x & 0x8080_8080_8080_8080 != 0
        } else {
            x != 0
        }
    }

    /// The first and last passing bytes.
    fn span(self, bytes: &[u8]) -> Option<(usize, usize)> {
        let word = |c: &[u8]| u64::from_le_bytes(c.try_into().expect("eight bytes"));
        let chunks = bytes.len() / 8;
        let first = (0..chunks)
            .find(|&c| self.any(word(&bytes[8 * c..8 * c + 8])))
            .map(|c| 8 * c)
            .unwrap_or(8 * chunks);
        let first = first + bytes[first..].iter().position(|&b| self.passes(b))?;
        let tail = 8 * chunks;
        let last = match bytes[tail..].iter().rposition(|&b| self.passes(b)) {
            Some(i) => tail + i,
            None => {
                let c = (0..chunks).rev().find(|&c| self.any(word(&bytes[8 * c..8 * c + 8])))?;
                8 * c + bytes[8 * c..8 * c + 8].iter().rposition(|&b| self.passes(b))?
            }
        };
        Some((first, last))
    }
}

/// Row buffers, reused.
#[derive(Default)]
struct Scratch {
    row: Vec<f32>,
    decoded: Vec<f64>,
}

/// The selection applied to voxel values.
struct Sampler<'a> {
    volume: &'a Volume,
    selection: &'a Selection,
}

impl Sampler<'_> {
    /// Labels are meshed from their averaged indicator; level sets as they are.
    fn blurred(&self) -> bool {
        !matches!(self.selection, Selection::Iso { .. })
    }

    /// Row `(j, k)` from voxel `i0` on: 1 inside and 0 outside for a label, the signed
    /// field (negative inside) for a level set.
    fn row(&self, j: usize, k: usize, i0: usize, decoded: &mut Vec<f64>, out: &mut [f32]) {
        let data = &self.volume.data;
        let start = (k * self.volume.dims[1] + j) * self.volume.dims[0] + i0;
        if let Some(test) = self.byte_selection() {
            let bytes = &data.raw()[start..start + out.len()];
            for (o, &b) in out.iter_mut().zip(bytes) {
                *o = f32::from(u8::from(test.passes(b)));
            }
            return;
        }
        decoded.resize(out.len(), 0.0);
        match *self.selection {
            Selection::NonZero => {
                out.fill(0.0);
                for c in 0..data.components() {
                    data.decode(c, start, decoded);
                    for (o, &v) in out.iter_mut().zip(decoded.iter()) {
                        if v != 0.0 {
                            *o = 1.0;
                        }
                    }
                }
            }
            Selection::Label { value, layer } => {
                data.decode(layer, start, decoded);
                let value = value as f64;
                for (o, &v) in out.iter_mut().zip(decoded.iter()) {
                    *o = f32::from(u8::from(v == value));
                }
            }
            Selection::Iso { value, inside } => {
                data.decode(0, start, decoded);
                for (o, &v) in out.iter_mut().zip(decoded.iter()) {
                    let g = match inside {
                        Side::Below => v - value,
                        Side::Above => value - v,
                    };
                    // NaN is outside; exactly on the level counts as outside too; infinities
                    // (a level set's background) are the largest finite values.
                    let g = g.clamp(-f32::MAX as f64, f32::MAX as f64) as f32;
                    *o = if g < 0.0 { g } else { g.max(f32::MIN_POSITIVE) };
                }
            }
        }
    }

    /// Label volumes are mostly bytes: then the test of a byte, compared as it is stored.
    fn byte_selection(&self) -> Option<ByteTest> {
        let data = &self.volume.data;
        if data.scalar() != ScalarType::U8 || data.components() != 1 || data.scaling().is_some() {
            return None;
        }
        match *self.selection {
            Selection::NonZero => Some(ByteTest { byte: 0, equal: false }),
            // (A label past 255 takes the general path, where it matches nothing.)
            Selection::Label { value, .. } => {
                u8::try_from(value).ok().map(|byte| ByteTest { byte, equal: true })
            }
            Selection::Iso { .. } => None,
        }
    }

    /// The first and last selected voxels of row `(j, k)` from `i0` on (`len` of them).
    fn row_span(
        &self,
        j: usize,
        k: usize,
        i0: usize,
        len: usize,
        scratch: &mut Scratch,
    ) -> Option<(usize, usize)> {
        if let Some(test) = self.byte_selection() {
            let start = (k * self.volume.dims[1] + j) * self.volume.dims[0] + i0;
            return test.span(&self.volume.data.raw()[start..start + len]);
        }
        scratch.row.resize(len, 0.0);
        self.row(j, k, i0, &mut scratch.decoded, &mut scratch.row);
        let first = scratch.row.iter().position(|&v| self.inside(v))?;
        let last = scratch.row.iter().rposition(|&v| self.inside(v)).expect("found one");
        Some((first, last))
    }

    /// The smallest box of voxels holding every selected one, if any.
    fn bounding_box(&self) -> Option<([usize; 3], [usize; 3])> {
        let [nx, ny, nz] = self.volume.dims;
        (0..nz)
            .into_par_iter()
            .map_init(Scratch::default, |scratch, k| {
                let mut b: Option<([usize; 3], [usize; 3])> = None;
                for j in 0..ny {
                    let Some((first, last)) = self.row_span(j, k, 0, nx, scratch) else {
                        continue;
                    };
                    b = Some(match b {
                        None => ([first, j, k], [last, j, k]),
                        Some((lo, hi)) => ([lo[0].min(first), lo[1], k], [hi[0].max(last), j, k]),
                    });
                }
                b
            })
            .reduce(
                || None,
                |a, b| match (a, b) {
                    (None, x) | (x, None) => x,
                    (Some((l1, h1)), Some((l2, h2))) => Some((
                        [0, 1, 2].map(|a| l1[a].min(l2[a])),
                        [0, 1, 2].map(|a| h1[a].max(h2[a])),
                    )),
                },
            )
    }

    fn inside(&self, v: f32) -> bool {
        if self.blurred() {
            v > 0.5
        } else {
            v < 0.0
        }
    }
}

/// What the volume holds, for the message of an empty selection: its label values and their
/// voxel counts (the first few), or its value range.
fn present(volume: &Volume) -> String {
    let data = &volume.data;
    let mut decoded = vec![0.0; volume.dims[0]];
    let mut counts: Vec<(f64, u64)> = Vec::new();
    let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
    let rows = volume.voxel_count() / volume.dims[0].max(1);
    for c in 0..data.components() {
        for r in 0..rows {
            data.decode(c, r * volume.dims[0], &mut decoded);
            for &v in &decoded {
                min = min.min(v);
                max = max.max(v);
                if data.scalar().is_float() || counts.len() > 256 {
                    continue;
                }
                match counts.iter_mut().find(|(value, _)| *value == v) {
                    Some((_, n)) => *n += 1,
                    None => counts.push((v, 1)),
                }
            }
        }
    }
    if data.scalar().is_float() || counts.len() > 256 {
        return format!("values from {min} to {max}");
    }
    counts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let shown: Vec<String> =
        counts.iter().take(12).map(|(v, n)| format!("label {v}: {n} voxels")).collect();
    let more =
        if counts.len() > 12 { format!(" and {} more", counts.len() - 12) } else { String::new() };
    format!("{}{more}", shown.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The word-at-a-time search against a byte-by-byte one.
    #[test]
    fn byte_spans_match_a_plain_search() {
        let mut state = 99u32;
        for len in [0usize, 1, 7, 8, 9, 16, 23, 64, 100] {
            for density in [0u32, 1, 20, 255] {
                let bytes: Vec<u8> = (0..len)
                    .map(|_| {
                        state = state.wrapping_mul(1_103_515_245).wrapping_add(12_345);
                        let r = state >> 16;
                        if r % 256 < density {
                            (r >> 8) as u8 % 4
                        } else {
                            0
                        }
                    })
                    .collect();
                for test in [0u8, 1, 3, 200]
                    .into_iter()
                    .flat_map(|byte| [true, false].map(|equal| ByteTest { byte, equal }))
                {
                    let first = bytes.iter().position(|&b| test.passes(b));
                    let last = bytes.iter().rposition(|&b| test.passes(b));
                    assert_eq!(test.span(&bytes), first.zip(last), "{bytes:?} {}", test.byte);
                }
            }
        }
    }
}
