//! A junction's chords to its branches filled in by cuts across them.

use glam::DVec3;
use lumen_mesh::{Mesh, Topology, VertexId};

use crate::inscribed::nearest_vertex;
use crate::planar::RawLine;
use crate::plane_cut::{cut_polygon_edges, polygon_centroid, polygon_contains, radii_about, Plane};

/// Fills the chord between a branch's junction end (`at_end`: its last point, else its first)
/// and its nearest point kept, where that is longer than `GAP` radii and its midpoint nearer
/// the wall than `CLEARANCE` radii: the cuts across the chord, every half radius, whose
/// centroids lie inside them and within a radius of the chord and whose sections are about
/// the branch's size, in order.
///
/// Trimming a branch back to its junction drops its points across the fork, and a bowel that
/// forks where two loops touch can run a long way round there before its points resume: the
/// chord alone cuts across the bend, near the wall. (A real fork's chord runs down its
/// child's lumen and is left alone: cuts near the fork span the branches.)
pub(crate) fn bridge(mesh: &Mesh, topology: &Topology, line: &mut RawLine, at_end: bool) {
    let n = line.points.len();
    if n < 3 {
        return;
    }
    let (j_at, kept_at) = if at_end { (n - 1, n - 2) } else { (0, 1) };
    let (j, kept) = (line.points[j_at], line.points[kept_at]);
    let r = line.radii[kept_at];
    let length = j.distance(kept);
    if !(r > 0.0 && length > GAP * r) {
        return;
    }
    let normal = (kept - j) / length;
    let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
    // A chord along the branch's lumen (a real fork's child) is left as it is.
    let seeds = line.walls[kept_at].iter().copied();
    let Some((start, clearance)) = nearest_vertex(mesh, topology, (j + kept) / 2.0, seeds) else {
        return;
    };
    if clearance >= CLEARANCE * r {
        return;
    }
    let steps = ((length / (0.5 * r)).floor() as usize).min(MAX_CUTS);
    let mut seed = start;
    let mut found: Vec<(DVec3, f64, f64, VertexId)> = Vec::new();
    // From the kept point towards the junction, each cut's seed walked from the last one's.
    for i in (1..steps).rev() {
        let p = j + (kept - j) * (i as f64 / steps as f64);
        seed = nearest_vertex(mesh, topology, p, [seed]).map_or(seed, |(v, _)| v);
        let plane = Plane { origin: p, normal };
        let mut edges = Vec::new();
        let Some(polygon) =
            cut_polygon_edges(mesh, topology, &plane, seed, MAX_FACES, Some(&mut edges))
        else {
            continue;
        };
        let Some((centroid, area, _)) = polygon_centroid(&polygon, normal) else { continue };
        let equivalent = (area / std::f64::consts::PI).sqrt();
        let plausible = centroid.distance(p) < r
            && (0.3 * r..1.25 * r).contains(&equivalent)
            && polygon_contains(&polygon, normal, centroid);
        if plausible {
            let wall = edges.iter().flatten().copied().map(VertexId).min_by(|&a, &b| {
                pos(a).distance_squared(centroid).total_cmp(&pos(b).distance_squared(centroid))
            });
            let (_, mean) = radii_about(&polygon, centroid);
            found.push((centroid, mean, area, wall.unwrap_or(seed)));
        }
    }
    if found.is_empty() {
        return;
    }
    // `found` runs from the kept point to the junction.
    if !at_end {
        found.reverse();
    }
    let at = if at_end { n - 1 } else { 1 };
    line.points.splice(at..at, found.iter().map(|f| f.0));
    line.radii.splice(at..at, found.iter().map(|f| f.1));
    line.areas.splice(at..at, found.iter().map(|f| f.2));
    line.walls.splice(at..at, found.iter().map(|f| vec![f.3]));
}

/// A chord longer than this many radii of the point it reaches is filled in,
const GAP: f64 = 1.0;

/// if its midpoint is nearer the wall than this many radii.
const CLEARANCE: f64 = 0.5;

/// Most cuts across one chord (a degenerate branch's radius can be tiny).
const MAX_CUTS: usize = 64;

/// Faces a bridging cut may walk: a loop round a bowel is a few hundred.
const MAX_FACES: usize = 4096;

#[cfg(test)]
mod tests {
    use lumen_mesh::Topology;
    use lumen_synth::{centerline_error, irregular_helix, HelixParams};

    use super::*;
    use crate::planar::{refine, End};
    use crate::{end_sections, sections};

    #[test]
    fn a_chord_across_a_bend_is_filled_from_the_lumen() {
        let params = HelixParams { triangles: 20_000, seed: 2, ..HelixParams::default() };
        let tube = irregular_helix(&params).unwrap();
        let (mesh, r) = (&tube.mesh, params.radius);
        let topology = Topology::build(mesh).unwrap();
        let ends = end_sections(mesh, topology.boundary_loops(), false);
        let s = sections(mesh, &topology, &ends);
        let raw = refine(mesh, &topology, &s, End::Loop(&ends.inlet), End::Loop(&ends.outlet), &[]);
        // A line starting at a point of the helix whose next points are gone for 6 radii of
        // arc: the chord's middle is about 0.9 r off the axis.
        let from = raw.points.len() / 3;
        let mut to = from + 1;
        while raw.points[to].distance(raw.points[from]) < 6.0 * r {
            to += 1;
        }
        fn cut<T: Clone>(v: &[T], from: usize, to: usize) -> Vec<T> {
            [&v[from..=from], &v[to..]].concat()
        }
        let mut line = RawLine {
            points: cut(&raw.points, from, to),
            radii: cut(&raw.radii, from, to),
            areas: cut(&raw.areas, from, to),
            walls: cut(&raw.walls, from, to),
            crescents: Vec::new(),
        };
        let chord = |l: &RawLine| {
            let mid = (l.points[0] + l.points[1]) / 2.0;
            centerline_error(&[mid.to_array()], &tube.truth, 0.0).all.max
        };
        assert!(chord(&line) > 0.5, "the chord leaves the axis");
        let n = line.points.len();
        bridge(mesh, &topology, &mut line, false);
        let added = line.points.len() - n;
        assert!(added >= 8, "{added} cuts added");
        let new: Vec<[f64; 3]> = line.points[1..=added].iter().map(|p| p.to_array()).collect();
        let err = centerline_error(&new, &tube.truth, 0.0);
        assert!(err.all.max < 0.05, "{err:?}");
        // In order from the junction end, and no longer a long chord.
        let gaps = line.points[..added + 2].windows(2).map(|w| w[0].distance(w[1]));
        assert!(gaps.fold(0.0, f64::max) < 1.5 * r);
        assert_eq!(line.points.len(), line.radii.len());
        assert_eq!(line.points.len(), line.walls.len());
    }
}
