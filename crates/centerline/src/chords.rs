//! Long chords of a line near the wall filled in by cuts across them.

use glam::DVec3;
use lumen_mesh::{Mesh, Topology, VertexId};

use crate::inscribed::nearest_vertex;
use crate::plane_cut::{cut_polygon_edges, polygon_centroid, polygon_contains, radii_about, Plane};
use crate::raw_line::RawLine;

/// Fills each chord between consecutive points longer than `GAP` radii (the lesser of its
/// ends') that comes nearer the wall than `CLEARANCE` radii: the cuts across it, every
/// half radius, whose centroids lie inside them and within a radius of the chord and whose
/// sections are about the line's size there, in order. A chord that passes through the wall
/// and gets none is cut the same way along the cubic that leaves and meets the line's own
/// directions at its ends (a plane normal to a chord across a bend's inner wall meets the
/// wall nearly face on; one normal to the bend's course cuts the lumen).
///
/// Dropped cuts leave chords, and on a tight bend a chord cuts the corner near the inner
/// wall. At a junction the branches lose their points across the fork, and a bowel that forks
/// where two loops touch can run a long way round there: the chord cuts across the bend. (A
/// chord down the lumen, a real fork's child, is left as it is: cuts near the fork span the
/// branches.)
pub(crate) fn fill_chords(mesh: &Mesh, topology: &Topology, line: &mut RawLine) {
    let n = line.points.len();
    let fills: Vec<(usize, Vec<Fill>)> = (0..n.saturating_sub(1))
        .filter_map(|i| Some((i, chord_cuts(mesh, topology, line, i)?)))
        .collect();
    if fills.is_empty() {
        return;
    }
    let old = std::mem::take(line);
    let mut next = fills.into_iter().peekable();
    for i in 0..n {
        line.points.push(old.points[i]);
        line.radii.push(old.radii[i]);
        line.areas.push(old.areas[i]);
        line.walls.push(old.walls[i].clone());
        line.normals.push(old.normals[i]);
        if next.peek().is_some_and(|(at, _)| *at == i) {
            for f in next.next().expect("peeked").1 {
                line.points.push(f.centroid);
                line.radii.push(f.radius);
                line.areas.push(f.area);
                line.walls.push(vec![f.wall]);
                line.normals.push(DVec3::ZERO);
            }
        }
    }
    line.crescents = old.crescents;
}

/// A cut filling a chord.
pub(crate) struct Fill {
    pub centroid: DVec3,
    pub radius: f64,
    pub area: f64,
    pub wall: VertexId,
}

/// The cuts filling the chord from point `i` to the next, in order; `None` if it needs none or
/// none is found.
fn chord_cuts(mesh: &Mesh, topology: &Topology, line: &RawLine, i: usize) -> Option<Vec<Fill>> {
    let (a, b) = (line.points[i], line.points[i + 1]);
    let r = [line.radii[i], line.radii[i + 1]]
        .into_iter()
        .filter(|&r| r > 0.0)
        .fold(f64::INFINITY, f64::min);
    let length = a.distance(b);
    if !(r.is_finite() && length > GAP * r) {
        return None;
    }
    let seeds = line.walls[i].iter().chain(&line.walls[i + 1]).copied();
    let (start, clearance) = nearest_vertex(mesh, topology, (a + b) / 2.0, seeds)?;
    let near = clearance < CLEARANCE * r || nears_wall(mesh, topology, a, b, r, start);
    let crosses = || crosses_wall(mesh, topology, a, b, r, &[start]);
    let steps = ((length / (0.5 * r)).floor() as usize).min(MAX_CUTS);
    let chord = (b - a) / length;
    if near {
        let found = cuts_along(mesh, topology, |u| (a + (b - a) * u, chord), steps, r, start);
        if !found.is_empty() {
            return Some(found);
        }
    }
    // A chord through the wall cuts a bend's corner, where planes normal to it meet the
    // wall nearly face on: the cuts follow the bend's own course instead.
    if !crosses() {
        return None;
    }
    let bend = Hermite::new(line, i, r);
    let along = |u| (bend.at(u), bend.direction(u).try_normalize().unwrap_or(chord));
    let found = cuts_along(mesh, topology, along, steps, r, start);
    (!found.is_empty()).then_some(found)
}

