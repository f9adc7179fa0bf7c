//! The breadth-first front split into branches where it splits: the level sets' graph.

use lumen_mesh::{Csr, Mesh, Topology, VertexId};
use rayon::prelude::*;

use crate::cycles::{find, narrowest_cuts};
use crate::planar::ring;
use crate::sections::{Joins, Sections};

/// The sections of one branch of the front, in order from where it starts.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BranchSections {
    /// Each level's piece of the front in this branch; an outlet loop the branch ends at is
    /// its last section.
    pub sections: Sections,
    /// The branch this one split from.
    pub parent: Option<usize>,
    /// The outlet loop (index into the outlets given) the branch ends at.
    pub outlet: Option<usize>,
}

/// The front's branches, how often two pieces of it met again (each meeting closes a cycle
/// round a handle; the later piece's branch ends there) and where to cut those cycles.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FrontTree {
    /// Every piece of every level.
    pieces: Csr<VertexId>,
    /// Each branch's pieces, in order.
    chains: Vec<Vec<u32>>,
    /// The branch each branch split from.
    pub parents: Vec<Option<usize>>,
    /// The outlet each branch ends at.
    ends: Vec<Option<usize>>,
    /// Outlets the front passed beside rather than ended at, in the order of their branches.
    pub sides: Vec<Side>,
    /// Pieces touching two of the level before.
    pub meetings: usize,
    /// The vertices of each cycle's narrowest piece ([`narrowest_cuts`]): taking them out of
    /// the surface cuts its handles open.
    pub cuts: Vec<Vec<VertexId>>,
    /// Outlets the front never came next to (they are on another component).
    pub unreached_outlets: usize,
}

const NONE: u32 = u32::MAX;

/// Splits the breadth-first levels of `sections` (from one inlet, with the vertices of all
/// `outlets` held back as its last section) into branches.
///
/// Each level's vertices fall into pieces joined by edges within the level: one ring on a
/// tube, two once the front has passed a fork. A piece's parent is the piece of the level
/// before that it touches. A chain of single pieces is a branch; where a piece has several
/// children a branch ends and each child starts one. Irregular meshes make short-lived
/// pieces (a vertex every neighbour of which the front has already reached; a bump of the
/// wall, a notch beside an oblique outlet): a child subtree that reaches no outlet is pruned
/// unless it lasts `MIN_LEVELS` levels and the tube's radius there (`CUT_STUB_RADII` radii if
/// it runs into a handle cut open by the vertices marked in `blocked`), its vertices left out.
/// A piece touching two of the level before (the front meeting itself round a handle)
/// continues the first one's branch; the other ends. Each such cycle's narrowest piece is
/// given in `cuts`, for the caller to cut the handle open there and run the front again.
///
/// O(V + E): the pieces and what each touches in the level before come from the front's own
/// pass over every vertex's edges (`joins`, from [`joined_sections`](crate::sections::joined_sections)).
pub(crate) fn front_tree(
    mesh: &Mesh,
    topology: &Topology,
    sections: &Sections,
    joins: Joins,
    outlets: &[&[VertexId]],
    blocked: &[bool],
) -> FrontTree {
    let csr = sections.as_csr();
    // The front is the positions the pass took from its queue; a last section beyond them
    // is the outlets held back. (Outlet vertices that are the inlet's too stay the inlet's,
    // so outlets given need not mean one was held.)
    let levels = match csr.offsets().last() {
        Some(&end) if end as usize > joins.dsu.len() => sections.len() - 1,
        _ => sections.len(),
    };
    let front = Front {
        offsets: &csr.offsets()[..=levels],
        queue: &csr.values()[..csr.offsets()[levels] as usize],
    };
    let Joins { pos, mut dsu, up, whole } = joins;
    let graph = front.pieces(&mut dsu, &whole, pos);
    let nodes = graph.len();
    // The mean edge length (a level's step) is asked where a stub of the front is to be
    // pruned, as on most real and irregular meshes: it is found on another thread while this
    // one links the pieces, which takes about as long (one pass over the front each).
    let (step, (parent, second_parent, cuts, outlet_of, unreached_outlets)) = rayon::join(
        || mean_edge_length(mesh, topology, &graph.pieces),
        || {
            let (parent, second_parent) = graph.parents(&up);
            let cuts = if second_parent.iter().all(|&s| s == NONE) {
                Vec::new()
            } else {
                let width: Vec<f64> = (0..nodes)
                    .into_par_iter()
                    .map(|d| ring(mesh, graph.pieces.group(d)).1)
                    .collect();
                let cut = narrowest_cuts(&parent, &second_parent, &width);
                cut.into_iter().map(|d| graph.pieces.group(d as usize).to_vec()).collect()
            };
            let (outlet_of, _, _, unreached) = graph.outlets(topology, outlets, &|_| true);
            (parent, second_parent, cuts, outlet_of, unreached)
        },
    );
    let keep = graph.kept(mesh, topology, &parent, &outlet_of, blocked, step);
    // A pruned notch may have been the last piece at its outlet: the last kept one ends it.
    let (outlet_of, last_nodes, first_levels, _) =
        graph.outlets(topology, outlets, &|d| keep[d as usize]);
    let meetings = (0..nodes)
        .filter(|&d| keep[d] && second_parent[d] != NONE && keep[second_parent[d] as usize])
        .count();
    let mut chains = branches(&parent, &keep, &outlet_of);
    let mut sides = Vec::new();
    if outlets.len() > 1 {
        // An outlet the front passes beside gets its branch from where the front first came
        // to it: the last piece there is past it, and in a pouch, round which the front wraps
        // for many levels, as far as the far wall.
        let side_nodes: Vec<u32> = (0..outlets.len())
            .map(|j| {
                let mut d = last_nodes[j];
                while d != NONE
                    && graph.node_level[d as usize] > first_levels[j]
                    && parent[d as usize] != NONE
                {
                    d = parent[d as usize];
                }
                d
            })
            .collect();
        // Levels are a hop apart. The front meets an oblique outlet's near rim before its far
        // one, up to 2 tan(θ) radii before (3 radii at 56°), so the outlet's branch may part
        // that much after the front came to it; a split later than that is not the outlet's.
        let long =
            |j: usize, gap: u32| gap as f64 * step > OBLIQUE_RIM_RADII * ring(mesh, outlets[j]).1;
        (chains, sides) = side_outlets(chains, &side_nodes, &graph.node_level, &long);
    }
    let (chains, parents, ends) = chains;
    FrontTree {
        pieces: graph.pieces,
        chains,
        parents,
        ends,
        sides,
        meetings,
        cuts,
        unreached_outlets,
    }
}

