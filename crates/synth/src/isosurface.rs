//! Narrow-band iso-surface extraction of a tube field (one tube or a union, any
//! [`Implicit`]) by marching tetrahedra on a sparse block grid, the way a CT segmentation is
//! meshed.
//!
//! The grid is rotated and shifted by a seeded random transform. Only blocks of `B³` cells
//! near the surface are visited: candidate blocks come from the field's covering balls (around
//! the curve samples), then an octree descent inside each block (block, half block, 2³ cells)
//! discards nodes whose centre value proves the field has no zero in them
//! (`|f(c)| > L · half-diagonal`, `L` a Lipschitz bound). Every surface vertex lies on a grid
//! edge and is owned by the block holding the edge's start vertex; triangles name vertices by
//! global edge key and are resolved to indices once all blocks are done, so the surface is
//! watertight across blocks.

use glam::{DQuat, DVec3};
use rayon::prelude::*;

use crate::implicit::Implicit;
use crate::rng::SplitMix64;
use crate::SynthError;
use lumen_mesh::marching_tets::{CubeEdge, Patch, TetTable};

/// Cells per block edge.
const B: i32 = 8;
// The octree descent visits nodes of half-extent 4, 2 and 1 cells.
const _: () = assert!(B == 8);
/// Vertices per block edge.
const NV: usize = B as usize + 1;
/// Grid coordinates must stay within ±2^19 so an edge key packs into 63 bits.
const COORD_LIMIT: f64 = (1u64 << 19) as f64 - 4.0 * B as f64;
const KEY_OFFSET: i64 = 1 << 19;
/// Grid values closer to zero than this (times h) are pushed to the outside, so no surface
/// vertex lands on a grid vertex.
const VALUE_SNAP: f64 = 1e-7;
/// Surface vertices keep at least this fraction of their edge from either end, so marching
/// tetrahedra never emits zero-area triangles.
const EDGE_CLAMP: f64 = 0.01;
/// At most this many field evaluations place a surface vertex on its edge (typically 2-3).
const MAX_REFINE: usize = 40;

/// A uniform grid of spacing `h`, rotated by `rot` and shifted by `offset` (in cells).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid {
    rot: DQuat,
    offset: DVec3,
    h: f64,
}

impl Grid {
    /// A grid of spacing `h` with a uniformly random rotation and sub-cell offset from `seed`.
    pub(crate) fn random(h: f64, seed: u64) -> Self {
        let mut rng = SplitMix64::new(seed ^ 0x6772_6964); // "grid": keep apart from other streams
                                                           // Shoemake's uniform random unit quaternion.
        let (u1, u2, u3) = (
            rng.next_f64(),
            rng.next_f64() * std::f64::consts::TAU,
            rng.next_f64() * std::f64::consts::TAU,
        );
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let rot =
            DQuat::from_xyzw(a * u2.sin(), a * u2.cos(), b * u3.sin(), b * u3.cos()).normalize();
        let offset = DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64());
        Self { rot, offset, h }
    }

    /// World position of grid point `g` (in cell units).
    fn world(&self, g: DVec3) -> DVec3 {
        self.rot * ((g + self.offset) * self.h)
    }

    /// Grid coordinates of world point `w`.
    fn grid_coords(&self, w: DVec3) -> DVec3 {
        self.rot.inverse() * w / self.h - self.offset
    }
}

/// How far the surface can be from the curve, and how fast the field can change.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Band {
    /// Smallest tube radius.
    pub r_min: f64,
    /// Largest tube radius.
    pub r_max: f64,
    /// Largest `|d radius / d arc length|`; 0 for a constant radius.
    pub radius_slope: f64,
    /// Largest curvature of the curve.
    pub curvature: f64,
    /// Distance from the surface within which the closest curve point stays on the same part
    /// of the curve (half the clearance between non-neighbouring parts, less `r_max`).
    pub same_part_within: f64,
    /// Distance from the curve within which closest-point queries are exact; farther out the
    /// field may be over-estimated, by at most half a sample gap plus `r_max - r_min`.
    pub exact_within: f64,
}