/// The plausible cuts across a curve from one end of a chord to the other (`curve`: its
/// point and unit direction at each parameter from 0 to 1), at `steps - 1` parameters evenly
/// spaced: centroids inside their sections, within `r` of the curve, sections about `r` in
/// size.
fn cuts_along(
    mesh: &Mesh,
    topology: &Topology,
    curve: impl Fn(f64) -> (DVec3, DVec3),
    steps: usize,
    r: f64,
    start: VertexId,
) -> Vec<Fill> {
    let mut seed = start;
    let mut found = Vec::new();
    for k in 1..steps {
        let (p, normal) = curve(k as f64 / steps as f64);
        seed = nearest_vertex(mesh, topology, p, [seed]).map_or(seed, |(v, _)| v);
        found.extend(cut_at(mesh, topology, p, normal, r, seed));
    }
    found
}

/// The cut through `p` normal to `normal`, walked from `seed`, if it is plausible: its
/// centroid inside it and within `r` of `p`, its section about `r` in size.
pub(crate) fn cut_at(
    mesh: &Mesh,
    topology: &Topology,
    p: DVec3,
    normal: DVec3,
    r: f64,
    seed: VertexId,
) -> Option<Fill> {
    let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
    let plane = Plane { origin: p, normal };
    let mut edges = Vec::new();
    let polygon = cut_polygon_edges(mesh, topology, &plane, seed, MAX_FACES, Some(&mut edges))?;
    let (centroid, area, _) = polygon_centroid(&polygon, normal)?;
    let equivalent = (area / std::f64::consts::PI).sqrt();
    let plausible = centroid.distance(p) < r
        && (0.3 * r..1.25 * r).contains(&equivalent)
        && polygon_contains(&polygon, normal, centroid);
    if !plausible {
        return None;
    }
    let wall = edges.iter().flatten().copied().map(VertexId).min_by(|&x, &y| {
        pos(x).distance_squared(centroid).total_cmp(&pos(y).distance_squared(centroid))
    });
    let (_, radius) = radii_about(&polygon, centroid);
    Some(Fill { centroid, radius, area, wall: wall.unwrap_or(seed) })
}

/// The cubic from point `i` of a line to the next that leaves and arrives along the line's
/// directions there (each from the point a radius beyond the chord, or along the chord at an
/// end of the line), its speed set so that it follows a circular arc between them closely.
struct Hermite {
    a: DVec3,
    b: DVec3,
    ta: DVec3,
    tb: DVec3,
}

impl Hermite {
    fn new(line: &RawLine, i: usize, r: f64) -> Self {
        let (a, b) = (line.points[i], line.points[i + 1]);
        let chord = (b - a).normalize_or_zero();
        let behind = (0..i).rev().map(|k| line.points[k]).find(|p| p.distance(a) >= r);
        let ahead = (i + 2..line.points.len()).map(|k| line.points[k]).find(|p| p.distance(b) >= r);
        let ta = behind.map_or(chord, |p| (a - p).normalize_or_zero());
        let tb = ahead.map_or(chord, |p| (p - b).normalize_or_zero());
        // An arc turning by θ between the ends has a Hermite speed of chord / cos²(θ / 4).
        let quarter = ta.dot(tb).clamp(-1.0, 1.0).acos() / 4.0;
        let speed = a.distance(b) / quarter.cos().powi(2);
        Self { a, b, ta: ta * speed, tb: tb * speed }
    }

    fn at(&self, u: f64) -> DVec3 {
        let (u2, u3) = (u * u, u * u * u);
        self.a * (2.0 * u3 - 3.0 * u2 + 1.0)
            + self.ta * (u3 - 2.0 * u2 + u)
            + self.b * (3.0 * u2 - 2.0 * u3)
            + self.tb * (u3 - u2)
    }

