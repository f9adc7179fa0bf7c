//! Surfaces with a handle (lumen-synth's hairpin: a thin tunnel joining the legs of a folded
//! tube, as where two loops of a bowel touch): the cycle is cut in the tunnel, and the
//! centerline runs round the fold end to end.

use glam::DVec3;
use lumen_centerline::{extract_tree, Options};
use lumen_synth::{centerline_error, hairpin, HairpinParams};

#[test]
fn a_hairpins_tunnel_is_cut_and_its_centerline_runs_round_the_fold() {
    // Legs 1.5 radii apart (a tunnel one radius long, which a front from the fold reaches
    // from both sides at once) and 2 radii apart; open and closed.
    for (bend_radius, closed) in [(7.5, false), (7.5, true), (10.0, false), (10.0, true)] {
        let params =
            HairpinParams { bend_radius, closed, triangles: 30_000, seed: 1, ..Default::default() };
        let tube = hairpin(&params).unwrap();
        let tree = extract_tree(&tube.mesh, &Options::default()).unwrap();
        let what = format!("bend radius {bend_radius}, closed {closed}");
        assert_eq!((tree.branches.len(), tree.cycles_cut), (1, 1), "{what}");
        let cl = &tree.branches[0];
        let r = params.radius;
        // Each end within 1.5 r of a different true end (a cap's tip is r beyond).
        let ends = [tube.truth.points[0], *tube.truth.points.last().unwrap()];
        let d = |p: [f64; 3], k: usize| DVec3::from(p).distance(DVec3::from(ends[k]));
        let (first, last) = (cl.points[0], *cl.points.last().unwrap());
        let near = |a: usize, b: usize| d(first, a) <= 1.5 * r && d(last, b) <= 1.5 * r;
        assert!(near(0, 1) || near(1, 0), "{what}: ends {first:?} {last:?}");
        // No point in the tunnel (it is over a radius from the truth), the whole fold covered,
        // and the core to the accuracy issue's colon limits.
        let err = centerline_error(&cl.points, &tube.truth, 2.0 * r);
        assert!(err.coverage > 0.99, "{what}: {err:?}");
        assert!(
            err.core.mean <= 0.01 && err.core.p95 <= 0.03 && err.core.max <= 0.05,
            "{what}: {err:?}"
        );
    }
}
