//! The loop in which a plane cuts the mesh around one place: walked face to face.

use glam::DVec3;
use lumen_mesh::{HalfEdgeId, Mesh, Topology, VertexId};

/// A plane through `origin` with unit `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point of the plane.
    pub origin: DVec3,
    /// Unit normal.
    pub normal: DVec3,
}

impl Plane {
    #[inline]
    pub(crate) fn side(&self, p: DVec3) -> f64 {
        (p - self.origin).dot(self.normal)
    }
}

/// A closed cross-section of the tube: the polygon where a plane cuts the surface.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossSection {
    /// Area centroid of the polygon (in the plane).
    pub centroid: DVec3,
    /// Enclosed area.
    pub area: f64,
    /// Length of the polygon.
    pub perimeter: f64,
    /// Distance from the centroid to the nearest polygon edge.
    pub inscribed_radius: f64,
    /// Mean distance of the polygon to the centroid, weighted by length.
    pub mean_radius: f64,
}

/// Cuts the mesh with `plane` along the loop that passes nearest `seed`, walking from face
/// to face across the edges the plane crosses.
///
/// Only the faces on that loop are visited, so a cut costs the loop's length in faces, and a
/// neighbouring part of the tube that the plane also crosses is never mixed in. Returns
/// `None` when no crossing edge is found near `seed`, when the loop runs into the boundary
/// (the plane leaves the tube), or when it is longer than `max_faces`.
pub fn cross_section(
    mesh: &Mesh,
    topology: &Topology,
    plane: &Plane,
    seed: VertexId,
    max_faces: usize,
) -> Option<CrossSection> {
    polygon_section(&cut_polygon(mesh, topology, plane, seed, max_faces)?, plane.normal)
}

/// The polygon of [`cross_section`]: where the plane crosses each edge of the loop, in order.
pub(crate) fn cut_polygon(
    mesh: &Mesh,
    topology: &Topology,
    plane: &Plane,
    seed: VertexId,
    max_faces: usize,
) -> Option<Vec<DVec3>> {
    cut_polygon_edges(mesh, topology, plane, seed, max_faces, None)
}

/// [`cut_polygon`], also listing the edge (vertex pair) each point lies on when asked.
pub(crate) fn cut_polygon_edges(
    mesh: &Mesh,
    topology: &Topology,
    plane: &Plane,
    seed: VertexId,
    max_faces: usize,
    edges: Option<&mut Vec<[u32; 2]>>,
) -> Option<Vec<DVec3>> {
    cut_polygon_listed(mesh, topology, plane, seed, max_faces, edges, None)
}

