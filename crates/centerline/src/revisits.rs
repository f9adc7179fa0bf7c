//! Points of a line that visit a stretch of lumen the line runs along elsewhere.

use glam::DVec3;

use crate::plane_cut::segment_distance_sq;
use crate::raw_line::RawLine;

/// Drops each inner point that the line reaches and leaves by legs longer than its radius
/// and that lies within `NEAR` radii of a part of the line at least `APART` radii away along
/// it, the longest-legged first, until none is left (or `MAX_DROPS` are gone; and none on a
/// line with more than `MAX_CANDIDATES` such legs, a ragged line this does not mend, so the
/// work stays linear in its points).
///
/// A cut near a wide section's end may be plausible for its ring and yet lie in lumen the
/// line comes to later (within the 1.5 ring radii allowed there, where a caecum's ring spans
/// 32 mm): the line then runs out to it and back, and that stretch twice. A real bend's
/// limbs, however tight, keep two walls between their centres, more than a radius.
pub(crate) fn drop_revisits(line: &mut RawLine) {
    for _ in 0..MAX_DROPS {
        let Some(i) = worst_revisit(&line.points, &line.radii) else { break };
        line.remove(i);
    }
}

/// The revisiting point with the longest legs, if any.
fn worst_revisit(points: &[DVec3], radii: &[f64]) -> Option<usize> {
    let n = points.len();
    let mut s = vec![0.0; n];
    for k in 1..n {
        s[k] = s[k - 1] + points[k].distance(points[k - 1]);
    }
    // Each point whose legs are both longer than its radius, with their sum.
    let long: Vec<(usize, f64)> = (1..n.saturating_sub(1))
        .filter_map(|i| {
            let legs = (points[i].distance(points[i - 1]), points[i].distance(points[i + 1]));
            (legs.0 > radii[i] && legs.1 > radii[i]).then_some((i, legs.0 + legs.1))
        })
        .collect();
    if long.len() > MAX_CANDIDATES {
        return None;
    }
    long.into_iter()
        .filter(|&(i, _)| {
            let (p, r) = (points[i], radii[i]);
            let far = |m: usize| (s[m] - s[i]).abs().min((s[m + 1] - s[i]).abs()) >= APART * r;
            (0..n - 1).any(|m| {
                far(m) && segment_distance_sq(p, points[m], points[m + 1]) < (NEAR * r).powi(2)
            })
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// How near, in its radii, a point may come to another part of the line,
const NEAR: f64 = 1.0;

/// that part counting as another from this many radii along the line.
const APART: f64 = 4.0;

/// Most points dropped from one line (a few a line on the real intestines in `../shared`).
const MAX_DROPS: usize = 16;

/// Most points with both legs longer than their radius a line may have for any to go.
const MAX_CANDIDATES: usize = 64;

#[cfg(test)]
mod tests {
    use super::*;

    /// A hairpin of radius 2: out along x at y = 0 from 0 to 40, every half unit but for a
    /// gap from 20 to 24 (a dropped cut), one point at the bend's apex, and back at y = 5
    /// (the limbs' centres two and a half radii apart); with `excursion`, a point in the gap
    /// that lies on the way back.
    fn hairpin(excursion: Option<DVec3>) -> RawLine {
        let mut points: Vec<DVec3> =
            (0..=40).map(|i| DVec3::new(0.5 * i as f64, 0.0, 0.0)).collect();
        points.extend(excursion);
        points.extend((48..=80).map(|i| DVec3::new(0.5 * i as f64, 0.0, 0.0)));
        points.push(DVec3::new(42.5, 2.5, 0.0));
        points.extend((0..=80).rev().map(|i| DVec3::new(0.5 * i as f64, 5.0, 0.0)));
        RawLine::through(points, 2.0)
    }

    #[test]
    fn a_point_out_on_the_way_back_goes_and_a_tight_bend_stays() {
        let e = DVec3::new(22.25, 4.5, 0.0);
        let mut line = hairpin(Some(e));
        let n = line.points.len();
        drop_revisits(&mut line);
        assert_eq!(line.points.len(), n - 1);
        assert!(!line.points.contains(&e));
        assert_eq!(line.radii.len(), n - 1);
        // Without it, nothing goes: not the gap's ends, not the apex with its long legs.
        let mut line = hairpin(None);
        let before = line.points.clone();
        drop_revisits(&mut line);
        assert_eq!(line.points, before);
    }
}