impl Band {
    /// A bound on `|f(p) - f(z)| / |p - z|` for a surface point `z` and `|p - z| <= reach`,
    /// given a bound `slope` on `|d radius / ds|` over the arc lengths `reach_s(reach)` around
    /// `p`'s closest point; infinity when there is none (nodes that large are never pruned).
    ///
    /// A constant radius makes `f` a distance function, 1-Lipschitz everywhere. Otherwise the
    /// radius term changes by `slope` per unit of arc length `s`, and `s` of the closest point
    /// moves by up to `1 / (1 - rho κ)` per unit at distance `rho` from the curve; across the
    /// medial surface between two parts of the curve it jumps, hence `same_part_within`.
    pub(crate) fn lipschitz(&self, reach: f64, slope: f64) -> f64 {
        if self.radius_slope == 0.0 && self.r_min == self.r_max {
            return 1.0;
        }
        let rho_kappa = (self.r_max + reach) * self.curvature;
        if rho_kappa >= 0.95 || reach >= self.same_part_within {
            return f64::INFINITY;
        }
        1.0 + slope / (1.0 - rho_kappa)
    }

    /// How far in arc length the closest point can move within `reach` of a surface point.
    pub(crate) fn reach_s(&self, reach: f64) -> f64 {
        reach / (1.0 - ((self.r_max + reach) * self.curvature).min(0.95))
    }
}

/// An indexed surface in double precision, with the closest curve parameter of every vertex.
#[derive(Clone, Debug, Default)]
pub(crate) struct Surface {
    pub positions: Vec<DVec3>,
    pub params: Vec<f64>,
    pub triangles: Vec<[u32; 3]>,
}

/// The surface pieces of one block: owned vertices sorted by edge key, triangles by edge key.
#[derive(Default)]
struct BlockOut {
    vertices: Vec<(u64, DVec3, f64)>,
    triangles: Vec<[u64; 3]>,
}

fn pack_block(b: [i64; 3]) -> u64 {
    let o = 1i64 << 20;
    (((b[0] + o) as u64) << 42) | (((b[1] + o) as u64) << 21) | ((b[2] + o) as u64)
}

fn unpack_block(k: u64) -> [i64; 3] {
    let o = 1i64 << 20;
    let m = (1u64 << 21) - 1;
    [((k >> 42) & m) as i64 - o, ((k >> 21) & m) as i64 - o, (k & m) as i64 - o]
}

/// Key of the grid edge from vertex `g` along direction mask `dir`.
fn edge_key(g: [i64; 3], dir: u8) -> u64 {
    let c = |x: i64| (x + KEY_OFFSET) as u64;
    (c(g[0]) << 43) | (c(g[1]) << 23) | (c(g[2]) << 3) | dir as u64
}

/// The block owning the edge with key `k` (the one holding its start vertex).
fn edge_block(k: u64) -> u64 {
    let m = (1u64 << 20) - 1;
    let g = [((k >> 43) & m) as i64, ((k >> 23) & m) as i64, ((k >> 3) & m) as i64]
        .map(|x| (x - KEY_OFFSET).div_euclid(B as i64));
    pack_block(g)
}

fn bits(mask: u8) -> [i64; 3] {
    [(mask & 1) as i64, ((mask >> 1) & 1) as i64, ((mask >> 2) & 1) as i64]
}

fn to_dvec(g: [i64; 3]) -> DVec3 {
    DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64)
}

