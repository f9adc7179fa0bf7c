//! Helical tubes: a structured ring-by-ring mesh and an irregular CT-like one.

use std::f64::consts::{PI, TAU};

use glam::DVec3;
use lumen_mesh::Mesh;

use crate::clip::EndPlane;
use crate::error::check;
use crate::field::TubeCurve;
use crate::irregular::{irregular_tube, TubeSpec};
use crate::isosurface::Band;
use crate::{SynthError, Truth, Tube};

/// A tube of constant radius around the helix `r(t) = (a cos t, a sin t, b t)`,
/// `t ∈ [0, 2π · turns]`. The rise per revolution is `2π b`.
#[derive(Clone, Debug, PartialEq)]
pub struct HelixParams {
    /// Helix radius (distance of the centerline from the z axis).
    pub a: f64,
    /// Rise per radian of `t`.
    pub b: f64,
    /// Tube radius.
    pub radius: f64,
    /// Number of revolutions.
    pub turns: f64,
    /// Requested triangle count (met within a few percent).
    pub triangles: usize,
    /// Seed of the voxel grid's random rotation and offset; only [`irregular_helix`] uses it.
    pub seed: u64,
}

impl Default for HelixParams {
    fn default() -> Self {
        Self { a: 25.0, b: 12.0, radius: 5.0, turns: 2.0, triangles: 20_000, seed: 0 }
    }
}

/// The helix centerline, extended by `margin` in `t` at both ends.
struct Helix {
    a: f64,
    b: f64,
    radius: f64,
    t0: f64,
    t1: f64,
}

impl TubeCurve for Helix {
    fn domain(&self) -> (f64, f64) {
        (self.t0, self.t1)
    }

    fn eval(&self, t: f64) -> [DVec3; 3] {
        let (s, c) = t.sin_cos();
        let (a, b) = (self.a, self.b);
        [
            DVec3::new(a * c, a * s, b * t),
            DVec3::new(-a * s, a * c, b),
            DVec3::new(-a * c, -a * s, 0.0),
        ]
    }

    fn radius(&self, _: f64) -> f64 {
        self.radius
    }

    fn radius_slope_near(&self, _: f64, _: f64) -> f64 {
        0.0
    }
}

impl HelixParams {
    fn t_max(&self) -> f64 {
        TAU * self.turns
    }

    fn speed(&self) -> f64 {
        self.a.hypot(self.b)
    }

    /// Arc length of the centerline.
    pub fn length(&self) -> f64 {
        self.speed() * self.t_max()
    }

    fn validate(&self) -> Result<(), SynthError> {
        let finite_pos = |x: f64| x.is_finite() && x > 0.0;
        check(finite_pos(self.a), "a", self.a, "must be finite and > 0")?;
        check(self.b.is_finite(), "b", self.b, "must be finite")?;
        check(finite_pos(self.radius), "radius", self.radius, "must be finite and > 0")?;
        check(finite_pos(self.turns), "turns", self.turns, "must be finite and > 0")?;
        check(self.triangles >= 100, "triangles", self.triangles as f64, "must be at least 100")?;
        check(
            self.triangles <= 400_000_000,
            "triangles",
            self.triangles as f64,
            "must be at most 4e8",
        )?;
        let curvature_radius = (self.a * self.a + self.b * self.b) / self.a;
        check(
            self.radius <= 0.5 * curvature_radius,
            "radius",
            self.radius,
            "must be at most half the centerline's radius of curvature (a² + b²) / a",
        )?;
        // Parts of the (extended) centerline half a turn or more apart must stay 3 radii apart:
        // two tube walls and one radius of clearance. Their distance depends only on Δt.
        let span = self.t_max() + 2.0 * self.margin();
        let mut gap = f64::INFINITY;
        let steps = 4096;
        for i in 0..=steps {
            let dt = PI + (span - PI).max(0.0) * i as f64 / steps as f64;
            if dt > span {
                break;
            }
            let d = (2.0 * self.a * self.a * (1.0 - dt.cos()) + self.b * self.b * dt * dt).sqrt();
            gap = gap.min(d);
        }
        check(
            gap >= 3.0 * self.radius,
            "b",
            self.b,
            "the tube touches itself: parts half a turn apart must be 3 radii apart (raise |b| or a, or lower radius)",
        )
    }

    /// Parameter margin by which the curve is extended past both ends before cutting.
    fn margin(&self) -> f64 {
        2.0 * self.radius / self.speed()
    }

    fn truth(&self) -> Truth {
        // Spacing at most radius / 20 along the curve.
        let n = (self.length() / (self.radius / 20.0)).ceil() as usize + 1;
        let (a, b) = (self.a, self.b);
        Truth::from_curve(
            |t| [a * t.cos(), a * t.sin(), b * t],
            |_| self.radius,
            0.0,
            self.t_max(),
            n,
        )
    }
}

