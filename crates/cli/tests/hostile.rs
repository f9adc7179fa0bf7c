//! Hostile meshes, one case per test: each asserts the error kind or the documented result,
//! through the libraries and, where the user sees it, through the `lumen` binary.

use std::path::PathBuf;
use std::process::{Command, Output};

use lumen_centerline::{extract, extract_tree, CenterlineError, Options};
use lumen_io::{read_mesh_bytes, write_mesh_to, Format, IoError, MeshEncoding};
use lumen_mesh::{repair, Diagnosis, Mesh, RepairOptions, Topology};
use lumen_synth::{structured_helix, HelixParams};

fn lumen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lumen")).args(args).output().expect("running lumen")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lumen-hostile-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A small open helical tube (about 2k triangles), consistently oriented.
fn tube() -> Mesh {
    let params = HelixParams { triangles: 2_000, ..HelixParams::default() };
    structured_helix(&params).unwrap().mesh
}

fn write(name: &str, mesh: &Mesh) -> PathBuf {
    let path = scratch(name);
    let mut bytes = Vec::new();
    write_mesh_to(&mut bytes, MeshEncoding::PlyBinaryLittleEndian, mesh).unwrap();
    std::fs::write(&path, bytes).unwrap();
    path
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The largest distance between corresponding points of two centerlines of one tube.
fn max_gap(a: &lumen_centerline::Centerline, b: &lumen_centerline::Centerline) -> f64 {
    assert_eq!(a.len(), b.len());
    a.points
        .iter()
        .zip(&b.points)
        .map(|(p, q)| (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max)
}

/// Distance from `p` to the polyline through `line`.
fn off_polyline(p: [f64; 3], line: &[[f64; 3]]) -> f64 {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    line.windows(2)
        .map(|w| {
            let (ab, ap) = (sub(w[1], w[0]), sub(p, w[0]));
            let t = (dot(ap, ab) / dot(ab, ab).max(1e-300)).clamp(0.0, 1.0);
            let d = sub(ap, ab.map(|c| c * t));
            dot(d, d).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn empty_mesh_is_its_own_error() {
    let ply = b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n\
                property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n";
    let mesh = read_mesh_bytes(ply, Format::Ply).unwrap();
    assert!(matches!(extract(&mesh, &Options::default()), Err(CenterlineError::EmptyMesh)));
    let path = scratch("empty.ply");
    std::fs::write(&path, ply).unwrap();
    let out = lumen(&["extract", path.to_str().unwrap(), "-o", scratch("e.csv").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("no triangles"), "{}", stderr(&out));
}

#[test]
fn single_triangle_is_not_a_tube() {
    let mesh =
        Mesh::new(vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2]]).unwrap();
    match extract(&mesh, &Options::default()) {
        Err(CenterlineError::UnsupportedTopology { boundary_loops: 1, components: 1, .. }) => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn isolated_vertices_are_ignored_and_reported() {
    let mut mesh = tube();
    let base = extract(&mesh, &Options::default()).unwrap();
    mesh.positions.to_mut().extend([[1e3, 0.0, 0.0], [0.0, -1e3, 5.0]]);
    let cl = extract(&mesh, &Options::default()).unwrap();
    assert!(max_gap(&base, &cl) < 1e-9);
    let d = Diagnosis::of(&mesh, &Topology::build(&mesh).unwrap());
    assert_eq!(d.isolated_vertices.len(), 2);
}

#[test]
fn zero_area_and_duplicated_triangles_are_found_and_repaired() {
    let mut mesh = tube();
    let clean = extract(&mesh, &Options::default()).unwrap();
    let (n, f) = (mesh.vertex_count() as u32, mesh.face_count());
    // A repeated index, a face on three collinear new vertices, and two repeats of face 7.
    mesh.positions.to_mut().extend([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]);
    let seventh = mesh.triangles[7];
    mesh.triangles.to_mut().extend([
        [0, 0, 1],
        [n, n + 1, n + 2],
        seventh,
        [seventh[1], seventh[2], seventh[0]],
    ]);
    let d = Diagnosis::of(&mesh, &Topology::build(&mesh).unwrap());
    assert_eq!(d.degenerate_faces.len(), 1);
    assert_eq!(d.zero_area_faces.len(), 1);
    assert_eq!(d.duplicate_faces.len(), 2);
    // The collinear face is a piece of its own, dropped as tiny; its vertices go with it.
    let (fixed, report) = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!(report.degenerate_faces, 1);
    assert_eq!(report.duplicate_faces, 2);
    assert_eq!((report.tiny_components, report.tiny_component_faces), (1, 1));
    assert_eq!(report.unused_vertices, 3);
    assert_eq!(fixed.face_count(), f);
    assert!(Diagnosis::of(&fixed, &Topology::build(&fixed).unwrap()).is_clean());
    assert!(max_gap(&clean, &extract(&fixed, &Options::default()).unwrap()) < 1e-9);
}

#[test]
fn zero_area_face_closing_a_t_junction_is_listed_but_kept() {
    // Split one face at the middle of its edge a-b, and close the T-junction with the
    // zero-area face b-m-a against the unsplit neighbour: still one closed wall.
    let mut mesh = tube();
    let base = extract(&mesh, &Options::default()).unwrap();
    let f = mesh.face_count() / 2;
    let [a, b, c] = mesh.triangles[f];
    let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
    mesh.positions.to_mut().push([0, 1, 2].map(|k| 0.5 * (pa[k] + pb[k])));
    let m = mesh.vertex_count() as u32 - 1;
    mesh.triangles[f] = [a, m, c];
    mesh.triangles.to_mut().extend([[m, b, c], [b, m, a]]);
    let d = Diagnosis::of(&mesh, &Topology::build(&mesh).unwrap());
    assert_eq!(d.zero_area_faces.len(), 1);
    let (fixed, report) = repair(&mesh, &RepairOptions::default()).unwrap();
    assert!(report.is_empty(), "{report:?}");
    let cl = extract(&fixed, &Options::default()).unwrap();
    let far = cl.points.iter().map(|p| off_polyline(*p, &base.points)).fold(0.0, f64::max);
    assert!(far < 0.01 * 5.0, "{far}");
}

#[test]
fn non_manifold_edge_is_listed_by_its_vertex_pair() {
    let mut mesh = tube();
    // A fin: a third face on an inner edge, of a face halfway along.
    let [a, b, _] = mesh.triangles[mesh.face_count() / 2];
    mesh.positions.to_mut().push([100.0, 100.0, 100.0]);
    let tip = mesh.vertex_count() as u32 - 1;
    mesh.triangles.to_mut().push([b, a, tip]);
    let d = Diagnosis::of(&mesh, &Topology::build(&mesh).unwrap());
    assert_eq!(d.non_manifold_edges.len(), 1);
    let pair = d.non_manifold_edges[0];
    assert_eq!([pair[0].0, pair[1].0], [a.min(b), a.max(b)]);
    // The fin's rim is a third boundary loop, but a face standing on an edge is no opening
    // of the tube (issue 16): it is dropped, and the centerline is the tube's.
    let base = extract(&tube(), &Options::default()).unwrap();
    let tree = extract_tree(&mesh, &Options::default()).unwrap();
    assert_eq!(tree.branches, [base]);
    // A face repeated in the wall makes its three edges non-manifold but leaves two ends:
    // the centerline is still the tube's.
    let mut doubled = tube();
    let base = extract(&doubled, &Options::default()).unwrap();
    let f = doubled.triangles[doubled.face_count() / 2];
    doubled.triangles.to_mut().push(f);
    let d = Diagnosis::of(&doubled, &Topology::build(&doubled).unwrap());
    assert_eq!(d.non_manifold_edges.len(), 3);
    let cl = extract(&doubled, &Options::default()).unwrap();
    let far = cl.points.iter().map(|p| off_polyline(*p, &base.points)).fold(0.0, f64::max);
    assert!(far < 0.01 * 5.0, "{far}");
}

#[test]
fn bowtie_vertex_is_a_non_manifold_vertex() {
    // Two triangles sharing only vertex 0.
    let mesh = Mesh::new(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]],
        vec![[0, 1, 2], [0, 3, 4]],
    )
    .unwrap();
    let d = Diagnosis::of(&mesh, &Topology::build(&mesh).unwrap());
    assert_eq!(d.non_manifold_vertices.iter().map(|v| v.0).collect::<Vec<_>>(), vec![0]);
    assert_eq!(d.components.len(), 1);
}

#[test]
fn inconsistent_orientation_changes_nothing_but_is_reported() {
    let mut mesh = tube();
    let base = extract(&mesh, &Options::default()).unwrap();
    for t in mesh.triangles.iter_mut().step_by(3) {
        t.swap(1, 2);
    }
    let topology = Topology::build(&mesh).unwrap();
    assert_eq!(topology.boundary_loops().len(), 2);
    let d = Diagnosis::of(&mesh, &topology);
    // Every edge between a flipped face and an unflipped one, counted here by brute force.
    let mut runs: std::collections::HashMap<[u32; 2], Vec<bool>> = Default::default();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            runs.entry([a.min(b), a.max(b)]).or_default().push(a < b);
        }
    }
    let mut expected: Vec<[u32; 2]> =
        runs.into_iter().filter(|(_, d)| d.len() == 2 && d[0] == d[1]).map(|(e, _)| e).collect();
    expected.sort();
    let mut found: Vec<[u32; 2]> = d.flipped_edges.iter().map(|e| [e[0].0, e[1].0]).collect();
    found.sort();
    assert!(expected.len() > mesh.face_count() / 3, "{} flipped edges", expected.len());
    assert_eq!(found, expected);
    let cl = extract(&mesh, &Options::default()).unwrap();
    assert!(max_gap(&base, &cl) < 1e-4 * 5.0, "moved by {}", max_gap(&base, &cl));
}

#[test]
fn coordinates_of_1e30_scale_the_centerline() {
    let mut mesh = tube();
    let base = extract(&mesh, &Options::default()).unwrap();
    for p in &mut mesh.positions {
        *p = p.map(|c| c * 1e30);
    }
    let cl = extract(&mesh, &Options::default()).unwrap();
    assert_eq!(cl.len(), base.len());
    for (p, q) in cl.points.iter().zip(&base.points) {
        for k in 0..3 {
            assert!(p[k].is_finite() && (p[k] / 1e30 - q[k]).abs() < 1e-4 * 30.0, "{p:?} vs {q:?}");
        }
    }
}

#[test]
fn needle_triangles_keep_it_centred() {
    let mut mesh = tube();
    let base = extract(&mesh, &Options::default()).unwrap();
    // Split every tenth face at a point a hair from one corner: two needles and a sliver.
    let faces = mesh.face_count();
    for f in (0..faces).step_by(10) {
        let [a, b, c] = mesh.triangles[f];
        let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        let pc = mesh.positions[c as usize];
        let q = [0, 1, 2].map(|k| pa[k] * 0.998 + pb[k] * 0.001 + pc[k] * 0.001);
        mesh.positions.to_mut().push(q);
        let m = mesh.vertex_count() as u32 - 1;
        mesh.triangles[f] = [a, b, m];
        mesh.triangles.to_mut().extend([[b, c, m], [c, a, m]]);
    }
    // Off the needle-free centerline (as a polyline: the stations move along it).
    let cl = extract(&mesh, &Options::default()).unwrap();
    let far = cl.points.iter().map(|p| off_polyline(*p, &base.points)).fold(0.0, f64::max);
    assert!(far < 0.05 * 5.0, "{far}");
}

#[test]
fn self_intersecting_tube_still_gives_a_centerline_inside_its_box() {
    // The paper's helix squashed along its axis to a tenth: its turns, 7.5 apart, run through
    // each other's walls (the tube is 10 across).
    let params = HelixParams { triangles: 4_000, ..HelixParams::default() };
    let mut mesh = structured_helix(&params).unwrap().mesh;
    for p in &mut mesh.positions {
        p[2] *= 0.1;
    }
    // The topology is a tube's, so there is a centerline: finite, inside the mesh's box, and
    // along the squashed helix (about two turns of 25 around, a tenth of the rise).
    let cl = extract(&mesh, &Options::default()).unwrap();
    let (lo, hi) = mesh.bounding_box().unwrap();
    for p in &cl.points {
        assert!((0..3).all(|k| p[k].is_finite() && p[k] >= lo[k] as f64 && p[k] <= hi[k] as f64));
    }
    assert!(cl.length() > 2.0 * std::f64::consts::TAU * 20.0, "length {}", cl.length());
}

#[test]
fn non_finite_coordinates_name_the_vertex() {
    let mut mesh = tube();
    mesh.positions[17][1] = f32::NAN;
    let mut bytes = Vec::new();
    write_mesh_to(&mut bytes, MeshEncoding::PlyBinaryLittleEndian, &mesh).unwrap();
    assert!(matches!(read_mesh_bytes(&bytes, Format::Ply), Err(IoError::NonFinite { .. })));
    let path = scratch("nan.ply");
    std::fs::write(&path, &bytes).unwrap();
    let out = lumen(&["extract", path.to_str().unwrap(), "-o", scratch("n.csv").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("vertex 17"), "{}", stderr(&out));
}

#[test]
fn mixed_line_endings_and_comments_read_alike() {
    let lf = b"ply\nformat ascii 1.0\ncomment a\nelement vertex 3\nproperty float x\n\
               property float y\nproperty float z\nelement face 1\n\
               property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let mixed = b"ply\r\nformat ascii 1.0\ncomment a\r\nelement vertex 3\nproperty float x\r\n\
                  property float y\nproperty float z\r\nelement face 1\n\
                  property list uchar int vertex_indices\r\nend_header\n0 0 0\r\n1 0 0\n0 1 0\r\n3 0 1 2\r\n";
    assert_eq!(
        read_mesh_bytes(lf, Format::Ply).unwrap(),
        read_mesh_bytes(mixed, Format::Ply).unwrap()
    );
    let obj = b"# a comment\r\nv 0 0 0\nv 1 0 0\r\n# another\nv 0 1 0\r\nf 1 2 3\n";
    assert_eq!(read_mesh_bytes(obj, Format::Obj).unwrap().triangles, vec![[0, 1, 2]]);
}

#[test]
fn check_lists_problems_and_exits_3_and_repair_makes_it_extractable() {
    let mut mesh = tube();
    let seventh = mesh.triangles[7];
    // The copy is the repeat: face `copy`, after every face of the tube.
    let copy = mesh.face_count();
    mesh.triangles.to_mut().push(seventh);
    let isolated = mesh.vertex_count();
    mesh.positions.to_mut().push([0.0, 0.0, 0.0]);
    let path = write("dup.ply", &mesh);
    let out = lumen(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(3));
    let text = String::from_utf8_lossy(&out.stdout);
    let line = |name: &str| text.lines().find(|l| l.trim_start().starts_with(name)).map(str::trim);
    assert_eq!(line("duplicated faces"), Some(&*format!("duplicated faces       1: {copy}")));
    assert_eq!(line("isolated vertices"), Some(&*format!("isolated vertices      1: {isolated}")));
    let csv = scratch("dup.csv");
    let out = lumen(&["extract", path.to_str().unwrap(), "-o", csv.to_str().unwrap(), "--repair"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("1 duplicated faces dropped"), "{}", stderr(&out));
    assert!(stderr(&out).contains("1 unused vertices removed"), "{}", stderr(&out));
    let clean = write("clean.ply", &tube());
    assert_eq!(lumen(&["check", clean.to_str().unwrap()]).status.code(), Some(0));
}

#[test]
fn check_json_names_each_problem_and_its_elements() {
    let mut mesh = tube();
    let copy = mesh.face_count();
    let seventh = mesh.triangles[7];
    mesh.triangles.to_mut().push(seventh);
    let isolated = mesh.vertex_count();
    mesh.positions.to_mut().push([0.0, 0.0, 0.0]);
    let out = lumen(&["check", write("dup_json.ply", &mesh).to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let p = &v["problems"];
    assert_eq!(p["duplicated_faces"], serde_json::json!({ "count": 1, "at": [copy] }));
    assert_eq!(p["isolated_vertices"], serde_json::json!({ "count": 1, "at": [isolated] }));
    // The copy's edges are each shared by three faces: the copy, face 7 and its neighbour.
    let mut corners = mesh.triangles[7];
    corners.sort();
    let [a, b, c] = corners;
    assert_eq!(p["non_manifold_edges"]["at"], serde_json::json!([[a, b], [a, c], [b, c]]));
    assert_eq!(p["non_manifold_vertices"]["at"], serde_json::json!(corners));
    for quiet in ["degenerate_faces", "zero_area_faces", "flipped_edges", "handles"] {
        assert_eq!(p[quiet]["count"], 0, "{quiet}: {v}");
    }
    assert_eq!(v["summary"]["problems"], 4);
    assert_eq!(v["summary"]["clean"], false);
    assert_eq!(v["summary"]["triangles"].as_u64(), Some(copy as u64 + 1));
    assert_eq!(v["components"].as_array().unwrap().len(), 1);
    assert_eq!(v["components"][0]["boundary_loops"], 2);

    let out = lumen(&["check", write("clean_json.ply", &tube()).to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["summary"]["clean"].as_bool(), v["summary"]["problems"].as_u64()),
        (Some(true), Some(0))
    );
}

/// The tube with every vertex duplicated 1e-6 away and half its faces moved to the copies:
/// in pieces until welded.
fn seam_split(mesh: &Mesh) -> Mesh {
    let n = mesh.vertex_count() as u32;
    let mut positions = mesh.positions.to_vec();
    positions.extend(mesh.positions.iter().map(|p| p.map(|c| c + 1e-6)));
    let triangles = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(f, t)| if f % 2 == 0 { *t } else { t.map(|v| v + n) })
        .collect();
    Mesh::new(positions, triangles).unwrap()
}

#[test]
fn weld_tolerance_through_the_cli_joins_the_seam() {
    let mesh = tube();
    let split = write("seam.ply", &seam_split(&mesh));
    let csv = scratch("seam.csv");
    let (input, output) = (split.to_str().unwrap(), csv.to_str().unwrap());
    // Exact welding (the default) leaves the copies apart.
    let out = lumen(&["extract", input, "-o", output, "--repair"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(!csv.exists());
    let out = lumen(&["extract", input, "-o", output, "--repair", "--weld-tolerance", "1e-4"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let welded = format!("{} vertices welded", mesh.vertex_count());
    assert!(stderr(&out).contains(&welded), "{}", stderr(&out));
    let clean = scratch("seam_clean.csv");
    let clean_mesh = write("seam_clean.ply", &mesh);
    assert!(lumen(&["extract", clean_mesh.to_str().unwrap(), "-o", clean.to_str().unwrap()])
        .status
        .success());
    let rows = |p: &PathBuf| -> Vec<[f64; 3]> {
        let text = std::fs::read_to_string(p).unwrap();
        text.lines()
            .skip(1)
            .map(|l| {
                let v: Vec<f64> = l.split(',').take(3).map(|c| c.parse().unwrap()).collect();
                [v[0], v[1], v[2]]
            })
            .collect()
    };
    let (a, b) = (rows(&csv), rows(&clean));
    assert_eq!(a.len(), b.len());
    let d = |p: &[f64; 3], q: &[f64; 3]| (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>();
    let gap = a.iter().zip(&b).map(|(p, q)| d(p, q).sqrt()).fold(0.0, f64::max);
    assert!(gap < 1e-4, "welded centerline {gap} from the clean one");
    // Without --repair the tolerance is a usage error.
    let out = lumen(&["extract", input, "-o", output, "--weld-tolerance", "1e-4"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn welding_joins_a_tube_cut_open_along_a_seam() {
    let mesh = tube();
    let n = mesh.vertex_count() as u32;
    let split = seam_split(&mesh);
    assert!(extract(&split, &Options::default()).is_err());
    let options = RepairOptions { weld_tolerance: 1e-4, ..RepairOptions::default() };
    let (welded, report) = repair(&split, &options).unwrap();
    assert_eq!(report.welded_vertices, n as usize);
    assert_eq!(welded.vertex_count(), n as usize);
    let base = extract(&mesh, &Options::default()).unwrap();
    assert!(max_gap(&base, &extract(&welded, &Options::default()).unwrap()) < 1e-4);
}

#[test]
fn tiny_components_are_dropped_by_repair() {
    let mut mesh = tube();
    let n = mesh.vertex_count() as u32;
    mesh.positions.to_mut().extend([[500.0, 0.0, 0.0], [501.0, 0.0, 0.0], [500.0, 1.0, 0.0]]);
    mesh.triangles.to_mut().push([n, n + 1, n + 2]);
    assert!(matches!(
        extract(&mesh, &Options::default()),
        Err(CenterlineError::UnsupportedTopology { components: 2, .. })
    ));
    let (fixed, report) = repair(&mesh, &RepairOptions::default()).unwrap();
    assert_eq!((report.tiny_components, report.tiny_component_faces), (1, 1));
    let base = extract(&tube(), &Options::default()).unwrap();
    assert!(max_gap(&base, &extract(&fixed, &Options::default()).unwrap()) < 1e-9);
}