/// The front's levels as runs of its queue: level `k` is `queue[offsets[k]..offsets[k + 1]]`.
struct Front<'a> {
    offsets: &'a [u32],
    queue: &'a [VertexId],
}

impl Front<'_> {
    fn levels(&self) -> usize {
        self.offsets.len() - 1
    }

    /// One node per union-find root, numbered level by level (a root is its run's lowest
    /// position, so it is met first), with its vertices.
    fn pieces(&self, dsu: &mut [u32], whole: &[bool], pos: Vec<u32>) -> Pieces {
        let (offsets, queue) = (self.offsets, self.queue);
        let mut node_at = vec![NONE; queue.len()];
        let mut node_level: Vec<u32> = Vec::new();
        let mut node_start: Vec<u32> = Vec::new();
        let mut members: Vec<VertexId> = vec![VertexId::NONE; queue.len()];
        for k in 0..self.levels() {
            let (a, b) = (offsets[k], offsets[k + 1]);
            let first = node_level.len() as u32;
            if whole[k] {
                // One piece (most levels), rooted at the level's first position and already
                // in order: no search, no sort.
                node_at[a as usize..b as usize].fill(first);
                node_level.push(k as u32);
                node_start.push(a);
                members[a as usize..b as usize].copy_from_slice(&queue[a as usize..b as usize]);
                continue;
            }
            for i in a..b {
                let root = find(dsu, i);
                if root == i {
                    node_at[i as usize] = node_level.len() as u32;
                    node_level.push(k as u32);
                } else {
                    node_at[i as usize] = node_at[root as usize];
                }
            }
            // Counting sort of the level's vertices by node.
            let count = (node_level.len() as u32 - first) as usize;
            let mut starts = vec![0u32; count + 1];
            for i in a..b {
                starts[(node_at[i as usize] - first) as usize + 1] += 1;
            }
            for c in 0..count {
                starts[c + 1] += starts[c];
            }
            node_start.extend(starts[..count].iter().map(|s| a + s));
            for i in a..b {
                let slot = &mut starts[(node_at[i as usize] - first) as usize];
                members[(a + *slot) as usize] = queue[i as usize];
                *slot += 1;
            }
        }
        node_start.push(queue.len() as u32);
        Pieces { pieces: Csr::from_parts(node_start, members), node_at, node_level, pos }
    }
}

