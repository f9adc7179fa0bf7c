//! Segments of a finished line that pass through the wall, rerouted through the lumen.
//!
//! Every other step aims to keep the line inside, but where cuts fail (a chord across a
//! bend's inner wall that neither straight nor curved cuts settle, a point dropped as a
//! revisit, the smoothing of a tight bend) a segment can still cut through the wall, and with
//! it the stretch of lumen it skips. Such a segment is found exactly (its faces), and the
//! lumen between its ends is searched on a grid local to it: grid points joined where the
//! step between them meets no face (nor a lid across an opening), the path between the ends
//! kept to the middle by the grid's distance from the faces. Its points, each moved to its
//! cut's centroid where that cut is plausible, become the line's.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use glam::DVec3;
use lumen_mesh::{Mesh, Topology, VertexId};
use rayon::prelude::*;

use crate::chords::{crosses_wall, cut_at, segment_meets_triangle, Fill};
use crate::inscribed::nearest_vertex;

/// A line's points and what each carries, as `finish` has them after smoothing.
pub(crate) struct Line<'a> {
    pub points: &'a mut Vec<DVec3>,
    pub radii: &'a mut Vec<f64>,
    pub areas: &'a mut Vec<f64>,
    pub walls: &'a mut Vec<Vec<VertexId>>,
}

