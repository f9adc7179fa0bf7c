//! A mesh in several pieces, as real pipelines deliver them: the same tube twice (a doubled
//! shell, or two copies a fraction of a voxel apart), overlapping segments, and an organ cut
//! into segments to be joined in order.

use glam::DVec3;

use crate::centerline::Centerline;
use crate::cycles::find;
use crate::tree::CenterlineTree;

/// A point runs inside a tube already kept when it lies within this fraction of its own
/// section radius of that tube's centerline: two distinct tubes side by side are at least the
/// sum of their radii apart.
const COINCIDE: f64 = 0.5;

/// A piece that coincides with kept ones over this fraction of its length is the same tube
/// again.
const DOUBLED: f64 = 0.9;

/// The trees of a mesh's pieces (largest piece first) as one forest, each tube once: a tree
/// that runs within half its radius of the centerlines kept before it over 90% of its length
/// is dropped, and a one-branch tree loses the ends that run there (the overlap of two
/// segments). Returns the forest and how many trees were dropped.
pub fn merge_pieces(trees: Vec<CenterlineTree>) -> (CenterlineTree, usize) {
    let mut forest = CenterlineTree::roots(Vec::new());
    // Each kept branch's bounding box, to pass over the far ones.
    let mut boxes: Vec<([f64; 3], [f64; 3])> = Vec::new();
    let mut dropped = 0;
    for tree in trees {
        let covered: Vec<Vec<bool>> = tree
            .branches
            .iter()
            .map(|b| {
                (0..b.len())
                    .map(|i| {
                        let (p, reach) = (b.points[i], COINCIDE * b.section_radii[i]);
                        forest.branches.iter().zip(&boxes).any(|(kept, (lo, hi))| {
                            (0..3).all(|k| p[k] >= lo[k] - reach && p[k] <= hi[k] + reach)
                                && runs_within(kept, p, reach)
                        })
                    })
                    .collect()
            })
            .collect();
        let total = tree.length();
        let inside: f64 =
            tree.branches.iter().zip(&covered).map(|(b, c)| covered_length(b, c)).sum();
        if total > 0.0 && inside >= DOUBLED * total {
            dropped += 1;
            continue;
        }
        let mut tree = tree;
        if tree.len() == 1 {
            let c = &covered[0];
            let first = c.iter().position(|&x| !x).unwrap_or(0);
            let end = c.iter().rposition(|&x| !x).map_or(c.len(), |i| i + 1);
            // Keep the step into the overlap at each trimmed end: the segments then meet.
            let (first, end) = (first.saturating_sub(1), (end + 1).min(c.len()));
            tree.branches[0] = slice(&tree.branches[0], first, end);
        }
        boxes.extend(tree.branches.iter().map(|b| {
            let lo = [0, 1, 2].map(|k| b.points.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min));
            let hi =
                [0, 1, 2].map(|k| b.points.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max));
            (lo, hi)
        }));
        forest.append(tree);
    }
    (forest, dropped)
}

/// The forest's trees joined end to end into one path, for an organ delivered as segments:
/// each tree's trunk, then, nearest first, two free ends of different paths joined until one
/// path is left (the gap between two segments a straight step). The first tree (the largest
/// piece) keeps its direction.
pub fn chained(forest: &CenterlineTree) -> CenterlineTree {
    let mut paths = forest.trunks().branches;
    paths.retain(|p| !p.is_empty());
    let k = paths.len();
    if k <= 1 {
        return CenterlineTree { cycles_cut: forest.cycles_cut, ..CenterlineTree::roots(paths) };
    }
    // End 2 i is path i's first point, 2 i + 1 its last.
    let end = |e: usize| {
        let p = &paths[e / 2].points;
        DVec3::from(if e.is_multiple_of(2) { p[0] } else { p[p.len() - 1] })
    };
    let mut pairs: Vec<(f64, usize, usize)> = (0..2 * k)
        .flat_map(|a| ((a / 2 + 1) * 2..2 * k).map(move |b| (a, b)))
        .map(|(a, b)| (end(a).distance(end(b)), a, b))
        .collect();
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut dsu: Vec<u32> = (0..k as u32).collect();
    let mut link = vec![usize::MAX; 2 * k];
    for (_, a, b) in pairs {
        let (ra, rb) = (find(&mut dsu, (a / 2) as u32), find(&mut dsu, (b / 2) as u32));
        if ra != rb && link[a] == usize::MAX && link[b] == usize::MAX {
            link[a] = b;
            link[b] = a;
            dsu[ra as usize] = rb;
        }
    }
    // Walk from a free end; run the other way if that takes path 0 backwards.
    let start = (0..2 * k).find(|&e| link[e] == usize::MAX).expect("a path has two free ends");
    let mut order = Vec::with_capacity(k);
    let mut e = start;
    loop {
        order.push(e);
        match link[e ^ 1] {
            usize::MAX => break,
            next => e = next,
        }
    }
    if order.contains(&1) {
        order = order.iter().rev().map(|&e| e ^ 1).collect();
    }
    let pieces: Vec<Centerline> = order
        .iter()
        .map(|&e| if e.is_multiple_of(2) { paths[e / 2].clone() } else { paths[e / 2].reversed() })
        .collect();
    // A piece trimmed to an overlap starts where the one before ends: that point once.
    let parts: Vec<(&Centerline, usize)> = pieces
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let repeats = i > 0 && pieces[i - 1].points.last() == p.points.first();
            (p, usize::from(repeats))
        })
        .collect();
    let line = Centerline::concatenated(&parts).expect("k > 1 paths");
    CenterlineTree { cycles_cut: forest.cycles_cut, ..CenterlineTree::single(line) }
}