/// The pieces of every level: the nodes of the level sets' graph.
struct Pieces {
    /// Each node's vertices.
    pieces: Csr<VertexId>,
    /// The node of each queue position.
    node_at: Vec<u32>,
    /// The level of each node.
    node_level: Vec<u32>,
    /// The queue position of each vertex (`NONE` outside the front).
    pos: Vec<u32>,
}

impl Pieces {
    fn len(&self) -> usize {
        self.node_level.len()
    }

    fn node_of(&self, v: VertexId) -> Option<u32> {
        let i = self.pos[v.idx()];
        (i != NONE).then(|| self.node_at[i as usize])
    }

    /// Each node's parent: the lowest-numbered piece of the level before that it touches; a
    /// second one is the front meeting itself.
    fn parents(&self, up: &[(u32, u32)]) -> (Vec<u32>, Vec<u32>) {
        let nodes = self.len();
        let mut parent = vec![NONE; nodes];
        let mut second_parent = vec![NONE; nodes];
        for (i, &(lo, hi)) in up.iter().enumerate() {
            if lo == NONE {
                continue;
            }
            let d = self.node_at[i] as usize;
            for p in [self.node_at[lo as usize], self.node_at[hi as usize]] {
                if parent[d] == NONE || p < parent[d] {
                    if parent[d] != NONE {
                        second_parent[d] = parent[d];
                    }
                    parent[d] = p;
                } else if p != parent[d] {
                    second_parent[d] = p;
                }
            }
        }
        (parent, second_parent)
    }

    /// The outlet each node ends (`NONE`: none): for each loop, the last piece touching it
    /// of those `allowed`; that piece and the first level touching it, for each loop; and how
    /// many loops no piece touches.
    fn outlets(
        &self,
        topology: &Topology,
        outlets: &[&[VertexId]],
        allowed: &dyn Fn(u32) -> bool,
    ) -> (Vec<u32>, Vec<u32>, Vec<u32>, usize) {
        let mut outlet_of = vec![NONE; self.len()];
        let mut nodes = Vec::with_capacity(outlets.len());
        let mut first_levels = Vec::with_capacity(outlets.len());
        let mut unreached = 0;
        for (j, lp) in outlets.iter().enumerate() {
            let (mut last, mut first_level) = (NONE, u32::MAX);
            for &u in lp.iter() {
                topology.for_each_neighbour(u, |w| {
                    let d = self.node_of(w).unwrap_or(NONE);
                    if d != NONE && allowed(d) {
                        first_level = first_level.min(self.node_level[d as usize]);
                    }
                    if d != NONE
                        && allowed(d)
                        && (last == NONE
                            || self.node_level[d as usize] > self.node_level[last as usize])
                    {
                        last = d;
                    }
                });
            }
            unreached += (last == NONE) as usize;
            if last != NONE && outlet_of[last as usize] == NONE {
                outlet_of[last as usize] = j as u32;
            }
            nodes.push(last);
            first_levels.push(first_level);
        }
        (outlet_of, nodes, first_levels, unreached)
    }