/// Reroutes each segment of `line` that passes through a face through the lumen between its
/// ends, where a path is found; a point both of whose segments pass through the wall (a point
/// in a pocket or a neighbouring limb, across the wall from the line either side) is dropped
/// first, and so is one between such a segment and an end of the line on the wall (a closed
/// tube's tip, whose segments are not tested: its own faces meet them there). `near`: each
/// point's nearest vertex and its distance. Returns whether the line changed.
pub(crate) fn reroute(
    mesh: &Mesh,
    topology: &Topology,
    line: Line<'_>,
    near: &[Option<(VertexId, f64)>],
) -> bool {
    let mut near = near.to_vec();
    let mut through = through_wall(mesh, topology, &line, &near);
    let mut stray: Vec<usize> =
        through.windows(2).filter(|w| w[1] == w[0] + 1).map(|w| w[1]).collect();
    let n = line.points.len();
    let on_wall = |end: usize, next: usize| {
        let length = line.points[end].distance(line.points[next]);
        near[end].is_some_and(|(_, c)| c <= ON_WALL * length)
    };
    if n >= 3 && on_wall(0, 1) && through.first() == Some(&1) {
        stray.insert(0, 1);
    }
    if n >= 3 && on_wall(n - 1, n - 2) && through.last() == Some(&(n - 3)) {
        stray.push(n - 2);
    }
    stray.dedup();
    for &i in stray.iter().rev() {
        line.points.remove(i);
        line.radii.remove(i);
        line.areas.remove(i);
        line.walls.remove(i);
        near.remove(i);
    }
    if !stray.is_empty() {
        through = through_wall(mesh, topology, &line, &near);
    }
    // Each edit replaces the points between i and j with a path's.
    let mut edits: Vec<(usize, usize, Vec<Fill>)> = Vec::new();
    for Through { at: i, bounds: (lo, hi), walls } in &boxed(mesh, topology, &line, through) {
        let i = *i;
        if edits.last().is_some_and(|&(_, j, _)| i < j) {
            continue;
        }
        let (a, b) = (line.points[i], line.points[i + 1]);
        let clear = near[i].map_or(0.0, |n| n.1).min(near[i + 1].map_or(0.0, |n| n.1));
        let Some(grid) = Grid::new(*lo, *hi, clear, walls) else { continue };
        let Some(mut path) = grid.path(a, b) else { continue };
        // A path that passes the line's next points on its way (the segment's far end lies
        // in a pocket or a fused limb beside the lumen ahead) rejoins the line at the last
        // it passes, and the points before it go.
        let mut j = i + 1;
        let ahead = (i + 2..line.points.len().min(i + 2 + REJOIN)).rev();
        for k in ahead {
            let q = line.points[k];
            let (at, d) = path
                .iter()
                .enumerate()
                .map(|(m, p)| (m, p.distance(q)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .expect("a path has its ends");
            if d <= 0.5 * line.radii[k] && grid.segment_clear(path[at], q) {
                path.truncate(at + 1);
                path.push(q);
                j = k;
                break;
            }
        }
        // Half the ends' radius apart (or their clearance, where an end has no section).
        let r = line.radii[i].min(line.radii[j]);
        let kept = thinned(&path, &grid, 0.5 * if r > 0.0 { r } else { clear });
        edits.push((i, j, centred(mesh, topology, &line, (i, j), &kept, &grid)));
    }
    let changed = !(edits.is_empty() && stray.is_empty());
    // Spliced in from the back, so that the earlier indices stay put.
    for (i, j, inner) in edits.into_iter().rev() {
        line.points.splice(i + 1..j, inner.iter().map(|f| f.centroid));
        line.radii.splice(i + 1..j, inner.iter().map(|f| f.radius));
        line.areas.splice(i + 1..j, inner.iter().map(|f| f.area));
        line.walls.splice(i + 1..j, inner.iter().map(|f| vec![f.wall]));
    }
    changed
}

/// The first points of the segments of `line` that pass through a face (the faces about the
/// walls nearest its middle, as a chord is tested). Only segments that the vertex-free balls
/// about their ends leave half uncovered are tested, ends on the wall (a closed tube's far
/// end is a vertex) excepted: a tube's line, its points a fraction of a radius apart, has
/// none.
fn through_wall(
    mesh: &Mesh,
    topology: &Topology,
    line: &Line<'_>,
    near: &[Option<(VertexId, f64)>],
) -> Vec<usize> {
    let n = line.points.len();
    (0..n.saturating_sub(1))
        .filter(|&i| {
            let (Some((va, ca)), Some((vb, cb))) = (near[i], near[i + 1]) else { return false };
            let (a, b) = (line.points[i], line.points[i + 1]);
            let length = a.distance(b);
            if length <= COVERED * (ca + cb) || ca.min(cb) <= ON_WALL * length {
                return false;
            }
            // The walls nearest the middle found from either end's: a descent stops in the
            // first valley it reaches, which can lie outside the ball the test looks in.
            let start = |v| nearest_vertex(mesh, topology, (a + b) / 2.0, [v]).map_or(v, |n| n.0);
            let r = line.radii[i].min(line.radii[i + 1]);
            crosses_wall(mesh, topology, a, b, r, &[start(va), start(vb)])
        })
        .take(MAX_REROUTES)
        .collect()
}

/// Each segment of `line` that `through` starts, with the box round it that a path is
/// searched in and every triangle in that box (one pass over the mesh's faces for all).
fn boxed<'a>(
    mesh: &'a Mesh,
    topology: &Topology,
    line: &Line<'_>,
    through: Vec<usize>,
) -> Vec<Through<'a>> {
    if through.is_empty() {
        return Vec::new();
    }
    let boxes: Vec<(DVec3, DVec3)> = through
        .iter()
        .map(|&i| {
            let (a, b) = (line.points[i], line.points[i + 1]);
            let pad = 0.5 * a.distance(b) + line.radii[i].max(line.radii[i + 1]);
            (a.min(b) - DVec3::splat(pad), a.max(b) + DVec3::splat(pad))
        })
        .collect();
    let faces = faces_in(mesh, topology, &boxes);
    let each = through.into_iter().zip(boxes).zip(faces);
    each.map(|((at, bounds), walls)| Through { at, bounds, walls }).collect()
}

/// A segment through the wall: its first point, the box its path is searched in, and the
/// triangles in that box.
struct Through<'a> {
    at: usize,
    bounds: (DVec3, DVec3),
    walls: Walls<'a>,
}

/// The triangles in a box: the mesh's faces by index, and the lids across its openings.
struct Walls<'a> {
    mesh: &'a Mesh,
    faces: Vec<u32>,
    lids: Vec<[DVec3; 3]>,
}

