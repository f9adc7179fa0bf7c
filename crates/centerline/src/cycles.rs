//! Where to cut the cycles of the front's graph (one per handle): at their narrowest piece.

/// No node.
const NONE: u32 = u32::MAX;

/// The pieces whose removal cuts every cycle of the front's graph at its narrowest place.
///
/// The graph joins each piece to its `parent` and its `second` parent (`NONE` where it has
/// none; pieces without a parent are the front's start). A handle gives it a cycle: the front
/// splits at a fork of the surface, the two pieces go round the handle and meet again.
/// Cutting where they meet can leave a spurious tunnel as a branch and the tube itself cut in
/// two; the narrowest piece of the cycle is the tunnel. A maximum spanning tree (Kruskal's,
/// widest edges first) leaves out each cycle's narrowest edge; an edge's width is that of the
/// narrower of its ends that has no other edge, so that taking the piece out cuts the cycle
/// and nothing else off. Edges without such an end are never cut (a cycle made of only
/// those is left: the front then ends one way round it where the pieces meet). The start's
/// pieces are one node from the start, so no cut falls between them.
///
/// Returns the pieces to take out, ascending.
pub(crate) fn narrowest_cuts(parent: &[u32], second: &[u32], width: &[f64]) -> Vec<u32> {
    let n = parent.len();
    let mut degree = vec![0u32; n];
    let edges: Vec<(u32, u32)> = (0..n as u32)
        .flat_map(|d| [(d, parent[d as usize]), (d, second[d as usize])])
        .filter(|&(_, p)| p != NONE)
        .collect();
    for &(a, b) in &edges {
        degree[a as usize] += 1;
        degree[b as usize] += 1;
    }
    // The piece that would be taken out for each edge, and the edge's width.
    let cut_at = |(a, b): (u32, u32)| {
        [a, b]
            .into_iter()
            .filter(|&x| degree[x as usize] == 2 && parent[x as usize] != NONE)
            .min_by(|&x, &y| width[x as usize].total_cmp(&width[y as usize]))
    };
    let key = |e: (u32, u32)| cut_at(e).map_or(f64::INFINITY, |x| width[x as usize]);
    let mut sorted: Vec<(f64, (u32, u32))> = edges.iter().map(|&e| (key(e), e)).collect();
    sorted.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    let mut dsu: Vec<u32> = (0..n as u32).collect();
    let roots: Vec<u32> = (0..n as u32).filter(|&d| parent[d as usize] == NONE).collect();
    for &r in &roots {
        dsu[r as usize] = roots[0];
    }
    let mut cuts = Vec::new();
    for (_, (a, b)) in sorted {
        let (ra, rb) = (find(&mut dsu, a), find(&mut dsu, b));
        if ra != rb {
            dsu[ra.max(rb) as usize] = ra.min(rb);
        } else if let Some(x) = cut_at((a, b)) {
            cuts.push(x);
        }
    }
    cuts.sort_unstable();
    cuts
}

/// A union-find root, halving the path.
pub(crate) fn find(dsu: &mut [u32], mut i: u32) -> u32 {
    while dsu[i as usize] != i {
        let up = dsu[dsu[i as usize] as usize];
        dsu[i as usize] = up;
        i = up;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ring of pieces round a handle: 0 splits into 1 and 2, which run on (3, 5 and 4, 6)
    /// and meet at 7; 8 follows 7.
    fn ring() -> (Vec<u32>, Vec<u32>) {
        let parent = vec![NONE, 0, 0, 1, 2, 3, 4, 5, 7];
        let mut second = vec![NONE; 9];
        second[7] = 6;
        (parent, second)
    }

    #[test]
    fn a_cycle_is_cut_at_its_narrowest_piece() {
        let (parent, second) = ring();
        let width = [5.0, 4.0, 3.0, 4.0, 1.0, 4.0, 3.5, 5.0, 5.0];
        assert_eq!(narrowest_cuts(&parent, &second, &width), vec![4]);
        // The fork (0) and the meeting (7) have other edges: never taken out, however narrow.
        let width = [0.1, 4.0, 3.0, 4.0, 2.0, 4.0, 3.5, 0.1, 5.0];
        assert_eq!(narrowest_cuts(&parent, &second, &width), vec![4]);
    }

    #[test]
    fn a_tree_has_no_cut() {
        let (parent, _) = ring();
        assert!(narrowest_cuts(&parent, &[NONE; 9], &[1.0; 9]).is_empty());
    }

    #[test]
    fn the_start_is_never_taken_out_and_each_handle_is_cut() {
        // Two start pieces, 0 and 1, whose fronts meet at 4 (by 2 and 3).
        let (parent, second) = (vec![NONE, NONE, 0, 1, 2], vec![NONE, NONE, NONE, NONE, 3]);
        assert_eq!(narrowest_cuts(&parent, &second, &[0.1, 0.1, 5.0, 3.0, 5.0]), vec![3]);
        // Two handles in a row, each cut at its own narrow piece.
        let parent = vec![NONE, 0, 0, 1, 3, 4, 4, 5, 7];
        let mut second = vec![NONE; 9];
        (second[3], second[7]) = (2, 6);
        let width = [5.0, 4.0, 1.5, 5.0, 5.0, 2.0, 4.0, 5.0, 5.0];
        assert_eq!(narrowest_cuts(&parent, &second, &width), vec![2, 5]);
    }
}
