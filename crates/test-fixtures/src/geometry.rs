//! Slow, obvious geometry for checking surfaces and centerlines in tests: distances to a
//! triangle surface, the volume it encloses, and a closed surface's inside sampled on a voxel
//! grid.

/// The signed volume a closed triangle surface encloses: positive when its faces are wound
/// with their normals out.
pub fn enclosed_volume(positions: &[[f32; 3]], triangles: &[[u32; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| positions[v as usize].map(f64::from));
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0
        })
        .sum()
}

/// Distance from `p` to triangle `t` (Ericson, Real-Time Collision Detection, 5.1.5).
pub fn point_triangle_distance(p: [f64; 3], t: &[[f64; 3]; 3]) -> f64 {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let along =
        |a: [f64; 3], d: [f64; 3], s: f64| [a[0] + s * d[0], a[1] + s * d[1], a[2] + s * d[2]];
    let [a, b, c] = *t;
    let (ab, ac, ap) = (sub(b, a), sub(c, a), sub(p, a));
    let (d1, d2) = (dot(ab, ap), dot(ac, ap));
    let closest = if d1 <= 0.0 && d2 <= 0.0 {
        a
    } else {
        let (bp, cp) = (sub(p, b), sub(p, c));
        let (d3, d4) = (dot(ab, bp), dot(ac, bp));
        let (d5, d6) = (dot(ab, cp), dot(ac, cp));
        let (vc, vb, va) = (d1 * d4 - d3 * d2, d5 * d2 - d1 * d6, d3 * d6 - d5 * d4);
        if d3 >= 0.0 && d4 <= d3 {
            b
        } else if d6 >= 0.0 && d5 <= d6 {
            c
        } else if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
            along(a, ab, d1 / (d1 - d3))
        } else if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
            along(a, ac, d2 / (d2 - d6))
        } else if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
            along(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)))
        } else {
            let denom = 1.0 / (va + vb + vc);
            along(along(a, ab, vb * denom), ac, vc * denom)
        }
    };
    let d = sub(p, closest);
    dot(d, d).sqrt()
}

/// Distances to a triangle surface, through a grid of cells listing the triangles whose
/// boxes meet them.
pub struct SurfaceDistance {
    triangles: Vec<[[f64; 3]; 3]>,
    origin: [f64; 3],
    cell: f64,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
}

impl SurfaceDistance {
    /// Indexes the triangles of a mesh given by positions and corner indices.
    pub fn new(positions: &[[f64; 3]], faces: &[[u32; 3]]) -> Self {
        let triangles: Vec<[[f64; 3]; 3]> =
            faces.iter().map(|f| f.map(|v| positions[v as usize])).collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let mut edges = 0.0;
        for t in &triangles {
            for p in t {
                for a in 0..3 {
                    lo[a] = lo[a].min(p[a]);
                    hi[a] = hi[a].max(p[a]);
                }
            }
            edges += (0..3).map(|a| (t[0][a] - t[1][a]).powi(2)).sum::<f64>().sqrt();
        }
        let cell = (2.0 * edges / triangles.len().max(1) as f64).max(1e-9);
        let dims = [0, 1, 2].map(|a| ((hi[a] - lo[a]) / cell) as usize + 1);
        let mut cells = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
        for (i, t) in triangles.iter().enumerate() {
            let c = |p: [f64; 3]| {
                [0, 1, 2].map(|a| (((p[a] - lo[a]) / cell) as usize).min(dims[a] - 1))
            };
            let (a, b) = (
                [0, 1, 2].map(|k| t.iter().map(|p| c(*p)[k]).min().unwrap()),
                [0, 1, 2].map(|k| t.iter().map(|p| c(*p)[k]).max().unwrap()),
            );
            for x in a[0]..=b[0] {
                for y in a[1]..=b[1] {
                    for z in a[2]..=b[2] {
                        cells[(z * dims[1] + y) * dims[0] + x].push(i as u32);
                    }
                }
            }
        }
        Self { triangles, origin: lo, cell, dims, cells }
    }