impl Walls<'_> {
    fn len(&self) -> usize {
        self.faces.len() + self.lids.len()
    }

    fn get(&self, k: usize) -> [DVec3; 3] {
        match self.faces.get(k) {
            Some(&f) => self.mesh.triangles[f as usize]
                .map(|v| DVec3::from(self.mesh.position(VertexId(v)).map(f64::from))),
            None => self.lids[k - self.faces.len()],
        }
    }
}

/// The inner points of a path from point `i` of the line to point `j`, each moved to the
/// centroid of its cut normal to the path where that cut is plausible (as a chord's are) and
/// the segments to it still meet no face; the rest keep their place, with the radius and
/// area of the ends' cuts, weighted by nearness.
fn centred(
    mesh: &Mesh,
    topology: &Topology,
    line: &Line<'_>,
    (i, j): (usize, usize),
    path: &[DVec3],
    grid: &Grid,
) -> Vec<Fill> {
    let clear = |p: DVec3, q: DVec3| grid.segment_clear(p, q);
    let seeds: Vec<VertexId> = line.walls[i].iter().chain(&line.walls[j]).copied().collect();
    let (a, b) = (path[0], path[path.len() - 1]);
    let mut out: Vec<Fill> = Vec::new();
    for m in 1..path.len() - 1 {
        let p = path[m];
        let (da, db) = (p.distance(a), p.distance(b));
        let u = if da + db > 0.0 { da / (da + db) } else { 0.0 };
        let radius = line.radii[i] + (line.radii[j] - line.radii[i]) * u;
        let area = line.areas[i] + (line.areas[j] - line.areas[i]) * u;
        let Some((wall, _)) = nearest_vertex(mesh, topology, p, seeds.iter().copied()) else {
            continue;
        };
        let before = out.last().map_or(a, |f| f.centroid);
        let normal = (path[m + 1] - path[m - 1]).normalize_or_zero();
        let cut = cut_at(mesh, topology, p, normal, radius, wall)
            .filter(|f| clear(before, f.centroid) && clear(f.centroid, path[m + 1]));
        out.push(cut.unwrap_or(Fill { centroid: p, radius, area, wall }));
    }
    out
}

/// The triangles within each box: the mesh's faces, and a fan across each boundary loop
/// from its vertices' mean (a lid, so that no path leaves the tube by an opening). One pass
/// over the faces for all boxes.
fn faces_in<'a>(mesh: &'a Mesh, topology: &Topology, boxes: &[(DVec3, DVec3)]) -> Vec<Walls<'a>> {
    let pos = |v: u32| DVec3::from(mesh.position(VertexId(v)).map(f64::from));
    let meets = |t: &[DVec3; 3], (blo, bhi): &(DVec3, DVec3)| {
        let (lo, hi) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
        lo.cmple(*bhi).all() && hi.cmpge(*blo).all()
    };
    let all = boxes
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), b| (lo.min(b.0), hi.max(b.1)));
    // Each vertex's side of the union box, a bit for each of its six planes: a face's box
    // misses it where its corners share a bit. A byte a vertex stays in cache where the
    // positions, gathered in the faces' order, would not.
    let sides: Vec<u8> = mesh
        .positions
        .par_iter()
        .map(|p| {
            let p = DVec3::from(p.map(f64::from));
            let (below, above) = (p.cmplt(all.0).bitmask(), p.cmpgt(all.1).bitmask());
            (below | above << 3) as u8
        })
        .collect();
    // In parallel blocks, each block's faces in order.
    let blocks: Vec<Vec<Vec<u32>>> = mesh
        .triangles
        .par_chunks(BLOCK)
        .enumerate()
        .map(|(k, block)| {
            let mut found = vec![Vec::new(); boxes.len()];
            for (f, t) in block.iter().enumerate() {
                if t.iter().fold(u8::MAX, |m, &v| m & sides[v as usize]) != 0 {
                    continue;
                }
                let t = t.map(pos);
                for (faces, bx) in found.iter_mut().zip(boxes) {
                    if meets(&t, bx) {
                        faces.push((k * BLOCK + f) as u32);
                    }
                }
            }
            found
        })
        .collect();
    let mut out: Vec<Walls<'a>> = (0..boxes.len())
        .map(|b| Walls {
            mesh,
            faces: blocks.iter().flat_map(|x| &x[b]).copied().collect(),
            lids: Vec::new(),
        })
        .collect();
    for lp in topology.boundary_loops().iter() {
        let centre = lp.iter().map(|v| pos(v.0)).sum::<DVec3>() / lp.len().max(1) as f64;
        for (k, v) in lp.iter().enumerate() {
            let t = [centre, pos(v.0), pos(lp[(k + 1) % lp.len()].0)];
            for (walls, bx) in out.iter_mut().zip(boxes) {
                if meets(&t, bx) {
                    walls.lids.push(t);
                }
            }
        }
    }
    out
}

