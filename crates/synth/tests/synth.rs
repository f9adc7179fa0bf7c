//! Integration tests: every generated tube is one open, oriented 2-manifold annulus with its
//! two boundary loops in the end planes, and lies on the tube around its truth.

use std::collections::{HashMap, HashSet};

use lumen_mesh::{Components, Mesh};
use lumen_synth::{
    capped_helix, colon, irregular_helix, structured_helix, Caps, ColonParams, HelixParams, Truth,
    Tube,
};

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn pos(mesh: &Mesh, v: u32) -> V3 {
    mesh.positions[v as usize].map(f64::from)
}

/// Closest point of the truth polyline to `p` (brute force is fine at test sizes):
/// (distance, segment, fraction along it).
fn closest_on_truth(truth: &Truth, p: V3) -> (f64, usize, f64) {
    let mut best = (f64::INFINITY, 0, 0.0);
    for i in 0..truth.len() - 1 {
        let (a, b) = (truth.points[i], truth.points[i + 1]);
        let ab = sub(b, a);
        let u = (dot(sub(p, a), ab) / dot(ab, ab)).clamp(0.0, 1.0);
        let q = [a[0] + u * ab[0], a[1] + u * ab[1], a[2] + u * ab[2]];
        let d = norm(sub(p, q));
        if d < best.0 {
            best = (d, i, u);
        }
    }
    best
}

/// Topology facts of a mesh, computed from scratch.
struct Topology {
    boundary_loops: Vec<Vec<u32>>,
    edges: usize,
    components: usize,
}

fn find(parent: &mut [usize], mut v: usize) -> usize {
    while parent[v] != v {
        parent[v] = parent[parent[v]];
        v = parent[v];
    }
    v
}

/// Checks manifoldness and orientation (panicking with the offending element) and returns the
/// boundary loops, edge count and component count.
fn topology(mesh: &Mesh) -> Topology {
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[0] != t[2],
            "triangle {f} repeats a vertex: {t:?}"
        );
        for i in 0..3 {
            let e = (t[i], t[(i + 1) % 3]);
            let prev = directed.insert(e, f as u32);
            assert!(prev.is_none(), "directed edge {e:?} used twice (faces {prev:?}, {f}): inconsistent orientation or non-manifold edge");
        }
    }
    let mut undirected = HashSet::new();
    let mut boundary_next: HashMap<u32, u32> = HashMap::new();
    for &(a, b) in directed.keys() {
        undirected.insert((a.min(b), a.max(b)));
        if !directed.contains_key(&(b, a)) {
            // A boundary half-edge; a vertex with two outgoing ones is a non-manifold vertex.
            assert!(boundary_next.insert(a, b).is_none(), "vertex {a} starts two boundary edges");
        }
    }
    // Chain boundary edges into loops.
    let mut seen = HashSet::new();
    let mut loops = Vec::new();
    let mut starts: Vec<u32> = boundary_next.keys().copied().collect();
    starts.sort_unstable();
    for s in starts {
        if seen.contains(&s) {
            continue;
        }
        let mut lp = vec![s];
        seen.insert(s);
        let mut v = boundary_next[&s];
        while v != s {
            assert!(seen.insert(v), "boundary loop through {v} does not close");
            lp.push(v);
            v = *boundary_next.get(&v).unwrap_or_else(|| panic!("boundary chain ends at {v}"));
        }
        loops.push(lp);
    }
    // Each vertex's fan must be one disc or half-disc: the corners around it link up into one
    // chain (next vertex after it -> previous vertex) with a single component.
    let mut fans: Vec<Vec<(u32, u32)>> = vec![Vec::new(); mesh.vertex_count()];
    for t in &mesh.triangles {
        for i in 0..3 {
            fans[t[i] as usize].push((t[(i + 1) % 3], t[(i + 2) % 3]));
        }
    }
    for (v, fan) in fans.iter().enumerate() {
        assert!(!fan.is_empty(), "vertex {v} is unused");
        let ids: HashMap<u32, usize> = fan
            .iter()
            .flat_map(|&(a, b)| [a, b])
            .collect::<HashSet<_>>()
            .into_iter()
            .enumerate()
            .map(|(i, x)| (x, i))
            .collect();
        let mut parent: Vec<usize> = (0..ids.len()).collect();
        for &(a, b) in fan {
            let (ra, rb) = (find(&mut parent, ids[&a]), find(&mut parent, ids[&b]));
            parent[ra] = rb;
        }
        let comps = (0..ids.len()).filter(|&i| find(&mut parent, i) == i).count();
        assert_eq!(
            comps, 1,
            "vertex {v} is non-manifold (its fan falls apart into {comps} pieces)"
        );
    }
    let mut parent: Vec<usize> = (0..mesh.vertex_count()).collect();
    for t in &mesh.triangles {
        for i in 1..3 {
            let (a, b) = (find(&mut parent, t[0] as usize), find(&mut parent, t[i] as usize));
            parent[a] = b;
        }
    }
    let components = (0..mesh.vertex_count()).filter(|&i| find(&mut parent, i) == i).count();
    Topology { boundary_loops: loops, edges: undirected.len(), components }
}

