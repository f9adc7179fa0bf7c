//! A colon-like tube: a seeded, smooth, self-avoiding random centerline with haustral folds
//! (a periodically varying radius), meshed like a CT segmentation.

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use crate::clip::EndPlane;
use crate::error::{check, check_triangles};
use crate::field::TubeCurve;
use crate::irregular::{irregular_tube, TubeSpec};
use crate::isosurface::Band;
use crate::rng::SplitMix64;
use crate::spline::BSpline;
use crate::{SynthError, Truth, Tube};

/// A colon-like tube: radius `r(s) = radius · (1 + fold_amplitude · sin(2π s / fold_period))`
/// around a random smooth centerline of arc length `length` (s measured from its start).
#[derive(Clone, Debug, PartialEq)]
pub struct ColonParams {
    /// Requested triangle count (met within a few percent).
    pub triangles: usize,
    /// Seed of the centerline and of the voxel grid's rotation and offset.
    pub seed: u64,
    /// Arc length of the centerline, mm.
    pub length: f64,
    /// Mean tube radius `r0`, mm.
    pub radius: f64,
    /// Relative amplitude of the folds.
    pub fold_amplitude: f64,
    /// Arc length between folds, mm.
    pub fold_period: f64,
}

impl Default for ColonParams {
    fn default() -> Self {
        Self {
            triangles: 200_000,
            seed: 0,
            length: 600.0,
            radius: 15.0,
            fold_amplitude: 0.25,
            fold_period: 20.0,
        }
    }
}

/// Attempts at drawing a centerline before giving up.
const MAX_CURVES: u32 = 200;

/// Derived sizes of the centerline construction.
struct Geometry {
    r_min: f64,
    r_max: f64,
    /// Smallest radius of curvature allowed: 2 r_max.
    bend: f64,
    /// Least distance between non-neighbouring parts of the curve: 2.5 r_max plus a margin.
    clearance: f64,
    /// Parts of the curve farther apart than this in arc length are non-neighbouring: half a
    /// turn at the tightest bend (closer parts are kept apart by the curvature bound).
    neighbourhood: f64,
    /// Straight-ish extension past each end, cut off by the end planes.
    extension: f64,
    /// Control polygon step.
    step: f64,
}

impl ColonParams {
    fn validate(&self) -> Result<Geometry, SynthError> {
        let finite_pos = |x: f64| x.is_finite() && x > 0.0;
        check(finite_pos(self.radius), "radius", self.radius, "must be finite and > 0")?;
        check(
            self.fold_amplitude.is_finite() && (0.0..=0.6).contains(&self.fold_amplitude),
            "fold_amplitude",
            self.fold_amplitude,
            "must be in [0, 0.6]",
        )?;
        check(
            finite_pos(self.fold_period),
            "fold_period",
            self.fold_period,
            "must be finite and > 0",
        )?;
        check(
            self.radius_slope() <= 2.0,
            "fold_period",
            self.fold_period,
            "folds too steep: 2π radius fold_amplitude / fold_period must be at most 2",
        )?;
        let r_max = self.radius * (1.0 + self.fold_amplitude);
        check(
            self.length.is_finite() && self.length >= 6.0 * r_max,
            "length",
            self.length,
            "must be finite and at least 6 maximum radii",
        )?;
        check(
            self.length <= 1e3 * r_max,
            "length",
            self.length,
            "must be at most 1000 maximum radii",
        )?;
        check_triangles(self.triangles)?;
        let bend = 2.0 * r_max;
        Ok(Geometry {
            r_min: self.radius * (1.0 - self.fold_amplitude),
            r_max,
            bend,
            clearance: 2.6 * r_max,
            neighbourhood: PI * bend,
            extension: 2.0 * r_max,
            step: 0.5 * r_max,
        })
    }

    fn radius_slope(&self) -> f64 {
        TAU * self.radius * self.fold_amplitude / self.fold_period
    }

    /// Radius at arc length `s` from the start of the kept centerline.
    fn radius_at(&self, s: f64) -> f64 {
        self.radius * (1.0 + self.fold_amplitude * (TAU * s / self.fold_period).sin())
    }

    /// Area of the tube wall between the end planes: `∫ 2π r sqrt(1 + r'²) ds`.
    fn area(&self) -> f64 {
        let n = ((self.length / self.fold_period) * 32.0).ceil().max(64.0) as usize;
        let ds = self.length / n as f64;
        let k = TAU / self.fold_period;
        let integrand = |s: f64| {
            let slope = self.radius * self.fold_amplitude * k * (k * s).cos();
            TAU * self.radius_at(s) * (1.0 + slope * slope).sqrt()
        };
        // Simpson's rule (n even).
        let n = n + n % 2;
        let ds = ds * (self.length / (ds * n as f64));
        let sum: f64 = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * integrand(i as f64 * ds)
            })
            .sum();
        sum * ds / 3.0
    }
}