/// A grid over a box, each cell listing the triangles whose bounding boxes meet it: a step
/// between neighbouring cells' centres lies within the two cells, so those lists hold every
/// triangle it can meet.
struct Grid {
    lo: DVec3,
    h: f64,
    /// The ends' distance from the nearest vertex.
    clear: f64,
    dims: [usize; 3],
    offsets: Vec<u32>,
    cells: Vec<u32>,
    /// The box's triangles, gathered once: the cells' lists index them, and the walls'
    /// vertices are scattered through the mesh's positions.
    triangles: Vec<[DVec3; 3]>,
}

impl Grid {
    /// Cells an eighth of `clear` across (the ends' distance from the wall), coarser where
    /// that would make more than `CELLS_PER_FACE` cells a face in the box (a grid the
    /// surface can justify) or `MAX_CELLS`; `None` for a degenerate box or too many listings.
    fn new(lo: DVec3, hi: DVec3, clear: f64, walls: &Walls<'_>) -> Option<Self> {
        let extent = hi - lo;
        let volume = extent.x * extent.y * extent.z;
        let cells = (CELLS_PER_FACE * walls.len()).clamp(MIN_CELLS, MAX_CELLS);
        let h = (clear / 8.0).max((volume / cells as f64).cbrt());
        if !(h.is_finite() && h > 0.0) {
            return None;
        }
        // Within the box, whose faces are the ones listed.
        let dims = extent.to_array().map(|e| ((e / h).floor() as usize).max(1));
        let count = dims[0] * dims[1] * dims[2];
        if count > 2 * MAX_CELLS {
            return None;
        }
        let range = |t: &[DVec3; 3]| {
            let tlo = ((t[0].min(t[1]).min(t[2]) - lo) / h).floor();
            let thi = ((t[0].max(t[1]).max(t[2]) - lo) / h).floor();
            let c = |x: f64, d: usize| (x.max(0.0) as usize).min(d - 1);
            [0, 1, 2].map(|k| (c(tlo[k], dims[k]), c(thi[k], dims[k])))
        };
        let mut offsets = vec![0u32; count + 1];
        let mut listings = 0usize;
        let each = |t: &[DVec3; 3], f: &mut dyn FnMut(usize)| {
            let [(x0, x1), (y0, y1), (z0, z1)] = range(t);
            for z in z0..=z1 {
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        f(x + dims[0] * (y + dims[1] * z));
                    }
                }
            }
        };
        let triangles: Vec<[DVec3; 3]> = (0..walls.len()).map(|k| walls.get(k)).collect();
        for t in &triangles {
            let [(x0, x1), (y0, y1), (z0, z1)] = range(t);
            listings += (x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1);
            if listings > MAX_LISTINGS {
                return None;
            }
            each(t, &mut |c| offsets[c + 1] += 1);
        }
        for c in 0..count {
            offsets[c + 1] += offsets[c];
        }
        let mut fill = offsets.clone();
        let mut cells = vec![0u32; listings];
        for (k, t) in triangles.iter().enumerate() {
            each(t, &mut |c| {
                cells[fill[c] as usize] = k as u32;
                fill[c] += 1;
            });
        }
        Some(Self { lo, h, clear, dims, offsets, cells, triangles })
    }

    fn centre(&self, c: usize) -> DVec3 {
        let [nx, ny, _] = self.dims;
        let (x, y, z) = (c % nx, (c / nx) % ny, c / (nx * ny));
        self.lo + (DVec3::new(x as f64, y as f64, z as f64) + 0.5) * self.h
    }

    fn cell_of(&self, p: DVec3) -> Option<usize> {
        let q = ((p - self.lo) / self.h).floor();
        let [nx, ny, nz] = self.dims;
        let inside =
            q.cmpge(DVec3::ZERO).all() && q.x < nx as f64 && q.y < ny as f64 && q.z < nz as f64;
        inside.then(|| q.x as usize + nx * (q.y as usize + ny * q.z as usize))
    }

    fn listed(&self, c: usize) -> &[u32] {
        &self.cells[self.offsets[c] as usize..self.offsets[c + 1] as usize]
    }

    /// Whether the segment from `p` to `q`, within cells `c` and `d`, meets no listed face.
    fn clear(&self, p: DVec3, q: DVec3, c: usize, d: usize) -> bool {
        let meets = |&f: &u32| segment_meets_triangle(p, q, self.triangles[f as usize]);
        !self.listed(c).iter().any(meets) && (c == d || !self.listed(d).iter().any(meets))
    }

    /// Whether the segment from `p` to `q` meets no listed face: the faces of every cell it
    /// passes through (Amanatides and Woo's walk); `false` if it leaves the grid.
    fn segment_clear(&self, p: DVec3, q: DVec3) -> bool {
        let (Some(first), Some(last)) = (self.cell_of(p), self.cell_of(q)) else { return false };
        let [nx, ny, _] = self.dims;
        let coords = |c: usize| [c % nx, (c / nx) % ny, c / (nx * ny)].map(|x| x as i64);
        let (mut at, stop) = (coords(first), coords(last));
        let (g, d) = ((p - self.lo) / self.h, (q - p) / self.h);
        let step = [0, 1, 2].map(|k| {
            if d[k] > 0.0 {
                1
            } else if d[k] < 0.0 {
                -1
            } else {
                0
            }
        });
        let mut next = [0, 1, 2].map(|k| match step[k] {
            1 => (at[k] as f64 + 1.0 - g[k]) / d[k],
            -1 => (g[k] - at[k] as f64) / -d[k],
            _ => f64::INFINITY,
        });
        let delta = [0, 1, 2].map(|k| 1.0 / d[k].abs());
        let meets = |c: usize| {
            self.listed(c).iter().any(|&f| segment_meets_triangle(p, q, self.triangles[f as usize]))
        };
        let moves: i64 = (0..3).map(|k| (stop[k] - at[k]).abs()).sum();
        for _ in 0..=moves {
            let c = at[0] as usize + nx * (at[1] as usize + ny * at[2] as usize);
            if meets(c) {
                return false;
            }
            if at == stop {
                return true;
            }
            let k = (0..3).min_by(|&x, &y| next[x].total_cmp(&next[y])).expect("three axes");
            at[k] += step[k];
            next[k] += delta[k];
            if at[k] < 0 || at[k] >= self.dims[k] as i64 {
                return false;
            }
        }
        // Rounding took the walk off the segment's cells: not known to be clear.
        false
    }

    fn neighbours(&self, c: usize) -> impl Iterator<Item = usize> {
        neighbours(self.dims, c)
    }

    /// Cells' distances, in steps, from the nearest cell that lists a face (`u32::MAX` where
    /// none does).
    fn depths(&self) -> Vec<u32> {
        let count = self.offsets.len() - 1;
        let seeds = (0..count).map(|c| if self.listed(c).is_empty() { u32::MAX } else { 0 });
        city_block(self.dims, seeds.collect())
    }

    /// The path from `a` to `b` through cell centres, each step meeting no face, a step's
    /// cost its length plus the square of the ends' clearance over the cell's depth (so the
    /// path keeps to the middle of the lumen); `a` and `b` at its ends. `None` if none is
    /// found within the grid.
    fn path(&self, a: DVec3, b: DVec3) -> Option<Vec<DVec3>> {
        let (ca, cb) = (self.cell_of(a)?, self.cell_of(b)?);
        let (ma, mb) = (self.centre(ca), self.centre(cb));
        if !(self.clear(a, ma, ca, ca) && self.clear(b, mb, cb, cb)) {
            return None;
        }
        let depth = self.depths();
        // A step costs its length and more near the wall, up to 1 + scale² beside it, so the
        // path keeps to the middle without a detour that only its width would pay for.
        let scale = (self.clear / self.h).max(1.0);
        let count = depth.len();
        let mut cost = vec![f64::INFINITY; count];
        let mut from = vec![u32::MAX; count];
        let mut heap = BinaryHeap::new();
        cost[ca] = 0.0;
        heap.push(Reverse((Ordered(0.0), ca)));
        while let Some(Reverse((Ordered(k), c))) = heap.pop() {
            if c == cb {
                break;
            }
            if k > cost[c] {
                continue;
            }
            let pc = self.centre(c);
            for d in self.neighbours(c) {
                let step = 1.0 + (scale / (1.0 + depth[d].min(1 << 20) as f64)).powi(2);
                if k + step < cost[d] && self.clear(pc, self.centre(d), c, d) {
                    cost[d] = k + step;
                    from[d] = c as u32;
                    heap.push(Reverse((Ordered(k + step), d)));
                }
            }
        }
        if !cost[cb].is_finite() {
            return None;
        }
        let mut path = vec![b];
        let mut c = cb;
        loop {
            path.push(self.centre(c));
            if c == ca {
                break;
            }
            c = from[c] as usize;
        }
        path.push(a);
        path.reverse();
        Some(path)
    }
}

