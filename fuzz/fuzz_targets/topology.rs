//! Fuzzes the topology from arbitrary index buffers: any triangles (repeated, degenerate,
//! out of range, fanned round one edge, mixed orientation) must give an error naming the
//! face or a topology that keeps every invariant.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lumen_mesh::{
    repair, Components, Diagnosis, HalfEdgeId, Mesh, MeshError, RepairOptions, Topology, VertexId,
};

fuzz_target!(|data: &[u8]| {
    // One byte of vertex count, then a u8 index per corner; indices may run past the count.
    let Some((&n, rest)) = data.split_first() else { return };
    let n = n as u32;
    let positions: Vec<[f32; 3]> =
        (0..n).map(|i| [(i % 7) as f32, (i / 7) as f32, (i % 3) as f32]).collect();
    let triangles: Vec<[u32; 3]> =
        rest.chunks_exact(3).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32]).collect();
    let faces = triangles.len() as u32;
    let mesh = match Mesh::new(positions, triangles.clone()) {
        Ok(mesh) => mesh,
        Err(MeshError::IndexOutOfRange { face, vertex, vertex_count }) => {
            assert!(face < faces && vertex >= vertex_count && vertex_count == n);
            assert!(triangles[face as usize].contains(&vertex));
            return;
        }
        Err(e) => panic!("unexpected error {e}"),
    };
    let topology = Topology::build(&mesh).expect("indices are in range");
    let half_edges = 3 * faces;
    for h in (0..half_edges).map(HalfEdgeId) {
        let t = topology.twin(&mesh, h);
        let count = topology.edge_face_count(&mesh, h);
        if t != HalfEdgeId::NONE {
            assert!(t.0 < half_edges && t != h && topology.twin(&mesh, t) == h, "twins of {h}");
            assert_eq!(count, 2);
        }
        assert!(count as usize <= faces as usize);
    }
    // Twins lie on the same vertex pair; the degenerate faces are exactly those with a
    // repeated vertex.
    let pair = |h: HalfEdgeId| {
        let t = mesh.triangles[h.face().idx()];
        let (a, b) = (t[h.corner() as usize], t[(h.corner() as usize + 1) % 3]);
        (a.min(b), a.max(b))
    };
    for h in (0..half_edges).map(HalfEdgeId) {
        let t = topology.twin(&mesh, h);
        if t != HalfEdgeId::NONE {
            assert_eq!(pair(h), pair(t), "twins of {h} on different edges");
        }
    }
    let repeated: Vec<u32> = (0..faces)
        .filter(|&f| {
            let [a, b, c] = triangles[f as usize];
            a == b || b == c || c == a
        })
        .collect();
    let listed: Vec<u32> = topology.degenerate_faces().iter().map(|f| f.0).collect();
    assert_eq!(listed, repeated);
    let nm = topology.non_manifold_edges();
    assert!(nm.windows(2).all(|w| w[0] < w[1]), "non-manifold edges unsorted or repeated");
    assert!(nm.iter().all(|&[a, b]| a < b && b.0 < n));
    for lp in topology.boundary_loops().iter() {
        assert!(!lp.is_empty() && lp.iter().all(|v| v.0 < n));
    }
    let loop_vertices: usize = topology.boundary_loops().iter().map(|l| l.len()).sum();
    assert!(loop_vertices <= half_edges as usize);
    assert!(topology.edge_count() <= half_edges as usize);
    for v in (0..n).map(VertexId) {
        for w in topology.neighbours(v) {
            assert!(w.0 < n && w != v);
            assert!(topology.neighbours(w).any(|u| u == v), "{v} -> {w} is one-sided");
        }
    }
    // Each non-manifold edge has three or more faces.
    for &[a, b] in nm {
        let on = triangles.iter().filter(|t| t.contains(&a.0) && t.contains(&b.0)).count();
        assert!(on >= 3, "{a}-{b} on {on} faces");
    }
    // What check finds is in range; repair leaves a valid mesh with nothing left to drop,
    // and accounts for every vertex.
    let d = Diagnosis::of(&mesh, &topology);
    assert!(d.duplicate_faces.iter().chain(&d.zero_area_faces).all(|f| f.0 < faces));
    assert!(d.components.iter().map(|c| c.faces).sum::<usize>() <= faces as usize);
    let (fixed, report) = repair(&mesh, &RepairOptions::default()).expect("valid input");
    fixed.validate().unwrap();
    let fixed_topology = Topology::build(&fixed).unwrap();
    let again = Diagnosis::of(&fixed, &fixed_topology);
    assert!(again.degenerate_faces.is_empty() && again.duplicate_faces.is_empty());
    assert!(again.isolated_vertices.is_empty());
    assert_eq!(fixed.vertex_count() + report.welded_vertices + report.unused_vertices, n as usize);
    let components = Components::build(&mesh);
    assert!(components.count() <= n as usize);
    assert!(components
        .labels()
        .iter()
        .all(|&c| c == u32::MAX || (c as usize) < components.count()));
});