/// The colon centerline (extended past both ends) and its radius.
struct Colon<'a> {
    params: &'a ColonParams,
    spline: BSpline,
    extension: f64,
    /// The spline's parameter range the tube is built around: the whole extended curve
    /// (then cut at the end planes), or just the colon's own length (then capped).
    domain: (f64, f64),
}

impl TubeCurve for Colon<'_> {
    fn domain(&self) -> (f64, f64) {
        self.domain
    }

    fn eval(&self, t: f64) -> [DVec3; 3] {
        self.spline.eval(t)
    }

    fn radius(&self, t: f64) -> f64 {
        self.params.radius_at(self.spline.arc_length(t) - self.extension)
    }

    fn radius_slope_near(&self, t: f64, ds: f64) -> f64 {
        // |r'| = r0 A k |cos(k s)|, and |cos| changes by at most k ds within ds.
        let p = self.params;
        let k = TAU / p.fold_period;
        let s = self.spline.arc_length(t) - self.extension;
        p.radius_slope() * ((k * s).cos().abs() + k * ds).min(1.0)
    }
}

/// One random walk of control points: constant step, a turning rate that drifts randomly
/// within the curvature bound, a gentle pull back towards the origin beyond a confinement
/// radius (so the colon folds up compactly), and each new point kept clear of the earlier,
/// non-neighbouring ones (with backtracking when stuck). `None` when stuck for good.
fn random_walk(rng: &mut SplitMix64, g: &Geometry, count: usize) -> Option<Vec<DVec3>> {
    // Turning angle per step for a radius of curvature of bend / 0.7: margin for the spline.
    let max_turn = 0.7 * g.step / g.bend;
    let confine = (count as f64 * g.step * 0.2).max(3.0 * g.clearance);
    // Control points stay farther apart than the curve must, by a step (the spline cuts
    // corners by a fraction of it).
    let clear2 = (g.clearance + g.step).powi(2);
    let lag = ((g.neighbourhood / g.step).floor() as usize).saturating_sub(2).max(2);

    let unit = |rng: &mut SplitMix64| loop {
        let v = DVec3::new(rng.normal(), rng.normal(), rng.normal());
        if v.length_squared() > 1e-6 {
            return v.normalize();
        }
    };
    let mut pts = vec![DVec3::ZERO];
    let mut dirs = vec![unit(rng)];
    let mut turns = vec![DVec3::ZERO];
    let mut budget = 40 * count;
    while pts.len() < count {
        let k = pts.len() - 1;
        let (p, d, w) = (pts[k], dirs[k], turns[k]);
        let mut placed = false;
        for attempt in 0..24 {
            budget = budget.checked_sub(1)?;
            let e1 = d.any_orthonormal_vector();
            let e2 = d.cross(e1);
            let noise =
                (e1 * rng.normal() + e2 * rng.normal()) * (0.4 + 0.1 * attempt as f64) * max_turn;
            let mut nw = 0.8 * w + noise;
            let out = p.length();
            if out > confine {
                let inward = -p / out;
                let inward = inward - d * inward.dot(d);
                nw += inward * (max_turn * ((out - confine) / confine).min(1.0));
            }
            nw -= d * nw.dot(d);
            if nw.length() > max_turn {
                nw *= max_turn / nw.length();
            }
            let angle = nw.length();
            let nd = if angle > 0.0 {
                (d * angle.cos() + nw / angle * angle.sin()).normalize()
            } else {
                d
            };
            let np = p + nd * g.step;
            let clear = pts.len() <= lag
                || pts[..pts.len() - lag].iter().all(|q| q.distance_squared(np) >= clear2);
            if clear {
                pts.push(np);
                dirs.push(nd);
                turns.push(nw - nd * nw.dot(nd));
                placed = true;
                break;
            }
        }
        if !placed {
            // Stuck: step back a few points and try another way.
            let keep = pts.len().saturating_sub(6).max(1);
            pts.truncate(keep);
            dirs.truncate(keep);
            turns.truncate(keep);
        }
    }
    Some(pts)
}

/// Whether the spline keeps its curvature bound and its clearance: samples farther apart
/// than the neighbourhood in arc length must be more than 2.5 r_max (plus a 0.05 r_max
/// margin) apart.
fn acceptable(spline: &BSpline, g: &Geometry, u_end: f64) -> bool {
    let n = (u_end * 16.0).ceil() as usize;
    if (0..=n).any(|i| spline.curvature(u_end * i as f64 / n as f64) * g.bend > 1.0) {
        return false;
    }
    let spacing = 0.25 * g.r_min;
    let m = (spline.arc_length(u_end) / spacing).ceil() as usize;
    let samples: Vec<(f64, DVec3)> = (0..=m)
        .map(|i| {
            let s = spline.arc_length(u_end) * i as f64 / m as f64;
            (s, spline.eval(spline.param_at(s))[0])
        })
        .collect();
    let need = (2.55 * g.r_max).powi(2);
    samples.iter().enumerate().all(|(i, &(si, pi))| {
        samples[i + 1..]
            .iter()
            .all(|&(sj, pj)| sj - si <= g.neighbourhood || pi.distance_squared(pj) > need)
    })
}

