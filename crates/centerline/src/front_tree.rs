//! The breadth-first front split into branches where it splits: the level sets' graph.

use lumen_mesh::{Csr, Mesh, Topology, VertexId};

use crate::Sections;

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

/// The front's branches and how often two pieces of it met again (each meeting closes a
/// cycle round a handle; the later piece's branch ends there).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FrontTree {
    pub branches: Vec<BranchSections>,
    pub meetings: usize,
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
/// wall): a child subtree that reaches no outlet and ends within the parent ring's mean
/// radius is pruned, its vertices left out. A piece touching two of the level before (the
/// front meeting itself round a handle) continues the first one's branch; the other ends.
///
/// O(V + E): one union-find pass over the edges within levels, one over those between them.
pub(crate) fn front_tree(
    mesh: &Mesh,
    topology: &Topology,
    sections: &Sections,
    outlets: &[&[VertexId]],
) -> FrontTree {
    let n = mesh.vertex_count();
    let held: usize = outlets.iter().map(|o| o.len()).sum();
    let levels = if held > 0 { sections.len() - 1 } else { sections.len() };
    let csr = sections.as_csr();
    let mut level = vec![NONE; n];
    for k in 0..levels {
        for &v in csr.group(k) {
            level[v.idx()] = k as u32;
        }
    }

    // Pieces: union-find over edges within a level, then one node per root.
    let mut dsu: Vec<u32> = (0..n as u32).collect();
    let find = |dsu: &mut Vec<u32>, mut v: u32| {
        while dsu[v as usize] != v {
            let up = dsu[dsu[v as usize] as usize];
            dsu[v as usize] = up;
            v = up;
        }
        v
    };
    for k in 0..levels {
        for &v in csr.group(k) {
            topology.for_each_neighbour(v, |w| {
                if level[w.idx()] == k as u32 {
                    let (a, b) = (find(&mut dsu, v.0), find(&mut dsu, w.0));
                    if a != b {
                        dsu[a.max(b) as usize] = a.min(b);
                    }
                }
            });
        }
    }
    let mut node_of = vec![NONE; n];
    let mut node_level: Vec<u32> = Vec::new();
    let mut node_start: Vec<u32> = Vec::new();
    let mut members: Vec<VertexId> = Vec::with_capacity(csr.values().len());
    for k in 0..levels {
        let first = node_level.len() as u32;
        let group = csr.group(k);
        for &v in group {
            let root = find(&mut dsu, v.0);
            if node_of[root as usize] == NONE {
                node_of[root as usize] = node_level.len() as u32;
                node_level.push(k as u32);
            }
            node_of[v.idx()] = node_of[root as usize];
        }
        // Counting sort of the level's vertices by node.
        let count = node_level.len() as u32 - first;
        let mut starts = vec![0u32; count as usize + 1];
        for &v in group {
            starts[(node_of[v.idx()] - first) as usize + 1] += 1;
        }
        for i in 0..count as usize {
            starts[i + 1] += starts[i];
        }
        let base = members.len() as u32;
        node_start.extend(starts[..count as usize].iter().map(|s| base + s));
        members.resize(members.len() + group.len(), VertexId::NONE);
        for &v in group {
            let slot = &mut starts[(node_of[v.idx()] - first) as usize];
            members[(base + *slot) as usize] = v;
            *slot += 1;
        }
    }
    let nodes = node_level.len();
    node_start.push(members.len() as u32);
    let pieces = Csr::from_parts(node_start, members);

    // Parents: the lowest-numbered piece of the level before that a piece touches.
    let mut parent = vec![NONE; nodes];
    let mut second_parent = vec![NONE; nodes];
    for (d, piece) in pieces.iter().enumerate() {
        let k = node_level[d];
        if k == 0 {
            continue;
        }
        let mut second = NONE;
        for &v in piece {
            topology.for_each_neighbour(v, |w| {
                if level[w.idx()] == k - 1 {
                    let p = node_of[w.idx()];
                    if parent[d] == NONE || p < parent[d] {
                        if parent[d] != NONE {
                            second = parent[d];
                        }
                        parent[d] = p;
                    } else if p != parent[d] {
                        second = p;
                    }
                }
            });
        }
        second_parent[d] = second;
    }

    // The outlet each loop ends: the last piece touching it (of those `allowed`).
    let designate = |allowed: &dyn Fn(u32) -> bool| {
        let mut outlet_of = vec![NONE; nodes];
        let mut unreached = 0;
        for (j, lp) in outlets.iter().enumerate() {
            let mut last = NONE;
            for &u in lp.iter() {
                topology.for_each_neighbour(u, |w| {
                    let d = node_of[w.idx()];
                    if d != NONE
                        && allowed(d)
                        && (last == NONE || node_level[d as usize] > node_level[last as usize])
                    {
                        last = d;
                    }
                });
            }
            unreached += (last == NONE) as usize;
            if last != NONE && outlet_of[last as usize] == NONE {
                outlet_of[last as usize] = j as u32;
            }
        }
        (outlet_of, unreached)
    };
    let (outlet_of, unreached_outlets) = designate(&|_| true);

    // Subtree height and whether it reaches an outlet, children before parents.
    let mut height = vec![0u32; nodes];
    let mut reaches = vec![false; nodes];
    for d in (0..nodes).rev() {
        reaches[d] |= outlet_of[d] != NONE;
        let p = parent[d];
        if p != NONE {
            height[p as usize] = height[p as usize].max(height[d] + 1);
            reaches[p as usize] |= reaches[d];
        }
    }
    // The tube's radius where each piece is: its ring's mean radius averaged back along its
    // ancestors over about one radius of travel, so a partial ring (beside an oblique outlet,
    // at a fork) does not set it alone.
    let hop = mean_edge_length(mesh, topology, &pieces);
    let mut tube_radius = vec![0.0f64; nodes];
    for d in 0..nodes {
        let r = mean_radius(mesh, pieces.group(d));
        tube_radius[d] = match parent[d] {
            NONE => r,
            p => {
                let before = tube_radius[p as usize];
                before + (r - before) * (hop / before.max(f64::MIN_POSITIVE)).min(1.0)
            }
        };
    }
    let mut children = vec![0u32; nodes];
    for &p in &parent {
        if p != NONE {
            children[p as usize] += 1;
        }
    }
    let mut keep = vec![false; nodes];
    let mut kept_children = vec![0u32; nodes];
    for d in 0..nodes {
        let p = parent[d];
        keep[d] = if p == NONE {
            node_level[d] == 0
        } else if !keep[p as usize] {
            false
        } else if children[p as usize] == 1 || (reaches[d] && height[d] + 1 >= MIN_OUTLET_LEVELS) {
            true
        } else {
            height[d] + 1 >= MIN_LEVELS && (height[d] + 1) as f64 * hop >= tube_radius[p as usize]
        };
        if keep[d] && p != NONE {
            kept_children[p as usize] += 1;
        }
    }
    // A pruned notch may have been the last piece at its outlet: the last kept one ends it.
    let (outlet_of, _) = designate(&|d| keep[d as usize]);
    let meetings = (0..nodes)
        .filter(|&d| keep[d] && second_parent[d] != NONE && keep[second_parent[d] as usize])
        .count();

    // Chains of pieces into branches.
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
    let branches = branch_nodes
        .iter()
        .zip(branch_parent)
        .map(|(chain, parent)| {
            let last = *chain.last().expect("a branch has a piece") as usize;
            let outlet = (outlet_of[last] != NONE).then(|| outlet_of[last] as usize);
            let mut out = Csr::with_capacity(chain.len() + 1, 0);
            for &d in chain {
                pieces.group(d as usize).iter().for_each(|&v| out.push_value(v));
                out.close_group();
            }
            if let Some(j) = outlet {
                outlets[j].iter().for_each(|&v| out.push_value(v));
                out.close_group();
            }
            BranchSections { sections: Sections::from_csr(out), parent, outlet }
        })
        .collect();
    FrontTree { branches, meetings, unreached_outlets }
}