    fn direction(&self, u: f64) -> DVec3 {
        let u2 = u * u;
        (self.b - self.a) * (6.0 * (u - u2))
            + self.ta * (3.0 * u2 - 4.0 * u + 1.0)
            + self.tb * (3.0 * u2 - 2.0 * u)
    }
}

/// Whether the chord from `a` to `b` passes through a face of the surface: the faces round
/// the vertices within a quarter radius more than the chord's half-length of its middle that
/// the surface joins to one of `starts` there (the nearest wall's). Exact where
/// [`nears_wall`]'s clearances are not: on a coarse mesh a chord through a bend's inner wall
/// can keep the nearest vertices half a radius away.
pub(crate) fn crosses_wall(
    mesh: &Mesh,
    topology: &Topology,
    a: DVec3,
    b: DVec3,
    r: f64,
    starts: &[VertexId],
) -> bool {
    let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
    let middle = (a + b) / 2.0;
    let reach = a.distance(b) / 2.0 + 0.25 * r;
    let in_ball = |w: u32| pos(VertexId(w)).distance_squared(middle) <= reach * reach;
    let mut seen = ahash::AHashSet::default();
    let mut queue: std::collections::VecDeque<VertexId> =
        starts.iter().copied().filter(|&v| seen.insert(v)).collect();
    while let Some(v) = queue.pop_front() {
        for h in topology.half_edges_from(v) {
            let corners = mesh.triangles[h.face().idx()];
            // Each face once, from the least of its corners that the search visits.
            let visited = |w: u32| w == v.0 || in_ball(w);
            if corners.into_iter().filter(|&w| visited(w)).min() != Some(v.0) {
                continue;
            }
            if segment_meets_triangle(a, b, corners.map(|w| pos(VertexId(w)))) {
                return true;
            }
        }
        if seen.len() >= MAX_BALL {
            break;
        }
        topology.for_each_neighbour(v, |w| {
            if in_ball(w.0) && seen.insert(w) {
                queue.push_back(w);
            }
        });
    }
    false
}

/// Whether the segment from `a` to `b` meets the triangle (Möller and Trumbore's test).
pub(crate) fn segment_meets_triangle(a: DVec3, b: DVec3, [p, q, s]: [DVec3; 3]) -> bool {
    let d = b - a;
    let (e1, e2) = (q - p, s - p);
    let h = d.cross(e2);
    let det = e1.dot(h);
    if det.abs() < 1e-12 * e1.length() * e2.length() * d.length() {
        return false;
    }
    let o = a - p;
    let u = o.dot(h) / det;
    let k = o.cross(e1);
    let v = d.dot(k) / det;
    let t = e2.dot(k) / det;
    (0.0..=1.0).contains(&u) && v >= 0.0 && u + v <= 1.0 && (0.0..=1.0).contains(&t)
}

/// Whether the chord from `a` to `b` comes nearer the wall than `CLEARANCE` radii anywhere,
/// sampled every quarter radius, each sample's nearest vertex descended to from the last
/// one's (from `start`): a chord that crosses the wall has a sample within an eighth of a
/// radius of it, however clear its midpoint is, and that sample's nearest vertex is nearer
/// than `CLEARANCE` radii where the faces are small against the radius. (Not on a coarse,
/// flattened lumen: chords leaving the GCA small intestine by 0.5-2.3 mm pass as clear,
/// their nearest vertices several millimetres off; docs/accuracy.md.)
fn nears_wall(
    mesh: &Mesh,
    topology: &Topology,
    a: DVec3,
    b: DVec3,
    r: f64,
    start: VertexId,
) -> bool {
    let n = ((a.distance(b) / (0.25 * r)).ceil() as usize).min(MAX_SAMPLES);
    let mut v = start;
    (1..n).any(|k| match nearest_vertex(mesh, topology, a.lerp(b, k as f64 / n as f64), [v]) {
        Some((w, d)) => {
            v = w;
            d < CLEARANCE * r
        }
        None => false,
    })
}