    /// Which nodes stay: the root level's, and each child of a kept node that is its only
    /// child, reaches an outlet over `MIN_OUTLET_LEVELS`, or lasts `MIN_LEVELS` levels and
    /// the tube's radius (`CUT_STUB_RADII` radii where it runs into a cut handle), levels
    /// being `step` (the mean edge length) apart.
    fn kept(
        &self,
        mesh: &Mesh,
        topology: &Topology,
        parent: &[u32],
        outlet_of: &[u32],
        blocked: &[bool],
        step: f64,
    ) -> Vec<bool> {
        let nodes = self.len();
        // Subtree height and whether it reaches an outlet, children before parents.
        let mut height = vec![0u32; nodes];
        let mut reaches = vec![false; nodes];
        // Whether it runs into a cut handle (a piece beside a `blocked` vertex): only the
        // cut's neighbours are looked at.
        let mut at_cut = vec![false; nodes];
        for v in (0..blocked.len() as u32).map(VertexId).filter(|v| blocked[v.idx()]) {
            topology.for_each_neighbour(v, |w| {
                if let Some(d) = self.node_of(w) {
                    at_cut[d as usize] = true;
                }
            });
        }
        for d in (0..nodes).rev() {
            reaches[d] |= outlet_of[d] != NONE;
            let p = parent[d];
            if p != NONE {
                height[p as usize] = height[p as usize].max(height[d] + 1);
                reaches[p as usize] |= reaches[d];
                at_cut[p as usize] |= at_cut[d];
            }
        }
        // The tube's radius at a piece: its ring's and its ancestors' mean radii averaged
        // over `TUBE_LEVELS` levels, so a partial ring (beside an oblique outlet, at a fork)
        // does not set it alone. Only asked where the front splits.
        let tube_radius = |d: u32| {
            let (mut sum, mut count, mut x) = (0.0, 0, d);
            while x != NONE && count < TUBE_LEVELS {
                sum += ring(mesh, self.pieces.group(x as usize)).1;
                count += 1;
                x = parent[x as usize];
            }
            sum / count.max(1) as f64
        };
        let mut children = vec![0u32; nodes];
        for &p in parent {
            if p != NONE {
                children[p as usize] += 1;
            }
        }
        let mut keep = vec![false; nodes];
        for d in 0..nodes {
            let p = parent[d];
            keep[d] = if p == NONE {
                self.node_level[d] == 0
            } else if !keep[p as usize] {
                false
            } else if children[p as usize] == 1
                || (reaches[d] && height[d] + 1 >= MIN_OUTLET_LEVELS)
            {
                true
            } else {
                // The radius is asked last: most such children are a vertex or two of the
                // front, and a radius averages many rings.
                let long = || if at_cut[d] { CUT_STUB_RADII } else { 1.0 } * tube_radius(p);
                height[d] + 1 >= MIN_LEVELS && (height[d] + 1) as f64 * step >= long()
            };
        }
        keep
    }
}

/// Each branch's nodes, the branch it leaves from and the outlet it ends at.
type Chains = (Vec<Vec<u32>>, Vec<Option<usize>>, Vec<Option<usize>>);

/// The kept nodes chained into branches: a node continues its parent's branch when it is the
/// parent's only kept child, else starts one.
fn branches(parent: &[u32], keep: &[bool], outlet_of: &[u32]) -> Chains {
    let nodes = parent.len();
    let mut kept_children = vec![0u32; nodes];
    for d in 0..nodes {
        if keep[d] && parent[d] != NONE {
            kept_children[parent[d] as usize] += 1;
        }
    }
    let mut branch_of = vec![NONE; nodes];
    let mut branch_nodes: Vec<Vec<u32>> = Vec::new();
    let mut branch_parent: Vec<Option<usize>> = Vec::new();
    for d in 0..nodes {
        if !keep[d] {
            continue;
        }
        let p = parent[d];
        let b = if p != NONE && kept_children[p as usize] == 1 {
            branch_of[p as usize]
        } else {
            branch_nodes.push(Vec::new());
            branch_parent.push((p != NONE).then(|| branch_of[p as usize] as usize));
            (branch_nodes.len() - 1) as u32
        };
        branch_of[d] = b;
        branch_nodes[b as usize].push(d as u32);
    }
    let ends = branch_nodes
        .iter()
        .map(|chain| {
            let last = *chain.last().expect("a branch has a piece") as usize;
            (outlet_of[last] != NONE).then(|| outlet_of[last] as usize)
        })
        .collect();
    (branch_nodes, branch_parent, ends)
}

/// An outlet the front passed beside: its branch leaves `branch` where the line is nearest the
/// front's piece `piece`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Side {
    pub branch: usize,
    pub piece: u32,
    pub outlet: usize,
}