/// The seeded centerline spline and the parameter where its extended part ends.
fn centerline(params: &ColonParams, g: &Geometry) -> Result<(BSpline, f64), SynthError> {
    let total = params.length + 2.0 * g.extension;
    let count = (total / g.step).ceil() as usize + 8;
    let mut rng = SplitMix64::new(params.seed);
    for _ in 0..MAX_CURVES {
        let Some(control) = random_walk(&mut rng, g, count) else { continue };
        let spline = BSpline::new(control);
        if spline.length() < total {
            continue;
        }
        let u_end = spline.param_at(total);
        if acceptable(&spline, g, u_end) {
            return Ok((spline, u_end));
        }
    }
    Err(SynthError::CurveNotFound { seed: params.seed, attempts: MAX_CURVES })
}

/// A colon-like tube meshed like a CT segmentation.
///
/// The centerline is a uniform cubic B-spline through a seeded random walk whose direction
/// turns smoothly: its radius of curvature is at least `2 r_max` and parts of it more than
/// `π · 2 r_max` apart in arc length stay more than `2.55 r_max` apart (the tube walls at
/// least `0.55 r_max` apart), where `r_max = radius · (1 + fold_amplitude)`. The wall is the
/// iso-surface `dist(p, curve) = r(s)` at the closest curve point, extracted by marching
/// tetrahedra on a randomly rotated voxel grid in a narrow band around the wall (memory grows
/// with the triangle count, not the bounding box), around a centerline extended by `2 r_max`
/// at each end, then cut exactly at the end planes normal to the centerline at `s = 0` and
/// `s = length`, where the boundary loops are circles of radius `radius`.
///
/// The same parameters (seed included) give the identical mesh.
pub fn colon(params: &ColonParams) -> Result<Tube, SynthError> {
    colon_tube(params, false)
}

/// A [`colon`] closed at both ends by hemispherical caps (the iso-surface round the
/// centerline's own length, not extended), as the marching cubes of a segmentation mask
/// gives it: watertight. The truth runs from `s = 0` to `s = length`; each cap's tip lies a
/// radius beyond.
pub fn closed_colon(params: &ColonParams) -> Result<Tube, SynthError> {
    colon_tube(params, true)
}

fn colon_tube(params: &ColonParams, closed: bool) -> Result<Tube, SynthError> {
    let g = params.validate()?;
    let (spline, u_end) = centerline(params, &g)?;
    let ext = g.extension;
    let (u_a, u_b) = (spline.param_at(ext), spline.param_at(ext + params.length));
    let domain = if closed { (u_a, u_b) } else { (0.0, u_end) };
    let curve = Colon { params, spline, extension: ext, domain };
    let spline = &curve.spline;

    let samples = (spline.max_speed() * u_end / (0.5 * g.r_min)).ceil() as usize + 1;
    let gap = spline.max_speed() * u_end / (samples - 1) as f64;
    let [c0, d0, _] = spline.eval(u_a);
    let [c1, d1, _] = spline.eval(u_b);
    let (r_a, r_b) = (params.radius_at(0.0), params.radius_at(params.length));
    let caps = if closed { TAU * (r_a * r_a + r_b * r_b) } else { 0.0 };
    let spec = TubeSpec {
        area: params.area() + caps,
        triangles: params.triangles,
        seed: params.seed,
        band: Band {
            r_min: g.r_min,
            r_max: g.r_max,
            radius_slope: params.radius_slope(),
            curvature: 1.0 / g.bend,
            same_part_within: (0.5 * 2.55 * g.r_max - g.r_max) / 2.0,
            exact_within: g.bend - 2.0 * gap,
        },
        samples,
        ends: vec![
            EndPlane {
                point: c0,
                normal: d0.normalize(),
                t: u_a,
                zone: (f64::NEG_INFINITY, spline.param_at(ext + 2.0 * g.r_max)),
                radius: params.radius_at(0.0),
            },
            EndPlane {
                point: c1,
                normal: -d1.normalize(),
                t: u_b,
                zone: (spline.param_at(ext + params.length - 2.0 * g.r_max), f64::INFINITY),
                radius: params.radius_at(params.length),
            },
        ]
        .into_iter()
        .filter(|_| !closed)
        .collect(),
    };
    let (mesh, _h) = irregular_tube(&curve, &spec)?;

    // Truth points evenly spaced in arc length, at most r_min / 20 apart.
    let n = (params.length / (g.r_min / 20.0)).ceil() as usize + 1;
    let (points, radii) = (0..n)
        .map(|i| {
            let s = params.length * i as f64 / (n - 1) as f64;
            let p = spline.eval(spline.param_at(ext + s))[0];
            ([p.x, p.y, p.z], params.radius_at(s))
        })
        .unzip();
    Ok(Tube { mesh, truth: Truth::from_points(points, radii) })
}