/// Extracts the zero set of `field` (for a tube, `f(p) = dist(p, curve) - radius`) as a
/// closed, oriented (outward) 2-manifold triangle mesh.
pub(crate) fn extract<F: Implicit>(field: &F, grid: &Grid) -> Result<Surface, SynthError> {
    let blocks = candidate_blocks(field, grid)?;
    let table = TetTable::new();
    let tets = TetTable::tets();
    let outs: Vec<BlockOut> = blocks
        .par_iter()
        .map_init(
            || field.local(grid.h),
            |local, &b| Block::new(field, grid, &table, &tets, b, local).run(),
        )
        .collect();

    // Global index of each block's first owned vertex.
    let mut vertex_start = Vec::with_capacity(outs.len() + 1);
    let (mut nv, mut nt) = (0usize, 0usize);
    for o in &outs {
        vertex_start.push(nv);
        nv += o.vertices.len();
        nt += o.triangles.len();
    }
    if nv >= u32::MAX as usize || nt >= (u32::MAX / 3) as usize {
        return Err(SynthError::TooLarge {
            what: "vertex or triangle count",
            count: nv.max(nt) as u64,
        });
    }

    let mut positions = vec![DVec3::ZERO; nv];
    let mut params = vec![0.0; nv];
    let mut triangles = vec![[0u32; 3]; nt];
    let resolve = |key: u64, own: usize| -> u32 {
        let owner = edge_block(key);
        let bi = if blocks[own] == owner {
            own
        } else {
            blocks
                .binary_search(&owner)
                .expect("isosurface: edge owner block was not visited (band too narrow)")
        };
        let vs = &outs[bi].vertices;
        let i = vs
            .binary_search_by_key(&key, |v| v.0)
            .expect("isosurface: crossing edge missing from its owner block");
        (vertex_start[bi] + i) as u32
    };
    let mut pos_rest = &mut positions[..];
    let mut par_rest = &mut params[..];
    let mut tri_rest = &mut triangles[..];
    let mut jobs = Vec::with_capacity(outs.len());
    for (bi, o) in outs.iter().enumerate() {
        let (p, pr) = std::mem::take(&mut pos_rest).split_at_mut(o.vertices.len());
        let (q, qr) = std::mem::take(&mut par_rest).split_at_mut(o.vertices.len());
        let (t, tr) = std::mem::take(&mut tri_rest).split_at_mut(o.triangles.len());
        (pos_rest, par_rest, tri_rest) = (pr, qr, tr);
        jobs.push((bi, p, q, t));
    }
    jobs.into_par_iter().for_each(|(bi, p, q, t)| {
        let o = &outs[bi];
        for (i, v) in o.vertices.iter().enumerate() {
            p[i] = v.1;
            q[i] = v.2;
        }
        for (dst, keys) in t.iter_mut().zip(&o.triangles) {
            *dst = keys.map(|k| resolve(k, bi));
        }
    });
    Ok(Surface { positions, params, triangles })
}

/// Sorted, distinct keys of the blocks that may hold a piece of the surface: those meeting a
/// covering ball (for a tube, radius `r_max` + half a sample gap around a curve sample), less
/// those lying wholly inside its inner ball (radius `r_min`: all inside the tube).
fn candidate_blocks<F: Implicit>(field: &F, grid: &Grid) -> Result<Vec<u64>, SynthError> {
    // Each sample in grid coordinates, with its ball's outer and inner radius in cells.
    let mut gs: Vec<(DVec3, f64, f64)> = Vec::new();
    for cover in field.covers(grid.h) {
        let reach = cover.outer / grid.h * (1.0 + 1e-9) + 1e-6;
        let inner = cover.inner / grid.h;
        gs.extend(cover.samples.iter().map(|&s| (grid.grid_coords(s), reach, inner)));
    }
    if let Some((g, _, _)) =
        gs.iter().find(|(g, reach, _)| g.abs().max_element() + reach > COORD_LIMIT)
    {
        return Err(SynthError::TooLarge {
            what: "grid extent in cells",
            count: g.abs().max_element() as u64,
        });
    }
    let bf = B as f64;
    let mut keys: Vec<u64> = gs
        .par_iter()
        .flat_map_iter(|&(q, reach, inner)| {
            let lo = ((q - reach) / bf).floor();
            let hi = ((q + reach) / bf).floor();
            let mut out = Vec::new();
            for x in lo.x as i64..=hi.x as i64 {
                for y in lo.y as i64..=hi.y as i64 {
                    for z in lo.z as i64..=hi.z as i64 {
                        let bmin = DVec3::new(x as f64, y as f64, z as f64) * bf;
                        let bmax = bmin + bf;
                        let near = q.clamp(bmin, bmax).distance(q);
                        // Farthest corner of the block from q.
                        let far = (q - bmin).abs().max((q - bmax).abs()).length();
                        if near <= reach && far >= inner {
                            out.push(pack_block([x, y, z]));
                        }
                    }
                }
            }
            out
        })
        .collect();
    keys.par_sort_unstable();
    keys.dedup();
    Ok(keys)
}