/// The cells beside cell `c` of a grid of `dims`, across its faces.
fn neighbours([nx, ny, nz]: [usize; 3], c: usize) -> impl Iterator<Item = usize> {
    let (x, y, z) = (c % nx, (c / nx) % ny, c / (nx * ny));
    [
        (x > 0).then(|| c - 1),
        (x + 1 < nx).then(|| c + 1),
        (y > 0).then(|| c - nx),
        (y + 1 < ny).then(|| c + nx),
        (z > 0).then(|| c - nx * ny),
        (z + 1 < nz).then(|| c + nx * ny),
    ]
    .into_iter()
    .flatten()
}

/// The city-block distance of each cell of a grid of `dims` from the nearest cell that is 0
/// in `depth` (the others `u32::MAX`): what a breadth-first search from those cells gives,
/// but in two sweeps of the grid, each cell taking the least of its three neighbours behind
/// it plus one (a shortest path can make all its steps up first and all its steps down
/// after, and each sweep follows one kind).
fn city_block([nx, ny, nz]: [usize; 3], mut depth: Vec<u32>) -> Vec<u32> {
    let strides = [1, nx, nx * ny];
    let sweep = |depth: &mut [u32], at: [usize; 3], back: bool| {
        let c = at[0] + nx * (at[1] + ny * at[2]);
        let mut d = depth[c];
        for k in 0..3 {
            let behind = match back {
                false => (at[k] > 0).then(|| c - strides[k]),
                true => (at[k] + 1 < [nx, ny, nz][k]).then(|| c + strides[k]),
            };
            if let Some(m) = behind {
                d = d.min(depth[m].saturating_add(1));
            }
        }
        depth[c] = d;
    };
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                sweep(&mut depth, [x, y, z], false);
            }
        }
    }
    for z in (0..nz).rev() {
        for y in (0..ny).rev() {
            for x in (0..nx).rev() {
                sweep(&mut depth, [x, y, z], true);
            }
        }
    }
    depth
}