/// [`cut_polygon_edges`], also listing, when asked with the axis's curvature vector `bend`,
/// each point's distance from the axis through the plane's origin as the wall section takes
/// it (see [`wall_section`](crate::wall::wall_section)): interpolated between its edge's two
/// vertices' distances as the point is between them. The walk has the vertices' positions and
/// sides at hand, and where it waits on memory that arithmetic is free.
pub(crate) fn cut_polygon_listed(
    mesh: &Mesh,
    topology: &Topology,
    plane: &Plane,
    seed: VertexId,
    max_faces: usize,
    mut edges: Option<&mut Vec<[u32; 2]>>,
    mut wall: Option<(DVec3, &mut Vec<f64>)>,
) -> Option<Vec<DVec3>> {
    let pos = |v: u32| DVec3::from(mesh.positions[v as usize].map(f64::from));
    // A vertex exactly on the plane counts as above it, the same way in every face, so
    // each face is crossed by exactly zero or two of its edges.
    let above = |v: u32| plane.side(pos(v)) >= 0.0;
    let tri = &mesh.triangles;
    // Where the edge from `pa` (side `da`) to `pb` crosses, and how far along it.
    let crossing = |pa: DVec3, da: f64, pb: DVec3, db: f64| {
        let t = da / (da - db);
        (pa + (pb - pa) * t, t)
    };
    let bend = wall.as_ref().map_or(DVec3::ZERO, |w| w.0);
    let axis = |p: DVec3| axis_distance(p, plane, bend);
    let along = |t: f64, ra: f64, rb: f64| (1.0 - t) * ra + t * rb;

    let start = first_crossing(mesh, topology, plane, seed, &above)?;
    // The entry edge u -> v of the current face, with its ends' positions and sides, carried
    // from face to face so each step loads only the face's third vertex, and that from the
    // run where the twin was found where it can (`apex`): the walk is a chain of dependent
    // loads, and the face's indices were a link of it.
    let t0 = tri[start.face().idx()];
    let (mut u, mut v) = (t0[start.corner() as usize], t0[start.next().corner() as usize]);
    let (mut pu, mut pv) = (pos(u), pos(v));
    let (mut du, mut dv) = (plane.side(pu), plane.side(pv));
    let (mut ru, mut rv) = match wall {
        Some(_) => (axis(pu), axis(pv)),
        None => (0.0, 0.0),
    };
    // As many points as the caller made room for edges (a cut crosses about twice as many
    // faces as its ring has vertices), else a small cut's worth.
    let room = edges.as_deref().map_or(64, Vec::capacity).max(64);
    let mut points: Vec<DVec3> = Vec::with_capacity(room);
    let (p, t) = crossing(pu, du, pv, dv);
    points.push(p);
    if let Some(e) = edges.as_deref_mut() {
        e.push([u, v]);
    }
    if let Some((_, r)) = wall.as_mut() {
        r.push(along(t, ru, rv));
    }
    let mut entry = start;
    let mut apex = VertexId::NONE;
    loop {
        let w = if apex != VertexId::NONE {
            apex.0
        } else {
            let t = tri[entry.face().idx()];
            // Faces that disagree on orientation pair an edge with one running the same way.
            if t[entry.corner() as usize] != u {
                (u, v, pu, pv, du, dv, ru, rv) = (v, u, pv, pu, dv, du, rv, ru);
            }
            t[(entry.corner() as usize + 2) % 3]
        };
        let pw = pos(w);
        let dw = plane.side(pw);
        let rw = if wall.is_some() { axis(pw) } else { 0.0 };
        // The plane leaves the face through v -> w, or else through w -> u.
        let through_vw = (dw >= 0.0) == (du >= 0.0);
        let (exit, from, to) =
            if through_vw { (entry.next(), v, w) } else { (entry.next().next(), w, u) };
        let twin;
        (twin, apex) = topology.twin_and_apex(exit, VertexId(from), VertexId(to));
        if twin.is_none() || points.len() > max_faces {
            return None;
        }
        if twin == start {
            break;
        }
        if apex != VertexId::NONE {
            // The next face's third vertex, and the run the next step may search.
            topology.prefetch_vertex(mesh, apex);
        }
        // The twin runs the other way: w -> v, or u -> w.
        if through_vw {
            let (p, t) = crossing(pv, dv, pw, dw);
            points.push(p);
            if let Some(e) = edges.as_deref_mut() {
                e.push([v, w]);
            }
            if let Some((_, r)) = wall.as_mut() {
                r.push(along(t, rv, rw));
            }
            (u, pu, du, ru) = (w, pw, dw, rw);
        } else {
            let (p, t) = crossing(pw, dw, pu, du);
            points.push(p);
            if let Some(e) = edges.as_deref_mut() {
                e.push([w, u]);
            }
            if let Some((_, r)) = wall.as_mut() {
                r.push(along(t, rw, ru));
            }
            (v, pv, dv, rv) = (w, pw, dw, rw);
        }
        entry = twin;
    }
    Some(points)
}

/// The distance of `p` from the axis through `plane`'s origin along its normal, bent by
/// `bend` (the axis's curvature vector): measured from the axis point s²/2 · `bend` aside,
/// for `p` a distance s off the plane.
#[inline]
pub(crate) fn axis_distance(p: DVec3, plane: &Plane, bend: DVec3) -> f64 {
    let n = plane.normal;
    let d = p - plane.origin;
    let s = d.dot(n);
    (d - n * s - bend * (0.5 * s * s)).length()
}

/// A half-edge crossing the plane near `seed`: of the seed's own edges, the one crossing
/// nearest the plane's origin (the plane can pass through the seed's faces twice, beside a
/// pocket of the wall, and the edges' order is the numbering's); failing those, the same from
/// the neighbour nearest the plane, stepping on.
fn first_crossing(
    mesh: &Mesh,
    topology: &Topology,
    plane: &Plane,
    seed: VertexId,
    above: &impl Fn(u32) -> bool,
) -> Option<HalfEdgeId> {
    let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
    let dist = |v: VertexId| plane.side(pos(v)).abs();
    let mut v = seed;
    for _ in 0..64 {
        let side = above(v.0);
        let pv = pos(v);
        let dv = plane.side(pv);
        let targets = topology.targets_from(v);
        let off = |w: VertexId| {
            let pw = pos(w);
            let dw = plane.side(pw);
            (pv + (pw - pv) * (dv / (dv - dw))).distance_squared(plane.origin)
        };
        let crossing =
            (0..targets.len()).filter(|&i| above(targets[i].0) != side).min_by(|&i, &j| {
                let (a, b) = (targets[i], targets[j]);
                off(a).total_cmp(&off(b)).then(a.0.cmp(&b.0))
            });
        if let Some(i) = crossing {
            return Some(topology.half_edges_from(v)[i]);
        }
        let next = topology.neighbours(v).min_by(|&a, &b| dist(a).total_cmp(&dist(b)))?;
        if dist(next) >= dist(v) {
            return None;
        }
        v = next;
    }
    None
}

