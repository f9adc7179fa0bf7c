//! Voxelized phantoms: a tube's solid sampled at the voxel centres of a (possibly oblique,
//! anisotropic) grid, as a CT segmentation holds it, with the tube's known centerline.

use rayon::prelude::*;

use crate::metrics::polyline::PolylineIndex;
use crate::rng::SplitMix64;
use crate::{SynthError, Truth};

/// The grid a phantom is sampled on, and what else the volume holds.
#[derive(Clone, Debug, PartialEq)]
pub struct VoxelGrid {
    /// Voxel size along i, j and k (world units).
    pub spacing: [f64; 3],
    /// Rotation of the grid's axes about the world's (1, 1, 1) direction, in degrees: 0 keeps
    /// them on the world axes.
    pub oblique_degrees: f64,
    /// The tube's label value (1-255).
    pub label: u8,
    /// Balls of other labels (the tube's label plus 1, 2, ...) placed away from the tube, as
    /// other organs in a segmentation.
    pub distractors: usize,
    /// Seed of the distractors' places.
    pub seed: u64,
}

impl Default for VoxelGrid {
    fn default() -> Self {
        Self { spacing: [0.5; 3], oblique_degrees: 0.0, label: 1, distractors: 0, seed: 1 }
    }
}

/// A label volume in memory: `labels[(k * dims[1] + j) * dims[0] + i]`, voxel centres at
/// integer indices placed in the world by `index_to_world` (3 x 4, as lumen-volume's).
#[derive(Clone, Debug, PartialEq)]
pub struct LabelVolume {
    /// Voxels along i, j, k.
    pub dims: [usize; 3],
    /// Index to world.
    pub index_to_world: [[f64; 4]; 3],
    /// One label per voxel, 0 outside everything.
    pub labels: Vec<u8>,
}

/// Most voxels a phantom may have (2 GiB of labels).
const MAX_VOXELS: usize = 1 << 31;

/// The solid of the tubes round `truths` (the branches of a tree, or one tube): a voxel is
/// inside when its centre is nearer a truth than the radius there and projects strictly
/// between its ends (flat ends, cut at the end planes); on `grid`, which covers them with two
/// voxels to spare.
///
/// # Panics
/// If `truths` is empty or a truth has fewer than two points.
pub fn voxelize(truths: &[Truth], grid: &VoxelGrid) -> Result<LabelVolume, SynthError> {
    let invalid = |name: &'static str, value: f64, reason: &'static str| {
        Err(SynthError::InvalidParameter { name, value, reason })
    };
    if let Some(&s) = grid.spacing.iter().find(|s| !(s.is_finite() && **s > 0.0)) {
        return invalid("spacing", s, "must be a positive length");
    }
    if !grid.oblique_degrees.is_finite() {
        return invalid("oblique", grid.oblique_degrees, "must be an angle in degrees");
    }
    if grid.label == 0 || grid.distractors > 255 - grid.label as usize {
        return invalid("label", grid.label as f64, "the label and distractors' must be 1-255");
    }
    assert!(!truths.is_empty(), "a phantom needs a tube");
    let r_max = truths.iter().flat_map(|t| t.radii.iter()).copied().fold(0.0, f64::max);
    let axes = rotation(grid.oblique_degrees.to_radians());
    // The tube's box in grid coordinates (axes rotated, not yet scaled).
    let gap = 2.0 * grid.spacing.iter().copied().fold(0.0, f64::max);
    let ball = 0.8 * r_max;
    // Room beside the tube for the distractors.
    let room = if grid.distractors > 0 { 2.0 * (ball + gap) } else { 0.0 };
    let margin = r_max + gap + room;
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in truths.iter().flat_map(|t| t.points.iter()) {
        for (a, axis) in axes.iter().enumerate() {
            let c = dot(*axis, *p);
            lo[a] = lo[a].min(c - margin);
            hi[a] = hi[a].max(c + margin);
        }
    }
    // Counted in f64 first: a tiny spacing must be refused, not overflow.
    let along = [0, 1, 2].map(|a| ((hi[a] - lo[a]) / grid.spacing[a]).ceil() + 1.0);
    let total = along.iter().product::<f64>();
    if total > MAX_VOXELS as f64 {
        return Err(SynthError::TooLarge {
            what: "voxel count",
            count: total.min(u64::MAX as f64) as u64,
        });
    }
    let dims = along.map(|n| n as usize);
    let count = dims.iter().product::<usize>();
    let mut index_to_world = [[0.0; 4]; 3];
    for r in 0..3 {
        for (a, axis) in axes.iter().enumerate() {
            index_to_world[r][a] = axis[r] * grid.spacing[a];
            index_to_world[r][3] += axis[r] * lo[a];
        }
    }
    let world = |ijk: [f64; 3]| -> [f64; 3] {
        let m = &index_to_world;
        [0, 1, 2].map(|r| m[r][0] * ijk[0] + m[r][1] * ijk[1] + m[r][2] * ijk[2] + m[r][3])
    };

    let tubes: Vec<(&Truth, PolylineIndex, Near)> = truths
        .iter()
        .map(|t| (t, PolylineIndex::new(&t.points), Near::new(&t.points, r_max)))
        .collect();
    let inside = |p: [f64; 3]| {
        tubes.iter().any(|(truth, index, near)| {
            if !near.contains(p) {
                return false;
            }
            let q = index.project(&p);
            let last = truth.points.len() - 2;
            let beyond = (q.seg == 0 && q.u <= 0.0) || (q.seg == last && q.u >= 1.0);
            let r = truth.radii[q.seg] * (1.0 - q.u) + truth.radii[q.seg + 1] * q.u;
            !beyond && q.dist < r
        })
    };
    let mut labels = vec![0u8; count];
    labels.par_chunks_mut(dims[0] * dims[1]).enumerate().for_each(|(k, plane)| {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                if inside(world([i as f64, j as f64, k as f64])) {
                    plane[j * dims[0] + i] = grid.label;
                }
            }
        }
    });

    let mut rng = SplitMix64::new(grid.seed);
    let mut centres: Vec<[f64; 3]> = Vec::new();
    for d in 0..grid.distractors {
        let value = grid.label + 1 + d as u8;
        let placed = (0..1000).find_map(|_| {
            let ijk = [0, 1, 2].map(|a| rng.next_f64() * (dims[a] - 1) as f64);
            let c = world(ijk);
            // Apart from each other too: each ball its own piece.
            let apart = centres.iter().all(|q| {
                (0..3).map(|a| (q[a] - c[a]).powi(2)).sum::<f64>().sqrt() > 2.0 * ball + gap
            });
            let clear =
                tubes.iter().all(|(_, index, _)| index.project(&c).dist > r_max + ball + gap);
            let inside_grid = (0..3).all(|a| {
                let reach = ball / grid.spacing[a] + 1.0;
                ijk[a] > reach && ijk[a] + reach < (dims[a] - 1) as f64
            });
            (clear && apart && inside_grid).then_some(c)
        });
        let Some(c) = placed else {
            return invalid(
                "distractors",
                grid.distractors as f64,
                "no room for them beside the tube",
            );
        };
        centres.push(c);
        labels.par_chunks_mut(dims[0] * dims[1]).enumerate().for_each(|(k, plane)| {
            for j in 0..dims[1] {
                for i in 0..dims[0] {
                    let p = world([i as f64, j as f64, k as f64]);
                    let d2: f64 = (0..3).map(|a| (p[a] - c[a]).powi(2)).sum();
                    if d2 < ball * ball {
                        plane[j * dims[0] + i] = value;
                    }
                }
            }
        });
    }
    Ok(LabelVolume { dims, index_to_world, labels })
}

