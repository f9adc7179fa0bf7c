//! Meshing a tree of tubes, shared by [`crate::y_bifurcation`] and [`crate::binary_tree`]: the
//! branches' clearance, the union's area, the iso-surface of the union cut at the open ends,
//! and the truth.

use std::f64::consts::{PI, TAU};

use glam::DVec3;
use lumen_mesh::{Mesh, Topology};

use crate::branch::BranchAxis;
use crate::clip::EndPlane;
use crate::error::{check, check_triangles};
use crate::field::CurveField;
use crate::implicit::OneTube;
use crate::irregular::{irregular_mesh, MeshSpec};
use crate::isosurface::Band;
use crate::truth::Truth;
use crate::union::TubeUnion;
use crate::{SynthError, TreeTube};

/// A tree to mesh: branch axes over `[0, length]`, each child starting at its parent's end.
pub(crate) struct TreePlan {
    pub axes: Vec<BranchAxis>,
    /// Parent of each branch (`None` only for branch 0); parents come before their children
    /// and siblings are consecutive (branches numbered level by level).
    pub parents: Vec<Option<usize>>,
    /// Tubes whose two capped ends are buried in the branches they join: each adds a handle
    /// and no centerline.
    pub bridges: Vec<BranchAxis>,
    pub triangles: usize,
    pub seed: u64,
    /// Round caps at the inlet and the outlets instead of cuts.
    pub closed: bool,
}

/// How far the tube continues past an open end before the end plane cuts it, in radii.
const EXTENSION: f64 = 2.0;

/// Least gap between tube walls that must stay apart, in units of the smallest radius.
const CLEARANCE: f64 = 0.5;

impl TreePlan {
    fn children(&self, b: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.parents.len()).filter(move |&c| self.parents[c] == Some(b))
    }

    /// The branches, then the bridges.
    fn tubes(&self) -> impl Iterator<Item = &BranchAxis> {
        self.axes.iter().chain(&self.bridges)
    }

    fn is_leaf(&self, b: usize) -> bool {
        self.children(b).next().is_none()
    }

    /// Whether branch `b`'s start and end are cut by a plane (else capped or a junction).
    fn open_ends(&self, b: usize) -> [bool; 2] {
        [!self.closed && self.parents[b].is_none(), !self.closed && self.is_leaf(b)]
    }

    /// The junction branches `a` and `b` share, if they meet.
    fn shared_junction(&self, a: usize, b: usize) -> Option<DVec3> {
        let (pa, pb) = (self.parents[a], self.parents[b]);
        if pb == Some(a) {
            Some(self.axes[a].end())
        } else if pa == Some(b) {
            Some(self.axes[b].end())
        } else if pa.is_some() && pa == pb {
            Some(self.axes[a].start)
        } else {
            None
        }
    }
}

