//! Tubes with fewer than two open ends, closed by hemispherical caps or blind at one end:
//! the ends are found on the mesh alone.

mod common;

use glam::DVec3;
use lumen_centerline::{extract, Options};
use lumen_mesh::Topology;
use lumen_synth::{
    capped_helix, centerline_error, closed_colon, Caps, ColonParams, HelixParams, Tube,
};

fn helix(caps: Caps) -> (HelixParams, Tube) {
    let params = HelixParams { triangles: 20_000, seed: 3, ..HelixParams::default() };
    let tube = capped_helix(&params, caps).unwrap();
    (params, tube)
}

/// Distances from `p` to the truth's two ends.
fn to_ends(p: [f64; 3], tube: &Tube) -> [f64; 2] {
    let (a, b) = (tube.truth.points[0], *tube.truth.points.last().unwrap());
    [a, b].map(|q| DVec3::from(p).distance(DVec3::from(q)))
}

/// Both ends of the centerline within 1.5 r of different true ends (a cap's tip is r
/// beyond), and the core, 2 r inside them, to the accuracy issue's limits for 5k-50k.
fn assert_end_to_end(params: &HelixParams, tube: &Tube) {
    let cl = extract(&tube.mesh, &Options::default()).unwrap();
    let r = params.radius;
    let (first, last) = (to_ends(cl.points[0], tube), to_ends(*cl.points.last().unwrap(), tube));
    let near = |d: [f64; 2], k: usize| d[k] <= 1.5 * r;
    assert!(
        (near(first, 0) && near(last, 1)) || (near(first, 1) && near(last, 0)),
        "ends {first:?} {last:?}"
    );
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * r);
    assert!(err.coverage >= 0.98, "{err:?}");
    assert!(err.core.mean <= 0.0075, "{err:?}");
    assert!(err.core.p95 <= 0.015, "{err:?}");
    assert!(err.core.max <= 0.02, "{err:?}");
}

#[test]
fn closed_tube_is_extracted_end_to_end() {
    let (params, tube) = helix(Caps::Closed);
    assert!(Topology::build(&tube.mesh).unwrap().boundary_loops().is_empty());
    assert_end_to_end(&params, &tube);
}

#[test]
fn blind_ended_tube_finds_its_far_end() {
    let (params, tube) = helix(Caps::Blind);
    assert_eq!(Topology::build(&tube.mesh).unwrap().boundary_loops().len(), 1);
    assert_end_to_end(&params, &tube);
    // It starts at the open end.
    let cl = extract(&tube.mesh, &Options::default()).unwrap();
    assert!(to_ends(cl.points[0], &tube)[0] < 0.1 * params.radius);
}

/// The closed colon-like tube at 100k triangles: the caps' tips found, and the colon limits
/// of the accuracy issue in the core.
#[test]
fn closed_colon_is_extracted_end_to_end() {
    let params = ColonParams { triangles: 100_000, seed: 1, ..ColonParams::default() };
    let tube = closed_colon(&params).unwrap();
    assert!(Topology::build(&tube.mesh).unwrap().boundary_loops().is_empty());
    let cl = extract(&tube.mesh, &Options::default()).unwrap();
    let r = params.radius;
    let (first, last) = (to_ends(cl.points[0], &tube), to_ends(*cl.points.last().unwrap(), &tube));
    let near = |d: [f64; 2], k: usize| d[k] <= 1.5 * r;
    assert!(
        (near(first, 0) && near(last, 1)) || (near(first, 1) && near(last, 0)),
        "ends {first:?} {last:?}: not at the two caps"
    );
    let err = centerline_error(&cl.points, &tube.truth, 2.0 * r);
    // End to end: the whole truth covered, not half of it between the right ends.
    assert!(err.coverage >= 0.98, "{err:?}");
    assert!(err.core.mean <= 0.01 && err.core.p95 <= 0.03 && err.core.max <= 0.05, "{err:?}");
}

/// A blind end's tip is where the front from the opening ends, whatever the vertices'
/// numbering: of the vertices it reaches last, the middle one, not the lowest-numbered.
#[test]
fn a_blind_ends_tip_does_not_follow_the_numbering() {
    // On a coarse mesh the cap's last layer holds several vertices (before, a renumbering
    // moved the tip 1.4 radii).
    let params = HelixParams { triangles: 5_000, seed: 2, ..HelixParams::default() };
    let tube = capped_helix(&params, Caps::Blind).unwrap();
    let tip = |mesh: &lumen_mesh::Mesh| {
        *extract(mesh, &Options::default()).unwrap().points.last().unwrap()
    };
    let first = tip(&tube.mesh);
    for step in [7_919u64, 104_729] {
        let shuffled = common::renumbered(&tube.mesh, step);
        let moved = DVec3::from(tip(&shuffled)).distance(DVec3::from(first));
        assert!(moved < 1e-6 * params.radius, "renumbered ({step}), the tip moved by {moved}");
    }
}
