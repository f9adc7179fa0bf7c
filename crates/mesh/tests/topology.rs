//! The parallel topology build checked against a slow, obvious sequential reference.

use std::collections::{BTreeMap, BTreeSet};

use lumen_mesh::{Components, FaceId, HalfEdgeId, Mesh, Topology, VertexId};
use proptest::prelude::*;

/// Everything recomputed with ordered maps and plain loops.
struct Reference {
    twins: Vec<HalfEdgeId>,
    edge_faces: Vec<u32>,
    loops: Vec<Vec<u32>>,
    components: Vec<u32>,
    component_count: u32,
    neighbours: Vec<BTreeSet<u32>>,
    non_manifold: Vec<[u32; 2]>,
}

fn reference(mesh: &Mesh) -> Reference {
    let tri = &mesh.triangles;
    let degenerate = |t: &[u32; 3]| t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    let mut by_edge: BTreeMap<[u32; 2], Vec<u32>> = BTreeMap::new();
    for (f, t) in tri.iter().enumerate() {
        if degenerate(t) {
            continue;
        }
        for c in 0..3 {
            let (a, b) = (t[c], t[(c + 1) % 3]);
            by_edge.entry([a.min(b), a.max(b)]).or_default().push(3 * f as u32 + c as u32);
        }
    }
    let mut twins = vec![HalfEdgeId::NONE; tri.len() * 3];
    let mut edge_faces = vec![0; tri.len() * 3];
    let mut non_manifold = Vec::new();
    for (e, hs) in &by_edge {
        for &h in hs {
            edge_faces[h as usize] = hs.len() as u32;
        }
        if hs.len() == 2 {
            twins[hs[0] as usize] = HalfEdgeId(hs[1]);
            twins[hs[1] as usize] = HalfEdgeId(hs[0]);
        }
        if hs.len() >= 3 {
            non_manifold.push(*e);
        }
    }

    let origin = |h: u32| tri[h as usize / 3][h as usize % 3];
    let target = |h: u32| tri[h as usize / 3][(h as usize % 3 + 1) % 3];
    let mut used = vec![false; tri.len() * 3];
    let mut loops = Vec::new();
    for start in 0..tri.len() as u32 * 3 {
        if edge_faces[start as usize] != 1 || used[start as usize] {
            continue;
        }
        let mut lp = Vec::new();
        let (mut h, mut from, mut to) = (start, origin(start), target(start));
        loop {
            used[h as usize] = true;
            lp.push(from);
            let free = |g: u32| edge_faces[g as usize] == 1 && !used[g as usize];
            let all = 0..tri.len() as u32 * 3;
            // Along a boundary edge leaving `to`, else against one arriving there.
            let next = all.clone().find(|&g| origin(g) == to && free(g)).map(|g| (g, target(g)));
            match next.or_else(|| {
                all.clone().find(|&g| target(g) == to && free(g)).map(|g| (g, origin(g)))
            }) {
                Some((g, far)) => (h, from, to) = (g, to, far),
                None => break,
            }
        }
        loops.push(lp);
    }

    let n = mesh.positions.len();
    let mut neighbours = vec![BTreeSet::new(); n];
    for t in tri.iter().filter(|t| !degenerate(t)) {
        for c in 0..3 {
            neighbours[t[c] as usize].insert(t[(c + 1) % 3]);
            neighbours[t[c] as usize].insert(t[(c + 2) % 3]);
        }
    }
    // Components by breadth-first search over faces sharing a vertex (degenerate ones too).
    let mut touching = vec![BTreeSet::new(); n];
    for t in tri {
        for &a in t {
            for &b in t {
                if a != b {
                    touching[a as usize].insert(b);
                }
            }
        }
    }
    let on_face: BTreeSet<u32> = tri.iter().flatten().copied().collect();
    let mut components = vec![u32::MAX; n];
    let mut component_count = 0;
    for v in 0..n as u32 {
        if components[v as usize] != u32::MAX || !on_face.contains(&v) {
            continue;
        }
        let mut stack = vec![v];
        components[v as usize] = component_count;
        while let Some(u) = stack.pop() {
            for &w in &touching[u as usize] {
                if components[w as usize] == u32::MAX {
                    components[w as usize] = component_count;
                    stack.push(w);
                }
            }
        }
        component_count += 1;
    }
    Reference { twins, edge_faces, loops, components, component_count, neighbours, non_manifold }
}

