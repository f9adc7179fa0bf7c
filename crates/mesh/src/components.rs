//! Connected components, by a lock-free parallel union-find over vertices.
//!
//! Kept apart from [`crate::Topology`]: the centerline front finds out for free whether it
//! reached every vertex, so components are only computed where they are asked for.

use std::sync::atomic::{AtomicU32, Ordering};

use rayon::prelude::*;

use crate::{Mesh, VertexId};

/// The connected components of a mesh: faces join their vertices (degenerate faces too).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Components {
    labels: Vec<u32>,
    count: u32,
}

impl Components {
    /// Labels every vertex with its component, in parallel. Components are numbered by their
    /// lowest vertex, so the labels are the same however the threads interleave.
    pub fn build(mesh: &Mesh) -> Self {
        let (labels, count) = vertex_components(mesh);
        Self { labels, count }
    }

    /// The number of components (vertices on no face are in none).
    pub fn count(&self) -> usize {
        self.count as usize
    }

    /// The component of vertex `v`, or `None` for a vertex on no face.
    pub fn of(&self, v: VertexId) -> Option<u32> {
        Some(self.labels[v.idx()]).filter(|&c| c != u32::MAX)
    }

    /// Component label per vertex, `u32::MAX` for vertices on no face.
    pub fn labels(&self) -> &[u32] {
        &self.labels
    }

    /// Each component of `mesh` (the mesh these labels were built from) as a mesh of its
    /// own, largest (most faces) first, ties by label; vertices and faces keep their order.
    pub fn pieces(&self, mesh: &Mesh) -> Vec<Mesh> {
        let n = self.count();
        let mut faces: Vec<Vec<[u32; 3]>> = vec![Vec::new(); n];
        for t in &mesh.triangles {
            faces[self.labels[t[0] as usize] as usize].push(*t);
        }
        // Each vertex's index within its piece.
        let mut local = vec![u32::MAX; mesh.vertex_count()];
        let mut positions: Vec<Vec<[f32; 3]>> = vec![Vec::new(); n];
        for (v, &c) in self.labels.iter().enumerate() {
            if c != u32::MAX {
                local[v] = positions[c as usize].len() as u32;
                positions[c as usize].push(mesh.positions[v]);
            }
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&c| (std::cmp::Reverse(faces[c].len()), c));
        order
            .into_iter()
            .map(|c| Mesh {
                positions: std::mem::take(&mut positions[c]).into(),
                triangles: faces[c].iter().map(|t| t.map(|v| local[v as usize])).collect(),
            })
            .collect()
    }
}

fn vertex_components(mesh: &Mesh) -> (Vec<u32>, u32) {
    let n = mesh.vertex_count();
    let parent: Vec<AtomicU32> = (0..n as u32).map(AtomicU32::new).collect();
    let used: Vec<AtomicU32> = (0..n).map(|_| AtomicU32::new(0)).collect();
    mesh.triangles.par_iter().with_min_len(4096).for_each(|&[a, b, c]| {
        union(&parent, a, b);
        union(&parent, b, c);
        for v in [a, b, c] {
            used[v as usize].store(1, Ordering::Relaxed);
        }
    });
    let roots: Vec<u32> = (0..n as u32).into_par_iter().map(|v| find(&parent, v)).collect();

    // A root is its component's lowest vertex, so one ascending pass numbers them in order.
    let mut label_of_root = vec![u32::MAX; n];
    let mut labels = vec![u32::MAX; n];
    let mut count = 0;
    for v in 0..n {
        if used[v].load(Ordering::Relaxed) == 0 {
            continue;
        }
        let r = roots[v] as usize;
        if label_of_root[r] == u32::MAX {
            label_of_root[r] = count;
            count += 1;
        }
        labels[v] = label_of_root[r];
    }
    (labels, count)
}

fn find(parent: &[AtomicU32], mut x: u32) -> u32 {
    loop {
        let p = parent[x as usize].load(Ordering::Relaxed);
        if p == x {
            return x;
        }
        let gp = parent[p as usize].load(Ordering::Relaxed);
        // Path halving; a failed exchange only means another thread shortened it first.
        let _ =
            parent[x as usize].compare_exchange_weak(p, gp, Ordering::Relaxed, Ordering::Relaxed);
        x = gp;
    }
}

fn union(parent: &[AtomicU32], a: u32, b: u32) {
    let (mut a, mut b) = (a, b);
    loop {
        a = find(parent, a);
        b = find(parent, b);
        if a == b {
            return;
        }
        // Always hang the higher root under the lower one: links only point downwards, so
        // no cycle can form and each root ends as its component's minimum.
        if a < b {
            std::mem::swap(&mut a, &mut b);
        }
        if parent[a as usize].compare_exchange(a, b, Ordering::AcqRel, Ordering::Relaxed).is_ok() {
            return;
        }
    }
}
