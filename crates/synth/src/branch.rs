//! The axis of one branch of a tree: a straight segment or a circular arc, parametrised by arc
//! length from its start, with a constant tube radius.

use glam::DVec3;

use crate::field::TubeCurve;

/// A branch axis: `length` of arc from `start` with unit `tangent` there, bending towards the
/// unit `normal` with `curvature` (0: straight). The tube around it spans the arc lengths
/// `domain`, past `[0, length]` where an end is cut by a plane.
#[derive(Clone, Debug)]
pub(crate) struct BranchAxis {
    pub start: DVec3,
    pub tangent: DVec3,
    pub normal: DVec3,
    pub curvature: f64,
    pub length: f64,
    pub radius: f64,
    pub domain: (f64, f64),
}

impl BranchAxis {
    /// The axis over `[0, length]`; `normal` is made perpendicular to `tangent`.
    pub(crate) fn new(
        start: DVec3,
        tangent: DVec3,
        normal: DVec3,
        curvature: f64,
        length: f64,
        radius: f64,
    ) -> Self {
        let tangent = tangent.normalize();
        let normal = (normal - tangent * normal.dot(tangent)).normalize();
        Self { start, tangent, normal, curvature, length, radius, domain: (0.0, length) }
    }

    /// The point at arc length `s`.
    pub(crate) fn point(&self, s: f64) -> DVec3 {
        self.eval(s)[0]
    }

    /// The end point (at `length`), where the children start.
    pub(crate) fn end(&self) -> DVec3 {
        self.point(self.length)
    }

    /// Unit tangent and normal at arc length `s`.
    pub(crate) fn frame(&self, s: f64) -> (DVec3, DVec3) {
        let (sin, cos) = (self.curvature * s).sin_cos();
        (self.tangent * cos + self.normal * sin, self.normal * cos - self.tangent * sin)
    }

    /// Distance from `p` to the axis over the arc lengths `[lo, hi]`, exactly: the closest
    /// point of a segment by projection, of an arc by the polar angle about its centre,
    /// clamped to the arc's ends.
    pub(crate) fn distance(&self, p: DVec3, lo: f64, hi: f64) -> f64 {
        let s = if self.curvature == 0.0 {
            (p - self.start).dot(self.tangent)
        } else {
            let centre = self.start + self.normal / self.curvature;
            let q = p - centre;
            // The axis point at s is centre + (sin θ tangent - cos θ normal) / κ, θ = κ s.
            let theta = q.dot(self.tangent).atan2(-q.dot(self.normal));
            let (a, b) = (self.curvature * lo, self.curvature * hi);
            if (a..=b).contains(&theta) {
                theta / self.curvature
            } else {
                // Outside the arc: the end nearer in angle (the distance grows with it).
                let off = |x: f64| (theta - x).rem_euclid(std::f64::consts::TAU);
                let around = |x: f64| off(x).min(std::f64::consts::TAU - off(x));
                if around(a) <= around(b) {
                    lo
                } else {
                    hi
                }
            }
        };
        p.distance(self.point(s.clamp(lo, hi)))
    }
}

impl TubeCurve for BranchAxis {
    fn domain(&self) -> (f64, f64) {
        self.domain
    }

    fn eval(&self, s: f64) -> [DVec3; 3] {
        let k = self.curvature;
        if k == 0.0 {
            return [self.start + self.tangent * s, self.tangent, DVec3::ZERO];
        }
        let (sin, cos) = (k * s).sin_cos();
        // 1 - cos θ as 2 sin²(θ/2): no cancellation at gentle bends.
        let versine = 2.0 * (0.5 * k * s).sin().powi(2);
        [
            self.start + self.tangent * (sin / k) + self.normal * (versine / k),
            self.tangent * cos + self.normal * sin,
            (self.normal * cos - self.tangent * sin) * k,
        ]
    }

    fn radius(&self, _: f64) -> f64 {
        self.radius
    }

    fn radius_slope_near(&self, _: f64, _: f64) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_distance_matches_dense_sampling() {
        let axis = BranchAxis::new(DVec3::ZERO, DVec3::Z, DVec3::X, 1.0 / 30.0, 40.0, 5.0);
        let (t, n) = axis.frame(40.0);
        assert!((t.length() - 1.0).abs() < 1e-12 && t.dot(n).abs() < 1e-12);
        for p in [
            DVec3::new(3.0, 1.0, 10.0),
            DVec3::new(-20.0, 4.0, -7.0),
            DVec3::new(40.0, 0.0, 30.0),
            DVec3::new(30.0, -2.0, 0.0),
        ] {
            let brute = (0..=40_000)
                .map(|i| p.distance(axis.point(-2.0 + 44.0 * i as f64 / 40_000.0)))
                .fold(f64::INFINITY, f64::min);
            let d = axis.distance(p, -2.0, 42.0);
            assert!((d - brute).abs() < 1e-5, "{p}: {d} vs {brute}");
        }
    }

    #[test]
    fn segment_starts_at_start() {
        let j = DVec3::new(1.0, 2.0, 3.0);
        let axis = BranchAxis::new(j, DVec3::new(1.0, 1.0, 0.0), DVec3::Z, 0.0, 10.0, 1.0);
        assert_eq!(axis.point(0.0), j);
        assert!((axis.distance(DVec3::new(1.0, 2.0, 5.0), 0.0, 10.0) - 2.0).abs() < 1e-12);
    }
}
