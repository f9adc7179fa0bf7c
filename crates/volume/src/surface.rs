//! The selected voxels' surface: marching tetrahedra on the Kuhn split of the voxel-centre
//! grid, streamed by slabs of planes in parallel, visiting only the selection's bounding box.
//!
//! A label is meshed as the 1/2 level of its indicator averaged over each voxel's 3 x 3 x 3
//! neighbourhood: the average (a multiple of 1/27) never equals 1/2, so no grid value lies
//! on the level and the surface is a closed, consistently oriented 2-manifold (the level set
//! of a piecewise-linear function at a regular value); and its vertices sit between the
//! voxel centres where the neighbourhood says, not at edge midpoints, which would leave the
//! staircase of the voxels in the wall. A level set (`--iso`) is meshed as it is, each
//! vertex interpolated linearly along its grid edge (kept 1% of the edge from its ends, so
//! no triangle is degenerate). Outside the grid every voxel is outside, so a label touching
//! the border is closed there.

use lumen_mesh::marching_tets::{Patch, TetTable};
use lumen_mesh::Mesh;
use rayon::prelude::*;

use crate::select::{Selection, Side};
use crate::{Volume, VolumeError};

/// Grid planes per slab: enough slabs for the threads to share, few enough that the planes
/// one slab recomputes at its edges cost little.
const SLAB: usize = 8;

