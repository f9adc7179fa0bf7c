//! Fuzzes topology and extraction on small meshes built from the input: a ring-by-ring tube
//! with faces dropped and vertices moved, or a free soup of triangles. Any mesh must give a
//! centerline or an error, and every output keeps its invariants.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lumen_centerline::{extract_with_topology, Method, Options};
use lumen_mesh::{HalfEdgeId, Topology, VertexId};

mod pipeline_mesh;
use pipeline_mesh::mesh_from;

fuzz_target!(|data: &[u8]| {
    let Some(mesh) = mesh_from(data) else { return };
    let topology = Topology::build(&mesh).expect("indices are in range by construction");
    let n = mesh.vertex_count() as u32;
    let half_edges = 3 * mesh.face_count() as u32;
    for h in (0..half_edges).map(HalfEdgeId) {
        let t = topology.twin(&mesh, h);
        if t != HalfEdgeId::NONE {
            assert!(t.0 < half_edges && topology.twin(&mesh, t) == h, "twins of {h} not mutual");
            assert_eq!(topology.edge_face_count(&mesh, h), 2);
        }
    }
    let loop_vertices: usize = topology.boundary_loops().iter().map(|l| l.len()).sum();
    assert!(loop_vertices <= half_edges as usize);
    for v in (0..n).map(VertexId) {
        for w in topology.neighbours(v) {
            assert!(w.0 < n && w != v);
            assert!(topology.neighbours(w).any(|u| u == v), "{v} -> {w} is one-sided");
        }
    }
    let Some((lo, hi)) = mesh.bounding_box() else { return };
    for method in [Method::Paper, Method::Planar] {
        let Ok(cl) =
            extract_with_topology(&mesh, &topology, &Options { method, ..Options::default() })
        else {
            continue;
        };
        for (i, p) in cl.points.iter().enumerate() {
            for k in 0..3 {
                let slack = 1e-3 * (1.0 + (hi[k] - lo[k]) as f64);
                assert!(p[k].is_finite(), "point {i} not finite");
                assert!(
                    p[k] >= lo[k] as f64 - slack && p[k] <= hi[k] as f64 + slack,
                    "point {i} outside the box"
                );
            }
            assert!(cl.radii[i].is_finite() && cl.radii[i] >= 0.0);
            assert!(cl.section_radii[i].is_finite() && cl.section_radii[i] >= 0.0);
        }
        assert!(cl.arc_length.windows(2).all(|w| w[1] >= w[0]));
    }
});