/// How far vertices may be from the tube surface, in absolute units.
fn check_tube(tube: &Tube, requested: usize, surface_tol: f64) {
    let (mesh, truth) = (&tube.mesh, &tube.truth);
    mesh.validate().expect("valid buffers");
    let f = mesh.face_count();
    let ratio = f as f64 / requested as f64;
    assert!((0.85..=1.15).contains(&ratio), "{f} triangles for {requested} requested");

    // No zero-area and no duplicate triangles.
    let mut distinct = HashSet::new();
    for (i, t) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = t.map(|v| pos(mesh, v));
        let area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
        assert!(area > 1e-9, "triangle {i} has area {area}");
        let mut key = *t;
        key.sort_unstable();
        assert!(distinct.insert(key), "triangle {i} is a duplicate");
    }

    let topo = topology(mesh);
    assert_eq!(topo.components, 1, "one connected component");
    assert_eq!(topo.boundary_loops.len(), 2, "two boundary loops");
    let euler = mesh.vertex_count() as i64 - topo.edges as i64 + f as i64;
    assert_eq!(euler, 0, "Euler characteristic of an annulus");

    // Boundary loops lie in the end planes (normal to the truth at its ends; the one-sided
    // second-order difference gets the tangent from the dense samples).
    let n = truth.len();
    let tangent = |a: V3, b: V3, c: V3| [0, 1, 2].map(|k| -3.0 * a[k] + 4.0 * b[k] - c[k]);
    let pt = &truth.points;
    let ends = [
        (pt[0], tangent(pt[0], pt[1], pt[2])),
        (pt[n - 1], tangent(pt[n - 1], pt[n - 2], pt[n - 3])),
    ];
    for lp in &topo.boundary_loops {
        let (c, dir) =
            if norm(sub(pos(mesh, lp[0]), ends[0].0)) < norm(sub(pos(mesh, lp[0]), ends[1].0)) {
                ends[0]
            } else {
                ends[1]
            };
        let dir = dir.map(|x| x / norm(dir));
        for &v in lp {
            let off = dot(sub(pos(mesh, v), c), dir).abs();
            assert!(off < 1e-3 * truth.radii[0], "boundary vertex {v} is {off} off its end plane");
        }
    }
    let first_start = topo
        .boundary_loops
        .iter()
        .any(|lp| norm(sub(pos(mesh, lp[0]), ends[0].0)) < 2.0 * truth.radii[0]);
    assert!(first_start, "one loop at the start");

    // Vertices on the surface; normals point away from the centerline.
    let mut outward = 0usize;
    for (v, p) in mesh.positions.iter().enumerate() {
        let (d, seg, u) = closest_on_truth(truth, p.map(f64::from));
        let r = truth.radii[seg] * (1.0 - u) + truth.radii[seg + 1] * u;
        assert!(
            (d - r).abs() <= surface_tol,
            "vertex {v} at {p:?} is {d} from the centerline (segment {seg} at {u}), radius {r}"
        );
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| pos(mesh, v));
        let centroid = [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0);
        let (_, seg, u) = closest_on_truth(truth, centroid);
        let (p0, p1) = (truth.points[seg], truth.points[seg + 1]);
        let q = [0, 1, 2].map(|k| p0[k] + u * (p1[k] - p0[k]));
        if dot(cross(sub(b, a), sub(c, a)), sub(centroid, q)) > 0.0 {
            outward += 1;
        }
    }
    assert!(outward as f64 >= 0.995 * f as f64, "only {outward} of {f} triangles face outward");
}

#[test]
fn structured_helix_is_an_open_tube() {
    let params = HelixParams::default();
    let tube = structured_helix(&params).unwrap();
    check_tube(&tube, params.triangles, 1e-4 * params.radius);
    // Ring 0 holds the lowest indices and sits at the start.
    let p0 = tube.mesh.positions[0].map(f64::from);
    assert!((norm(sub(p0, tube.truth.points[0])) - params.radius).abs() < 1e-4);
}