/// The surface of the voxels `selection` picks, in the volume's world coordinates, oriented
/// with outward normals whatever the handedness of its index-to-world matrix.
pub fn surface(volume: &Volume, selection: &Selection) -> Result<Mesh, VolumeError> {
    selection.check(volume)?;
    let sampler = Sampler { volume, selection };
    let Some((lo, hi)) = sampler.bounding_box() else {
        return Err(VolumeError::EmptySelection {
            selection: selection.describe(),
            present: present(volume),
        });
    };
    // Grid vertices are voxel centres; the blur reaches one voxel, and one more keeps the
    // field outside on the grid's faces.
    let pad = if sampler.blurred() { 2 } else { 1 };
    let origin = [0, 1, 2].map(|a| lo[a] as i64 - pad);
    let n = [0, 1, 2].map(|a| hi[a] - lo[a] + 1 + 2 * pad as usize);
    let grid = Grid { origin, n };
    let table = TetTable::new();
    let tets = TetTable::tets();
    let m = &volume.index_to_world;
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let flip = det < 0.0;
    let slabs: Vec<(usize, usize)> =
        (0..n[2]).step_by(SLAB).map(|a| (a, (a + SLAB).min(n[2]))).collect();
    let outs: Vec<SlabOut> =
        slabs.par_iter().map(|&(a, b)| slab(&sampler, &grid, &table, &tets, flip, a, b)).collect();

    let mut start = Vec::with_capacity(outs.len());
    let (mut nv, mut nt) = (0usize, 0usize);
    for o in &outs {
        start.push(nv);
        nv += o.keys.len();
        nt += o.triangles.len();
    }
    if nv > u32::MAX as usize || nt > (u32::MAX / 3) as usize {
        return Err(VolumeError::TooManyVertices { vertices: nv as u64 });
    }
    let plane = 8 * (n[0] * n[1]) as u64;
    let resolve = |key: u64| -> u32 {
        let s = (key / plane) as usize / SLAB;
        let i = outs[s].keys.binary_search(&key).expect("every crossed edge has its vertex");
        (start[s] + i) as u32
    };
    let triangles: Vec<[u32; 3]> =
        outs.par_iter().flat_map_iter(|o| o.triangles.iter().map(|t| t.map(resolve))).collect();
    let positions: Vec<[f32; 3]> = outs.into_iter().flat_map(|o| o.positions).collect();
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

/// One slab's vertices (keys ascending, with their positions) and triangles (by key).
struct SlabOut {
    keys: Vec<u64>,
    positions: Vec<[f32; 3]>,
    triangles: Vec<[u64; 3]>,
}

/// The vertices on edges starting in grid planes `a..b` and the triangles of the cubes
/// between planes `a..b` and the next.
fn slab(
    sampler: &Sampler,
    grid: &Grid,
    table: &TetTable,
    tets: &[[u8; 4]; 6],
    flip: bool,
    a: usize,
    b: usize,
) -> SlabOut {
    let [nx, ny, nz] = grid.n;
    let mut field = Field::new(sampler, grid);
    let mut out = SlabOut { keys: Vec::new(), positions: Vec::new(), triangles: Vec::new() };
    let m = &sampler.volume.index_to_world;
    let world = |p: [f64; 3]| -> [f32; 3] {
        let q = [0, 1, 2].map(|a| p[a] + grid.origin[a] as f64);
        [0, 1, 2].map(|r| (m[r][0] * q[0] + m[r][1] * q[1] + m[r][2] * q[2] + m[r][3]) as f32)
    };
    let mut below = field.plane(a as i64);
    for z in a..b {
        let above = if z + 1 < nz { field.plane(z as i64 + 1) } else { vec![1.0; nx * ny] };
        let value = |x: usize, y: usize, dz: usize| {
            if dz == 0 {
                below[y * nx + x]
            } else {
                above[y * nx + x]
            }
        };
        // Vertices, in key order.
        for y in 0..ny {
            for x in 0..nx {
                let f0 = value(x, y, 0);
                for dir in 1u8..8 {
                    let (dx, dy, dz) =
                        ((dir & 1) as usize, (dir >> 1 & 1) as usize, (dir >> 2) as usize);
                    if x + dx >= nx || y + dy >= ny || z + dz >= nz {
                        continue;
                    }
                    let f1 = value(x + dx, y + dy, dz);
                    if (f0 < 0.0) == (f1 < 0.0) {
                        continue;
                    }
                    let t = (f0 / (f0 - f1)).clamp(0.01, 0.99) as f64;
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
                for x in 0..nx - 1 {
                    let mut corners = [0.0f32; 8];
                    let mut inside = 0u8;
                    for (c, v) in corners.iter_mut().enumerate() {
                        *v = value(x + (c & 1), y + (c >> 1 & 1), c >> 2);
                        inside |= u8::from(*v < 0.0) << c;
                    }
                    if inside == 0 || inside == 0xff {
                        continue;
                    }
                    let key = |e: lumen_mesh::marching_tets::CubeEdge| {
                        let s = e.start as usize;
                        grid.key(x + (s & 1), y + (s >> 1 & 1), z + (s >> 2), e.dir)
                    };
                    let mut push = |t: [u64; 3]| {
                        out.triangles.push(if flip { [t[0], t[2], t[1]] } else { t });
                    };
                    for (tet, corner) in tets.iter().enumerate() {
                        let mask = (0..4)
                            .fold(0usize, |m, i| m | ((inside >> corner[i] & 1) as usize) << i);
                        match table.cases[tet][mask] {
                            Patch::None => {}
                            Patch::Tri(es) => push(es.map(key)),
                            Patch::Quad(es) => {
                                let k = es.map(key);
                                push([k[0], k[1], k[2]]);
                                push([k[0], k[2], k[3]]);
                            }
                        }
                    }
                }
            }
        }
        below = above;
    }
    out
}

/// The field on the grid's planes, negative inside.
struct Field<'a> {
    sampler: &'a Sampler<'a>,
    grid: &'a Grid,
    /// Label mode: the 3 x 3 in-plane sums of the indicator of the last volume planes asked
    /// for, with their plane index (each is needed by three consecutive grid planes).
    sums: Vec<(i64, Vec<f32>)>,
    row: Vec<f32>,
    decoded: Vec<f64>,
}

impl<'a> Field<'a> {
    fn new(sampler: &'a Sampler<'a>, grid: &'a Grid) -> Self {
        Self { sampler, grid, sums: Vec::new(), row: Vec::new(), decoded: Vec::new() }
    }

    /// Grid plane `z`: `n[0] * n[1]` values, x fastest.
    fn plane(&mut self, z: i64) -> Vec<f32> {
        let [nx, ny, _] = self.grid.n;
        let k = self.grid.origin[2] + z;
        if !self.sampler.blurred() {
            let mut plane = vec![1.0f32; nx * ny];
            self.samples(k, 0, &mut plane);
            return plane;
        }
        let mut total = vec![0.0f32; nx * ny];
        for dk in -1..=1 {
            let sums = self.in_plane_sums(k + dk);
            for (t, s) in total.iter_mut().zip(sums) {
                *t += s;
            }
        }
        total.iter_mut().for_each(|t| *t = 0.5 - *t / 27.0);
        total
    }

    /// The indicator of volume plane `k` summed over each grid vertex's 3 x 3 neighbours in
    /// the plane (cached: three grid planes in a row ask for it).
    fn in_plane_sums(&mut self, k: i64) -> &[f32] {
        if let Some(i) = self.sums.iter().position(|(kk, _)| *kk == k) {
            return &self.sums[i].1;
        }
        let [nx, ny, _] = self.grid.n;
        let (wx, wy) = (nx + 2, ny + 2);
        let mut indicator = vec![0.0f32; wx * wy];
        self.samples(k, 1, &mut indicator);
        let mut rows = vec![0.0f32; nx * wy];
        for y in 0..wy {
            let r = &indicator[y * wx..(y + 1) * wx];
            for x in 0..nx {
                rows[y * nx + x] = r[x] + r[x + 1] + r[x + 2];
            }
        }
        let mut sums = vec![0.0f32; nx * ny];
        for y in 0..ny {
            for x in 0..nx {
                sums[y * nx + x] =
                    rows[y * nx + x] + rows[(y + 1) * nx + x] + rows[(y + 2) * nx + x];
            }
        }
        if self.sums.len() == 3 {
            self.sums.remove(0);
        }
        self.sums.push((k, sums));
        &self.sums.last().expect("just pushed").1
    }

    /// Volume plane `k` over the grid's rows widened by `margin` on each side, into `out`
    /// (rows of `n[0] + 2 margin` values); voxels outside the volume keep `out`'s value.
    fn samples(&mut self, k: i64, margin: i64, out: &mut [f32]) {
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
            self.row.resize((hi - lo) as usize, 0.0);
            self.sampler.row(j as usize, k as usize, lo as usize, &mut self.decoded, &mut self.row);
            let at = y * width + (lo - i0) as usize;
            out[at..at + self.row.len()].copy_from_slice(&self.row);
        }
    }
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
                    // NaN is outside; exactly on the level counts as outside too.
                    *o = if g < 0.0 { g as f32 } else { (g as f32).max(f32::MIN_POSITIVE) };
                }
            }
        }
    }

    /// The smallest box of voxels holding every selected one, if any.
    fn bounding_box(&self) -> Option<([usize; 3], [usize; 3])> {
        let [nx, ny, nz] = self.volume.dims;
        (0..nz)
            .into_par_iter()
            .map_init(
                || (Vec::new(), vec![0.0f32; nx]),
                |(decoded, row), k| {
                    let mut b: Option<([usize; 3], [usize; 3])> = None;
                    for j in 0..ny {
                        self.row(j, k, 0, decoded, row);
                        let first = row.iter().position(|&v| self.inside(v));
                        let Some(first) = first else { continue };
                        let last = row.iter().rposition(|&v| self.inside(v)).expect("found one");
                        b = Some(match b {
                            None => ([first, j, k], [last, j, k]),
                            Some((lo, hi)) => {
                                ([lo[0].min(first), lo[1], k], [hi[0].max(last), j, k])
                            }
                        });
                    }
                    b
                },
            )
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