/// The path's points a `spacing` or so apart along it, its ends kept: from each kept point,
/// the farthest point within `spacing` along the path whose segment from it meets no face.
fn thinned(path: &[DVec3], grid: &Grid, spacing: f64) -> Vec<DVec3> {
    let clear = |p: DVec3, q: DVec3| grid.segment_clear(p, q);
    let mut kept = vec![path[0]];
    let mut at = 0;
    while at + 1 < path.len() {
        let mut along = 0.0;
        let mut next = at + 1;
        for j in at + 1..path.len() {
            along += path[j].distance(path[j - 1]);
            if along > spacing {
                break;
            }
            next = j;
        }
        while next > at + 1 && !clear(path[at], path[next]) {
            next -= 1;
        }
        kept.push(path[next]);
        at = next;
    }
    kept
}

/// An `f64` ordered for the heap (costs are finite and non-negative).
#[derive(Clone, Copy, PartialEq)]
struct Ordered(f64);

impl Eq for Ordered {}

impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// A segment is tested for the wall if it is longer than this many times the sum of its
/// ends' distances from the nearest vertex (below one, the vertex-free balls about its ends
/// cover it; but the faces' sagitta, and a descent that stops at a nearer wall's ridge, make
/// those distances long).
const COVERED: f64 = 0.5;

