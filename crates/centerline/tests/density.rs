//! The paper's Figure 10 claim, as the accuracy issue states it: across the density sweep of
//! `lumen validate` (irregular helices, a = 25, b = 12, r = 5, two turns) the error never
//! grows as triangles are added (each density's mean at most 1.2 times the next coarser
//! one's), and the default method's â and b̂ stay within 0.1% of the truth at every density.

use lumen_centerline::{extract, Method, Options};
use lumen_synth::{centerline_error, circle_fit_xy, irregular_helix, pitch_fit, HelixParams};

/// Checks the sweep over `densities` (coarse to fine), both methods.
fn sweep(densities: &[usize]) {
    let mut coarser: [Option<(usize, f64)>; 2] = [None, None];
    for &triangles in densities {
        let params = HelixParams { triangles, ..HelixParams::default() };
        let tube = irregular_helix(&params).unwrap();
        for (k, method) in [Method::Paper, Method::Planar].into_iter().enumerate() {
            let cl = extract(&tube.mesh, &Options { method, ..Options::default() }).unwrap();
            let mean = centerline_error(&cl.points, &tube.truth, 2.0 * params.radius).all.mean;
            if let Some((before, previous)) = coarser[k] {
                assert!(
                    mean <= 1.2 * previous,
                    "{method:?}: mean {mean} r at {triangles} triangles, {previous} r at {before}"
                );
            }
            coarser[k] = Some((triangles, mean));
            if method == Method::Planar {
                let circle = circle_fit_xy(&cl.points);
                let pitch = pitch_fit(&cl.points, circle.center);
                let (a, b) = (circle.radius / params.a - 1.0, pitch.b / params.b - 1.0);
                assert!(a.abs() <= 1e-3 && b.abs() <= 1e-3, "{triangles}: â {a:+e}, b̂ {b:+e}");
            }
        }
    }
}

#[test]
fn error_never_grows_with_density_up_to_100k() {
    sweep(&[5_000, 10_000, 20_000, 50_000, 100_000]);
}

/// The fine end of `lumen validate`'s sweep (seconds in a release build, more in a test one).
#[test]
#[ignore]
fn error_never_grows_with_density_from_100k_to_1m() {
    sweep(&[100_000, 200_000, 500_000, 1_000_000]);
}