    /// Distance from `p` to the nearest triangle.
    pub fn distance(&self, p: [f64; 3]) -> f64 {
        let c = [0, 1, 2].map(|a| {
            let x = ((p[a] - self.origin[a]) / self.cell).floor();
            x.clamp(0.0, (self.dims[a] - 1) as f64) as usize
        });
        // How far p lies outside the grid: cells beyond shell k are at least k - 1 cells, less
        // that, away.
        let outside: f64 = (0..3)
            .map(|a| {
                let lo = self.origin[a];
                let hi = lo + self.dims[a] as f64 * self.cell;
                (lo - p[a]).max(p[a] - hi).max(0.0)
            })
            .fold(0.0, f64::max);
        let mut best = f64::INFINITY;
        let reach = self.dims.iter().copied().max().unwrap_or(1);
        for k in 0..=reach {
            let lo = c.map(|x| x.saturating_sub(k));
            let hi = [0, 1, 2].map(|a| (c[a] + k).min(self.dims[a] - 1));
            for x in lo[0]..=hi[0] {
                for y in lo[1]..=hi[1] {
                    for z in lo[2]..=hi[2] {
                        let shell =
                            x.abs_diff(c[0]) == k || y.abs_diff(c[1]) == k || z.abs_diff(c[2]) == k;
                        if !shell {
                            continue;
                        }
                        for &t in &self.cells[(z * self.dims[1] + y) * self.dims[0] + x] {
                            best =
                                best.min(point_triangle_distance(p, &self.triangles[t as usize]));
                        }
                    }
                }
            }
            if best <= outside + k as f64 * self.cell {
                break;
            }
        }
        best
    }
}

/// The index-to-world matrix (rows x, y, z) of [`voxelize_surface`]'s grid.
pub fn grid_matrix(origin: [f64; 3], spacing: f64) -> [[f64; 4]; 3] {
    [0, 1, 2].map(|r| {
        let mut row = [0.0; 4];
        row[r] = spacing;
        row[3] = origin[r];
        row
    })
}

/// The inside of a closed surface sampled at the voxel centres of an axis-aligned grid:
/// `labels[(k * dims[1] + j) * dims[0] + i]` is 1 where the centre `origin + spacing * (i, j,
/// k)` is inside (crossings of the row's ray along x, counted in order). The grid covers the
/// surface's box with two voxels to spare.
pub fn voxelize_surface(
    positions: &[[f64; 3]],
    faces: &[[u32; 3]],
    spacing: f64,
) -> ([usize; 3], [f64; 3], Vec<u8>) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in positions {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let origin = lo.map(|x| x - 2.0 * spacing);
    let dims = [0, 1, 2].map(|a| ((hi[a] - origin[a]) / spacing).ceil() as usize + 3);
    // Triangles by the rows (j, k) their yz boxes meet.
    let mut rows = vec![Vec::new(); dims[1] * dims[2]];
    for (f, t) in faces.iter().enumerate() {
        let p = t.map(|v| positions[v as usize]);
        // The grid rows whose centres the triangle's box spans, as a half-open range.
        let range = |a: usize| {
            let lo = p.iter().map(|q| q[a]).fold(f64::INFINITY, f64::min);
            let hi = p.iter().map(|q| q[a]).fold(f64::NEG_INFINITY, f64::max);
            let first = ((lo - origin[a]) / spacing).ceil().max(0.0) as usize;
            let end = (((hi - origin[a]) / spacing).floor() + 1.0).clamp(0.0, dims[a] as f64);
            first..(end as usize).max(first)
        };
        for k in range(2) {
            for j in range(1) {
                rows[k * dims[1] + j].push(f);
            }
        }
    }
    let mut labels = vec![0u8; dims.iter().product()];
    let mut xs = Vec::new();
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            let (y, z) = (origin[1] + j as f64 * spacing, origin[2] + k as f64 * spacing);
            xs.clear();
            for &f in &rows[k * dims[1] + j] {
                let [a, b, c] = faces[f].map(|v| positions[v as usize]);
                // Barycentric coordinates of (y, z) in the triangle's yz projection; a
                // half-open rule on edges so a ray through an edge counts it once.
                let d = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
                if d == 0.0 {
                    continue;
                }
                let u = ((y - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (z - a[2])) / d;
                let v = ((b[1] - a[1]) * (z - a[2]) - (y - a[1]) * (b[2] - a[2])) / d;
                if u >= 0.0 && v >= 0.0 && u + v < 1.0 && (u > 0.0 || v > 0.0) {
                    xs.push(a[0] + u * (b[0] - a[0]) + v * (c[0] - a[0]));
                }
            }
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                let first = ((pair[0] - origin[0]) / spacing).ceil().max(0.0) as usize;
                let end =
                    (((pair[1] - origin[0]) / spacing).floor() + 1.0).clamp(0.0, dims[0] as f64);
                let row = (k * dims[1] + j) * dims[0];
                for i in first..(end as usize).max(first) {
                    labels[row + i] = 1;
                }
            }
        }
    }
    (dims, origin, labels)
}