/// A segment with an end nearer the nearest vertex than this fraction of its length is not
/// tested (an end on the wall: its own faces meet it there).
const ON_WALL: f64 = 0.01;

/// How many of the line's next points a rerouted path may rejoin it at.
const REJOIN: usize = 16;

/// Faces a block of the scan for the boxes' faces takes.
const BLOCK: usize = 1 << 14;

/// Most segments rerouted on one line (their boxes' faces are gathered in one pass over the
/// mesh's).
const MAX_REROUTES: usize = 16;

/// Cells of one reroute's grid per face in its box, at least `MIN_CELLS` and at most
/// `MAX_CELLS` (coarser cells beyond): a soup of a hundred faces gets no grid of a million.
const CELLS_PER_FACE: usize = 256;
const MIN_CELLS: usize = 1 << 12;
const MAX_CELLS: usize = 1 << 19;

/// Most face listings over one grid's cells.
const MAX_LISTINGS: usize = 1 << 22;

#[cfg(test)]
mod tests {
    use lumen_mesh::Topology;
    use lumen_synth::Tube;

    use super::*;
    use crate::chords::tests::{gapped_line, off_axis};
    use crate::raw_line::RawLine;

    /// Whether the segment from `p` to `q` meets any face of the tube.
    fn meets_a_face(tube: &Tube, p: DVec3, q: DVec3) -> bool {
        let pos = |v: u32| DVec3::from(tube.mesh.position(VertexId(v)).map(f64::from));
        tube.mesh.triangles.iter().any(|t| segment_meets_triangle(p, q, t.map(pos)))
    }

    /// Reroutes `line`: whether it changed.
    fn rerouted(tube: &Tube, topology: &Topology, line: &mut RawLine) -> bool {
        let mesh = &tube.mesh;
        let near: Vec<_> = (line.points.iter().zip(&line.walls))
            .map(|(&p, w)| nearest_vertex(mesh, topology, p, w.iter().copied()))
            .collect();
        let view = Line {
            points: &mut line.points,
            radii: &mut line.radii,
            areas: &mut line.areas,
            walls: &mut line.walls,
        };
        reroute(mesh, topology, view, &near)
    }

    /// The slow reference for `city_block`: a breadth-first search from every seed.
    fn breadth_first(dims: [usize; 3], seeds: &[u32]) -> Vec<u32> {
        let mut depth = seeds.to_vec();
        let mut queue: std::collections::VecDeque<usize> =
            (0..depth.len()).filter(|&c| depth[c] == 0).collect();
        while let Some(c) = queue.pop_front() {
            for d in neighbours(dims, c) {
                if depth[d] == u32::MAX {
                    depth[d] = depth[c] + 1;
                    queue.push_back(d);
                }
            }
        }
        depth
    }

