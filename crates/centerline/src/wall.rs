//! The smooth wall through a cut's points: where a coarse mesh's chords do not reach.

use glam::DVec3;

use crate::plane_cut::{next, Plane};

/// The section through a cut's `points` as the tube's smooth wall bounds it, seen in polar
/// coordinates about the plane's origin, a point near the axis; `distances` are the points'
/// distances from the axis as [`cut_polygon_listed`](crate::plane_cut::cut_polygon_listed)
/// finds them.
///
/// A cut point lies on an edge, a chord of the wall, and so inside it; the chord's two
/// vertices lie on the wall. So each point's distance from the axis is interpolated between
/// its vertices' distances, and between points the distance is taken as linear in the
/// angle, which a circle about the origin is and the polygon's own chords again are not.
/// The axis bends: a vertex a distance s off the plane is measured from the axis point
/// s²/2 · b aside (b its curvature vector, given to the walk), without which the outer
/// wall's vertices would all seem further out on a bend. On the coarsest lumen-synth
/// helices this takes the error from 0.8% to 0.05% of the radius.
///
/// Returns the area centroid and area, and moves `points` onto the wall; `None` (and
/// `points` left as they are) when the section is not star-shaped about the origin, or comes
/// out far from the chords' (`chord_area`): on a tube the wall adds the chords' segments,
/// a few percent, so less area, more than 1.5 times it or a centroid outside the moved
/// points' bounding box means a bend estimate gone wrong.
pub(crate) fn wall_section(
    plane: &Plane,
    points: &mut [DVec3],
    distances: &[f64],
    chord_area: f64,
) -> Option<(DVec3, f64)> {
    let (n, centre) = (plane.normal, plane.origin);
    // Each point as its unit direction from `centre` in the plane and its wall distance.
    let polar: Vec<(DVec3, f64)> = points
        .iter()
        .zip(distances)
        .map(|(&p, &rho)| ((p - centre).normalize_or_zero(), rho))
        .collect();
    if polar.len() < 3 {
        return None;
    }
    // Where the plane grazes a face the cut can zigzag, stepping back by a little: those
    // points are left out, and stay on their chords.
    let (moved, (area, moment)) = match integrate(&polar, n) {
        Some(integral) => (None, integral),
        None => {
            let kept = monotone(&polar, n)?;
            let subset: Vec<(DVec3, f64)> = kept.iter().map(|&i| polar[i]).collect();
            let mut moved = vec![false; points.len()];
            kept.iter().for_each(|&i| moved[i] = true);
            (Some(moved), integrate(&subset, n)?)
        }
    };
    let (centroid, area) = (centre + moment / area, area.abs());
    let is_moved = |i: usize| moved.as_ref().is_none_or(|m| m[i]);
    let position =
        |i: usize| if is_moved(i) { centre + polar[i].0 * polar[i].1 } else { points[i] };
    let lo = (0..points.len()).map(position).fold(DVec3::INFINITY, DVec3::min);
    let hi = (0..points.len()).map(position).fold(DVec3::NEG_INFINITY, DVec3::max);
    let plausible = area >= chord_area
        && area <= 1.5 * chord_area
        && centroid.cmpge(lo).all()
        && centroid.cmple(hi).all();
    if !plausible {
        return None;
    }
    for (i, p) in points.iter_mut().enumerate().filter(|(i, _)| is_moved(*i)) {
        *p = centre + polar[i].0 * polar[i].1;
    }
    Some((centroid, area))
}

/// Area and moment about the centre of the curve through `polar` (unit direction, distance)
/// with the distance linear in the angle: A = ½∫ρ² dθ and moment = ⅓∫ρ³ u(θ) dθ, by
/// Simpson's rule on each step from one point's direction to the next (its middle direction
/// the bisector of its ends'). `None` unless the steps turn once around, always the same way.
fn integrate(polar: &[(DVec3, f64)], n: DVec3) -> Option<(f64, DVec3)> {
    use std::f64::consts::TAU;
    let (mut area, mut moment, mut total, mut turns) = (0.0, DVec3::ZERO, 0.0, [false; 2]);
    for (i, &(u0, r0)) in polar.iter().enumerate() {
        let (u1, r1) = polar[next(i, polar.len())];
        let d = angle(u0.cross(u1).dot(n), u0.dot(u1));
        total += d;
        if d != 0.0 {
            turns[(d > 0.0) as usize] = true;
        }
        let (um, rm) = ((u0 + u1).normalize_or_zero(), 0.5 * (r0 + r1));
        let k = d / 6.0;
        area += k * 0.5 * (r0 * r0 + 4.0 * rm * rm + r1 * r1);
        moment += (u0 * r0.powi(3) + um * (4.0 * rm.powi(3)) + u1 * r1.powi(3)) * (k / 3.0);
    }
    let once_around = turns[0] != turns[1] && (total.abs() - TAU).abs() <= 1e-6;
    let sum_sq: f64 = polar.iter().map(|&(_, r)| r * r).sum();
    (once_around && area.abs() > f64::EPSILON * sum_sq).then_some((area, moment))
}

/// The indices of the points that keep turning the way the whole cut turns, skipping those
/// that step back; `None` if fewer than three are left.
fn monotone(polar: &[(DVec3, f64)], n: DVec3) -> Option<Vec<usize>> {
    let step = |a: usize, b: usize| {
        let (u0, u1) = (polar[a].0, polar[b].0);
        angle(u0.cross(u1).dot(n), u0.dot(u1))
    };
    let way = (0..polar.len()).map(|i| step(i, next(i, polar.len()))).sum::<f64>().signum();
    let mut kept = vec![0];
    for i in 1..polar.len() {
        if step(*kept.last().expect("not empty"), i) * way > 0.0 {
            kept.push(i);
        }
    }
    while kept.len() > 1 && step(*kept.last().expect("not empty"), 0) * way <= 0.0 {
        kept.pop();
    }
    (kept.len() >= 3).then_some(kept)
}

/// The angle with sine `sin` and cosine `cos` (of a unit pair): a series for the small steps
/// between neighbouring cut points, which are nearly all of them, and `atan2` otherwise.
#[inline]
fn angle(sin: f64, cos: f64) -> f64 {
    if cos > 0.995 {
        // asin to seventh order: the remainder is under 1e-9 of the angle here.
        let s2 = sin * sin;
        sin * (1.0 + s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0 + s2 * (5.0 / 112.0))))
    } else {
        sin.atan2(cos)
    }
}
