//! The implicit tube around a smooth curve: closest-point queries and the signed field
//! `f(p) = |p - c(t*)| - radius(t*)`, where `t*` is the parameter of the closest curve point.

use glam::DVec3;

/// A smooth (C²) parametric curve with a radius along it, the centre of a tube.
pub(crate) trait TubeCurve: Sync {
    /// The parameter interval the curve is defined on.
    fn domain(&self) -> (f64, f64);
    /// Point, first and second derivative at `t`.
    fn eval(&self, t: f64) -> [DVec3; 3];
    /// Tube radius at `t`.
    fn radius(&self, t: f64) -> f64;
    /// A bound on `|d radius / d arc length|` within arc length `ds` of the point at `t`.
    fn radius_slope_near(&self, t: f64, ds: f64) -> f64;
}

/// The closest curve point to a query point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Closest {
    /// Its parameter.
    pub t: f64,
    /// Distance from the query point.
    pub dist: f64,
}

/// A curve with samples evenly spaced in parameter, which seed the closest-point search.
///
/// Every query takes a candidate subset of the samples that must contain the nearest one
/// ([`CurveField::candidates`]); then the result depends only on the query point, so the same
/// grid vertex evaluated from two blocks gets bit-identical values (the surface stays watertight).
pub(crate) struct CurveField<'a, C: TubeCurve> {
    pub curve: &'a C,
    ts: Vec<f64>,
    pts: Vec<DVec3>,
    /// Curve derivative at each sample, so bracketing costs no curve evaluation.
    tangents: Vec<DVec3>,
}

impl<'a, C: TubeCurve> CurveField<'a, C> {
    /// Samples the curve at `n >= 2` evenly spaced parameters. Consecutive samples must be
    /// closer than the smallest tube radius, so a bracket of two sample intervals around the
    /// nearest sample contains the closest point.
    pub(crate) fn new(curve: &'a C, n: usize) -> Self {
        let (t0, t1) = curve.domain();
        let n = n.max(2);
        let ts: Vec<f64> = (0..n)
            .map(|i| if i + 1 == n { t1 } else { t0 + (t1 - t0) * i as f64 / (n - 1) as f64 })
            .collect();
        let (pts, tangents) = ts
            .iter()
            .map(|&t| {
                let [c, d1, _] = curve.eval(t);
                (c, d1)
            })
            .unzip();
        Self { curve, ts, pts, tangents }
    }

    /// The sample points.
    pub(crate) fn samples(&self) -> &[DVec3] {
        &self.pts
    }

    /// The largest distance between consecutive samples.
    pub(crate) fn gap(&self) -> f64 {
        self.pts.windows(2).map(|w| w[0].distance(w[1])).fold(0.0, f64::max)
    }

    /// Indices (ascending) of every sample that can be the nearest one to some point within
    /// `reach` of `center`: those within `nearest + 2 reach` of `center`. Returns `nearest`,
    /// the distance from `center` to its nearest sample.
    pub(crate) fn candidates(&self, center: DVec3, reach: f64, out: &mut Vec<u32>) -> f64 {
        out.clear();
        let nearest =
            self.pts.iter().map(|q| q.distance_squared(center)).fold(f64::INFINITY, f64::min);
        let nearest = nearest.sqrt();
        let limit = nearest + 2.0 * reach;
        let limit2 = limit * limit * (1.0 + 1e-9) + 1e-12;
        out.extend(
            self.pts
                .iter()
                .enumerate()
                .filter(|(_, q)| q.distance_squared(center) <= limit2)
                .map(|(i, _)| i as u32),
        );
        nearest
    }

    /// The closest curve point to `p`; `cands` from [`Self::candidates`] must include `p`'s
    /// nearest sample. Every local minimum of the sample distances (within runs of consecutive
    /// candidates) seeds a bracketed Newton search, so a point between two nearby parts of the
    /// curve finds the right one. Exact (to rounding) for points closer to the curve than
    /// about its radius of curvature minus two sample gaps; farther away the distance may be
    /// over-estimated by up to half a sample gap.
    pub(crate) fn closest(&self, p: DVec3, cands: &[u32]) -> Closest {
        // Squared sample distances, computed once (candidate lists are short).
        let mut small = [0.0f64; 64];
        let mut large = Vec::new();
        let d2: &mut [f64] = if cands.len() <= small.len() {
            &mut small[..cands.len()]
        } else {
            large.resize(cands.len(), 0.0);
            &mut large
        };
        for (d, &i) in d2.iter_mut().zip(cands) {
            *d = self.pts[i as usize].distance_squared(p);
        }
        let mut best = Closest { t: f64::NAN, dist: f64::INFINITY };
        let n = cands.len();
        for j in 0..n {
            let i = cands[j];
            // A local minimum of the sequence (neighbours outside the candidate set count as
            // larger: the nearest sample is a minimum either way).
            let left = j > 0 && cands[j - 1] + 1 == i && d2[j - 1] < d2[j];
            let right = j + 1 < n && cands[j + 1] == i + 1 && d2[j + 1] <= d2[j];
            if left || right {
                continue;
            }
            let c = self.closest_near(p, i as usize);
            if c.dist < best.dist {
                best = c;
            }
        }
        best
    }

