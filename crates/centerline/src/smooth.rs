//! Smoothing a polyline by local least-squares quadratics in arc length.

use glam::DVec3;

/// Each inner point replaced by the value at its arc length of a weighted least-squares
/// quadratic through the inner points within `width` local radii of it (weights
/// 1 - (σ / h)², and with `by_slope` less where the radius changes fast along the line).
/// The two end points, the boundary loops' centroids, stay as they are.
///
/// A quadratic follows a bend to second order, so on a smooth curve this removes scatter
/// without pulling the points inwards, as a moving average would; where the window would
/// span more than `MAX_TURN` of bend it is narrowed, since there the quadratic itself starts
/// to cut the corner.
pub(crate) fn smooth(line: &[DVec3], radii: &[f64], width: f64, by_slope: bool) -> Vec<DVec3> {
    smooth_tilted(line, radii, width, by_slope, None)
}

/// [`smooth`], where each inner point `j` is a cut's centroid that a tilt of its plane
/// shifts: `c_j = x(s_j) + d_j (t_j - x'(s_j))` for the line `x` through the sections'
/// centres, the cut's normal `t_j` and its tilt sensitivity `d_j` (`tilt`: the `d_j` and
/// `t_j`); the quadratic `x` is fitted to that model. With every `d_j` zero it is [`smooth`].
pub(crate) fn smooth_tilted(
    line: &[DVec3],
    radii: &[f64],
    width: f64,
    by_slope: bool,
    tilt: Option<(&[f64], &[DVec3])>,
) -> Vec<DVec3> {
    let n = line.len();
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + line[i].distance(line[i - 1]);
    }
    // A cut through a wall that slopes along the axis (a fold's flank) shifts sideways by
    // about its tilt times the slope, so such points can count for less. (Not for the
    // tangents: there the few points left on a real colon's irregular folds tilt the cuts.)
    let slope_weight: Vec<f64> = (0..n)
        .map(|j| {
            if !by_slope || j == 0 || j + 1 == n {
                return 1.0;
            }
            let slope =
                (radii[j + 1] - radii[j - 1]) / (s[j + 1] - s[j - 1]).max(f64::MIN_POSITIVE);
            1.0 / (1.0 + (slope / SLOPE_SCALE).powi(2))
        })
        .collect();
    let fit = |i: usize, h: f64| -> Option<[DVec3; 3]> {
        let (mut m, mut rhs, mut count) = ([[0.0f64; 3]; 3], [DVec3::ZERO; 3], 0);
        for j in window(&s, i, h) {
            let sigma = (s[j] - s[i]) / h;
            if sigma.abs() > 1.0 {
                continue;
            }
            count += 1;
            let w = (1.0 - sigma * sigma) * slope_weight[j];
            let (d, shift) = match tilt {
                Some((d, t)) => (d[j] / h, t[j] * d[j]),
                None => (0.0, DVec3::ZERO),
            };
            let basis = [1.0, sigma - d, sigma * sigma - 2.0 * d * sigma];
            let target = line[j] - shift;
            for r in 0..3 {
                for c in 0..3 {
                    m[r][c] += w * basis[r] * basis[c];
                }
                rhs[r] += w * basis[r] * target;
            }
        }
        // Too few neighbours to pin a quadratic down.
        let d = det3(m);
        if count < 6 || d.abs() < 1e-12 * m[0][0].powi(3) {
            return None;
        }
        // Cramer's rule, coefficient by coefficient.
        Some([0, 1, 2].map(|col| {
            let coord = |k: usize| {
                let mut mk = m;
                for r in 0..3 {
                    mk[r][col] = rhs[r][k];
                }
                det3(mk) / d
            };
            DVec3::new(coord(0), coord(1), coord(2))
        }))
    };
    (0..n)
        .map(|i| {
            if i == 0 || i == n - 1 {
                return line[i];
            }
            let h = width * radii[i];
            let Some(c) = fit(i, h) else { return line[i] };
            // On a bend tighter than the window the quadratic starts to cut the corner:
            // narrow the window to a fixed angle of the bend.
            let speed = c[1].length().max(f64::MIN_POSITIVE);
            let curvature = 2.0 * c[2].reject_from(c[1]).length() / (speed * speed);
            let c = if curvature * h > MAX_TURN { fit(i, MAX_TURN / curvature) } else { Some(c) };
            // A fit pulled far off by an outlier is no smoothing: keep the point.
            match c {
                Some(c) if c[0].distance(line[i]) <= MAX_SHIFT * radii[i] => c[0],
                _ => line[i],
            }
        })
        .collect()
}

/// Wall slope (radius change per unit length) at which a point's weight is halved: chosen on
/// the lumen-synth colon, whose folds slope by up to 1.2.
const SLOPE_SCALE: f64 = 0.3;
/// Largest angle (radians) of bend a smoothing window may span.
const MAX_TURN: f64 = 0.4;
/// Largest move of a point by smoothing, in local radii.
const MAX_SHIFT: f64 = 0.25;