#[test]
fn irregular_helix_is_an_open_tube() {
    let params = HelixParams::default();
    let tube = irregular_helix(&params).unwrap();
    check_tube(&tube, params.triangles, 0.02 * params.radius);
}

#[test]
fn irregular_helix_seeds_differ() {
    let a = irregular_helix(&HelixParams { triangles: 10_000, seed: 1, ..HelixParams::default() })
        .unwrap();
    let b = irregular_helix(&HelixParams { triangles: 10_000, seed: 1, ..HelixParams::default() })
        .unwrap();
    let c = irregular_helix(&HelixParams { triangles: 10_000, seed: 2, ..HelixParams::default() })
        .unwrap();
    assert_eq!(a, b, "same seed, same mesh");
    assert_ne!(a.mesh, c.mesh, "another seed, another triangulation");
}

#[test]
fn truth_of_helix_matches_parameters() {
    let params = HelixParams::default();
    let tube = structured_helix(&params).unwrap();
    let truth = &tube.truth;
    assert!((truth.length() - params.length()).abs() < 1e-3 * params.length());
    let spacing = truth.arc_length[1] - truth.arc_length[0];
    assert!(spacing <= params.radius / 20.0);
    assert!(truth.radii.iter().all(|&r| r == params.radius));
}

#[test]
fn invalid_parameters_are_rejected() {
    let bad = [
        HelixParams { radius: -1.0, ..HelixParams::default() },
        HelixParams { radius: 20.0, ..HelixParams::default() },
        HelixParams { b: 0.5, ..HelixParams::default() },
        HelixParams { a: f64::NAN, ..HelixParams::default() },
        HelixParams { triangles: 10, ..HelixParams::default() },
    ];
    for p in &bad {
        assert!(structured_helix(p).is_err(), "{p:?}");
        assert!(irregular_helix(p).is_err(), "{p:?}");
    }
    // Too coarse a grid for an irregular tube.
    assert!(irregular_helix(&HelixParams { triangles: 1_000, ..HelixParams::default() }).is_err());
}

/// Many seeds and sizes; slow in debug: `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn irregular_helix_many_seeds() {
    for seed in 0..200u64 {
        let triangles = [12_000, 20_000, 35_000, 50_000][seed as usize % 4];
        let params = HelixParams { triangles, seed, ..HelixParams::default() };
        let tube = irregular_helix(&params).unwrap();
        eprintln!("seed {seed}");
        check_tube(&tube, triangles, 0.02 * params.radius);
    }
}

#[test]
fn metrics_on_a_structured_centerline() {
    let params = HelixParams::default();
    let tube = structured_helix(&params).unwrap();
    // The fits recover the generating parameters from the truth.
    let fit = lumen_synth::circle_fit_xy(&tube.truth.points);
    assert!((fit.radius - params.a).abs() < 1e-6, "{fit:?}");
    let pitch = lumen_synth::pitch_fit(&tube.truth.points, fit.center);
    assert!((pitch.b - params.b).abs() < 1e-6, "{pitch:?}");
}

#[test]
fn centerline_error_is_fast_on_big_inputs() {
    // 40k truth segments, 5k centerline points, out of order and some far away.
    let truth = Truth::from_curve(
        |t| [25.0 * t.cos(), 25.0 * t.sin(), 12.0 * t],
        |_| 5.0,
        0.0,
        40.0,
        40_001,
    );
    let mut points: Vec<[f64; 3]> = (0..5_000)
        .map(|i| {
            let t = 40.0 * ((i * 7919) % 5_000) as f64 / 5_000.0;
            [26.0 * t.cos(), 26.0 * t.sin(), 12.0 * t]
        })
        .collect();
    points.extend((0..50).map(|i| [300.0, -200.0, i as f64 * 10.0]));
    let start = std::time::Instant::now();
    let e = lumen_synth::centerline_error(&points, &truth, 10.0);
    let took = start.elapsed().as_secs_f64();
    assert!(took < 2.0, "took {took} s");
    assert!((e.core.p95 - 0.2).abs() < 1e-3, "{e:?}");
    assert!(e.all.max > 10.0);
}

