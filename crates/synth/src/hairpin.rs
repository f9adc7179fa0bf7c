//! A hairpin: a tube folded back on itself whose two legs are joined by a thin tunnel, the
//! handle a segmentation leaves where two loops of a bowel touch.

use std::f64::consts::PI;

use glam::DVec3;

use crate::branch::BranchAxis;
use crate::branching::{check_length, mesh_tree, TreePlan};
use crate::error::{check, check_triangles};
use crate::{SynthError, Truth, Tube};

/// Two straight legs `leg_length` long, side by side along `z` and joined at `z = leg_length`
/// by a half-turn of centerline radius `bend_radius` (in the `xz` plane), and a straight tunnel
/// between the legs at their mid-length.
#[derive(Clone, Debug, PartialEq)]
pub struct HairpinParams {
    /// Tube radius.
    pub radius: f64,
    /// Length of each leg's centerline.
    pub leg_length: f64,
    /// Centerline radius of the half-turn, at least 1.5 radii: the legs' axes are twice this
    /// apart, so their walls stay at least a radius apart.
    pub bend_radius: f64,
    /// The tunnel's radius over the tube's, in [0.2, 0.8].
    pub tunnel_ratio: f64,
    /// Requested triangle count (met within a few percent).
    pub triangles: usize,
    /// Seed of the voxel grid's random rotation and offset.
    pub seed: u64,
    /// Close both ends with hemispherical caps: a watertight surface of genus 1.
    pub closed: bool,
}

impl Default for HairpinParams {
    fn default() -> Self {
        Self {
            radius: 5.0,
            leg_length: 40.0,
            bend_radius: 10.0,
            tunnel_ratio: 0.4,
            triangles: 50_000,
            seed: 0,
            closed: false,
        }
    }
}

impl HairpinParams {
    fn validate(&self) -> Result<(), SynthError> {
        let r = self.radius;
        check(r.is_finite() && r > 0.0, "radius", r, "must be finite and > 0")?;
        check_length("leg_length", self.leg_length, r)?;
        check(
            self.bend_radius.is_finite() && self.bend_radius >= 1.5 * r,
            "bend_radius",
            self.bend_radius,
            "must be at least 1.5 radii (the legs' walls must stay a radius apart)",
        )?;
        check(
            (0.2..=0.8).contains(&self.tunnel_ratio),
            "tunnel_ratio",
            self.tunnel_ratio,
            "must be in [0.2, 0.8]",
        )?;
        check_triangles(self.triangles)
    }
}

/// A hairpin with a tunnel meshed like a CT segmentation (as [`crate::y_bifurcation`]): one
/// handle (Euler characteristic -2 open, with a boundary loop at each leg's end; 0 closed).
/// The truth runs along the first leg, round the half-turn and back along the second; the
/// tunnel has none.
pub fn hairpin(params: &HairpinParams) -> Result<Tube, SynthError> {
    params.validate()?;
    let (r, len, bend) = (params.radius, params.leg_length, params.bend_radius);
    let first = BranchAxis::new(DVec3::ZERO, DVec3::Z, DVec3::X, 0.0, len, r);
    let turn = BranchAxis::new(first.end(), DVec3::Z, DVec3::X, 1.0 / bend, PI * bend, r);
    let second = BranchAxis::new(turn.end(), -DVec3::Z, DVec3::X, 0.0, len, r);
    let mid = DVec3::new(0.0, 0.0, 0.5 * len);
    // From one leg's axis to the other's: the ends are buried in the legs.
    let tunnel = BranchAxis::new(mid, DVec3::X, DVec3::Z, 0.0, 2.0 * bend, params.tunnel_ratio * r);
    let tree = mesh_tree(TreePlan {
        axes: vec![first, turn, second],
        parents: vec![None, Some(0), Some(1)],
        bridges: vec![tunnel],
        triangles: params.triangles,
        seed: params.seed,
        closed: params.closed,
    })?;
    let (mut points, mut radii) = (Vec::new(), Vec::new());
    for (b, truth) in tree.branches.iter().enumerate() {
        // Each leg starts where the one before ends.
        let skip = usize::from(b > 0);
        points.extend_from_slice(&truth.points[skip..]);
        radii.extend_from_slice(&truth.radii[skip..]);
    }
    Ok(Tube { mesh: tree.mesh, truth: Truth::from_points(points, radii) })
}

#[cfg(test)]
mod tests {
    use lumen_mesh::Topology;

    use super::*;

    #[test]
    fn a_hairpin_has_one_handle_and_its_truth_runs_leg_to_leg() {
        for closed in [false, true] {
            let params = HairpinParams { triangles: 20_000, closed, ..HairpinParams::default() };
            let tube = hairpin(&params).unwrap();
            let topology = Topology::build(&tube.mesh).unwrap();
            let euler = tube.mesh.vertex_count() as i64 - topology.edge_count() as i64
                + tube.mesh.face_count() as i64;
            let loops = topology.boundary_loops().len();
            assert_eq!((loops, euler), if closed { (0, 0) } else { (2, -2) });
            let expected = 2.0 * params.leg_length + PI * params.bend_radius;
            assert!((tube.truth.length() - expected).abs() < 1e-3 * expected);
            let end = tube.truth.points.last().unwrap();
            assert!((end[0] - 2.0 * params.bend_radius).abs() < 1e-9 && end[2].abs() < 1e-9);
            // Every vertex is on the wall of a leg, the half-turn or the tunnel.
            let tunnel_r = params.tunnel_ratio * params.radius;
            for p in &tube.mesh.positions {
                let p = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
                let axis = tube
                    .truth
                    .points
                    .iter()
                    .map(|q| p.distance(DVec3::from(*q)))
                    .fold(f64::INFINITY, f64::min);
                let across = DVec3::new(0.0, p.y, p.z - 0.5 * params.leg_length).length();
                let on_tunnel = (across - tunnel_r).abs() < 0.1 * params.radius;
                assert!((axis - params.radius).abs() < 0.1 * params.radius || on_tunnel, "{p}");
            }
        }
    }

    #[test]
    fn legs_too_close_or_a_tunnel_too_wide_is_an_invalid_parameter() {
        for (params, field) in [
            (HairpinParams { bend_radius: 7.0, ..HairpinParams::default() }, "bend_radius"),
            (HairpinParams { tunnel_ratio: 0.9, ..HairpinParams::default() }, "tunnel_ratio"),
        ] {
            match hairpin(&params) {
                Err(SynthError::InvalidParameter { name, .. }) => assert_eq!(name, field),
                other => panic!("{field}: {other:?}"),
            }
        }
    }
}