/// The inner points (`1..n - 1` of the `n` arc lengths `s`) that may lie within `h` of point
/// `i`, where |s_j - s_i| / h <= 1: with the arc lengths finite and `h` positive the offsets
/// ascend along the line, so those are a run of it, found by bisection rather than by a pass
/// over the whole line for each point (a long line has thousands); else all of them.
fn window(s: &[f64], i: usize, h: f64) -> std::ops::Range<usize> {
    let n = s.len();
    if !(h > 0.0 && s[n - 1].is_finite()) {
        return 1..n - 1;
    }
    let sigma = |x: f64| (x - s[i]) / h;
    let first = 1 + s[1..n - 1].partition_point(|&x| sigma(x) < -1.0);
    first..first + s[first..n - 1].partition_point(|&x| sigma(x) <= 1.0)
}

fn det3(m: [[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn takes_in_the_shift_that_tilted_cuts_give_on_a_sloping_wall() {
        // A straight axis along x through folds (the sensitivity -r r' alternating every 1.3
        // radii), every cut made 0.02 rad off it: each centroid moved by d times the tilt.
        let n = 81;
        let truth: Vec<DVec3> = (0..n).map(|i| DVec3::new(i as f64 * 0.25, 0.0, 0.0)).collect();
        let radii = vec![1.0; n];
        let inner = |i: usize| i > 0 && i + 1 < n;
        let d: Vec<f64> =
            (0..n)
                .map(|i| {
                    if inner(i) {
                        (i as f64 * 0.25 * std::f64::consts::TAU / 1.3).sin()
                    } else {
                        0.0
                    }
                })
                .collect();
        let cut_normal = DVec3::new(1.0, 0.02, 0.0).normalize();
        let normals: Vec<DVec3> =
            (0..n).map(|i| if inner(i) { cut_normal } else { DVec3::ZERO }).collect();
        let centroids: Vec<DVec3> =
            (0..n).map(|i| truth[i] + (normals[i] - DVec3::X) * d[i]).collect();
        let error = |line: &[DVec3]| (8..n - 8).map(|i| line[i].y.abs()).fold(0.0, f64::max);
        let plain = smooth(&centroids, &radii, 2.0, false);
        let tilted = smooth_tilted(&centroids, &radii, 2.0, false, Some((&d, &normals)));
        assert!(error(&plain) > 5e-4, "the plain fit keeps part of the shift: {}", error(&plain));
        assert!(error(&tilted) < 1e-4, "{}", error(&tilted));
    }

    #[test]
    fn the_window_holds_exactly_the_points_within_its_width() {
        // Arc lengths with repeats (points that coincide), widths down to none.
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let n = 3 + (next() * 60.0) as usize;
            let mut s = vec![0.0];
            for _ in 1..n {
                let step = if next() < 0.2 { 0.0 } else { next() };
                s.push(s.last().unwrap() + step);
            }
            for i in 1..n - 1 {
                // Also widths that put a neighbour exactly on the window's edge.
                let edges = [s[i] - s[i - 1], s[i + 1] - s[i]];
                for h in [0.0, 1e-300, next() * 0.3, next() * 3.0, 100.0, edges[0], edges[1]] {
                    // As the fit counts them: a NaN offset (no width, a repeated point) too.
                    let inside = |j: usize| {
                        let sigma = (s[j] - s[i]) / h;
                        sigma.abs() <= 1.0 || sigma.is_nan()
                    };
                    let all: Vec<usize> = (1..n - 1).filter(|&j| inside(j)).collect();
                    let found: Vec<usize> = window(&s, i, h).filter(|&j| inside(j)).collect();
                    assert_eq!(found, all, "i {i}, h {h}, s {s:?}");
                    if h > 0.0 {
                        assert!(window(&s, i, h).all(inside), "a point outside, i {i}, h {h}");
                    }
                }
            }
        }
    }

    #[test]
    fn keeps_a_parabola_and_its_ends_and_removes_alternating_scatter() {
        let truth: Vec<DVec3> =
            (0..41).map(|i| DVec3::new(i as f64 * 0.25, 0.002 * (i as f64).powi(2), 0.0)).collect();
        let radii = vec![1.0; truth.len()];
        // Exact on a quadratic (arc length is close to x here; the check allows for that).
        let same = smooth(&truth, &radii, 2.0, false);
        for (a, b) in truth.iter().zip(&same) {
            assert!(a.distance(*b) < 5e-3, "{a} -> {b}");
        }
        let noisy: Vec<DVec3> = truth
            .iter()
            .enumerate()
            .map(|(i, p)| *p + DVec3::Z * if i % 2 == 0 { 0.05 } else { -0.05 })
            .collect();
        let smoothed = smooth(&noisy, &radii, 2.0, false);
        assert_eq!(smoothed[0], noisy[0]);
        assert_eq!(smoothed[40], noisy[40]);
        for (i, p) in smoothed.iter().enumerate().take(33).skip(8) {
            assert!(p.z.abs() < 0.01, "point {i}: {}", p.z);
        }
    }
}