/// Whether `p` lies within `reach` of `line`, beside it rather than past either end.
fn runs_within(line: &Centerline, p: [f64; 3], reach: f64) -> bool {
    let (p, pts) = (DVec3::from(p), &line.points);
    let last = pts.len().saturating_sub(2);
    // The nearest point of the polyline, and whether it is an end that `p` lies beyond.
    let mut best = (f64::INFINITY, false);
    for i in 0..pts.len().saturating_sub(1) {
        let (a, b) = (DVec3::from(pts[i]), DVec3::from(pts[i + 1]));
        let ab = b - a;
        let t = (p - a).dot(ab) / ab.length_squared().max(f64::MIN_POSITIVE);
        let past = (i == 0 && t < 0.0) || (i == last && t > 1.0);
        let d = p.distance(a + ab * t.clamp(0.0, 1.0));
        if d < best.0 {
            best = (d, past);
        }
    }
    best.0 <= reach && !best.1
}

/// Length of the steps of `line` between two covered points.
fn covered_length(line: &Centerline, covered: &[bool]) -> f64 {
    (1..line.len())
        .filter(|&i| covered[i - 1] && covered[i])
        .map(|i| line.arc_length[i] - line.arc_length[i - 1])
        .sum()
}

/// Points `first..end` of `line`.
fn slice(line: &Centerline, first: usize, end: usize) -> Centerline {
    Centerline::with_section_radii(
        line.points[first..end].to_vec(),
        line.radii[first..end].to_vec(),
        line.section_radii[first..end].to_vec(),
        line.method,
    )
    .with_section_areas(line.section_areas[first..end].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::centerline::Method;

    /// A straight line of `n` points from `a` to `b`, radius `r`.
    fn line(a: [f64; 3], b: [f64; 3], n: usize, r: f64) -> Centerline {
        let points = (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                [0, 1, 2].map(|k| a[k] + t * (b[k] - a[k]))
            })
            .collect();
        Centerline::new(points, vec![r; n], Method::Planar)
    }

    #[test]
    fn a_tube_twice_is_kept_once_and_tubes_side_by_side_twice() {
        let a = CenterlineTree::single(line([0.0; 3], [100.0, 0.0, 0.0], 51, 5.0));
        // The same tube, a fraction of its radius off.
        let again = CenterlineTree::single(line([0.5, 0.3, 0.0], [99.0, 0.3, 0.0], 40, 4.8));
        // A tube touching it: the sum of the radii apart.
        let beside = CenterlineTree::single(line([0.0, 10.0, 0.0], [100.0, 10.0, 0.0], 51, 5.0));
        let (forest, dropped) = merge_pieces(vec![a.clone(), again, beside.clone()]);
        assert_eq!(dropped, 1);
        assert_eq!(forest.branches, [a.branches[0].clone(), beside.branches[0].clone()]);
    }

    #[test]
    fn overlapping_segments_lose_the_overlap() {
        let a = CenterlineTree::single(line([0.0; 3], [60.0, 0.0, 0.0], 61, 5.0));
        let b = CenterlineTree::single(line([40.0, 0.0, 0.0], [100.0, 0.0, 0.0], 61, 5.0));
        let (forest, dropped) = merge_pieces(vec![a, b]);
        assert_eq!((dropped, forest.len()), (0, 2));
        let kept = &forest.branches[1];
        // Trimmed to start at the first segment's end (x = 60), one step before it leaves.
        assert_eq!(kept.points[0], [60.0, 0.0, 0.0]);
        assert_eq!(kept.points.last(), Some(&[100.0, 0.0, 0.0]));
    }

    #[test]
    fn segments_chain_in_order_along_the_organ() {
        // An L-shaped organ in four segments, given out of order and two of them backwards.
        let s = [
            line([0.0; 3], [30.0, 0.0, 0.0], 31, 3.0),
            line([31.0, 0.0, 0.0], [60.0, 0.0, 0.0], 30, 3.0),
            line([61.0, 0.0, 0.0], [61.0, 30.0, 0.0], 31, 3.0),
            line([61.0, 31.0, 0.0], [61.0, 60.0, 0.0], 30, 3.0),
        ];
        let forest = CenterlineTree::roots(vec![
            s[1].clone(),
            s[3].reversed(),
            s[0].reversed(),
            s[2].clone(),
        ]);
        let chain = chained(&forest);
        assert_eq!(chain.len(), 1);
        let points = &chain.branches[0].points;
        assert_eq!(points.len(), 122);
        // The first tree (s[1], x rising) keeps its direction: the chain runs s0 s1 s2 s3.
        assert_eq!(points[0], [0.0; 3]);
        assert_eq!(points.last(), Some(&[61.0, 60.0, 0.0]));
        let step = |w: &[[f64; 3]]| DVec3::from(w[0]).distance(DVec3::from(w[1]));
        assert!(points.windows(2).all(|w| step(w) <= 1.0 + 1e-9));
    }
}
