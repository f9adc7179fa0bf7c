//! The default (planar) method on lumen-synth tubes, against their true centerlines.

mod common;

use glam::DVec3;
use lumen_centerline::{extract, Centerline, CenterlineError, Options};
use lumen_mesh::Mesh;
use lumen_synth::{
    centerline_error, circle_fit_xy, colon, irregular_helix, pitch_fit, ColonParams, HelixParams,
    Tube,
};

fn default_centerline(mesh: &Mesh) -> Centerline {
    extract(mesh, &Options::default()).unwrap()
}

fn helix(radius: f64, triangles: usize, seed: u64) -> (HelixParams, Tube) {
    let params = HelixParams { a: 25.0, b: 12.0, radius, turns: 2.0, triangles, seed };
    let tube = irregular_helix(&params).unwrap();
    (params, tube)
}

/// Checks the accuracy issue's limits: core mean, p95 and max in units of r, overall max 15%,
/// coverage 98%, and the fitted a and b within 0.1%.
fn assert_centred(radius: f64, triangles: usize, seed: u64, [mean, p95, max]: [f64; 3]) {
    let (params, tube) = helix(radius, triangles, seed);
    let cl = default_centerline(&tube.mesh);
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * params.radius);
    let case = format!("r = {radius}, {} triangles", tube.mesh.face_count());
    assert!(err.core.mean <= mean, "{case}: core mean {} r", err.core.mean);
    assert!(err.core.p95 <= p95, "{case}: core p95 {} r", err.core.p95);
    assert!(err.core.max <= max, "{case}: core max {} r", err.core.max);
    assert!(err.all.max <= 0.15, "{case}: max {} r", err.all.max);
    assert!(err.coverage >= 0.98, "{case}: coverage {}", err.coverage);
    let circle = circle_fit_xy(&cl.points);
    let pitch = pitch_fit(&cl.points, circle.center);
    assert!((circle.radius / 25.0 - 1.0).abs() <= 0.001, "{case}: a_hat {}", circle.radius);
    assert!((pitch.b / 12.0 - 1.0).abs() <= 0.001, "{case}: b_hat {}", pitch.b);
}

/// The limits for 5k to 50k triangles at the coarse end, where a tube of radius 3 is barely
/// more than a grid cell across.
#[test]
fn coarse_irregular_helices_are_centred() {
    for (radius, seed) in [(3.0, 1), (3.0, 2), (5.0, 1), (8.0, 1)] {
        assert_centred(radius, 5_000, seed, [0.0075, 0.015, 0.02]);
    }
}

/// The limits from 50k triangles up.
#[test]
fn fine_irregular_helix_is_centred() {
    assert_centred(5.0, 50_000, 1, [0.001, 0.002, 0.005]);
}