    #[test]
    fn two_sweeps_give_the_breadth_first_depths() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for (dims, in_100) in [([7, 5, 9], 3), ([1, 1, 40], 5), ([12, 11, 1], 1), ([6, 6, 6], 0)] {
            let count = dims[0] * dims[1] * dims[2];
            let seeds: Vec<u32> =
                (0..count).map(|_| if next() % 100 < in_100 { 0 } else { u32::MAX }).collect();
            assert_eq!(city_block(dims, seeds.clone()), breadth_first(dims, &seeds), "{dims:?}");
        }
    }

    #[test]
    fn a_segment_through_the_wall_is_rerouted_through_the_lumen() {
        // The helix's points gone for 9 radii of arc: the segment leaves the tube by its
        // inner wall.
        let (tube, topology, mut line, r, i) = gapped_line(9.0, true);
        assert!(meets_a_face(&tube, line.points[i], line.points[i + 1]));
        let n = line.points.len();
        assert!(rerouted(&tube, &topology, &mut line));
        let added = line.points.len() - n;
        assert!(added >= 12, "{added} points added");
        assert_eq!(
            (line.radii.len(), line.areas.len(), line.walls.len()),
            (n + added, n + added, n + added)
        );
        for w in line.points.windows(2) {
            assert!(!meets_a_face(&tube, w[0], w[1]), "a segment leaves the tube");
        }
        let new = &line.points[i..=i + added + 1];
        let worst = new.iter().map(|&p| off_axis(&tube, p)).fold(0.0, f64::max);
        assert!(worst < 0.05, "{worst} r off the axis");
        let gaps = new.windows(2).map(|w| w[0].distance(w[1])).fold(0.0, f64::max);
        assert!(gaps < r, "a gap of {gaps}");
        // A line inside the tube throughout is left as it is.
        let (tube, topology, mut whole, _, _) = gapped_line(0.0, true);
        let before = whole.points.clone();
        assert!(!rerouted(&tube, &topology, &mut whole));
        assert_eq!(whole.points, before);
    }

    #[test]
    fn a_point_across_the_wall_from_the_line_and_beside_its_end_on_the_wall_goes() {
        // The line ends at a wall vertex (as at a closed tube's tip), and the point before
        // that end is moved out through the wall: its segment to the end is not tested.
        let (tube, topology, mut line, _, i) = gapped_line(0.0, true);
        let mesh = &tube.mesh;
        let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
        let near = |p: DVec3| nearest_vertex(mesh, &topology, p, line.walls[i].iter().copied());
        let (w, _) = near(line.points[i + 1]).unwrap();
        let stray = line.points[i + 1] + (pos(w) - line.points[i + 1]) * 1.3;
        let (tip, _) = near(line.points[i + 2]).unwrap();
        line.split_off(i + 3);
        (line.points[i + 1], line.points[i + 2]) = (stray, pos(tip));
        line.walls[i + 2] = vec![tip];
        assert!(meets_a_face(&tube, line.points[i], stray));
        assert!(rerouted(&tube, &topology, &mut line));
        assert_eq!(line.points.len(), i + 2);
        assert!(!line.points.contains(&stray));
        for w in line.points[..i + 1].windows(2) {
            assert!(!meets_a_face(&tube, w[0], w[1]), "a segment leaves the tube");
        }
    }

    #[test]
    fn a_point_across_the_wall_either_side_goes() {
        // One point of the line moved a turn along the helix: both its segments pass
        // between the turns, through the wall twice each.
        let (tube, topology, mut line, r, i) = gapped_line(0.0, true);
        let pitch = DVec3::Z * std::f64::consts::TAU * 12.0;
        let stray = [pitch, -pitch]
            .into_iter()
            .filter_map(|d| {
                let q = line.points[i + 1] + d;
                line.points.iter().copied().find(|p| p.distance(q) < 0.5 * r)
            })
            .next()
            .expect("a point a turn along");
        line.points[i + 1] = stray;
        assert!(meets_a_face(&tube, line.points[i], stray));
        assert!(meets_a_face(&tube, stray, line.points[i + 2]));
        let n = line.points.len();
        assert!(rerouted(&tube, &topology, &mut line));
        assert_eq!(line.points.len(), n - 1);
        assert_eq!(line.points.iter().filter(|&&p| p == stray).count(), 1, "the line's own");
        for w in line.points.windows(2) {
            assert!(!meets_a_face(&tube, w[0], w[1]), "a segment leaves the tube");
        }
    }
}
