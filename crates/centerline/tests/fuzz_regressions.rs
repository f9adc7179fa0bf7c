//! Replays every committed finding of the `pipeline` fuzz target (`fuzz/regressions/pipeline`)
//! through the target's own mesh builder and checks its invariants, plus what each finding
//! broke.

use lumen_centerline::{
    end_sections, external_vertices, extract, extract_tree, sections, Centerline, CenterlineError,
    Method, Options,
};
use lumen_mesh::{Mesh, Topology};

#[path = "../../../fuzz/fuzz_targets/pipeline_mesh.rs"]
mod pipeline_mesh;

fn dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions/pipeline")
}

fn finding(name: &str) -> Mesh {
    let data = std::fs::read(dir().join(name)).expect("a committed finding");
    pipeline_mesh::mesh_from(&data).expect("the finding builds a mesh")
}

/// What each committed finding must give, by both methods: a centerline, or a refusal as
/// a branching surface (whose tree is then checked instead).
const EXPECTED: [(&str, Outcome); 7] = [
    ("bowtie_loops", Outcome::Extracts),
    ("folded_end_loop", Outcome::Branching),
    ("many_branches_rerouted", Outcome::Branching),
    ("outlet_within_inlet", Outcome::Extracts),
    ("rerouted_out_of_the_box", Outcome::Extracts),
    ("spike_on_wall", Outcome::Extracts),
    ("spiky_triangular_prism", Outcome::Extracts),
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Outcome {
    Extracts,
    Branching,
}

/// Points inside the mesh's bounding box and finite radii.
fn assert_invariants(mesh: &Mesh, cl: &Centerline, what: &str) {
    let (lo, hi) = mesh.bounding_box().unwrap();
    for p in &cl.points {
        for k in 0..3 {
            let slack = 1e-3 * (1.0 + (hi[k] - lo[k]) as f64);
            let inside = p[k] >= lo[k] as f64 - slack && p[k] <= hi[k] as f64 + slack;
            assert!(inside, "{what}: point {p:?} outside the box");
        }
    }
    assert!(!cl.is_empty(), "{what}: no points");
    assert!(cl.radii.iter().chain(&cl.section_radii).all(|r| r.is_finite() && *r >= 0.0));
}

#[test]
fn committed_pipeline_findings_keep_their_invariants() {
    let mut names: Vec<String> = std::fs::read_dir(dir())
        .expect("the regressions folder")
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    let listed: Vec<&str> = EXPECTED.iter().map(|(name, _)| *name).collect();
    assert_eq!(names, listed, "each finding in {} needs its expected outcome", dir().display());
    for (name, outcome) in EXPECTED {
        let mesh = finding(name);
        for method in [Method::Paper, Method::Planar] {
            let options = Options { method, ..Options::default() };
            let what = format!("{name} ({method:?})");
            match (outcome, extract(&mesh, &options)) {
                (Outcome::Extracts, Ok(cl)) => assert_invariants(&mesh, &cl, &what),
                (Outcome::Branching, Err(CenterlineError::Branching { .. })) => {
                    let tree = extract_tree(&mesh, &options).unwrap();
                    for cl in &tree.branches {
                        assert_invariants(&mesh, cl, &what);
                    }
                }
                (_, result) => {
                    panic!("{what}: expected {outcome:?}, got {:?}", result.map(|c| c.len()))
                }
            }
        }
    }
}

/// A one-band tube with two faces removed: its boundary loops pass through bowtie vertices,
/// listed twice, which overran the front's queue.
#[test]
fn boundary_loops_through_bowtie_vertices_give_each_vertex_one_section() {
    let mesh = finding("bowtie_loops");
    let topology = Topology::build(&mesh).unwrap();
    let loops = external_vertices(&topology);
    assert_eq!(loops.len(), 2);
    let ends = end_sections(&mesh, loops, false);
    let mut seen = vec![0; mesh.vertex_count()];
    for s in sections(&mesh, &topology, &ends).iter() {
        assert!(!s.is_empty());
        for v in s {
            seen[v.idx()] += 1;
        }
    }
    assert!(seen.iter().all(|&k| k <= 1), "a vertex in two sections: {seen:?}");
}

/// A ring tube with one vertex pulled seven radii out: a cut through the spike folded over
/// itself, and its centroid and then the smoothing left the bounding box. Both methods still
/// give a centerline.
#[test]
fn a_spike_on_the_wall_still_gives_a_centerline() {
    let mesh = finding("spike_on_wall");
    for method in [Method::Paper, Method::Planar] {
        extract(&mesh, &Options { method, ..Options::default() }).unwrap();
    }
}