#[test]
fn colon_is_an_open_tube() {
    let params = ColonParams { triangles: 20_000, seed: 3, ..ColonParams::default() };
    let tube = colon(&params).unwrap();
    // At 20k triangles the grid is coarse (about 5 mm); vertices still lie on the wall.
    check_tube(&tube, params.triangles, 0.02 * params.radius);
    let truth = &tube.truth;
    assert!((truth.length() - params.length).abs() < 1e-3 * params.length, "{}", truth.length());
    let spacing = truth.arc_length[1] - truth.arc_length[0];
    assert!(spacing <= params.radius * (1.0 - params.fold_amplitude) / 20.0 + 1e-9);
    let (lo, hi) =
        truth.radii.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &r| (lo.min(r), hi.max(r)));
    assert!((lo - 11.25).abs() < 0.01 && (hi - 18.75).abs() < 0.01, "radii {lo}..{hi}");
}

#[test]
fn colon_is_deterministic_per_seed() {
    let params = ColonParams { triangles: 20_000, seed: 11, ..ColonParams::default() };
    let a = colon(&params).unwrap();
    let b = colon(&params).unwrap();
    assert_eq!(a, b, "same seed, same mesh and truth");
    let c = colon(&ColonParams { seed: 12, ..params.clone() }).unwrap();
    assert_ne!(a.truth, c.truth, "another seed, another centerline");
    assert_ne!(a.mesh, c.mesh);
}

#[test]
fn colon_centerline_keeps_its_clearance() {
    let params = ColonParams { triangles: 20_000, seed: 5, ..ColonParams::default() };
    let tube = colon(&params).unwrap();
    let t = &tube.truth;
    let r_max = params.radius * (1.0 + params.fold_amplitude);
    let neighbourhood = std::f64::consts::PI * 2.0 * r_max;
    for i in (0..t.len()).step_by(8) {
        for j in (i..t.len()).step_by(8) {
            if t.arc_length[j] - t.arc_length[i] > neighbourhood {
                let d = norm(sub(t.points[i], t.points[j]));
                assert!(d > 2.5 * r_max, "points {i} and {j} are {d} apart");
            }
        }
    }
}

#[test]
fn invalid_colon_parameters_are_rejected() {
    let bad = [
        ColonParams { radius: 0.0, ..ColonParams::default() },
        ColonParams { fold_amplitude: 0.9, ..ColonParams::default() },
        ColonParams { fold_period: 1.0, ..ColonParams::default() },
        ColonParams { length: 50.0, ..ColonParams::default() },
        ColonParams { triangles: 10, ..ColonParams::default() },
    ];
    for p in &bad {
        assert!(colon(p).is_err(), "{p:?}");
    }
}

/// Many seeds; slow in debug: `cargo test --release -- --ignored`.
#[test]
#[ignore]
fn colon_many_seeds() {
    for seed in 0..40u64 {
        let triangles = [20_000, 35_000, 50_000][seed as usize % 3];
        let params = ColonParams { triangles, seed, ..ColonParams::default() };
        eprintln!("seed {seed}");
        let tube = colon(&params).unwrap();
        check_tube(&tube, triangles, 0.02 * params.radius);
    }
}

/// Capped helices: watertight (no boundary, Euler characteristic 2) or blind (one loop,
/// Euler 1), manifold, one piece, the vertices on the capsule's surface.
#[test]
fn capped_helices_are_closed_or_blind_capsules() {
    let params = HelixParams { triangles: 10_000, seed: 2, ..HelixParams::default() };
    for (caps, loops, euler) in [(Caps::Closed, 0, 2), (Caps::Blind, 1, 1)] {
        let tube = capped_helix(&params, caps).unwrap();
        let m = &tube.mesh;
        let topo = lumen_mesh::Topology::build(m).unwrap();
        assert_eq!(topo.boundary_loops().len(), loops, "{caps:?}");
        assert!(topo.non_manifold_edges().is_empty());
        assert_eq!(Components::build(m).count(), 1);
        let e = m.vertex_count() as i64 - topo.edge_count() as i64 + m.face_count() as i64;
        assert_eq!(e, euler, "{caps:?}");
        // Every vertex a radius from the (unextended) helix segment.
        let truth = &tube.truth.points;
        for p in &m.positions {
            let p = p.map(f64::from);
            let d = truth
                .windows(2)
                .map(|w| {
                    let (a, b) = (w[0], w[1]);
                    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
                    let l2 = ab.iter().map(|x| x * x).sum::<f64>();
                    let t =
                        (ap.iter().zip(&ab).map(|(x, y)| x * y).sum::<f64>() / l2).clamp(0.0, 1.0);
                    (0..3).map(|k| (ap[k] - t * ab[k]).powi(2)).sum::<f64>().sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!((d / params.radius - 1.0).abs() < 0.02, "{caps:?}: vertex at {d}");
        }
    }
}