/// The working state of one block.
struct Block<'a, F: Implicit> {
    field: &'a F,
    grid: &'a Grid,
    table: &'a TetTable,
    tets: &'a [[u8; 4]; 6],
    /// Grid coordinates of the block's vertex (0, 0, 0).
    base: [i64; 3],
    local: &'a mut F::Local,
    /// Field values at the block's (B+1)³ vertices, NaN until evaluated.
    values: [f64; NV * NV * NV],
    /// Lower bounds of the exact field there, for the octree test.
    lower: [f64; NV * NV * NV],
    /// Closest curve parameters at the evaluated vertices.
    params: [f64; NV * NV * NV],
    out: BlockOut,
}

impl<'a, F: Implicit> Block<'a, F> {
    fn new(
        field: &'a F,
        grid: &'a Grid,
        table: &'a TetTable,
        tets: &'a [[u8; 4]; 6],
        key: u64,
        local: &'a mut F::Local,
    ) -> Self {
        let b = unpack_block(key);
        let base = b.map(|x| x * B as i64);
        Self {
            field,
            grid,
            table,
            tets,
            base,
            local,
            values: [f64::NAN; NV * NV * NV],
            lower: [f64::NAN; NV * NV * NV],
            params: [f64::NAN; NV * NV * NV],
            out: BlockOut::default(),
        }
    }

    fn world(&self, local: [i64; 3]) -> DVec3 {
        self.grid.world(to_dvec([
            self.base[0] + local[0],
            self.base[1] + local[1],
            self.base[2] + local[2],
        ]))
    }

    fn index(l: [i64; 3]) -> usize {
        (l[0] as usize * NV + l[1] as usize) * NV + l[2] as usize
    }

    /// Field value at a block vertex, evaluated once.
    fn value(&mut self, l: [i64; 3]) -> f64 {
        let i = Self::index(l);
        let v = self.values[i];
        if !v.is_nan() {
            return v;
        }
        let probe = self.field.probe(self.world(l), self.local);
        let mut f = probe.value;
        if f.abs() < VALUE_SNAP * self.grid.h {
            f = VALUE_SNAP * self.grid.h;
        }
        self.values[i] = f;
        self.params[i] = probe.param;
        self.lower[i] = f - probe.slack;
        f
    }

    /// Whether the cube of half-extent `half` cells around block vertex `c` may hold a zero.
    fn may_cross(&mut self, c: [i64; 3], half: i64) -> bool {
        let f = self.value(c);
        let lower = self.lower[Self::index(c)];
        let i = Self::index(c);
        let d = 3f64.sqrt() * half as f64 * self.grid.h;
        let reach =
            self.field.lipschitz(f, self.params[i], d) * d * (1.0 + 1e-9) + 1e-9 * self.grid.h;
        // Values are only ever too high, and only far outside: test that side's lower bound.
        -reach <= f && lower <= reach
    }

    fn run(mut self) -> BlockOut {
        let half = B as i64 / 2;
        let center = self.world([half; 3]);
        self.field.prepare(center, 3f64.sqrt() * half as f64 * self.grid.h, self.local);
        if !self.may_cross([half; 3], half) {
            return self.out;
        }
        for q in 0..8u8 {
            let c4 = bits(q).map(|b| b * half + half / 2);
            if !self.may_cross(c4, half / 2) {
                continue;
            }
            for o in 0..8u8 {
                let c2 = [0, 1, 2].map(|k| c4[k] - half / 2 + 1 + 2 * bits(o)[k]);
                if !self.may_cross(c2, 1) {
                    continue;
                }
                for cell in 0..8u8 {
                    let m = [0, 1, 2].map(|k| c2[k] - 1 + bits(cell)[k]);
                    self.cell(m);
                }
            }
        }
        self.out.vertices.sort_unstable_by_key(|v| v.0);
        self.out
    }