/// Distance from `p` to the nearest of `lines` (points with a radius each), the radius there
/// (interpolated along the segment), and whether that nearest point is a line's end (`p`
/// lies beyond it).
pub fn nearest_on(lines: &[Vec<([f64; 3], f64)>], p: [f64; 3]) -> (f64, f64, bool) {
    let mut best = (f64::INFINITY, 0.0, false);
    for line in lines {
        for (i, w) in line.windows(2).enumerate() {
            let ((a, ra), (b, rb)) = (w[0], w[1]);
            let ab = [0, 1, 2].map(|k| b[k] - a[k]);
            let ap = [0, 1, 2].map(|k| p[k] - a[k]);
            let len2: f64 = ab.iter().map(|c| c * c).sum();
            let t =
                ab.iter().zip(&ap).map(|(u, v)| u * v).sum::<f64>() / len2.max(f64::MIN_POSITIVE);
            let beyond = (i == 0 && t < 0.0) || (i + 2 == line.len() && t > 1.0);
            let t = t.clamp(0.0, 1.0);
            let d = (0..3).map(|k| (ap[k] - ab[k] * t).powi(2)).sum::<f64>().sqrt();
            if d < best.0 {
                best = (d, ra + (rb - ra) * t, beyond);
            }
        }
    }
    best
}

/// The mean distance of `points` from `lines` in the lines' local radii, and how many points
/// it is over: those beyond a line's end or within its radius of one (another program's
/// centerline stops short of the caps), and those within two radii of `junction`, are left
/// out.
pub fn mean_offset_in_radii(
    lines: &[Vec<([f64; 3], f64)>],
    points: impl IntoIterator<Item = [f64; 3]>,
    junction: [f64; 3],
) -> (f64, usize) {
    let dist = |a: [f64; 3], b: [f64; 3]| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
    let ends: Vec<([f64; 3], f64)> = lines.iter().flat_map(|l| [l[0], l[l.len() - 1]]).collect();
    let (mut sum, mut count) = (0.0, 0);
    for p in points {
        let (d, r, beyond) = nearest_on(lines, p);
        let near_end = ends.iter().any(|&(e, re)| dist(p, e) < re);
        if beyond || near_end || dist(p, junction) < 2.0 * r {
            continue;
        }
        sum += d / r;
        count += 1;
    }
    (sum / count as f64, count)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube as 12 triangles.
    fn cube() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let p = (0..8).map(|m| [(m & 1) as f64, (m >> 1 & 1) as f64, (m >> 2) as f64]).collect();
        let f = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        (p, f)
    }

    #[test]
    fn distances_to_a_cube() {
        let (p, f) = cube();
        let d = SurfaceDistance::new(&p, &f);
        assert!((d.distance([0.5, 0.5, 0.5]) - 0.5).abs() < 1e-12);
        assert!((d.distance([0.5, 0.5, 3.0]) - 2.0).abs() < 1e-12);
        assert!((d.distance([2.0, 2.0, 0.5]) - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_cube_voxelized_holds_its_volume() {
        let (p, f) = cube();
        let (dims, origin, labels) = voxelize_surface(&p, &f, 0.1);
        let inside = labels.iter().filter(|&&l| l == 1).count();
        // Centres at 0.05 + 0.1 n within (0, 1): 10 per axis, give or take the faces.
        assert!((900..=1331).contains(&inside), "{inside} of {dims:?} from {origin:?}");
    }
}