/// A chord longer than this many radii (the lesser of its ends') is filled in,
const GAP: f64 = 1.0;

/// if some point of it is nearer the wall than this many radii.
const CLEARANCE: f64 = 0.5;

/// Most cuts across one chord (a degenerate branch's radius can be tiny).
const MAX_CUTS: usize = 64;

/// Most samples of one chord in the test for the wall (a quarter radius apart, where the
/// cuts are half a radius apart).
const MAX_SAMPLES: usize = 4 * MAX_CUTS;

/// Most vertices [`crosses_wall`] looks round, nearest the wall it starts from first: a
/// chord's crossing was found within 3,800 on every real surface in `../shared`, subdivided
/// up to 64 times, where a clear chord's ball holds up to 13,000; by the junction of a
/// million-triangle Y it holds 30,000 and more, and at 32,768 the test took a quarter of the
/// Y's time.
const MAX_BALL: usize = 1 << 13;

/// Faces a filling cut may walk: a loop round a bowel is a few hundred.
const MAX_FACES: usize = 4096;

#[cfg(test)]
pub(crate) mod tests {
    use lumen_mesh::Topology;
    use lumen_synth::{centerline_error, irregular_helix, HelixParams, Tube};

    use super::*;
    use crate::clustering::end_sections;
    use crate::planar::{refine, End};
    use crate::sections::sections;

    /// An irregular helix, its topology, and its refined line with the points between one
    /// third of the way along and the first point `span` radii from it taken out: a line
    /// with one long chord, from its point 0 to its point 1.
    fn chord_line(span: f64) -> (Tube, Topology, RawLine, f64) {
        let (tube, topology, line, r, _) = gapped_line(span, false);
        (tube, topology, line, r)
    }

    /// [`chord_line`], with the points before the chord kept (`before`): the line and the
    /// index of the chord's first point.
    pub(crate) fn gapped_line(span: f64, before: bool) -> (Tube, Topology, RawLine, f64, usize) {
        let params = HelixParams { triangles: 20_000, seed: 2, ..HelixParams::default() };
        let tube = irregular_helix(&params).unwrap();
        let topology = Topology::build(&tube.mesh).unwrap();
        let mesh = &tube.mesh;
        let ends = end_sections(mesh, topology.boundary_loops(), false);
        let s = sections(mesh, &topology, &ends);
        let raw = refine(mesh, &topology, &s, End::Loop(&ends.inlet), End::Loop(&ends.outlet), &[]);
        let r = params.radius;
        let from = raw.points.len() / 3;
        let mut to = from + 1;
        while raw.points[to].distance(raw.points[from]) < span * r {
            to += 1;
        }
        let first = if before { 0 } else { from };
        fn cut<T: Clone>(v: &[T], first: usize, from: usize, to: usize) -> Vec<T> {
            [&v[first..=from], &v[to..]].concat()
        }
        let line = RawLine {
            points: cut(&raw.points, first, from, to),
            radii: cut(&raw.radii, first, from, to),
            areas: cut(&raw.areas, first, from, to),
            walls: cut(&raw.walls, first, from, to),
            normals: cut(&raw.normals, first, from, to),
            crescents: Vec::new(),
        };
        (tube, topology, line, r, from - first)
    }

    /// How far `p` is from the tube's true centerline, in radii.
    pub(crate) fn off_axis(tube: &Tube, p: DVec3) -> f64 {
        centerline_error(&[p.to_array()], &tube.truth, 0.0).all.max
    }

    /// Fills `line`'s chords: how many points it gains after its first, and the farthest of
    /// them from the true centerline, in radii (infinite if none).
    fn fill(tube: &Tube, topology: &Topology, line: &mut RawLine) -> (usize, f64) {
        let n = line.points.len();
        fill_chords(&tube.mesh, topology, line);
        let added = line.points.len() - n;
        let worst = line.points[1..=added].iter().map(|&p| off_axis(tube, p));
        (added, worst.fold(if added == 0 { f64::INFINITY } else { 0.0 }, f64::max))
    }