/// The outlets the front passed beside rather than ended at (an opening in the side of a tube
/// or a pouch, round which the front never splits), each with the piece `side_nodes` gives
/// for it and the branch that piece is on. So is one the front came to `split_long_after`
/// levels before it split off the branch that ends there (at a pouch's far wall), and that
/// branch then ends blind. A leaf that reaches no outlet but whose last piece is beside one
/// ends there instead. The chains are not split: each is refined whole, and the outlet's
/// branch is cut into the line afterwards.
fn side_outlets(
    (chains, parents, mut ends): Chains,
    side_nodes: &[u32],
    node_level: &[u32],
    split_long_after: &dyn Fn(usize, u32) -> bool,
) -> (Chains, Vec<Side>) {
    let mut place = vec![(NONE, 0u32); node_level.len()];
    for (b, chain) in chains.iter().enumerate() {
        for (i, &d) in chain.iter().enumerate() {
            place[d as usize] = (b as u32, i as u32);
        }
    }
    let mut ended_by = vec![NONE; side_nodes.len()];
    for (b, end) in ends.iter().enumerate() {
        if let Some(j) = *end {
            ended_by[j] = b as u32;
        }
    }
    let mut has_children = vec![false; chains.len()];
    parents.iter().flatten().for_each(|&p| has_children[p] = true);
    let mut sides = Vec::new();
    for (j, &d) in side_nodes.iter().enumerate() {
        let (b, i) = if d == NONE { (NONE, 0) } else { place[d as usize] };
        if b == NONE || b == ended_by[j] {
            continue;
        }
        if let Some(other) = chains.get(ended_by[j] as usize) {
            let gap = node_level[other[0] as usize].saturating_sub(node_level[d as usize]);
            if !split_long_after(j, gap) {
                continue;
            }
            ends[ended_by[j] as usize] = None;
        }
        let b = b as usize;
        if i as usize + 1 == chains[b].len() && !has_children[b] && ends[b].is_none() {
            ends[b] = Some(j);
        } else {
            sides.push(Side { branch: b, piece: d, outlet: j });
        }
    }
    sides.sort_by_key(|s| s.branch);
    ((chains, parents, ends), sides)
}

impl FrontTree {
    /// Number of branches.
    pub fn len(&self) -> usize {
        self.chains.len()
    }

    /// The outlet branch `b` ends at.
    pub fn ends_at(&self, b: usize) -> Option<usize> {
        self.ends[b]
    }

    /// The vertices of piece `d`.
    pub fn piece(&self, d: u32) -> &[VertexId] {
        self.pieces.group(d as usize)
    }

    /// Branch `b`'s sections (copied out: only a tree needs them one by one).
    pub fn branch(&self, b: usize, outlets: &[&[VertexId]]) -> BranchSections {
        let chain = &self.chains[b];
        let outlet = self.ends[b];
        let mut out = Csr::with_capacity(chain.len() + 1, 0);
        for &d in chain {
            self.pieces.group(d as usize).iter().for_each(|&v| out.push_value(v));
            out.close_group();
        }
        if let Some(j) = outlet {
            outlets[j].iter().for_each(|&v| out.push_value(v));
            out.close_group();
        }
        BranchSections { sections: Sections::from_csr(out), parent: self.parents[b], outlet }
    }
}

/// Mean length of the edges from the vertices of every 16th piece: the front's step.
fn mean_edge_length(mesh: &Mesh, topology: &Topology, pieces: &Csr<VertexId>) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for piece in pieces.iter().step_by(16) {
        for (i, &v) in piece.iter().enumerate() {
            // The pieces lie all along the tube, far apart in memory: without the hints
            // (as the front's, a few vertices ahead) each vertex waits for its run in turn.
            if let Some(&ahead) = piece.get(i + 16) {
                topology.prefetch_run_start(ahead);
            }
            if let Some(&ahead) = piece.get(i + 8) {
                topology.prefetch_run(ahead);
                topology.prefetch_position(mesh, ahead);
            }
            if let Some(&ahead) = piece.get(i + 4) {
                topology
                    .targets_from(ahead)
                    .iter()
                    .for_each(|&w| topology.prefetch_position(mesh, w));
            }
            let p = mesh.position(v);
            topology.for_each_neighbour(v, |w| {
                let q = mesh.position(w);
                sum += (0..3).map(|k| (p[k] as f64 - q[k] as f64).powi(2)).sum::<f64>().sqrt();
                count += 1;
            });
        }
    }
    if count == 0 {
        0.0
    } else {
        sum / count as f64
    }
}