fn assert_matches_reference(mesh: &Mesh) {
    let topo = Topology::build(mesh).unwrap();
    // The same from the faces borrowed in place, which the build reads with its checks on.
    let positions = std::borrow::Cow::Borrowed(&mesh.positions[..]);
    Mesh::with_borrowed(positions, std::borrow::Cow::Borrowed(&mesh.triangles[..]), |m| {
        assert!(m.triangles.is_borrowed());
        let checked = Topology::build(m).unwrap();
        for h in 0..mesh.triangles.len() as u32 * 3 {
            assert_eq!(checked.twin(m, HalfEdgeId(h)), topo.twin(mesh, HalfEdgeId(h)));
        }
        assert_eq!(checked.boundary_loops(), topo.boundary_loops());
    })
    .unwrap();
    let r = reference(mesh);
    for h in 0..mesh.triangles.len() as u32 * 3 {
        let h = HalfEdgeId(h);
        assert_eq!(topo.edge_face_count(mesh, h), r.edge_faces[h.idx()].min(255), "faces on {h}");
        assert_eq!(topo.twin(mesh, h), r.twins[h.idx()], "twin of {h}");
        let t = mesh.triangles[h.face().idx()];
        if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
            let c = h.corner() as usize;
            let (origin, target) = (VertexId(t[c]), VertexId(t[(c + 1) % 3]));
            let (twin, apex) = topo.twin_and_apex(h, origin, target);
            assert_eq!(twin, r.twins[h.idx()], "twin of {h} with its apex");
            // Where an apex is given, the twin runs target -> origin and the apex is the
            // twin face's third corner.
            if apex != VertexId::NONE {
                let g = mesh.triangles[twin.face().idx()];
                let k = twin.corner() as usize;
                assert_eq!([g[k], g[(k + 1) % 3], g[(k + 2) % 3]], [target.0, origin.0, apex.0]);
            }
        }
    }
    let loops: Vec<Vec<u32>> =
        topo.boundary_loops().iter().map(|l| l.iter().map(|v| v.0).collect()).collect();
    assert_eq!(loops, r.loops);
    let components = Components::build(mesh);
    assert_eq!(components.count() as u32, r.component_count);
    assert_eq!(components.labels(), &r.components[..]);
    for v in 0..mesh.positions.len() {
        let list: Vec<u32> = topo.neighbours(VertexId(v as u32)).map(|w| w.0).collect();
        let got: BTreeSet<u32> = list.iter().copied().collect();
        assert_eq!(got.len(), list.len(), "duplicate neighbour of {v}: {list:?}");
        assert_eq!(got, r.neighbours[v], "neighbours of {v}");
    }
    let nm: Vec<[u32; 2]> = topo.non_manifold_edges().iter().map(|e| [e[0].0, e[1].0]).collect();
    assert_eq!(nm, r.non_manifold);
    let boundary = r.edge_faces.iter().filter(|&&k| k == 1).count();
    let interior = r.edge_faces.iter().filter(|&&k| k == 2).count() / 2;
    assert_eq!(topo.edge_count(), boundary + interior + r.non_manifold.len());
}

/// A `w` by `h` grid of quads, each split in two, with some faces dropped: manifold, with
/// holes, several loops and sometimes several components.
fn holey_grid(w: u32, h: u32, drop: &[bool]) -> Mesh {
    let positions = (0..=h).flat_map(|y| (0..=w).map(move |x| [x as f32, y as f32, 0.0])).collect();
    let mut triangles = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let v = y * (w + 1) + x;
            triangles.push([v, v + 1, v + w + 2]);
            triangles.push([v, v + w + 2, v + w + 1]);
        }
    }
    let triangles = triangles
        .into_iter()
        .enumerate()
        .filter(|(i, _)| !drop.get(*i).copied().unwrap_or(false))
        .map(|(_, t)| t)
        .collect();
    Mesh { positions, triangles }
}

