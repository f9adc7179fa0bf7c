//! A generated branching tube together with its known centerline tree.

use std::fmt::Write as _;

use lumen_mesh::Mesh;

use crate::metrics::polyline::{PolylineIndex, Projection};
use crate::truth::dist;
use crate::Truth;

/// A generated branching tube (a [`y_bifurcation`](crate::y_bifurcation) or a
/// [`binary_tree`](crate::binary_tree)) and the centerline tree it was built around.
///
/// Branch 0 is the root; every other branch's parent has a lower index. A branch's
/// [`Truth`] runs from its start (the inlet end for the root, the junction where it leaves its
/// parent for the others) to its end (an outlet, or the junction where its children start),
/// and its radius is constant. The children of a branch start exactly at its last truth point.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TreeTube {
    /// The triangle mesh: one connected, outward-oriented 2-manifold; open, one boundary loop
    /// in the end plane of the inlet and of every outlet, or closed (watertight).
    pub mesh: Mesh,
    /// The true centerline of each branch.
    pub branches: Vec<Truth>,
    /// The parent branch of each branch; `None` for the root.
    pub parents: Vec<Option<usize>>,
    /// One per branch point: junction `i` is the end of the `i`-th branch (in index order)
    /// that has children, where they start.
    pub junctions: Vec<[f64; 3]>,
}

/// Where a point is relative to the nearest branch centerline, from [`BranchLocator::locate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchPoint {
    /// The branch whose centerline is nearest (the lowest index on ties).
    pub branch: usize,
    /// Distance to that centerline, in units of the branch's radius.
    pub distance: f64,
    /// Arc length along the branch of the closest centerline point.
    pub arc_length: f64,
    /// The nearest junction within the given number of radii, if any; a junction's radius is
    /// that of the branch ending there (the widest of the branches meeting there).
    pub junction: Option<usize>,
}

/// Nearest-branch queries on a [`TreeTube`]'s centerlines, indexed once
/// ([`TreeTube::locator`]).
pub struct BranchLocator<'a> {
    tree: &'a TreeTube,
    index: Vec<PolylineIndex<'a>>,
    /// Radius of the branch ending at each junction.
    junction_radius: Vec<f64>,
}

impl std::fmt::Debug for BranchLocator<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // The segment grids are an index, not content worth printing.
        f.debug_struct("BranchLocator")
            .field("branches", &self.index.len())
            .field("junction_radius", &self.junction_radius)
            .finish()
    }
}

impl TreeTube {
    /// The branches whose parent is `branch`, ascending.
    pub fn children(&self, branch: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.parents.len()).filter(move |&b| self.parents[b] == Some(branch))
    }

    /// An index of the branch centerlines for [`BranchLocator::locate`].
    ///
    /// # Panics
    /// If a branch's truth has fewer than two points.
    pub fn locator(&self) -> BranchLocator<'_> {
        let index = self.branches.iter().map(|t| PolylineIndex::new(&t.points)).collect();
        let junction_radius = (0..self.branches.len())
            .filter(|&b| self.children(b).next().is_some())
            .map(|b| self.branches[b].radii.last().copied().unwrap_or(0.0))
            .collect();
        BranchLocator { tree: self, index, junction_radius }
    }

    /// The centerline tree as CSV with header `x,y,z,radius,arc_length,branch,parent`, one
    /// line per truth point, branches in order; `parent` is -1 for the root.
    pub fn to_csv_string(&self) -> String {
        let points = self.branches.iter().map(Truth::len).sum::<usize>();
        let mut out = String::with_capacity(72 * (points + 1));
        out.push_str("x,y,z,radius,arc_length,branch,parent\n");
        for (b, (truth, parent)) in self.branches.iter().zip(&self.parents).enumerate() {
            let parent = parent.map_or(-1, |p| p as i64);
            for ((p, r), s) in truth.points.iter().zip(&truth.radii).zip(&truth.arc_length) {
                // `{}` prints the shortest string that round-trips, so the file is exact.
                let _ = writeln!(out, "{},{},{},{},{},{b},{parent}", p[0], p[1], p[2], r, s);
            }
        }
        out
    }
}

impl BranchLocator<'_> {
    /// The nearest branch centerline to `p`, the distance to it in that branch's radii, and
    /// the nearest junction `J` with `|p - J| <= junction_radii · r_J`.
    ///
    /// # Panics
    /// If the tree has no branches.
    pub fn locate(&self, p: [f64; 3], junction_radii: f64) -> BranchPoint {
        let (branch, proj) = self
            .index
            .iter()
            .map(|index| index.project(&p))
            .enumerate()
            .fold(None, |best: Option<(usize, Projection)>, (b, q)| match best {
                Some((_, bq)) if bq.dist <= q.dist => best,
                _ => Some((b, q)),
            })
            .expect("a tree has a branch");
        let truth = &self.tree.branches[branch];
        let (s0, s1) = (truth.arc_length[proj.seg], truth.arc_length[proj.seg + 1]);
        let r = truth.radii[proj.seg] * (1.0 - proj.u) + truth.radii[proj.seg + 1] * proj.u;
        let junction = self
            .tree
            .junctions
            .iter()
            .zip(&self.junction_radius)
            .enumerate()
            .map(|(j, (q, rj))| (j, dist(q, &p), rj))
            .filter(|&(_, d, rj)| d <= junction_radii * rj)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(j, _, _)| j);
        BranchPoint {
            branch,
            distance: proj.dist / r,
            arc_length: s0 + (s1 - s0) * proj.u,
            junction,
        }
    }
}