/// Area centroid, area and perimeter of a closed planar polygon: the cheap part of
/// [`polygon_section`].
pub(crate) fn polygon_centroid(points: &[DVec3], normal: DVec3) -> Option<(DVec3, f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let o = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let (mut area, mut moment, mut perimeter) = (0.0, DVec3::ZERO, 0.0);
    for (i, &p) in points.iter().enumerate() {
        let q = points[next(i, points.len())];
        let a = (p - o).cross(q - o).dot(normal) * 0.5;
        area += a;
        moment += (o + p + q) / 3.0 * a;
        perimeter += p.distance(q);
    }
    if area.abs() <= f64::EPSILON * perimeter * perimeter {
        return None;
    }
    let centroid = moment / area;
    // A polygon that folds over itself has a small signed area and a centroid anywhere: one
    // outside the polygon's own bounding box (with slack for rounding) is no centroid.
    let lo = points.iter().copied().fold(DVec3::INFINITY, DVec3::min);
    let hi = points.iter().copied().fold(DVec3::NEG_INFINITY, DVec3::max);
    let slack = DVec3::splat(1e-6 * (hi - lo).max_element());
    let inside = centroid.cmpge(lo - slack).all() && centroid.cmple(hi + slack).all();
    inside.then_some((centroid, area.abs(), perimeter))
}

/// Whether `p` (in the polygon's plane) lies inside the closed planar polygon `points`, by
/// the crossing count of a ray in the plane. A bent, flattened lumen's section is a crescent,
/// and its area centroid can lie outside it.
pub(crate) fn polygon_contains(points: &[DVec3], normal: DVec3, p: DVec3) -> bool {
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    let flat = |q: DVec3| ((q - p).dot(u), (q - p).dot(v));
    let mut inside = false;
    let mut a = flat(points[points.len() - 1]);
    for &q in points {
        let b = flat(q);
        // The edge crosses the ray from p along +u.
        if (a.1 > 0.0) != (b.1 > 0.0) && a.0 - (b.0 - a.0) * a.1 / (b.1 - a.1) > 0.0 {
            inside = !inside;
        }
        a = b;
    }
    inside
}

/// The point of a grid over the closed planar polygon `points` that is inside it and farthest
/// from its edges: the centre of about its largest inscribed circle, for a section whose area
/// centroid lies outside it, with its distance from the edges. `None` for a polygon too thin
/// for the grid (the cut is then dropped).
pub(crate) fn polygon_pole(points: &[DVec3], normal: DVec3) -> Option<(DVec3, f64)> {
    const STEPS: usize = 16;
    let lo = points.iter().copied().fold(DVec3::INFINITY, DVec3::min);
    let hi = points.iter().copied().fold(DVec3::NEG_INFINITY, DVec3::max);
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    let o = (lo + hi) / 2.0;
    let half = (hi - lo).length() / 2.0;
    let mut best: Option<(f64, DVec3)> = None;
    for i in 0..=STEPS {
        for j in 0..=STEPS {
            let (a, b) = (i as f64 / STEPS as f64 * 2.0 - 1.0, j as f64 / STEPS as f64 * 2.0 - 1.0);
            let p = o + (u * a + v * b) * half;
            if !polygon_contains(points, normal, p) {
                continue;
            }
            let (clearance, _) = radii_about(points, p);
            if best.is_none_or(|(c, _)| clearance > c) {
                best = Some((clearance, p));
            }
        }
    }
    best.map(|(clearance, p)| (p, clearance))
}