/// A CT-sized label volume of `dims` voxels holding the [`crate::colon`] of `seed` (label 1)
/// in about `fill` of its voxels, centred, on an axis-aligned isotropic grid: the benchmark
/// of a segmentation's centerline.
pub fn ct_colon(dims: [usize; 3], fill: f64, seed: u64) -> Result<LabelVolume, SynthError> {
    if !(fill > 0.0 && fill < 1.0) {
        return Err(SynthError::InvalidParameter {
            name: "fill",
            value: fill,
            reason: "must be in (0, 1)",
        });
    }
    let params = crate::ColonParams { triangles: 20_000, seed, ..crate::ColonParams::default() };
    let truth = crate::colon(&params)?.truth;
    let solid: f64 = truth
        .arc_length
        .windows(2)
        .zip(truth.radii.windows(2))
        .map(|(s, r)| std::f64::consts::PI * r[0] * r[1] * (s[1] - s[0]))
        .sum();
    let spacing = (solid / (fill * dims.iter().product::<usize>() as f64)).cbrt();
    let tube = voxelize(&[truth], &VoxelGrid { spacing: [spacing; 3], ..VoxelGrid::default() })?;
    if (0..3).any(|a| tube.dims[a] > dims[a]) {
        return Err(SynthError::TooLarge {
            what: "colon in voxels along an axis",
            count: tube.dims.iter().copied().max().unwrap_or(0) as u64,
        });
    }
    let shift = [0, 1, 2].map(|a| (dims[a] - tube.dims[a]) / 2);
    let mut labels = vec![0u8; dims.iter().product()];
    for k in 0..tube.dims[2] {
        for j in 0..tube.dims[1] {
            let from = (k * tube.dims[1] + j) * tube.dims[0];
            let to = ((k + shift[2]) * dims[1] + j + shift[1]) * dims[0] + shift[0];
            labels[to..to + tube.dims[0]].copy_from_slice(&tube.labels[from..from + tube.dims[0]]);
        }
    }
    let mut index_to_world = tube.index_to_world;
    for row in &mut index_to_world {
        row[3] -= (0..3).map(|a| row[a] * shift[a] as f64).sum::<f64>();
    }
    Ok(LabelVolume { dims, index_to_world, labels })
}

