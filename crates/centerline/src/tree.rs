//! The result for a branching surface: centerlines joined at junctions.

use crate::centerline::Centerline;

/// Centerlines joined into a tree, or several trees (a forest: one per piece of a mesh).
///
/// A branch starts where its parent ends, at a junction (its first point is the junction's
/// point); a root starts at an inlet. A non-branching tube is one root branch.
#[derive(Clone, Debug, PartialEq)]
pub struct CenterlineTree {
    /// The branches, every parent before its children.
    pub branches: Vec<Centerline>,
    /// The branch each branch leaves from; `None` for a root.
    pub parents: Vec<Option<usize>>,
    /// Where branches meet.
    pub junctions: Vec<Junction>,
    /// Cycles of the surface (handles) cut to make it a tree.
    pub cycles_cut: usize,
    /// Whether each branch ends at an opening of the surface (a boundary loop), rather than
    /// blind (a cap, the far wall of a pouch) or where its children start.
    pub open_ends: Vec<bool>,
}

/// A point where a branch ends and its children start.
#[derive(Clone, Debug, PartialEq)]
pub struct Junction {
    /// The junction's position: the last point of `parent` and the first of each child.
    pub point: [f64; 3],
    /// The branch that ends here.
    pub parent: usize,
    /// The branches that start here.
    pub children: Vec<usize>,
}

impl CenterlineTree {
    /// A tree of one branch.
    pub fn single(centerline: Centerline) -> Self {
        Self::roots(vec![centerline])
    }

    /// A forest of unconnected branches, each a root.
    pub fn roots(branches: Vec<Centerline>) -> Self {
        let parents = vec![None; branches.len()];
        let open_ends = vec![false; branches.len()];
        Self { branches, parents, junctions: Vec::new(), cycles_cut: 0, open_ends }
    }

    /// Appends the branches of `other` as further trees of this forest.
    pub fn append(&mut self, other: CenterlineTree) {
        let offset = self.branches.len();
        self.branches.extend(other.branches);
        self.parents.extend(other.parents.into_iter().map(|p| p.map(|p| p + offset)));
        self.junctions.extend(other.junctions.into_iter().map(|j| Junction {
            point: j.point,
            parent: j.parent + offset,
            children: j.children.into_iter().map(|c| c + offset).collect(),
        }));
        self.cycles_cut += other.cycles_cut;
        self.open_ends.extend(other.open_ends);
    }

    /// Number of branches.
    pub fn len(&self) -> usize {
        self.branches.len()
    }

    /// Whether it has no branches.
    pub fn is_empty(&self) -> bool {
        self.branches.is_empty()
    }

    /// Total length of all branches.
    pub fn length(&self) -> f64 {
        self.branches.iter().map(Centerline::length).sum()
    }

    /// The branches from a root to the leaf farthest from it along the tree, in order: the
    /// end-to-end path of a tube with side branches. A leaf at an opening is taken over any
    /// blind one: an open tube runs between its openings, whatever pouch it has. (Of a forest,
    /// the longest such path.)
    pub fn trunk(&self) -> Vec<usize> {
        let reach = self.reach();
        (0..self.len())
            .max_by(|&x, &y| self.farther(&reach, x, y))
            .map_or_else(Vec::new, |leaf| self.path_to(leaf))
    }

    /// Which of two branch ends a trunk prefers: one at an opening, then the farther.
    fn farther(&self, reach: &[f64], x: usize, y: usize) -> std::cmp::Ordering {
        self.ends_open(x).cmp(&self.ends_open(y)).then(reach[x].total_cmp(&reach[y]))
    }

    /// Whether branch `b` ends at an opening (see [`CenterlineTree::open_ends`]).
    pub fn ends_open(&self, b: usize) -> bool {
        self.open_ends.get(b).copied().unwrap_or(false)
    }

    /// The branches of [`CenterlineTree::trunk`] joined into one centerline (each junction
    /// once).
    pub fn trunk_centerline(&self) -> Option<Centerline> {
        self.joined(&self.trunk())
    }