/// A structured helical tube: rings of `m` vertices in the planes normal to the curve (Frenet
/// frame), consecutive rings staggered by half a step and joined by `2m` triangles, spaced so
/// the triangles are nearly equilateral. Ring 0 is at `t = 0` and the last ring at
/// `t = 2π turns`, exactly in the end planes; ring 0 holds the lowest vertex indices.
pub fn structured_helix(params: &HelixParams) -> Result<Tube, SynthError> {
    params.validate()?;
    let (r, len, t_max) = (params.radius, params.length(), params.t_max());
    let target = params.triangles as f64;
    // 2 m (n - 1) triangles; ring spacing √3/2 of the circumferential spacing 2πr/m.
    let m = ((target * 3f64.sqrt() * PI * r / (2.0 * len)).sqrt().round() as usize).max(3);
    let n = ((target / (2 * m) as f64).round() as usize).max(1) + 1;
    let helix = Helix { a: params.a, b: params.b, radius: r, t0: 0.0, t1: t_max };
    let mut positions = Vec::with_capacity(m * n);
    for i in 0..n {
        let t = t_max * i as f64 / (n - 1) as f64;
        let [c, d1, d2] = helix.eval(t);
        let tangent = d1.normalize();
        // The helix's principal normal points at the z axis; binormal completes the frame.
        let normal = (d2 - tangent * d2.dot(tangent)).normalize();
        let binormal = tangent.cross(normal);
        for j in 0..m {
            let theta = TAU * (j as f64 + 0.5 * i as f64) / m as f64;
            let p = c + r * (theta.cos() * normal + theta.sin() * binormal);
            positions.push([p.x as f32, p.y as f32, p.z as f32]);
        }
    }
    let mut triangles = Vec::with_capacity(2 * m * (n - 1));
    for i in 0..n - 1 {
        for j in 0..m {
            let v = |ii: usize, jj: usize| (ii * m + jj % m) as u32;
            // Ring i+1 vertex j sits between ring i vertices j and j+1 (the stagger).
            triangles.push([v(i, j), v(i, j + 1), v(i + 1, j)]);
            triangles.push([v(i, j + 1), v(i + 1, j + 1), v(i + 1, j)]);
        }
    }
    Ok(Tube {
        mesh: Mesh { positions: positions.into(), triangles: triangles.into() },
        truth: params.truth(),
    })
}

/// An irregular helical tube, triangulated like a CT segmentation: the iso-surface
/// `dist(p, helix) = radius` extracted by marching tetrahedra on a voxel grid with a random
/// rotation and sub-voxel offset drawn from `params.seed`, its spacing chosen for the requested
/// triangle count. The tube is extracted around a helix extended by two radii at each end, then
/// cut exactly at the end planes (normal to the curve at `t = 0` and `t = 2π turns`).
/// Vertices lie on the exact surface to about 1e-3 of the grid spacing (a few tenths of a
/// percent of the radius at 20k triangles).
pub fn irregular_helix(params: &HelixParams) -> Result<Tube, SynthError> {
    irregular(params, [false, false])
}

/// Which ends of a [`capped_helix`] are closed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Caps {
    /// The end at `t = 2π turns` closed, the other open: a blind-ended tube.
    Blind,
    /// Both ends closed: a watertight tube.
    Closed,
}

/// An [`irregular_helix`] with one or both ends closed by hemispherical caps (the iso-surface
/// around the helix itself, not extended, so the tube ends in half a sphere of its radius
/// round each end point). The truth still runs from `t = 0` to `t = 2π turns`; a capped end's
/// tip lies one radius beyond.
pub fn capped_helix(params: &HelixParams, caps: Caps) -> Result<Tube, SynthError> {
    irregular(params, [caps == Caps::Closed, true])
}

/// The iso-surface tube with the ends `capped` ([start, end]) closed.
fn irregular(params: &HelixParams, capped: [bool; 2]) -> Result<Tube, SynthError> {
    params.validate()?;
    let (r, t_max, margin) = (params.radius, params.t_max(), params.margin());
    let (t0, t1) =
        (if capped[0] { 0.0 } else { -margin }, if capped[1] { t_max } else { t_max + margin });
    let helix = Helix { a: params.a, b: params.b, radius: r, t0, t1 };
    let samples = (helix.speed_len() / (0.5 * r)).ceil() as usize + 1;
    let gap = helix.speed_len() / (samples - 1) as f64;
    let curvature_radius = (params.a * params.a + params.b * params.b) / params.a;
    let [c0, d0, _] = helix.eval(0.0);
    let [c1, d1, _] = helix.eval(t_max);
    // Each plane acts on the extension, the cap and two radii of tube inside it.
    let planes = [
        EndPlane {
            point: c0,
            normal: d0.normalize(),
            t: 0.0,
            zone: (f64::NEG_INFINITY, margin),
            radius: r,
        },
        EndPlane {
            point: c1,
            normal: -d1.normalize(),
            t: t_max,
            zone: (t_max - margin, f64::INFINITY),
            radius: r,
        },
    ];
    let ends = planes.into_iter().zip(capped).filter(|(_, c)| !c).map(|(p, _)| p).collect();
    // A hemisphere per cap: 2π r².
    let caps = capped.iter().filter(|&&c| c).count() as f64;
    let spec = TubeSpec {
        area: TAU * r * params.length() + caps * TAU * r * r,
        triangles: params.triangles,
        seed: params.seed,
        band: Band {
            r_min: r,
            r_max: r,
            radius_slope: 0.0,
            curvature: 1.0 / curvature_radius,
            same_part_within: f64::INFINITY,
            exact_within: curvature_radius - 2.0 * gap,
        },
        samples,
        ends,
    };
    let (mesh, _h) = irregular_tube(&helix, &spec)?;
    Ok(Tube { mesh, truth: params.truth() })
}

impl Helix {
    /// Arc length of the extended curve.
    fn speed_len(&self) -> f64 {
        self.a.hypot(self.b) * (self.t1 - self.t0)
    }
}
