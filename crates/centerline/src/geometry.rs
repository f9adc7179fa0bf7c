//! A centerline's shape, as vmtkcenterlinegeometry reports it: curvature and torsion per
//! point, length and tortuosity per branch.

use glam::DVec3;

use crate::centerline::Centerline;

/// Bend (radians over the sampling step) below which a line counts as straight.
const STRAIGHT: f64 = 0.01;

/// Curvature and torsion at each point of a centerline (1 / length units).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointGeometry {
    /// Curvature κ = |r' × r''| / |r'|³.
    pub curvature: Vec<f64>,
    /// Torsion τ = (r' × r'') · r''' / |r' × r''|² (0 where the line is straight).
    pub torsion: Vec<f64>,
}

/// One branch's shape.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BranchGeometry {
    /// Length along the polyline.
    pub length: f64,
    /// Length over the distance between the ends, less one (VMTK's definition: 0 for a
    /// straight branch).
    pub tortuosity: f64,
    /// Mean curvature, weighted by length.
    pub mean_curvature: f64,
}

impl Centerline {
    /// Curvature and torsion at every point, from derivatives by finite differences of the
    /// polyline resampled at the local inscribed radius either side (at least the mean point
    /// spacing): the points' own spacing is too short for second and third differences
    /// of a smoothed line, and a radius is the scale a tube's axis can bend on.
    pub fn point_geometry(&self) -> PointGeometry {
        let n = self.len();
        let total = self.length();
        if n < 3 || total <= 0.0 {
            return PointGeometry { curvature: vec![0.0; n], torsion: vec![0.0; n] };
        }
        let spacing = total / (n - 1) as f64;
        let at = |s: f64| -> DVec3 {
            let s = s.clamp(0.0, total);
            let i = self.arc_length.partition_point(|&x| x < s).clamp(1, n - 1);
            let (s0, s1) = (self.arc_length[i - 1], self.arc_length[i]);
            let w = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
            DVec3::from(self.points[i - 1]).lerp(DVec3::from(self.points[i]), w)
        };
        let (mut curvature, mut torsion) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            let s = self.arc_length[i];
            let h = self.radii[i].max(spacing);
            let [m2, m1, p0, p1, p2] = [-2.0, -1.0, 0.0, 1.0, 2.0].map(|k| at(s + k * h));
            let d1 = (p1 - m1) / (2.0 * h);
            let d2 = (p1 - 2.0 * p0 + m1) / (h * h);
            let d3 = (p2 - 2.0 * p1 + 2.0 * m1 - m2) / (2.0 * h * h * h);
            let cross = d1.cross(d2);
            let speed = d1.length();
            let k = if speed > 0.0 { cross.length() / speed.powi(3) } else { 0.0 };
            // Torsion is undefined on a straight line and noise on a nearly straight one: under
            // `STRAIGHT` radians of bend over h it is taken as none.
            let t = if k * h > STRAIGHT { cross.dot(d3) / cross.length_squared() } else { 0.0 };
            curvature.push(if k.is_finite() { k } else { 0.0 });
            torsion.push(if t.is_finite() { t } else { 0.0 });
        }
        PointGeometry { curvature, torsion }
    }

    /// Length, tortuosity and mean curvature.
    pub fn branch_geometry(&self) -> BranchGeometry {
        let length = self.length();
        let chord = match (self.points.first(), self.points.last()) {
            (Some(&a), Some(&b)) => DVec3::from(a).distance(DVec3::from(b)),
            _ => 0.0,
        };
        let tortuosity = if chord > 0.0 { length / chord - 1.0 } else { 0.0 };
        let curvature = self.point_geometry().curvature;
        let mut weighted = 0.0;
        for i in 1..self.len() {
            let ds = self.arc_length[i] - self.arc_length[i - 1];
            weighted += 0.5 * (curvature[i - 1] + curvature[i]) * ds;
        }
        let mean_curvature = if length > 0.0 { weighted / length } else { 0.0 };
        BranchGeometry { length, tortuosity, mean_curvature }
    }
}

#[cfg(test)]
mod tests {
    use crate::centerline::{Centerline, Method};

    #[test]
    fn a_helix_has_its_curvature_and_torsion() {
        // r(t) = (a cos t, a sin t, b t): κ = a / (a² + b²), τ = b / (a² + b²).
        let (a, b) = (25.0f64, 12.0f64);
        let points: Vec<[f64; 3]> = (0..=800)
            .map(|i| {
                let t = i as f64 * 4.0 * std::f64::consts::PI / 800.0;
                [a * t.cos(), a * t.sin(), b * t]
            })
            .collect();
        let cl = Centerline::new(points, vec![5.0; 801], Method::Planar);
        let g = cl.point_geometry();
        let (kappa, tau) = (a / (a * a + b * b), b / (a * a + b * b));
        for i in 100..700 {
            assert!((g.curvature[i] / kappa - 1.0).abs() < 0.01, "{i}: {}", g.curvature[i]);
            assert!((g.torsion[i] / tau - 1.0).abs() < 0.01, "{i}: {}", g.torsion[i]);
        }
        let bg = cl.branch_geometry();
        assert!((bg.mean_curvature / kappa - 1.0).abs() < 0.02);
        // Two turns: length 4π √(a² + b²), end to end 4π b.
        let expected = (a * a + b * b).sqrt() / b - 1.0;
        assert!((bg.tortuosity / expected - 1.0).abs() < 1e-3, "{}", bg.tortuosity);
    }

    #[test]
    fn a_straight_line_is_not_bent() {
        let points: Vec<[f64; 3]> = (0..50).map(|i| [i as f64, 2.0 * i as f64, 0.0]).collect();
        let cl = Centerline::new(points, vec![1.0; 50], Method::Planar);
        let g = cl.point_geometry();
        assert!(g.curvature.iter().all(|&k| k.abs() < 1e-9));
        assert!(g.torsion.iter().all(|&t| t == 0.0));
        assert!(cl.branch_geometry().tortuosity.abs() < 1e-12);
    }
}
