//! Inlet and outlet: the external vertices split in two (the paper's section 2.2).

use lumen_mesh::{Csr, Mesh, VertexId};

/// The two clusters of external vertices: the moving section (inlet) and the reference
/// section (outlet).
#[derive(Clone, Debug, PartialEq)]
pub struct EndSections {
    /// Where the front starts.
    pub inlet: Vec<VertexId>,
    /// Where the front stops.
    pub outlet: Vec<VertexId>,
}

/// Splits the external vertices into two clusters by single-linkage agglomerative
/// hierarchical clustering, cutting the dendrogram at two clusters.
///
/// Single linkage merges clusters in order of their closest pair, so its two-cluster cut is
/// the minimum spanning tree without its longest edge. Each boundary loop is chained by its
/// own edges; if the longest loop edge is shorter than the gap between the two loops, every
/// loop is merged before any two loops are, and the two clusters are exactly the two loops.
/// That condition is checked in O(n log n) over the n external vertices (a sorted grid), so
/// the usual case never builds the O(n²) linkage. When it fails (loops closer than their own
/// edge lengths) the exact clustering runs on the vertices themselves (Prim, O(n²)).
///
/// The inlet is the cluster with the longer boundary (the larger opening); on a tie (relative
/// difference under 1e-6) the cluster holding the lowest vertex index. `reverse` swaps them.
pub fn end_sections(mesh: &Mesh, loops: &Csr<VertexId>, reverse: bool) -> EndSections {
    debug_assert_eq!(loops.len(), 2);
    let (a, b) = if loops_are_the_clusters(mesh, loops) {
        (loops.group(0).to_vec(), loops.group(1).to_vec())
    } else {
        let all: Vec<VertexId> = loops.values().to_vec();
        single_linkage_two_clusters(mesh, &all)
    };
    let (pa, pb) = (perimeter(mesh, &a), perimeter(mesh, &b));
    let a_first = if (pa - pb).abs() <= 1e-6 * pa.max(pb) {
        a.iter().min() < b.iter().min()
    } else {
        pa > pb
    };
    let (inlet, outlet) = if a_first != reverse { (a, b) } else { (b, a) };
    EndSections { inlet, outlet }
}

fn pos(mesh: &Mesh, v: VertexId) -> [f64; 3] {
    mesh.position(v).map(f64::from)
}

fn dist2(p: [f64; 3], q: [f64; 3]) -> f64 {
    (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)
}

/// Length of the closed polyline through the vertices in order.
pub(crate) fn perimeter(mesh: &Mesh, cycle: &[VertexId]) -> f64 {
    let n = cycle.len();
    (0..n).map(|i| dist2(pos(mesh, cycle[i]), pos(mesh, cycle[(i + 1) % n])).sqrt()).sum()
}

/// Whether every loop edge is shorter than the closest approach of the two loops.
fn loops_are_the_clusters(mesh: &Mesh, loops: &Csr<VertexId>) -> bool {
    let longest = loops
        .iter()
        .map(|l| {
            let n = l.len();
            (0..n).map(|i| dist2(pos(mesh, l[i]), pos(mesh, l[(i + 1) % n]))).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
        .sqrt();
    // Zero-length loop edges (or NaN) give no usable scale.
    if longest.is_nan() || longest <= 0.0 {
        return false;
    }
    // Bucket loop 1 into cells of the longest edge's size; any pair closer than that lies in
    // neighbouring cells.
    let cell = |p: [f64; 3]| p.map(|c| (c / longest).floor() as i64);
    let mut grid: Vec<([i64; 3], VertexId)> =
        loops.group(1).iter().map(|&v| (cell(pos(mesh, v)), v)).collect();
    grid.sort_unstable();
    let limit = longest * longest;
    !loops.group(0).iter().any(|&u| {
        let p = pos(mesh, u);
        let c = cell(p);
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dz| {
                    let key = [c[0] + dx, c[1] + dy, c[2] + dz];
                    let start = grid.partition_point(|(k, _)| *k < key);
                    grid[start..]
                        .iter()
                        .take_while(|(k, _)| *k == key)
                        .any(|&(_, v)| dist2(p, pos(mesh, v)) <= limit)
                })
            })
        })
    })
}