/// Tube radii a child that reaches no outlet but runs into a cut handle must last to be kept:
/// half a tunnel between walls that touched is a stub the cut made, a vessel round a loop is
/// far longer.
const CUT_STUB_RADII: f64 = 2.0;

/// Outlet radii between the front's first coming to an outlet and the split of the branch
/// that ends there, over which the outlet is taken as one in the side of the tube before.
const OBLIQUE_RIM_RADII: f64 = 3.0;

/// Levels over which the tube's radius at a fork is averaged.
const TUBE_LEVELS: usize = 16;

/// Fewest levels a child that reaches an outlet must last to be kept: a one-level piece
/// beside a loop is a notch of the front where it passes a hole or flap in the wall.
const MIN_OUTLET_LEVELS: u32 = 2;

/// Fewest levels a child that reaches no outlet must last to be kept, whatever the radius:
/// one or two levels are the mesh's irregularity, not a branch.
const MIN_LEVELS: u32 = 3;

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use lumen_mesh::{Topology, VertexId};
    use lumen_synth::{irregular_helix, y_bifurcation, HelixParams, YParams};

    use super::front_tree;
    use crate::clustering::{end_sections, EndSections};
    use crate::sections::{joined_sections, sections};

    /// The pieces of every level by a plain search per level: sets of vertices, per level.
    fn slow_pieces(topology: &Topology, levels: &[&[VertexId]]) -> Vec<BTreeSet<Vec<u32>>> {
        levels
            .iter()
            .map(|level| {
                let inside: BTreeSet<u32> = level.iter().map(|v| v.0).collect();
                let mut seen = BTreeSet::new();
                let mut pieces = BTreeSet::new();
                for &start in level.iter() {
                    if !seen.insert(start.0) {
                        continue;
                    }
                    let (mut piece, mut stack) = (vec![start.0], vec![start]);
                    while let Some(v) = stack.pop() {
                        for w in topology.neighbours(v) {
                            if inside.contains(&w.0) && seen.insert(w.0) {
                                piece.push(w.0);
                                stack.push(w);
                            }
                        }
                    }
                    piece.sort_unstable();
                    pieces.insert(piece);
                }
                pieces
            })
            .collect()
    }

    #[test]
    fn pieces_are_the_levels_components() {
        let helix = irregular_helix(&HelixParams { triangles: 5_000, ..HelixParams::default() });
        let y = y_bifurcation(&YParams { triangles: 20_000, ..YParams::default() });
        for mesh in [helix.unwrap().mesh, y.unwrap().mesh] {
            let topology = Topology::build(&mesh).unwrap();
            let loops = topology.boundary_loops();
            let (inlet, outlets): (Vec<VertexId>, Vec<&[VertexId]>) = if loops.len() == 2 {
                let ends = end_sections(&mesh, loops, false);
                (ends.inlet, vec![loops.group(1)])
            } else {
                (loops.group(0).to_vec(), (1..loops.len()).map(|i| loops.group(i)).collect())
            };
            let held: Vec<VertexId> = outlets.concat();
            let ends = EndSections { inlet, outlet: held };
            let (s, joins) = joined_sections(&mesh, &topology, &ends, &[]);
            assert_eq!(s, sections(&mesh, &topology, &ends));
            let tree = front_tree(&mesh, &topology, &s, joins, &outlets, &[]);
            let levels: Vec<&[VertexId]> = s.iter().take(s.len() - 1).collect();
            let expected = slow_pieces(&topology, &levels);
            let mut got = vec![BTreeSet::new(); levels.len()];
            let mut at = 0;
            for (k, level) in levels.iter().enumerate() {
                let mut total = 0;
                while total < level.len() {
                    let mut piece: Vec<u32> = tree.pieces.group(at).iter().map(|v| v.0).collect();
                    total += piece.len();
                    piece.sort_unstable();
                    got[k].insert(piece);
                    at += 1;
                }
            }
            assert_eq!(got, expected);
            // The Y's front does split.
            if loops.len() > 2 {
                assert!(expected.iter().any(|pieces| pieces.len() == 2));
            }
        }
    }
}
