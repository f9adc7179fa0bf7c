//! The maximum inscribed sphere's radius at a centerline point: its distance to the wall.

use glam::DVec3;
use lumen_mesh::{FaceId, HalfEdgeId, Mesh, Topology, VertexId};

/// Most faces one point's search visits; past it the nearest so far is returned (a
/// pathological mesh only: on a tube the search stays within a band of faces around the
/// nearest wall point).
const MAX_FACES: usize = 1 << 16;

/// The distance from `p` to the nearest point of the surface near `candidates` (vertices
/// around `p`, such as its section's): the radius of the largest sphere about `p` that the
/// surface leaves empty, VMTK's MaximumInscribedSphereRadius (which VMTK measures to the
/// nearest vertex; on a coarse mesh the flat faces come a few percent nearer).
///
/// The search descends from the faces around the nearest candidate: a face is searched
/// through while it is no further than the nearest distance so far plus eight times its own
/// sagitta, which carries it across the flat facets' local minima to the wall's. On a tube
/// it visits a few hundred faces about the nearest wall, whatever the mesh's size (a test
/// checks it against all the faces). Being a descent it finds the nearest wall of the valley
/// it starts in: where two folds are nearly as close it may stop at the further one, and a
/// separate part of the surface pressed close (a neighbouring loop of a colon) is not looked
/// at.
pub(crate) fn wall_distance(
    mesh: &Mesh,
    topology: &Topology,
    p: DVec3,
    candidates: impl IntoIterator<Item = VertexId>,
    seen: &mut FaceSet,
) -> f64 {
    let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
    let Some((start, start_distance)) =
        candidates.into_iter().map(|v| (v, pos(v).distance(p))).min_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return f64::INFINITY;
    };
    // Each face's distance, and its slack: eight times the sagitta of its longest edge L on a
    // wall as curved as the section, L² / 8d. (Twice the sagitta misses the nearest face by
    // up to 4% on a 20k-triangle helix.)
    let distance = |f: FaceId, nearest: f64| {
        let [a, b, c] = mesh.triangle(f).map(pos);
        let longest = a.distance_squared(b).max(b.distance_squared(c)).max(c.distance_squared(a));
        (point_triangle_distance(p, a, b, c), longest / nearest.max(f64::MIN_POSITIVE))
    };
    let mut queue: Vec<FaceId> = Vec::new();
    for &h in topology.half_edges_from(start) {
        if seen.insert(h.face()) {
            queue.push(h.face());
        }
    }
    let mut nearest = start_distance;
    while let Some(f) = queue.pop() {
        let (d, slack) = distance(f, nearest);
        nearest = nearest.min(d);
        if d > nearest + slack || seen.len() > MAX_FACES {
            continue;
        }
        for corner in 0..3 {
            let twin = topology.twin(HalfEdgeId::new(f, corner));
            if !twin.is_none() && seen.insert(twin.face()) {
                queue.push(twin.face());
            }
        }
    }
    seen.clear();
    nearest
}

/// A set of faces as a bit per face, cleared by the faces it holds: one per thread, reused
/// from point to point.
pub(crate) struct FaceSet {
    bits: Vec<u64>,
    members: Vec<FaceId>,
}

impl FaceSet {
    pub(crate) fn new(faces: usize) -> Self {
        Self { bits: vec![0; faces.div_ceil(64)], members: Vec::new() }
    }

    /// Adds `f`; whether it was new.
    fn insert(&mut self, f: FaceId) -> bool {
        let (word, bit) = (f.idx() / 64, 1u64 << (f.idx() % 64));
        let new = self.bits[word] & bit == 0;
        if new {
            self.bits[word] |= bit;
            self.members.push(f);
        }
        new
    }

    fn len(&self) -> usize {
        self.members.len()
    }

    fn clear(&mut self) {
        for f in self.members.drain(..) {
            self.bits[f.idx() / 64] = 0;
        }
    }
}

/// Distance from `p` to the triangle `a b c` (closest point by the triangle's Voronoi
/// regions, after Ericson, *Real-Time Collision Detection*, 5.1.5).
pub(crate) fn point_triangle_distance(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ap.length();
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return bp.length();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return p.distance(a + ab * (d1 / (d1 - d3)));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return cp.length();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return p.distance(a + ac * (d2 / (d2 - d6)));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return p.distance(b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
    }
    let denom = va + vb + vc;
    if denom.abs() <= f64::MIN_POSITIVE {
        // A degenerate triangle: its longest edge.
        return [(a, b), (b, c), (c, a)]
            .map(|(u, v)| segment_distance(p, u, v))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
    }
    let (v, w) = (vb / denom, vc / denom);
    p.distance(a + ab * v + ac * w)
}

fn segment_distance(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the distance to a dense sampling of the triangle.
    #[test]
    fn point_triangle_distance_matches_sampling() {
        let (a, b, c) = (DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.5, 1.5, 0.0));
        let n = 400;
        let samples: Vec<DVec3> = (0..=n)
            .flat_map(|i| (0..=n - i).map(move |j| (i, j)))
            .map(|(i, j)| a + (b - a) * (i as f64 / n as f64) + (c - a) * (j as f64 / n as f64))
            .collect();
        for p in [
            DVec3::new(0.7, 0.4, 0.9),
            DVec3::new(-1.0, -1.0, 0.2),
            DVec3::new(3.0, 0.5, -0.4),
            DVec3::new(0.2, 2.5, 0.0),
            DVec3::new(1.5, 1.5, 1.0),
            DVec3::new(1.0, -0.5, 0.0),
        ] {
            let sampled = samples.iter().map(|s| s.distance(p)).fold(f64::INFINITY, f64::min);
            let exact = point_triangle_distance(p, a, b, c);
            assert!(
                exact <= sampled + 1e-12 && sampled - exact < 5e-3,
                "{p}: {exact} vs {sampled}"
            );
        }
        // Degenerate: all three on a line.
        let d = point_triangle_distance(DVec3::new(1.0, 1.0, 0.0), a, b, DVec3::new(1.0, 0.0, 0.0));
        assert!((d - 1.0).abs() < 1e-12);
    }
}