/// Exact single-linkage two-cluster cut: Prim's minimum spanning tree over the points, then
/// the tree without its longest edge.
fn single_linkage_two_clusters(mesh: &Mesh, vs: &[VertexId]) -> (Vec<VertexId>, Vec<VertexId>) {
    let n = vs.len();
    let p: Vec<[f64; 3]> = vs.iter().map(|&v| pos(mesh, v)).collect();
    let mut in_tree = vec![false; n];
    let mut best = vec![f64::INFINITY; n];
    let mut link = vec![0usize; n];
    let mut parent = vec![usize::MAX; n];
    let mut order = Vec::with_capacity(n);
    best[0] = 0.0;
    for _ in 0..n {
        let u =
            (0..n).filter(|&i| !in_tree[i]).min_by(|&i, &j| best[i].total_cmp(&best[j])).unwrap();
        in_tree[u] = true;
        parent[u] = if order.is_empty() { usize::MAX } else { link[u] };
        order.push(u);
        for w in 0..n {
            let d = dist2(p[u], p[w]);
            if !in_tree[w] && d < best[w] {
                best[w] = d;
                link[w] = u;
            }
        }
    }
    // Cut the longest tree edge; the subtree below it is one cluster.
    let cut = (1..n).map(|i| order[i]).max_by(|&i, &j| best[i].total_cmp(&best[j])).unwrap();
    let mut side = vec![false; n];
    for &u in &order {
        side[u] = u == cut || (parent[u] != usize::MAX && side[parent[u]]);
    }
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for i in 0..n {
        if side[i] {
            b.push(vs[i])
        } else {
            a.push(vs[i])
        }
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(n: u32, z: f32, r: f32) -> Vec<[f32; 3]> {
        (0..n)
            .map(|i| {
                let t = i as f32 / n as f32 * std::f32::consts::TAU;
                [r * t.cos(), r * t.sin(), z]
            })
            .collect()
    }

    #[test]
    fn exact_linkage_agrees_with_the_loop_shortcut_on_far_apart_loops() {
        let mut positions = ring(12, 0.0, 1.0);
        positions.extend(ring(8, 5.0, 2.0));
        let mesh = Mesh { positions: positions.into(), triangles: Default::default() };
        let loops = Csr::from_parts(vec![0, 12, 20], (0..20).map(VertexId).collect());
        assert!(loops_are_the_clusters(&mesh, &loops));
        let (mut a, mut b) = single_linkage_two_clusters(&mesh, loops.values());
        a.sort();
        b.sort();
        let (small, big) = if a.len() < b.len() { (a, b) } else { (b, a) };
        assert_eq!(big, loops.group(0));
        assert_eq!(small, loops.group(1));
        // The larger opening (radius 2) is the inlet, unless reversed.
        assert_eq!(end_sections(&mesh, &loops, false).inlet, loops.group(1));
        assert_eq!(end_sections(&mesh, &loops, true).inlet, loops.group(0));
    }

    /// Single linkage as its definition reads: merge the two clusters with the closest pair
    /// of points until two are left.
    fn agglomerate_to_two(mesh: &Mesh, vs: &[VertexId]) -> Vec<Vec<VertexId>> {
        let mut clusters: Vec<Vec<VertexId>> = vs.iter().map(|&v| vec![v]).collect();
        while clusters.len() > 2 {
            let linkage = |a: &[VertexId], b: &[VertexId]| {
                let d = |u: &VertexId, w: &VertexId| dist2(pos(mesh, *u), pos(mesh, *w));
                a.iter().flat_map(|u| b.iter().map(move |w| d(u, w))).fold(f64::INFINITY, f64::min)
            };
            let (mut best, mut pair) = (f64::INFINITY, (0, 1));
            for i in 0..clusters.len() {
                for j in i + 1..clusters.len() {
                    let d = linkage(&clusters[i], &clusters[j]);
                    if d < best {
                        (best, pair) = (d, (i, j));
                    }
                }
            }
            let merged = clusters.swap_remove(pair.1);
            clusters[pair.0].extend(merged);
        }
        for c in &mut clusters {
            c.sort();
        }
        clusters.sort();
        clusters
    }

    #[test]
    fn close_loops_fall_back_to_exact_linkage() {
        // Two coarse rings 0.5 apart whose edges are longer than the gap, nudged so that no two
        // distances tie: the vertices pair up across the gap, so the two clusters are not the
        // two loops.
        let mut positions = ring(4, 0.0, 3.0);
        positions.extend(ring(4, 0.5, 3.0));
        for (i, p) in positions.iter_mut().enumerate() {
            p[0] += 0.05 * (i * i % 7) as f32;
            p[1] += 0.03 * (i * 5 % 11) as f32;
        }
        let mesh = Mesh { positions: positions.into(), triangles: Default::default() };
        let loops = Csr::from_parts(vec![0, 4, 8], (0..8).map(VertexId).collect());
        assert!(!loops_are_the_clusters(&mesh, &loops));
        let ends = end_sections(&mesh, &loops, false);
        let mut ours = [ends.inlet.clone(), ends.outlet.clone()];
        for c in &mut ours {
            c.sort();
        }
        ours.sort();
        assert_eq!(ours.to_vec(), agglomerate_to_two(&mesh, loops.values()));
        assert!(ours.iter().all(|c| c.iter().any(|v| v.0 < 4) && c.iter().any(|v| v.0 >= 4)));
    }

    #[test]
    fn exact_linkage_agrees_with_merging_closest_clusters() {
        // Scattered points in two loose clumps, none tied (a fixed pseudo-random sequence).
        let mut state = 12_345u32;
        let mut next = || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1 << 24) as f32
        };
        for n in [5, 13, 30] {
            let positions: Vec<[f32; 3]> = (0..n)
                .map(|i| {
                    let shift = if i % 3 == 0 { 4.0 } else { 0.0 };
                    [next() * 3.0 + shift, next() * 3.0, next() * 3.0]
                })
                .collect();
            let mesh = Mesh { positions: positions.into(), triangles: Default::default() };
            let vs: Vec<VertexId> = (0..n).map(VertexId).collect();
            let (mut a, mut b) = single_linkage_two_clusters(&mesh, &vs);
            a.sort();
            b.sort();
            let mut ours = vec![a, b];
            ours.sort();
            assert_eq!(ours, agglomerate_to_two(&mesh, &vs), "{n} points");
        }
    }
}