    #[test]
    fn a_chord_across_a_bend_is_filled_from_the_lumen() {
        // The helix's next points gone for 6 radii of arc: the chord's middle is about 0.9 r
        // off the axis.
        let (tube, topology, mut line, r) = chord_line(6.0);
        let mid = (line.points[0] + line.points[1]) / 2.0;
        assert!(off_axis(&tube, mid) > 0.5, "the chord leaves the axis");
        let (added, worst) = fill(&tube, &topology, &mut line);
        assert!(added >= 8, "{added} cuts added");
        assert!(worst < 0.05, "{worst} r off the axis");
        // In order from the first point, and no longer a long chord.
        let gaps = line.points[..added + 2].windows(2).map(|w| w[0].distance(w[1]));
        assert!(gaps.fold(0.0, f64::max) < 1.5 * r);
        assert_eq!(line.points.len(), line.radii.len());
        assert_eq!(line.points.len(), line.walls.len());
    }

    #[test]
    fn a_chord_near_the_wall_by_one_end_only_is_filled() {
        // A chord of 2.5 radii whose far end is moved off the axis towards the bend's inner
        // wall: its middle is clear of the wall, the stretch by that end is not.
        let (tube, topology, mut line, r) = chord_line(2.5);
        let (a, b) = (line.points[0], line.points[1]);
        // Towards the inside of the bend: between the directions to the points either side.
        let inward = ((a - b).normalize() + (line.points[2] - b).normalize()).normalize();
        line.points[1] = b + 0.6 * r * inward;
        let b = line.points[1];
        assert!(off_axis(&tube, b) > 0.55, "the end is off the axis");
        let seeds = line.walls[0].iter().chain(&line.walls[1]).copied();
        let (_, clearance) = nearest_vertex(&tube.mesh, &topology, (a + b) / 2.0, seeds).unwrap();
        assert!(clearance > CLEARANCE * r, "the middle is clear: {clearance}");
        let (added, worst) = fill(&tube, &topology, &mut line);
        assert!(added >= 2, "{added} cuts added");
        assert!(worst < 0.05, "{worst} r off the axis");
    }

    #[test]
    fn a_chord_through_the_wall_is_found_and_cut_along_the_bend() {
        // The helix's points gone for 9 radii of arc: the chord leaves the tube by its inner
        // wall; for 2.5 radii it stays inside.
        let (tube, topology, line, r, i) = gapped_line(9.0, true);
        let mesh = &tube.mesh;
        let (a, b) = (line.points[i], line.points[i + 1]);
        assert!(off_axis(&tube, (a + b) / 2.0) > 1.0, "the chord leaves the tube");
        let seeds = line.walls[i].iter().copied();
        let (start, _) = nearest_vertex(mesh, &topology, (a + b) / 2.0, seeds).unwrap();
        assert!(crosses_wall(mesh, &topology, a, b, r, &[start]));
        let (inner, inner_topology, short, _) = chord_line(2.5);
        let (c, d) = (short.points[0], short.points[1]);
        let seeds = short.walls[0].iter().copied();
        let (near, _) = nearest_vertex(&inner.mesh, &inner_topology, (c + d) / 2.0, seeds).unwrap();
        assert!(!crosses_wall(&inner.mesh, &inner_topology, c, d, r, &[near]));
        // Along the curve that leaves and meets the line's own directions the cuts are
        // sections of the tube, on its axis.
        let bend = Hermite::new(&line, i, r);
        let along = |u| (bend.at(u), bend.direction(u).normalize());
        let steps = (a.distance(b) / (0.5 * r)) as usize;
        let found = cuts_along(mesh, &topology, along, steps, r, start);
        assert!(found.len() + 3 >= steps, "{} of {} cuts", found.len(), steps - 1);
        let worst = found.iter().map(|f| off_axis(&tube, f.centroid)).fold(0.0, f64::max);
        assert!(worst < 0.05, "{worst} r off the axis");
    }
}
