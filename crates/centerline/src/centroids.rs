//! Section centroids and radii (the paper's section 2.4).

use lumen_mesh::{Mesh, VertexId};
use rayon::prelude::*;

use crate::centerline::{Centerline, Method};
use crate::sections::Sections;

/// The centroid of each section, `c = (1/n) Σ p_i` coordinate by coordinate (the paper's
/// equations 6 to 8), and the section's radius: the mean distance of its vertices to `c`.
pub fn centroid_centerline(mesh: &Mesh, sections: &Sections, method: Method) -> Centerline {
    // The sections are independent, each a pass over vertices scattered in memory: split
    // over the threads (each sum still in its section's order).
    let (points, radii): (Vec<[f64; 3]>, Vec<f64>) = (0..sections.len())
        .into_par_iter()
        .with_min_len(64)
        .map(|k| {
            let section = sections.as_csr().group(k);
            let c = centroid(mesh, section);
            let r = section.iter().map(|&v| distance(position(mesh, v), c)).sum::<f64>()
                / section.len() as f64;
            (c, r)
        })
        .unzip();
    Centerline::new(points, radii, method)
}

fn position(mesh: &Mesh, v: VertexId) -> [f64; 3] {
    mesh.position(v).map(f64::from)
}

fn centroid(mesh: &Mesh, vs: &[VertexId]) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for &v in vs {
        let p = position(mesh, v);
        for k in 0..3 {
            sum[k] += p[k];
        }
    }
    sum.map(|s| s / vs.len() as f64)
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