/// The grid's unit axes: the world's, turned by `angle` about (1, 1, 1) (Rodrigues).
fn rotation(angle: f64) -> [[f64; 3]; 3] {
    let k = [1.0 / 3f64.sqrt(); 3];
    let (s, c) = angle.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]].map(|v| {
        let kxv = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]];
        let kv = dot(k, v);
        [0, 1, 2].map(|a| v[a] * c + kxv[a] * s + k[a] * kv * (1.0 - c))
    })
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cells of side `r` plus half the longest truth segment, holding or neighbouring a truth
/// point: every point within `r` of the truth is within a cell of a truth point, so it lies in
/// one, and the rest of the grid needs no projection.
struct Near {
    origin: [f64; 3],
    cell: f64,
    dims: [usize; 3],
    marked: Vec<bool>,
}

impl Near {
    fn new(points: &[[f64; 3]], r: f64) -> Self {
        let longest = points
            .windows(2)
            .map(|w| (0..3).map(|a| (w[0][a] - w[1][a]).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        let cell = (r + 0.5 * longest).max(1e-9);
        let mut origin = [f64::INFINITY; 3];
        let mut top = [f64::NEG_INFINITY; 3];
        for p in points {
            for a in 0..3 {
                origin[a] = origin[a].min(p[a] - 2.0 * cell);
                top[a] = top[a].max(p[a] + 2.0 * cell);
            }
        }
        let dims = [0, 1, 2].map(|a| ((top[a] - origin[a]) / cell).ceil() as usize + 1);
        let mut marked = vec![false; dims[0] * dims[1] * dims[2]];
        for p in points {
            let c = [0, 1, 2].map(|a| ((p[a] - origin[a]) / cell) as usize);
            for x in c[0] - 1..=c[0] + 1 {
                for y in c[1] - 1..=c[1] + 1 {
                    for z in c[2] - 1..=c[2] + 1 {
                        marked[(z * dims[1] + y) * dims[0] + x] = true;
                    }
                }
            }
        }
        Self { origin, cell, dims, marked }
    }

    fn contains(&self, p: [f64; 3]) -> bool {
        let c = [0, 1, 2].map(|a| (p[a] - self.origin[a]) / self.cell);
        if c.iter().zip(&self.dims).any(|(&x, &d)| x < 0.0 || x >= d as f64) {
            return false;
        }
        let [x, y, z] = c.map(|x| x as usize);
        self.marked[(z * self.dims[1] + y) * self.dims[0] + x]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_too_fine_or_too_many_labels_is_refused() {
        let truth = Truth::from_points(vec![[0.0; 3], [0.0, 0.0, 10.0]], vec![2.0; 2]);
        let fine = VoxelGrid { spacing: [1e-300; 3], ..VoxelGrid::default() };
        assert!(matches!(
            voxelize(std::slice::from_ref(&truth), &fine),
            Err(SynthError::TooLarge { .. })
        ));
        let many = VoxelGrid { label: 200, distractors: 56, ..VoxelGrid::default() };
        assert!(matches!(
            voxelize(&[truth], &many),
            Err(SynthError::InvalidParameter { name: "label", .. })
        ));
    }

    /// A straight tube of radius 3 along z, 20 long, on a 30° oblique grid of 0.5.
    #[test]
    fn a_straight_tube_fills_its_cylinder() {
        let points: Vec<[f64; 3]> = (0..=200).map(|i| [1.0, 2.0, i as f64 * 0.1]).collect();
        let truth = Truth::from_points(points, vec![3.0; 201]);
        let grid = VoxelGrid { oblique_degrees: 30.0, distractors: 2, ..VoxelGrid::default() };
        let v = voxelize(&[truth], &grid).unwrap();
        let voxel = 0.5f64.powi(3);
        let tube = v.labels.iter().filter(|&&l| l == 1).count() as f64 * voxel;
        let cylinder = std::f64::consts::PI * 9.0 * 20.0;
        assert!((tube / cylinder - 1.0).abs() < 0.01, "{tube} vs {cylinder}");
        // Each distractor is a ball of 0.8 r.
        let ball = 4.0 / 3.0 * std::f64::consts::PI * 2.4f64.powi(3);
        for label in [2u8, 3] {
            let got = v.labels.iter().filter(|&&l| l == label).count() as f64 * voxel;
            assert!((got / ball - 1.0).abs() < 0.05, "label {label}: {got} vs {ball}");
        }
        // The grid is oblique: its first axis is not the world's x.
        assert!((v.index_to_world[0][0] / 0.5 - 1.0).abs() > 0.05);
    }
}