/// Checks the parameters every tree shares: radius, angle, ratio and triangle count.
pub(crate) fn check_common(
    radius: f64,
    angle: f64,
    (name, ratios): (&'static str, &[f64]),
    triangles: usize,
) -> Result<(), SynthError> {
    check(radius.is_finite() && radius > 0.0, "radius", radius, "must be finite and > 0")?;
    check(angle > 10.0 && angle < 170.0, "angle", angle, "must be in (10, 170) degrees")?;
    for &ratio in ratios {
        check(ratio > 0.3 && ratio <= 1.0, name, ratio, "must be in (0.3, 1]")?;
    }
    check_triangles(triangles)
}

/// Checks that a branch of radius `radius` can be `length` long.
pub(crate) fn check_length(name: &'static str, length: f64, radius: f64) -> Result<(), SynthError> {
    check(
        length.is_finite() && length >= 3.0 * radius,
        name,
        length,
        "must be finite and at least 3 radii of its branch",
    )?;
    check(length <= 1e3 * radius, name, length, "must be at most 1000 radii of its branch")
}

/// Meshes `plan` and returns it with its truth.
pub(crate) fn mesh_tree(mut plan: TreePlan) -> Result<TreeTube, SynthError> {
    for b in 0..plan.axes.len() {
        let open = plan.open_ends(b);
        let axis = &mut plan.axes[b];
        let ext = EXTENSION * axis.radius;
        axis.domain =
            (if open[0] { -ext } else { 0.0 }, axis.length + if open[1] { ext } else { 0.0 });
    }
    let narrowest = clearance(&plan)?;
    let r_min = plan.tubes().map(|a| a.radius).fold(f64::INFINITY, f64::min);

    let parts = plan
        .tubes()
        .map(|axis| {
            let span = axis.domain.1 - axis.domain.0;
            // Spacing below r / 2, as the closest-point search needs.
            let samples = (span / (0.5 * axis.radius)).ceil() as usize + 1;
            let field = CurveField::new(axis, samples);
            let exact_within = if axis.curvature > 0.0 {
                1.0 / axis.curvature - 2.0 * field.gap()
            } else {
                // A segment's sample distances have a single minimum: always exact.
                f64::INFINITY
            };
            let band = Band {
                r_min: axis.radius,
                r_max: axis.radius,
                radius_slope: 0.0,
                curvature: axis.curvature,
                same_part_within: f64::INFINITY,
                exact_within,
            };
            OneTube::new(field, band)
        })
        .collect();
    // Siblings (consecutive, as the plan promises) are chamfered together at their crotch.
    let groups = plan.parents.iter().copied().chain(plan.bridges.iter().map(|_| None)).collect();
    let union = TubeUnion::new(parts, groups);

    let mut ends = Vec::new();
    for (b, axis) in plan.axes.iter().enumerate() {
        let [start, end] = plan.open_ends(b);
        let (r, len) = (axis.radius, axis.length);
        // Each plane acts on its branch's extension and two radii of tube inside it.
        if start {
            ends.push(EndPlane {
                point: axis.start,
                normal: axis.tangent,
                t: union.param(b, 0.0),
                zone: (union.param(b, axis.domain.0), union.param(b, 2.0 * r)),
                radius: r,
            });
        }
        if end {
            ends.push(EndPlane {
                point: axis.end(),
                normal: -axis.frame(len).0,
                t: union.param(b, len),
                zone: (union.param(b, len - 2.0 * r), union.param(b, axis.domain.1)),
                radius: r,
            });
        }
    }
    let spec = MeshSpec {
        area: area(&plan),
        triangles: plan.triangles,
        seed: plan.seed,
        // Two cells across the thinnest branch, finer than a lone tube needs (radius / 0.8):
        // a thin child at a coarse grid can break off its parent. Walls that must stay apart
        // must be farther apart than the union's chamfer fills (2 h), with a margin.
        max_spacing: r_min.min(0.4 * narrowest),
        too_coarse: "too few to resolve the thinnest branch and the gaps between branches (the \
                     grid spacing must be at most the smallest radius and 0.4 of the narrowest \
                     gap)",
        ends: &ends,
    };
    let (mesh, _h) = irregular_mesh(&union, &spec)?;
    check_topology(&plan, &mesh)?;

    let branches = plan
        .axes
        .iter()
        .map(|axis| {
            // Spacing at most radius / 20 along the axis.
            let n = (axis.length / (axis.radius / 20.0)).ceil() as usize + 1;
            Truth::from_curve(|s| axis.point(s).to_array(), |_| axis.radius, 0.0, axis.length, n)
        })
        .collect();
    let junctions = (0..plan.axes.len())
        .filter(|&b| !plan.is_leaf(b))
        .map(|b| plan.axes[b].end().to_array())
        .collect();
    Ok(TreeTube { mesh, branches, parents: plan.parents, junctions })
}

/// Checks that the mesh is the tree's surface: a sphere with one hole per open end and one
/// handle per bridge (the extraction keeps one component; a too coarse grid could still lose a
/// thin branch or bridge a narrow gap).
fn check_topology(plan: &TreePlan, mesh: &Mesh) -> Result<(), SynthError> {
    let expected_loops = (0..plan.axes.len())
        .map(|b| plan.open_ends(b).iter().filter(|&&o| o).count())
        .sum::<usize>();
    let topology = Topology::build(mesh).expect("generated indices are in range");
    let loops = topology.boundary_loops().len();
    let euler =
        mesh.vertex_count() as i64 - topology.edge_count() as i64 + mesh.face_count() as i64;
    let expected_euler = 2 - expected_loops as i64 - 2 * plan.bridges.len() as i64;
    if loops == expected_loops && euler == expected_euler {
        Ok(())
    } else {
        Err(SynthError::WrongTopology { loops, euler, expected_loops, expected_euler })
    }
}

/// Checks that the tubes meet only at their junctions and returns the narrowest gap between
/// walls that must stay open (between tubes that share no junction, and near the free ends).
/// Bridges are not checked: they join walls on purpose.
///
/// Every pair of branches is measured along the axis of each, at sample points a quarter of
/// the smallest radius apart (the extensions past the open ends included: they are meshed
/// before the cut). Branches that share no junction must keep their walls `CLEARANCE` radii
/// apart everywhere. Branches that share one overlap near it; walking away from it, their walls
/// must part by `CLEARANCE` radii before the last radius of the axis and then stay apart, so
/// the end planes cut one tube only.
fn clearance(plan: &TreePlan) -> Result<f64, SynthError> {
    let axes = &plan.axes;
    let r_min = axes.iter().map(|a| a.radius).fold(f64::INFINITY, f64::min);
    let need = CLEARANCE * r_min;
    let step = 0.25 * r_min;
    let mut narrowest = f64::INFINITY;
    for a in 0..axes.len() {
        for b in 0..axes.len() {
            if a == b {
                continue;
            }
            let (pa, pb) = (&axes[a], &axes[b]);
            let (lo, hi) = pa.domain;
            let n = ((hi - lo) / step).ceil() as usize + 1;
            let gap_at =
                |s: f64| pb.distance(pa.point(s), pb.domain.0, pb.domain.1) - pa.radius - pb.radius;
            let touch =
                |gap: f64| SynthError::BranchesTouch { first: a.min(b), second: a.max(b), gap };
            match plan.shared_junction(a, b) {
                None => {
                    for i in 0..n {
                        let gap = gap_at(lo + (hi - lo) * i as f64 / (n - 1) as f64);
                        if gap < need {
                            return Err(touch(gap));
                        }
                        narrowest = narrowest.min(gap);
                    }
                }
                Some(j) => {
                    // Walk from the junction's end of `a` to the other.
                    let from_start = pa.start.distance(j) <= pa.end().distance(j);
                    let mut apart = false;
                    for i in 0..n {
                        let f = i as f64 / (n - 1) as f64;
                        let s = if from_start { lo + (hi - lo) * f } else { hi - (hi - lo) * f };
                        let gap = gap_at(s);
                        // Arc length still to go along the axis proper.
                        let left = if from_start { pa.length - s } else { s };
                        if apart && gap < need {
                            return Err(touch(gap));
                        }
                        apart |= gap >= need;
                        if left <= pa.radius {
                            if !apart {
                                return Err(touch(gap));
                            }
                            narrowest = narrowest.min(gap);
                        }
                    }
                }
            }
        }
    }
    Ok(narrowest)
}

/// Area of the union's surface between the end planes: each tube's capsule (its wall over
/// `[0, length]`, a hemisphere at each end that is not cut) sampled on a regular grid, each
/// sample weighted by its area element and kept when no other tube contains it (on walls that
/// coincide, the lower branch keeps it).
fn area(plan: &TreePlan) -> f64 {
    let axes: Vec<&BranchAxis> = plan.tubes().collect();
    // Samples about r / 8 apart on the walls.
    const AROUND: usize = 48;
    let mut total = 0.0;
    for (k, &axis) in axes.iter().enumerate() {
        let r = axis.radius;
        let outside = |p: DVec3| {
            axes.iter().enumerate().all(|(j, other)| {
                if j == k {
                    return true;
                }
                let d = other.distance(p, 0.0, other.length) - other.radius;
                d > 1e-9 * r || (d >= -1e-9 * r && j > k)
            })
        };
        let along = ((axis.length / (r / 8.0)).ceil() as usize).max(1);
        let ds = axis.length / along as f64;
        let dphi = TAU / AROUND as f64;
        for i in 0..along {
            let s = (i as f64 + 0.5) * ds;
            let (t, n) = axis.frame(s);
            let bn = t.cross(n);
            let c = axis.point(s);
            for j in 0..AROUND {
                let (sin, cos) = ((j as f64 + 0.5) * dphi).sin_cos();
                // The wall of a bent tube is shorter on the inside of the bend.
                let w = r * ds * dphi * (1.0 - axis.curvature * r * cos);
                if outside(c + r * (cos * n + sin * bn)) {
                    total += w;
                }
            }
        }
        // A bridge's ends are capped (and buried).
        let open = if k < plan.axes.len() { plan.open_ends(k) } else { [false; 2] };
        let (t_end, n_end) = axis.frame(axis.length);
        let caps = [
            (!open[0], axis.start, -axis.tangent, axis.normal),
            (!open[1], axis.end(), t_end, n_end),
        ];
        const POLAR: usize = 12;
        let dtheta = 0.5 * PI / POLAR as f64;
        for (capped, c, t, n) in caps {
            if !capped {
                continue;
            }
            let bn = t.cross(n);
            for i in 0..POLAR {
                let theta = (i as f64 + 0.5) * dtheta;
                let (st, ct) = theta.sin_cos();
                for j in 0..AROUND {
                    let (sin, cos) = ((j as f64 + 0.5) * dphi).sin_cos();
                    let p = c + r * (ct * t + st * (cos * n + sin * bn));
                    if outside(p) {
                        total += r * r * st * dtheta * dphi;
                    }
                }
            }
        }
    }
    total
}