    /// The closest point in the basin of sample `k`.
    fn closest_near(&self, p: DVec3, k: usize) -> Closest {
        let last = self.ts.len() - 1;
        // phi(t) = |c(t) - p|² / 2; its derivative g is zero at the closest point.
        let g = |s: usize| (self.pts[s] - p).dot(self.tangents[s]);
        let (mut lo, mut hi) = (k.saturating_sub(1), (k + 1).min(last));
        let (mut g_lo, mut g_hi) = (g(lo), g(hi));
        // The neighbours of a sample minimum almost always bracket the minimum; step outwards
        // when they do not.
        for _ in 0..4 {
            if g_lo > 0.0 && lo > 0 {
                lo -= 1;
                g_lo = g(lo);
            } else if g_hi < 0.0 && hi < last {
                hi += 1;
                g_hi = g(hi);
            } else {
                break;
            }
        }
        let mut out = if g_lo >= 0.0 {
            Closest { t: self.ts[lo], dist: self.pts[lo].distance(p) }
        } else if g_hi <= 0.0 {
            Closest { t: self.ts[hi], dist: self.pts[hi].distance(p) }
        } else {
            // Narrow to one sample interval, then start at the secant root of g.
            let (mut a, mut b) = (lo, hi);
            if lo < k && k < hi {
                let g_k = g(k);
                if g_k < 0.0 {
                    (a, g_lo) = (k, g_k);
                } else {
                    (b, g_hi) = (k, g_k);
                }
            }
            let (ta, tb) = (self.ts[a], self.ts[b]);
            self.newton(p, ta, tb, ta + (tb - ta) * g_lo / (g_lo - g_hi))
        };
        // Guard against a stationary point that is not the minimum (possible only far from the
        // curve, outside the band that matters).
        for s in [lo, k, hi] {
            let d = self.pts[s].distance(p);
            if d < out.dist {
                out = Closest { t: self.ts[s], dist: d };
            }
        }
        out
    }

    /// Safeguarded Newton on phi'(t) = 0 in `[lo, hi]`, where phi' < 0 at lo and > 0 at hi.
    /// Returns the last evaluated point, within the tolerance of the root.
    fn newton(&self, p: DVec3, mut lo: f64, mut hi: f64, start: f64) -> Closest {
        let tol = 1e-13 * (1.0 + lo.abs().max(hi.abs()));
        let mut t = start.clamp(lo, hi);
        let mut out = Closest { t, dist: f64::INFINITY };
        for _ in 0..60 {
            let [c, d1, d2] = self.curve.eval(t);
            let e = c - p;
            out = Closest { t, dist: e.length() };
            let g = e.dot(d1);
            if g == 0.0 {
                break;
            }
            if g < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let hess = d1.length_squared() + e.dot(d2);
            let newton = if hess > 0.0 { t - g / hess } else { f64::NAN };
            // Bisect whenever Newton leaves the bracket, so convergence is guaranteed.
            let next = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if (next - t).abs() <= tol || hi - lo <= tol {
                break;
            }
            t = next;
        }
        out
    }

    /// Field value `dist - radius` at `p` and the closest parameter.
    pub(crate) fn value(&self, p: DVec3, cands: &[u32]) -> (f64, f64) {
        let c = self.closest(p, cands);
        (c.dist - self.curve.radius(c.t), c.t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle of radius 10 in the xy plane, t in radians.
    struct Circle;
    impl TubeCurve for Circle {
        fn domain(&self) -> (f64, f64) {
            (0.0, 5.0)
        }
        fn eval(&self, t: f64) -> [DVec3; 3] {
            let (s, c) = t.sin_cos();
            [
                DVec3::new(10.0 * c, 10.0 * s, 0.0),
                DVec3::new(-10.0 * s, 10.0 * c, 0.0),
                DVec3::new(-10.0 * c, -10.0 * s, 0.0),
            ]
        }
        fn radius(&self, _: f64) -> f64 {
            2.0
        }
        fn radius_slope_near(&self, _: f64, _: f64) -> f64 {
            0.0
        }
    }

    #[test]
    fn closest_on_circle_is_radial() {
        let field = CurveField::new(&Circle, 40);
        let mut cands = Vec::new();
        for &(r, phi, z) in
            &[(8.5, 1.0, 0.3), (11.9, 2.2, -1.0), (10.0, 4.9, 1.7), (9.0, 0.01, 0.0)]
        {
            let p = DVec3::new(r * f64::cos(phi), r * f64::sin(phi), z);
            field.candidates(p, 0.0, &mut cands);
            let c = field.closest(p, &cands);
            assert!((c.t - phi).abs() < 1e-10, "{} vs {phi}", c.t);
            let expect = ((r - 10.0f64).powi(2) + z * z).sqrt();
            assert!((c.dist - expect).abs() < 1e-10);
        }
        // Beyond the end, the closest point is the end point.
        let p = DVec3::new(10.0 * f64::cos(5.5), 10.0 * f64::sin(5.5), 0.0);
        field.candidates(p, 0.0, &mut cands);
        assert_eq!(field.closest(p, &cands).t, 5.0);
    }
}