    /// Marches the cell with min corner `m` (block-local): emits the crossings on the 7 edges
    /// it owns (those starting at `m`) and the triangles of its 6 tetrahedra.
    fn cell(&mut self, m: [i64; 3]) {
        let mut v = [0.0; 8];
        let mut inside = 0u8;
        for (c, val) in v.iter_mut().enumerate() {
            let b = bits(c as u8);
            *val = self.value([m[0] + b[0], m[1] + b[1], m[2] + b[2]]);
            if *val < 0.0 {
                inside |= 1 << c;
            }
        }
        if inside == 0 || inside == 0xFF {
            return;
        }
        let g0 = [0, 1, 2].map(|k| self.base[k] + m[k]);
        for dir in 1..8u8 {
            if (inside & 1) != ((inside >> dir) & 1) {
                let b = bits(dir);
                let (p, t) = self.crossing(
                    m,
                    [m[0] + b[0], m[1] + b[1], m[2] + b[2]],
                    v[0],
                    v[dir as usize],
                );
                self.out.vertices.push((edge_key(g0, dir), p, t));
            }
        }
        let key = |e: CubeEdge| {
            let b = bits(e.start);
            edge_key([g0[0] + b[0], g0[1] + b[1], g0[2] + b[2]], e.dir)
        };
        // Where the surface meets an edge by linear interpolation, in grid units: only to pick
        // the shorter diagonal of a quad.
        let approx = |e: CubeEdge| {
            let (a, b) = (v[e.start as usize], v[(e.start | e.dir) as usize]);
            to_dvec(bits(e.start)) + to_dvec(bits(e.dir)) * (a / (a - b))
        };
        for (ti, tet) in self.tets.iter().enumerate() {
            let mask =
                (0..4).fold(0usize, |acc, i| acc | ((((inside >> tet[i]) & 1) as usize) << i));
            match self.table.cases[ti][mask] {
                Patch::None => {}
                Patch::Tri(es) => self.out.triangles.push(es.map(key)),
                Patch::Quad(es) => {
                    let q = es.map(approx);
                    let ks = es.map(key);
                    if q[0].distance_squared(q[2]) <= q[1].distance_squared(q[3]) {
                        self.out.triangles.push([ks[0], ks[1], ks[2]]);
                        self.out.triangles.push([ks[0], ks[2], ks[3]]);
                    } else {
                        self.out.triangles.push([ks[1], ks[2], ks[3]]);
                        self.out.triangles.push([ks[1], ks[3], ks[0]]);
                    }
                }
            }
        }
    }

    /// The surface point on the edge between block vertices `a` and `b` (values `fa`, `fb` of
    /// opposite signs), refined by Illinois regula falsi (with bisection steps) on the exact
    /// field to 1e-6 h, and its closest curve parameter.
    fn crossing(&mut self, a: [i64; 3], b: [i64; 3], fa: f64, fb: f64) -> (DVec3, f64) {
        let (pa, pb) = (self.world(a), self.world(b));
        let (mut lo, mut hi, mut flo, mut fhi) = (0.0, 1.0, fa, fb);
        let mut s = fa / (fa - fb);
        let mut param = 0.0;
        let mut kept_side = 0i8;
        for it in 0..MAX_REFINE {
            let (f, t) = self.field.value(pa + (pb - pa) * s, self.local);
            param = t;
            if f.abs() <= 1e-6 * self.grid.h {
                break;
            }
            // Illinois: halve the value of an end kept twice in a row, so both ends converge.
            if (f < 0.0) == (flo < 0.0) {
                (lo, flo) = (s, f);
                if kept_side == 1 {
                    fhi *= 0.5;
                }
                kept_side = 1;
            } else {
                (hi, fhi) = (s, f);
                if kept_side == -1 {
                    flo *= 0.5;
                }
                kept_side = -1;
            }
            s = lo + (hi - lo) * flo / (flo - fhi);
            // Along an edge nearly tangent to the surface the field is far from linear and
            // regula falsi crawls; every third step bisects, so the bracket always shrinks.
            if it % 3 == 2 {
                s = 0.5 * (lo + hi);
            }
            if hi - lo < 1e-9 {
                break;
            }
        }
        let s = s.clamp(EDGE_CLAMP, 1.0 - EDGE_CLAMP);
        (pa + (pb - pa) * s, param)
    }
}