#[test]
fn radii_tangents_and_arc_length_describe_the_tube() {
    let (params, tube) = helix(5.0, 20_000, 2);
    let cl = default_centerline(&tube.mesh);
    let n = cl.len();
    // Inner points: the nearest wall and the mean section radius are the tube's radius (the
    // facets lie up to a few percent inside the true cylinder).
    for i in 2..n - 2 {
        assert!((cl.radii[i] / params.radius - 1.0).abs() < 0.08, "radius {}", cl.radii[i]);
        let q = cl.section_radii[i];
        assert!((q / params.radius - 1.0).abs() < 0.01, "section radius {q}");
        // The cut normal to the axis of a round tube: a disc.
        let area = cl.section_areas[i] / (std::f64::consts::PI * params.radius.powi(2));
        assert!((area - 1.0).abs() < 0.02, "section area {area} of the disc's");
        // The nearest vertex is no further than the mean wall (to within the wall's facets).
        assert!(cl.radii[i] <= 1.01 * q, "inscribed {} > mean {q}", cl.radii[i]);
    }
    // Every radius, the ends' too, against the nearest of all the vertices: never nearer (it
    // is a distance to a vertex), and at most 0.5% further (the search is a descent).
    for (i, p) in cl.points.iter().enumerate() {
        let nearest = tube
            .mesh
            .positions
            .iter()
            .map(|&q| v3(q).distance(v(*p)))
            .fold(f64::INFINITY, f64::min);
        let r = cl.radii[i];
        assert!(r >= nearest - 1e-9 && r <= 1.005 * nearest, "point {i}: {r} vs nearest {nearest}");
    }
    // Tangents are unit and, away from the ends, follow the true curve's direction.
    let truth = &tube.truth;
    for (i, t) in cl.tangents.iter().enumerate() {
        assert!((v(*t).length() - 1.0).abs() < 1e-12);
        let s = cl.arc_length[i];
        if s < 2.0 * params.radius || s > cl.length() - 2.0 * params.radius {
            continue;
        }
        let p = v(cl.points[i]);
        let near = |a: usize| v(truth.points[a]).distance(p);
        let j = (0..truth.len() - 1).min_by(|&a, &b| near(a).total_cmp(&near(b))).unwrap();
        let d = (v(truth.points[j + 1]) - v(truth.points[j])).normalize();
        // The extraction may run either way along the truth.
        assert!(v(*t).dot(d).abs() > 0.999, "tangent {i} off the curve");
    }
    assert!(
        (cl.length() / truth.length() - 1.0).abs() < 0.01,
        "{} vs {}",
        cl.length(),
        truth.length()
    );
    assert!(cl.arc_length.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn resampling_gives_uniform_steps_along_the_same_curve() {
    let (_, tube) = helix(5.0, 20_000, 3);
    let cl = default_centerline(&tube.mesh);
    let step = 0.5;
    let r = cl.resampled(step).unwrap();
    assert_eq!(r.points[0], cl.points[0]);
    assert_eq!(r.points.last(), cl.points.last());
    assert_eq!(r.len(), (cl.length() / step).floor() as usize + 2);
    for w in r.points.windows(2).take(r.len() - 2) {
        let d = v(w[1]).distance(v(w[0]));
        // Chords of the polyline are at most the arc between them.
        assert!(d <= step + 1e-9 && d > 0.98 * step, "step {d}");
    }
    let err = centerline_error(&r.points, &tube.truth, 10.0);
    assert!(err.core.max <= 0.02, "{err:?}");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-12] {
        assert!(matches!(cl.resampled(bad), Err(CenterlineError::InvalidParameter { .. })));
    }
}

/// Rotating, translating and scaling the mesh maps the centerline the same way; flipping the
/// faces and shuffling vertices and faces leaves it where it was.
#[test]
fn centerline_is_invariant_under_similarity_and_renumbering() {
    let (params, tube) = helix(5.0, 20_000, 4);
    let base = default_centerline(&tube.mesh);
    let scale = 1e-3; // millimetres to metres
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    let map = |p: [f64; 3]| {
        let q = [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]];
        let q = [q[0], c * q[1] - s * q[2], s * q[1] + c * q[2]];
        [q[0] * scale + 0.3, q[1] * scale - 1.2, q[2] * scale + 7.0]
    };
    let moved = Mesh {
        positions: tube
            .mesh
            .positions
            .iter()
            .map(|p| map(p.map(f64::from)).map(|x| x as f32))
            .collect(),
        triangles: tube.mesh.triangles.clone(),
    };
    let cl = default_centerline(&moved);
    assert_eq!(cl.len(), base.len());
    let size = params.a * scale;
    for (p, q) in base.points.iter().zip(&cl.points) {
        let e = v(map(*p)).distance(v(*q));
        assert!(e <= 1e-5 * size, "moved by {e} (size {size})");
    }

    // Flipped orientation and shuffled vertex and face order.
    let renumbered = common::renumbered(&tube.mesh, 7_919);
    let mut triangles: Vec<[u32; 3]> =
        renumbered.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect();
    let m = triangles.len();
    triangles = (0..m).map(|f| triangles[f * 3_001 % m]).collect();
    assert!(common::gcd(3_001, m as u64) == 1);
    let cl =
        default_centerline(&Mesh { positions: renumbered.positions, triangles: triangles.into() });
    assert_eq!(cl.len(), base.len());
    for (p, q) in base.points.iter().zip(&cl.points) {
        let e = v(*p).distance(v(*q));
        assert!(e <= 1e-4 * params.radius, "renumbering moved a point by {e}");
    }
}