/// The centre of the lobe of the closed planar polygon `points` that `p` (inside it, its
/// distance from the edges `clearance`) lies in: the clearance climbed from `p`, in steps
/// that halve when no direction of eight is clearer, down to a hundredth of where it began
/// (and at most `CLIMB` steps, whatever the polygon).
pub(crate) fn lobe_centre(points: &[DVec3], normal: DVec3, mut p: DVec3, clearance: f64) -> DVec3 {
    const CLIMB: usize = 256;
    let u = normal.any_orthonormal_vector();
    let v = normal.cross(u);
    let (mut c, mut step) = (clearance, 0.5 * clearance);
    for _ in 0..CLIMB {
        if step <= 0.01 * clearance {
            break;
        }
        let clearer = (0..8)
            .map(|k| {
                let a = k as f64 * std::f64::consts::FRAC_PI_4;
                p + (u * a.cos() + v * a.sin()) * step
            })
            .filter(|&q| polygon_contains(points, normal, q))
            .map(|q| (radii_about(points, q).0, q))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        match clearer {
            Some((cq, q)) if cq > c => (p, c) = (q, cq),
            _ => step *= 0.5,
        }
    }
    p
}

/// Area, area centroid, perimeter, inscribed and mean radius of a closed planar polygon.
pub(crate) fn polygon_section(points: &[DVec3], normal: DVec3) -> Option<CrossSection> {
    let (centroid, area, perimeter) = polygon_centroid(points, normal)?;
    let (inscribed_radius, mean_radius) = radii_about(points, centroid);
    Some(CrossSection { centroid, area, perimeter, inscribed_radius, mean_radius })
}

/// The distance from `centroid` to the nearest edge of the closed polygon `points`, and the
/// polygon's mean distance from it weighted by length.
pub(crate) fn radii_about(points: &[DVec3], centroid: DVec3) -> (f64, f64) {
    let (mut nearest_sq, mut length_moment, mut perimeter) = (f64::INFINITY, 0.0, 0.0);
    let mut p = points[points.len() - 1];
    let mut dp = p.distance(centroid);
    for &q in points {
        let dq = q.distance(centroid);
        nearest_sq = nearest_sq.min(segment_distance_sq(centroid, p, q));
        length_moment += p.distance(q) * 0.5 * (dp + dq);
        perimeter += p.distance(q);
        (p, dp) = (q, dq);
    }
    (nearest_sq.sqrt(), length_moment / perimeter)
}

/// The index after `i` round a closed polygon of `len` points, without the integer division
/// of `(i + 1) % len` in every step of the loops over a cut's points.
#[inline]
pub(crate) fn next(i: usize, len: usize) -> usize {
    if i + 1 == len {
        0
    } else {
        i + 1
    }
}

pub(crate) fn segment_distance_sq(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    p.distance_squared(a.lerp(b, segment_fraction(p, a, b)))
}