    /// Each tree of the forest reduced to its trunk, one root branch per tree: the
    /// end-to-end centerline of a tube whose side pouches (or loops touching along a fold)
    /// split the front.
    pub fn trunks(&self) -> CenterlineTree {
        let reach = self.reach();
        let mut root = vec![0; self.len()];
        let mut farthest: Vec<Option<usize>> = vec![None; self.len()];
        for b in 0..self.len() {
            root[b] = self.parents[b].map_or(b, |p| root[p]);
            let best = &mut farthest[root[b]];
            if best.is_none_or(|f| self.farther(&reach, b, f).is_gt()) {
                *best = Some(b);
            }
        }
        let (branches, open_ends) = farthest
            .iter()
            .flatten()
            .filter_map(|&leaf| Some((self.joined(&self.path_to(leaf))?, self.ends_open(leaf))))
            .unzip();
        CenterlineTree { cycles_cut: self.cycles_cut, open_ends, ..Self::roots(branches) }
    }

    /// Length along the tree from a root to the end of each branch.
    fn reach(&self) -> Vec<f64> {
        let mut reach = vec![0.0; self.len()];
        for b in 0..self.len() {
            reach[b] = self.parents[b].map_or(0.0, |p| reach[p]) + self.branches[b].length();
        }
        reach
    }

    /// The branches from a root down to `leaf`, in order.
    fn path_to(&self, mut b: usize) -> Vec<usize> {
        let mut path = vec![b];
        while let Some(p) = self.parents[b] {
            path.push(p);
            b = p;
        }
        path.reverse();
        path
    }

    /// The branches of `path` joined into one centerline (each junction once).
    fn joined(&self, path: &[usize]) -> Option<Centerline> {
        let parts: Vec<(&Centerline, usize)> = path
            .iter()
            .enumerate()
            .map(|(k, &b)| (&self.branches[b], usize::from(k > 0)))
            .collect();
        Centerline::concatenated(&parts)
    }

    /// Points in all branches (a junction counts once per branch it is on).
    pub fn point_count(&self) -> usize {
        self.branches.iter().map(Centerline::len).sum()
    }

    /// A tree of one root re-rooted at the end of the longest path between two of its
    /// branch ends, where that path is longer than any from the root's start by more than
    /// `margin`; as it was otherwise. Of the path's two ends the one nearer the root's start
    /// becomes the root, so the tree keeps its direction. The root's start counts as blind.
    ///
    /// For a closed surface, whose root starts at a far end found by hops: at a colon's
    /// caecum the appendix tip and the caecum's pole can lie in one last layer, and which
    /// the sweep takes follows the triangulation. From the pole the appendix is a branch,
    /// and the path from its end, along the tree, is the longer.
    pub(crate) fn rooted_at_longest_path(self, margin: f64) -> CenterlineTree {
        let roots = self.parents.iter().filter(|p| p.is_none()).count();
        if roots != 1 || self.branches.iter().any(Centerline::is_empty) {
            return self;
        }
        let reach = self.reach();
        let mut has_children = vec![false; self.len()];
        self.parents.iter().flatten().for_each(|&p| has_children[p] = true);
        let leaves: Vec<usize> = (0..self.len()).filter(|&b| !has_children[b]).collect();
        let paths: Vec<Vec<usize>> = leaves.iter().map(|&b| self.path_to(b)).collect();
        let from_root = leaves.iter().map(|&b| reach[b]).fold(0.0, f64::max);
        let mut best = (from_root + margin, None);
        for (i, (&x, px)) in leaves.iter().zip(&paths).enumerate() {
            for (&y, py) in leaves.iter().zip(&paths).skip(i + 1) {
                // The two paths part at the end of the last branch they share.
                let shared = px.iter().zip(py).take_while(|(a, b)| a == b).count();
                let fork = reach[px[shared - 1]];
                let length = reach[x] + reach[y] - 2.0 * fork;
                if length > best.0 {
                    best = (length, Some(if reach[x] <= reach[y] { x } else { y }));
                }
            }
        }
        match best.1 {
            Some(leaf) => self.rerooted(leaf),
            None => self,
        }
    }