/// Mean length of the edges from the vertices of every 16th piece: the front's step.
fn mean_edge_length(mesh: &Mesh, topology: &Topology, pieces: &Csr<VertexId>) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for piece in pieces.iter().step_by(16) {
        for &v in piece {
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

/// Mean distance of the vertices from their centroid.
fn mean_radius(mesh: &Mesh, vs: &[VertexId]) -> f64 {
    let pos = |v: VertexId| mesh.position(v).map(f64::from);
    let c = vs.iter().fold([0.0; 3], |s, &v| {
        let p = pos(v);
        [s[0] + p[0], s[1] + p[1], s[2] + p[2]]
    });
    let c = c.map(|x| x / vs.len().max(1) as f64);
    let d = |p: [f64; 3]| (0..3).map(|k| (p[k] - c[k]).powi(2)).sum::<f64>().sqrt();
    vs.iter().map(|&v| d(pos(v))).sum::<f64>() / vs.len().max(1) as f64
}

/// Fewest levels a child that reaches an outlet must last to be kept: a one-level piece
/// beside a loop is a notch of the front where it passes a hole or flap in the wall.
const MIN_OUTLET_LEVELS: u32 = 2;

/// Fewest levels a child that reaches no outlet must last to be kept, whatever the radius:
/// one or two levels are the mesh's irregularity, not a branch.
const MIN_LEVELS: u32 = 3;
