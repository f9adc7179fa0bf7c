//! A three-level binary tree of tubes: a root, two children, four grandchildren.

use glam::DVec3;

use crate::branch::BranchAxis;
use crate::branching::{check_common, check_length, mesh_tree, TreePlan};
use crate::error::check;
use crate::{SynthError, TreeTube};

/// A binary tree of straight tubes three levels deep: the root along `+z` from the origin,
/// splitting into two children in the xz plane, each of which splits into two grandchildren
/// in the plane turned 90 degrees about its axis. Every level's radius and length are the
/// previous level's times `ratio` and `length_ratio`.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeParams {
    /// Root tube radius.
    pub radius: f64,
    /// Root centerline length, inlet to junction.
    pub length: f64,
    /// Full angle between the two children's axes at every junction, degrees, in (10, 170).
    pub angle: f64,
    /// Radius of a child over its parent's, in (0.3, 1].
    pub ratio: f64,
    /// Length of a child over its parent's, in [0.3, 3].
    pub length_ratio: f64,
    /// Requested triangle count (met within a few percent).
    pub triangles: usize,
    /// Seed of the voxel grid's random rotation and offset.
    pub seed: u64,
    /// Close the inlet and the four outlets with hemispherical caps: a watertight surface.
    pub closed: bool,
}

impl Default for TreeParams {
    fn default() -> Self {
        Self {
            radius: 5.0,
            length: 40.0,
            angle: 70.0,
            ratio: 0.8,
            length_ratio: 0.8,
            triangles: 100_000,
            seed: 0,
            closed: false,
        }
    }
}

/// Branches per level: root, children, grandchildren.
const LEVELS: usize = 3;

impl TreeParams {
    fn validate(&self) -> Result<(), SynthError> {
        check_common(self.radius, self.angle, ("ratio", &[self.ratio]), self.triangles)?;
        check(
            (0.3..=3.0).contains(&self.length_ratio),
            "length_ratio",
            self.length_ratio,
            "must be in [0.3, 3]",
        )?;
        check_length("length", self.length, self.radius)?;
        let deepest = (LEVELS - 1) as i32;
        check_length(
            "length_ratio",
            self.length * self.length_ratio.powi(deepest),
            self.radius * self.ratio.powi(deepest),
        )
    }
}

/// A three-level binary tree meshed like a CT segmentation (as [`crate::y_bifurcation`]):
/// 7 branches, 3 junctions, and open (the default) 5 boundary loops, one at the inlet and one
/// at each of the 4 outlets (Euler characteristic -3), or closed with hemispherical caps
/// (watertight, Euler characteristic 2).
///
/// Branches are numbered level by level: 0 the root, 1 and 2 its children (1 towards `+x`),
/// 3 and 4 the children of 1, 5 and 6 those of 2; junction `i` is the end of branch `i`. Turning
/// each level's bifurcation plane by 90 degrees keeps the grandchildren apart; the tubes must
/// still meet only at their junctions ([`SynthError::BranchesTouch`] otherwise).
pub fn binary_tree(params: &TreeParams) -> Result<TreeTube, SynthError> {
    params.validate()?;
    let (sin, cos) = (0.5 * params.angle.to_radians()).sin_cos();
    // The root, with the direction its children spread towards.
    let mut axes =
        vec![BranchAxis::new(DVec3::ZERO, DVec3::Z, DVec3::X, 0.0, params.length, params.radius)];
    let mut parents = vec![None];
    let mut level = vec![0usize];
    for _ in 1..LEVELS {
        let mut next = Vec::new();
        for &p in &level {
            let (start, d, e) = (axes[p].end(), axes[p].tangent, axes[p].normal);
            // The children's own spread: perpendicular to this bifurcation's plane.
            let turned = d.cross(e);
            for side in [1.0, -1.0] {
                next.push(axes.len());
                parents.push(Some(p));
                axes.push(BranchAxis::new(
                    start,
                    cos * d + side * sin * e,
                    turned,
                    0.0,
                    axes[p].length * params.length_ratio,
                    axes[p].radius * params.ratio,
                ));
            }
        }
        level = next;
    }
    mesh_tree(TreePlan {
        axes,
        parents,
        bridges: Vec::new(),
        triangles: params.triangles,
        seed: params.seed,
        closed: params.closed,
    })
}