    /// The tree (of one root, no branch empty) re-rooted at the end of branch `leaf`, which
    /// has no children: the branches between it and the root run the other way, the rest as
    /// they did.
    fn rerooted(&self, leaf: usize) -> CenterlineTree {
        // Nodes: the root's start, each junction, each other branch end; a branch joins its
        // start node to its end node.
        let n = self.len();
        let mut start = vec![0; n];
        let mut end = vec![usize::MAX; n];
        let mut nodes = 1;
        for jn in &self.junctions {
            end[jn.parent] = nodes;
            jn.children.iter().for_each(|&c| start[c] = nodes);
            nodes += 1;
        }
        for e in end.iter_mut().filter(|e| **e == usize::MAX) {
            *e = nodes;
            nodes += 1;
        }
        let mut at: Vec<Vec<usize>> = vec![Vec::new(); nodes];
        for b in 0..n {
            at[start[b]].push(b);
            at[end[b]].push(b);
        }
        // Breadth first from the new root: each branch leaves the node it is reached from.
        let mut order: Vec<(usize, bool, Option<usize>)> = Vec::with_capacity(n);
        let mut seen = vec![false; n];
        let mut queue = vec![(end[leaf], None)];
        let mut junctions = Vec::new();
        let mut next = 0;
        while next < queue.len() {
            let (node, via) = queue[next];
            next += 1;
            let mut children = Vec::new();
            for &b in &at[node] {
                if std::mem::replace(&mut seen[b], true) {
                    continue;
                }
                let forward = start[b] == node;
                children.push(order.len());
                queue.push((if forward { end[b] } else { start[b] }, Some(order.len())));
                order.push((b, forward, via));
            }
            if let (Some(parent), false) = (via, children.is_empty()) {
                let (b, forward, _) = order[parent];
                let line = &self.branches[b];
                let point = if forward { line.points.last() } else { line.points.first() };
                junctions.push(Junction {
                    point: *point.expect("a branch has points"),
                    parent,
                    children,
                });
            }
        }
        let line = |&(b, forward, _): &(usize, bool, Option<usize>)| match forward {
            true => self.branches[b].clone(),
            false => self.branches[b].reversed(),
        };
        let branches = order.iter().map(line).collect();
        let parents = order.iter().map(|&(_, _, via)| via).collect();
        let open_ends = order.iter().map(|&(b, forward, _)| forward && self.ends_open(b)).collect();
        CenterlineTree { branches, parents, junctions, cycles_cut: self.cycles_cut, open_ends }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::centerline::Method;

    fn line(points: &[[f64; 3]]) -> Centerline {
        Centerline::new(points.to_vec(), vec![1.0; points.len()], Method::Planar)
    }

    #[test]
    fn trunks_follow_each_tree_to_its_farthest_end() {
        // A fork at (1, 0, 0) into a short and a long child, and a separate straight tree.
        let mut forest = CenterlineTree {
            branches: vec![
                line(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
                line(&[[1.0, 0.0, 0.0], [1.0, 2.0, 0.0]]),
                line(&[[1.0, 0.0, 0.0], [1.0, -2.0, 0.0], [1.0, -5.0, 0.0]]),
            ],
            parents: vec![None, Some(0), Some(0)],
            junctions: vec![Junction { point: [1.0, 0.0, 0.0], parent: 0, children: vec![1, 2] }],
            cycles_cut: 1,
            open_ends: vec![false; 3],
        };
        forest.append(CenterlineTree::single(line(&[[9.0, 0.0, 0.0], [9.0, 0.0, 3.0]])));
        let trunks = forest.trunks();
        assert_eq!(trunks.len(), 2);
        assert_eq!(trunks.parents, vec![None, None]);
        assert!(trunks.junctions.is_empty());
        assert_eq!(trunks.cycles_cut, 1);
        // The junction once: root, then the long child.
        assert_eq!(
            trunks.branches[0].points,
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, -2.0, 0.0], [1.0, -5.0, 0.0]]
        );
        assert!((trunks.branches[0].length() - 6.0).abs() < 1e-12);
        assert_eq!(trunks.branches[1], forest.branches[3]);
        assert_eq!(forest.trunk(), vec![0, 2]);

        // The short child ending at an opening: the trunk goes there, past the longer blind
        // one, and says it ends open.
        forest.open_ends[1] = true;
        assert_eq!(forest.trunk(), vec![0, 1]);
        let trunks = forest.trunks();
        assert_eq!(
            trunks.branches[0].points,
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 2.0, 0.0]]
        );
        assert_eq!(trunks.open_ends, vec![true, false]);
    }

    #[test]
    fn a_tree_is_rooted_at_its_longest_paths_end_nearer_its_root() {
        // A root of 1 to a fork at (1, 0, 0); a child of 4 and one of 3 that forks again at
        // (1, -3, 0) into children of 1 and 2. From the root's start the longest path is 6;
        // from the end of the child of 4 to that of 2 it is 9.
        let tree = CenterlineTree {
            branches: vec![
                line(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
                line(&[[1.0, 0.0, 0.0], [1.0, 2.0, 0.0], [1.0, 4.0, 0.0]]),
                line(&[[1.0, 0.0, 0.0], [1.0, -3.0, 0.0]]),
                line(&[[1.0, -3.0, 0.0], [2.0, -3.0, 0.0]]),
                line(&[[1.0, -3.0, 0.0], [1.0, -5.0, 0.0]]),
            ],
            parents: vec![None, Some(0), Some(0), Some(2), Some(2)],
            junctions: vec![
                Junction { point: [1.0, 0.0, 0.0], parent: 0, children: vec![1, 2] },
                Junction { point: [1.0, -3.0, 0.0], parent: 2, children: vec![3, 4] },
            ],
            cycles_cut: 2,
            open_ends: vec![false; 5],
        };
        // Not by more than the margin: as it was.
        assert_eq!(tree.clone().rooted_at_longest_path(3.5), tree);

        let rooted = tree.clone().rooted_at_longest_path(1.0);
        assert_eq!(rooted.len(), 5);
        assert_eq!(rooted.cycles_cut, 2);
        assert!((rooted.length() - tree.length()).abs() < 1e-12);
        // The child of 4 (its end 5 from the root's start, against 6 for the other end),
        // run backwards, is the root now.
        assert_eq!(rooted.parents[0], None);
        assert_eq!(
            rooted.branches[0].points,
            vec![[1.0, 4.0, 0.0], [1.0, 2.0, 0.0], [1.0, 0.0, 0.0]]
        );
        assert_eq!(rooted.parents.iter().filter(|p| p.is_none()).count(), 1);
        for (b, p) in rooted.parents.iter().enumerate() {
            if let Some(p) = *p {
                assert!(p < b, "parents first");
                assert_eq!(rooted.branches[p].points.last(), rooted.branches[b].points.first());
            }
        }
        for jn in &rooted.junctions {
            assert_eq!(rooted.branches[jn.parent].points.last(), Some(&jn.point));
            for &c in &jn.children {
                assert_eq!(rooted.parents[c], Some(jn.parent));
                assert_eq!(rooted.branches[c].points.first(), Some(&jn.point));
            }
        }
        assert_eq!(rooted.junctions.len(), 2);
        // The old root's start is a branch end, and the trunk is the longest path.
        assert!(rooted.branches.iter().any(|b| b.points.last() == Some(&[0.0, 0.0, 0.0])));
        let trunk = rooted.trunk_centerline().unwrap();
        assert!((trunk.length() - 9.0).abs() < 1e-12);
        assert_eq!(trunk.points.first(), Some(&[1.0, 4.0, 0.0]));
        assert_eq!(trunk.points.last(), Some(&[1.0, -5.0, 0.0]));
    }
}
