//! The paper method on lumen-synth helices, against their true centerlines.

use lumen_centerline::{end_sections, extract, sections, Method, Options};
use lumen_mesh::Topology;
use lumen_synth::{
    centerline_error, circle_fit_xy, irregular_helix, pitch_fit, structured_helix, HelixParams,
};

fn paper() -> Options {
    Options { method: Method::Paper, ..Options::default() }
}

fn paper_helix() -> HelixParams {
    HelixParams { a: 25.0, b: 12.0, radius: 5.0, turns: 2.0, triangles: 20_000, seed: 0 }
}

#[test]
fn structured_helix_is_recovered_within_one_percent() {
    let params = HelixParams { triangles: 21_000, ..paper_helix() };
    let tube = structured_helix(&params).unwrap();
    assert!(tube.mesh.face_count() >= 20_000);
    let cl = extract(&tube.mesh, &paper()).unwrap();
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * params.radius);
    assert!(err.all.mean <= 0.01, "mean {} r", err.all.mean);
    assert!(err.coverage >= 0.95, "coverage {}", err.coverage);
    let circle = circle_fit_xy(&cl.points);
    let pitch = pitch_fit(&cl.points, circle.center);
    assert!((circle.radius / 25.0 - 1.0).abs() <= 0.01, "a_hat {}", circle.radius);
    assert!((pitch.b / 12.0 - 1.0).abs() <= 0.01, "b_hat {}", pitch.b);
    // The section radius is the tube's.
    let mean_r = cl.radii.iter().sum::<f64>() / cl.len() as f64;
    assert!((mean_r / 5.0 - 1.0).abs() < 0.01, "radius {mean_r}");
}

#[test]
fn irregular_helix_runs_off_centre_but_covers_the_tube() {
    let params = HelixParams { triangles: 30_000, ..paper_helix() };
    let tube = irregular_helix(&params).unwrap();
    let cl = extract(&tube.mesh, &paper()).unwrap();
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * params.radius);
    // The published method is off-centre on such meshes, up to the wall at the very ends
    // (its last rings are small patches), but it covers the tube end to end.
    assert!(err.core.max < 0.5, "core max {} r", err.core.max);
    assert!(err.all.mean < 0.3, "mean {} r", err.all.mean);
    assert!(err.coverage >= 0.95, "coverage {}", err.coverage);
}

#[test]
fn every_vertex_lands_in_exactly_one_section() {
    let tube = irregular_helix(&HelixParams { triangles: 10_000, ..paper_helix() }).unwrap();
    let topo = Topology::build(&tube.mesh).unwrap();
    let ends = end_sections(&tube.mesh, topo.boundary_loops(), false);
    let secs = sections(&tube.mesh, &topo, &ends);
    let mut seen = vec![0u32; tube.mesh.vertex_count()];
    for s in secs.iter() {
        assert!(!s.is_empty());
        for v in s {
            seen[v.idx()] += 1;
        }
    }
    assert!(seen.iter().all(|&k| k == 1), "some vertex in 0 or 2+ sections");
}

#[test]
fn reverse_starts_at_the_other_end() {
    let tube = structured_helix(&HelixParams { triangles: 5_000, ..paper_helix() }).unwrap();
    let forward = extract(&tube.mesh, &paper()).unwrap();
    let backward = extract(&tube.mesh, &Options { reverse: true, ..paper() }).unwrap();
    let (start, end) = (tube.truth.points[0], *tube.truth.points.last().unwrap());
    let d = |p: [f64; 3], q: [f64; 3]| {
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    };
    assert!(d(forward.points[0], start) < 0.5);
    assert!(d(backward.points[0], end) < 0.5);
    assert_eq!(forward.len(), backward.len());
}

#[test]
fn two_components_are_reported() {
    let a = structured_helix(&HelixParams { triangles: 2_000, ..paper_helix() }).unwrap().mesh;
    let mut mesh = a.clone();
    let n = a.vertex_count() as u32;
    mesh.positions.to_mut().extend(a.positions.iter().map(|p| [p[0] + 100.0, p[1], p[2]]));
    mesh.triangles.to_mut().extend(a.triangles.iter().map(|t| t.map(|v| v + n)));
    let err = extract(&mesh, &paper()).unwrap_err();
    assert_eq!(
        err,
        lumen_centerline::CenterlineError::UnsupportedTopology {
            method: "paper",
            boundary_loops: 4,
            components: 2
        }
    );
}