proptest! {
    #[test]
    fn parallel_build_equals_reference_on_random_soups(
        n in 3u32..40,
        faces in prop::collection::vec((0u32..40, 0u32..40, 0u32..40), 0..120),
    ) {
        let positions = (0..n).map(|i| [i as f32, 0.0, 0.0]).collect();
        let triangles = faces.into_iter().map(|(a, b, c)| [a % n, b % n, c % n]).collect();
        assert_matches_reference(&Mesh { positions, triangles });
    }

    #[test]
    fn parallel_build_equals_reference_on_holey_grids(
        w in 1u32..12,
        h in 1u32..12,
        drop in prop::collection::vec(prop::bool::weighted(0.2), 0..288),
    ) {
        assert_matches_reference(&holey_grid(w, h, &drop));
    }
}

#[test]
fn a_grid_past_one_offset_block_equals_the_reference() {
    // 201 x 171 vertices: the runs' offsets are found in blocks of 32,768 vertices, and a
    // block's running total starts from the blocks before it.
    let drop: Vec<bool> = (0..68_000).map(|i| i % 97 == 0).collect();
    assert_matches_reference(&holey_grid(200, 170, &drop));
}

#[test]
fn out_of_range_index_names_the_face() {
    let mesh =
        Mesh { positions: vec![[0.0; 3]; 3].into(), triangles: vec![[0, 1, 2], [0, 1, 7]].into() };
    let err = Topology::build(&mesh).unwrap_err();
    assert_eq!(err, lumen_mesh::MeshError::IndexOutOfRange { face: 1, vertex: 7, vertex_count: 3 });
}

#[test]
fn the_faces_are_checked_in_order_whichever_thread_reads_them() {
    // Eight threads' chunks of 1,250 faces each (two threads': 5,000).
    let pool = rayon::ThreadPoolBuilder::new().num_threads(8).build().unwrap();
    let mut triangles = vec![[0, 1, 2]; 10_000];
    for f in [100, 2_600, 6_000, 9_999] {
        triangles[f] = [1, 2, 1];
    }
    let positions = vec![[0.0; 3]; 3];
    let mesh = Mesh { positions: positions.clone().into(), triangles: triangles.clone().into() };
    let topology = pool.install(|| Topology::build(&mesh)).unwrap();
    let expected: Vec<FaceId> = [100, 2_600, 6_000, 9_999].map(FaceId).into();
    assert_eq!(topology.degenerate_faces(), &expected[..]);
    // The first bad face is named, and in it the first bad index; the degenerate faces
    // before it change nothing.
    triangles[3_000] = [0, 9, 8];
    triangles[9_000] = [7, 1, 2];
    let mesh = Mesh { positions: positions.into(), triangles: triangles.into() };
    let err = pool.install(|| Topology::build(&mesh)).unwrap_err();
    assert_eq!(
        err,
        lumen_mesh::MeshError::IndexOutOfRange { face: 3_000, vertex: 9, vertex_count: 3 }
    );
}

#[test]
fn three_faces_on_an_edge_are_reported_not_linked() {
    let positions = vec![[0.0; 3]; 5];
    let mesh = Mesh {
        positions: positions.into(),
        triangles: vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]].into(),
    };
    let topo = Topology::build(&mesh).unwrap();
    assert_eq!(topo.non_manifold_edges(), &[[VertexId(0), VertexId(1)]]);
    assert_eq!(topo.twin(&mesh, HalfEdgeId(0)), HalfEdgeId::NONE);
}

#[test]
fn large_grid_matches_reference() {
    // Big enough that rayon splits the work across threads.
    let drop: Vec<bool> = (0..2 * 60 * 60).map(|i| i % 37 == 0).collect();
    assert_matches_reference(&holey_grid(60, 60, &drop));
}

#[test]
fn a_consistent_grid_gives_the_apex_of_every_twin_from_an_inner_vertex() {
    // At a boundary vertex the twin comes from the general search, without its apex.
    let mesh = holey_grid(8, 8, &[]);
    let topo = Topology::build(&mesh).unwrap();
    let inner = |v: u32| (1..8).contains(&(v % 9)) && (1..8).contains(&(v / 9));
    let (mut from_inner, mut given) = (0, 0);
    for h in (0..mesh.triangles.len() as u32 * 3).map(HalfEdgeId) {
        let t = mesh.triangles[h.face().idx()];
        let c = h.corner() as usize;
        let (origin, target) = (VertexId(t[c]), VertexId(t[(c + 1) % 3]));
        from_inner += inner(origin.0) as usize;
        given += (topo.twin_and_apex(h, origin, target).1 != VertexId::NONE) as usize;
    }
    assert_eq!((given, from_inner), (from_inner, 7 * 7 * 6));
}