/// Vertex noise of 10% of the mean edge length keeps the mean error within 2% of r.
#[test]
fn noisy_vertices_keep_it_centred() {
    let (params, tube) = helix(5.0, 20_000, 5);
    let mesh = &tube.mesh;
    let mut edge = 0.0;
    for t in &mesh.triangles {
        for c in 0..3 {
            let (a, b) = (mesh.positions[t[c] as usize], mesh.positions[t[(c + 1) % 3] as usize]);
            edge += v(a.map(f64::from)).distance(v(b.map(f64::from)));
        }
    }
    let sigma = 0.1 * edge / (3 * mesh.triangles.len()) as f64;
    let mut state = 99u64;
    let mut gauss = || {
        // Box-Muller from two uniform draws.
        let mut u = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    };
    let positions =
        mesh.positions.iter().map(|p| p.map(|x| (x as f64 + sigma * gauss()) as f32)).collect();
    let noisy = Mesh { positions, triangles: mesh.triangles.clone() };
    let cl = default_centerline(&noisy);
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * params.radius);
    assert!(err.all.mean <= 0.02, "mean {} r with noise {sigma}", err.all.mean);
    assert!(err.coverage >= 0.98);
}

fn v(p: [f64; 3]) -> DVec3 {
    DVec3::from(p)
}

fn v3(p: [f32; 3]) -> DVec3 {
    DVec3::from(p.map(f64::from))
}

/// The accuracy issue's limits on the colon-like tube at 100k triangles: folds a quarter of
/// the radius deep every 1.3 radii, bends tighter than two diameters.
#[test]
fn colon_like_tube_is_centred() {
    let params = ColonParams { triangles: 100_000, seed: 1, ..ColonParams::default() };
    let tube = colon(&params).unwrap();
    let cl = default_centerline(&tube.mesh);
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * params.radius);
    assert!(err.all.mean <= 0.01, "mean {} r", err.all.mean);
    assert!(err.all.p95 <= 0.03, "p95 {} r", err.all.p95);
    assert!(err.core.max <= 0.05, "core max {} r", err.core.max);
    assert!(err.coverage >= 0.98, "coverage {}", err.coverage);
    // The fit that takes the cuts' tilt shift in: measured 0.70 / 1.39% r in the core, 0.81
    // / 1.70 without it.
    assert!(err.core.mean <= 0.0075 && err.core.p95 <= 0.016, "{:?}", err.core);
}

/// A straight tube whose section is two overlapping discs, radius 1 about the axis and 0.85
/// about (1.7, 0), the outline of their union (a waist 0.73 across between them) sampled at
/// `m` points evenly along it, `rings` rings 0.1 apart along z.
fn two_lobed_tube(m: usize, rings: usize) -> Mesh {
    let (c, s) = (1.7f64, 0.85f64);
    // Where the circles cross, and the angles of that point about each centre.
    let x = (1.0 - s * s + c * c) / (2.0 * c);
    let y = (1.0 - x * x).sqrt();
    let (big, small) = (y.atan2(x), y.atan2(x - c));
    // Arc lengths: the big disc's from its crossing round the back, then the small one's.
    let (l1, l2) = (2.0 * (std::f64::consts::PI - big), 2.0 * small * s);
    let at = |u: f64| {
        if u < l1 {
            let t = big + u;
            (t.cos(), t.sin())
        } else {
            let t = -small + (u - l1) / s;
            (c + s * t.cos(), s * t.sin())
        }
    };
    let positions = (0..rings * m)
        .map(|i| {
            let (px, py) = at((i % m) as f64 / m as f64 * (l1 + l2));
            [px as f32, py as f32, (i / m) as f32 * 0.1]
        })
        .collect();
    let mut triangles = Vec::new();
    for r in 0..rings as u32 - 1 {
        let m = m as u32;
        for j in 0..m {
            let (a, b) = (r * m + j, r * m + (j + 1) % m);
            triangles.push([a, b, b + m]);
            triangles.push([a, b + m, a + m]);
        }
    }
    Mesh::new(positions, triangles).unwrap()
}

#[test]
fn a_section_with_a_waist_is_followed_through_its_widest_lobe() {
    // The area centroid is 0.71 from the big disc's centre, in the waist, 0.43 from the wall
    // (a third of the equivalent radius); the largest inscribed circle is the big disc.
    let cl = default_centerline(&two_lobed_tube(720, 100));
    let core = &cl.points[cl.len() / 5..cl.len() * 4 / 5];
    assert!(core.len() > 5, "{} points", cl.len());
    for p in core {
        let off = p[0].hypot(p[1]);
        assert!(off < 0.2, "{p:?} is {off:.3} from the big lobe's axis");
    }
}