/// Where on the segment `a`-`b` the point nearest `p` lies, as a fraction from `a`.
pub(crate) fn segment_fraction(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    ((p - a).dot(b - a) / (b - a).length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_walks_axis_distances_are_its_edges_vertices_interpolated() {
        use lumen_synth::{irregular_helix, HelixParams};
        let params = HelixParams { triangles: 20_000, seed: 5, ..HelixParams::default() };
        let mut mesh = irregular_helix(&params).unwrap().mesh;
        // Every seventh face the other way round: the walk swaps its carried ends there.
        for t in mesh.triangles.iter_mut().step_by(7) {
            t.swap(1, 2);
        }
        let topology = Topology::build(&mesh).unwrap();
        let pos = |v: u32| DVec3::from(mesh.positions[v as usize].map(f64::from));
        let mut cuts = 0;
        for (k, seed) in (0..mesh.vertex_count() as u32).step_by(997).enumerate() {
            // A plane through a wall vertex, tilted off the tube's cross-section by varying
            // amounts, and a bend across it.
            let normal = DVec3::new(1.0, 0.3 * k as f64 % 1.0, 2.0).normalize();
            let plane = Plane { origin: pos(seed) + normal.any_orthonormal_vector(), normal };
            let bend = normal.any_orthonormal_vector().cross(normal) * 0.01;
            let (mut edges, mut distances) = (Vec::new(), Vec::new());
            let wall = Some((bend, &mut distances));
            let seed = VertexId(seed);
            let cut =
                cut_polygon_listed(&mesh, &topology, &plane, seed, 10_000, Some(&mut edges), wall);
            let Some(points) = cut else {
                continue;
            };
            cuts += 1;
            assert_eq!((edges.len(), distances.len()), (points.len(), points.len()));
            // The reference: each point's edge's two vertices found again.
            for ((&[a, b], &rho), p) in edges.iter().zip(&distances).zip(&points) {
                let (da, db) = (plane.side(pos(a)), plane.side(pos(b)));
                let (ra, rb) =
                    (axis_distance(pos(a), &plane, bend), axis_distance(pos(b), &plane, bend));
                let t = da / (da - db);
                assert_eq!(rho, (1.0 - t) * ra + t * rb);
                assert_eq!(*p, pos(a) + (pos(b) - pos(a)) * t);
            }
            let plain = cut_polygon(&mesh, &topology, &plane, seed, 10_000);
            assert_eq!(plain.as_ref(), Some(&points));
        }
        assert!(cuts > 5, "{cuts} cuts closed");
    }

    #[test]
    fn a_crescents_centroid_lies_outside_it_and_its_pole_inside() {
        // A half annulus (radii 0.8 and 1) in a tilted plane: its area centroid is near the
        // circles' centre, in the hollow.
        let normal = DVec3::new(1.0, 2.0, 3.0).normalize();
        let u = normal.any_orthonormal_vector();
        let v = normal.cross(u);
        let at = |r: f64, a: f64| DVec3::splat(5.0) + (u * a.cos() + v * a.sin()) * r;
        let n = 32;
        let mut crescent: Vec<DVec3> =
            (0..=n).map(|i| at(1.0, std::f64::consts::PI * i as f64 / n as f64)).collect();
        crescent.extend((0..=n).rev().map(|i| at(0.8, std::f64::consts::PI * i as f64 / n as f64)));
        let (centroid, _, _) = polygon_centroid(&crescent, normal).unwrap();
        assert!(!polygon_contains(&crescent, normal, centroid));
        assert!(polygon_contains(&crescent, normal, at(0.9, 1.0)));
        assert!(!polygon_contains(&crescent, normal, at(1.1, 1.0)));
        assert!(!polygon_contains(&crescent, normal, at(0.9, -1.0)));
        // The pole: inside, about mid-thickness (0.1 from either rim, on a grid of 1/16 of
        // the diagonal).
        let (pole, clearance) = polygon_pole(&crescent, normal).unwrap();
        assert!(polygon_contains(&crescent, normal, pole));
        assert!(radii_about(&crescent, pole).0 > 0.07, "{pole}");
        assert_eq!(clearance, radii_about(&crescent, pole).0);
        let disc: Vec<DVec3> =
            (0..n).map(|i| at(1.0, std::f64::consts::TAU * i as f64 / n as f64)).collect();
        let (centroid, _, _) = polygon_centroid(&disc, normal).unwrap();
        assert!(polygon_contains(&disc, normal, centroid));
    }

    #[test]
    fn a_lobe_centre_is_found_from_inside_the_lobe() {
        // Two discs, radii 1 and 1.5, centres 2.3 apart, as one outline with a waist where
        // they overlap: the area centroid lies outside the small disc, the pole is the large
        // one's centre.
        let normal = DVec3::new(3.0, -1.0, 2.0).normalize();
        let u = normal.any_orthonormal_vector();
        let v = normal.cross(u);
        let (small, large) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(1.0, 2.0, 3.0) + u * 2.3);
        // The rims meet at x = 0.878 from the small centre, y = ±0.478: the small disc's arc
        // from there round its far side, then the large disc's round its own.
        let x = (2.3f64.powi(2) + 1.0 - 2.25) / 4.6;
        let y = (1.0 - x * x).sqrt();
        let (from_small, from_large) = (y.atan2(x), y.atan2(x - 2.3));
        let arc = |c: DVec3, r: f64, a0: f64, a1: f64| {
            let n = 128;
            (0..n).map(move |i| {
                let a = a0 + (a1 - a0) * i as f64 / n as f64;
                c + (u * a.cos() + v * a.sin()) * r
            })
        };
        let outline: Vec<DVec3> = arc(small, 1.0, from_small, std::f64::consts::TAU - from_small)
            .chain(arc(large, 1.5, -from_large, from_large))
            .collect();
        let (centroid, _, _) = polygon_centroid(&outline, normal).unwrap();
        assert!(centroid.distance(small) > 1.0, "{centroid}");
        assert!(polygon_pole(&outline, normal).unwrap().0.distance(large) < 0.25);
        // From a point of the small disc, the climb ends at its centre; from one of the large
        // disc, at the large one's.
        for (from, centre, r) in [(small + v * 0.6, small, 1.0), (large - v * 0.9, large, 1.5)] {
            let clearance = radii_about(&outline, from).0;
            let found = lobe_centre(&outline, normal, from, clearance);
            assert!(found.distance(centre) < 0.05 * r, "{found} from {from}: {centre}");
        }
    }
}
