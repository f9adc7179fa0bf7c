//! Windowed-sinc smoothing of a surface (Taubin, Zhang and Golub, 1996), as VTK's
//! `vtkWindowedSincPolyDataFilter` does it and Slicer applies it to segmentations: a
//! low-pass filter of the mesh Laplacian, written as a Chebyshev polynomial so that it runs
//! as `iterations` Laplacian steps, which removes the voxels' staircase without shrinking.

use lumen_mesh::{Mesh, Topology, VertexId};
use rayon::prelude::*;

use crate::VolumeError;

/// The filter: `iterations` steps, passing frequencies below `passband` (of the Laplacian's
/// range, 0 to 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Smoothing {
    /// Steps, the polynomial's degree.
    pub iterations: usize,
    /// The pass band.
    pub passband: f64,
}

impl Default for Smoothing {
    /// Slicer's closed-surface defaults: 20 iterations, smoothing factor 0.5 (pass band
    /// 10^(-4 x 0.5) = 0.01).
    fn default() -> Self {
        Self { iterations: 20, passband: 0.01 }
    }
}

/// The mesh with its vertices filtered; the triangles are unchanged.
pub fn smooth(mesh: &Mesh, options: &Smoothing) -> Result<Mesh, VolumeError> {
    let n = options.iterations;
    if n == 0 || !(options.passband > 0.0 && options.passband < 2.0) {
        return Err(VolumeError::BadSelection(format!(
            "smoothing: {n} iterations, pass band {}: give at least one iteration and a pass band in (0, 2)",
            options.passband
        )));
    }
    let topology = Topology::build(mesh)?;
    let c = coefficients(n, options.passband);
    let x0: Vec<[f64; 3]> = mesh.positions.iter().map(|p| p.map(f64::from)).collect();
    // Each step moves every vertex by half its umbrella vector (the mean of its neighbours
    // less itself): x_k = 2 (x_{k-1} + Δx_{k-1} / 2) - x_{k-2}, and the result is Σ c_k x_k.
    let umbrella = |x: &[[f64; 3]]| -> Vec<[f64; 3]> {
        (0..x.len())
            .into_par_iter()
            .map(|v| {
                let (mut sum, mut count) = ([0.0; 3], 0usize);
                for w in topology.neighbours(VertexId(v as u32)) {
                    let q = x[w.idx()];
                    sum = [0, 1, 2].map(|a| sum[a] + q[a]);
                    count += 1;
                }
                if count == 0 {
                    return [0.0; 3];
                }
                [0, 1, 2].map(|a| sum[a] / count as f64 - x[v][a])
            })
            .collect()
    };
    let delta = umbrella(&x0);
    let mut previous = x0.clone();
    let mut current: Vec<[f64; 3]> =
        x0.iter().zip(&delta).map(|(p, d)| [0, 1, 2].map(|a| p[a] + 0.5 * d[a])).collect();
    let mut result: Vec<[f64; 3]> = x0
        .iter()
        .zip(&current)
        .map(|(p, q)| [0, 1, 2].map(|a| c[0] * p[a] + c[1] * q[a]))
        .collect();
    for &ck in &c[2..] {
        let delta = umbrella(&current);
        let next: Vec<[f64; 3]> = (0..x0.len())
            .into_par_iter()
            .map(|v| [0, 1, 2].map(|a| 2.0 * current[v][a] + delta[v][a] - previous[v][a]))
            .collect();
        result.par_iter_mut().zip(&next).for_each(|(r, q)| {
            for a in 0..3 {
                r[a] += ck * q[a];
            }
        });
        previous = std::mem::replace(&mut current, next);
    }
    let positions = result.iter().map(|p| p.map(|c| c as f32)).collect();
    Ok(Mesh::new(positions, mesh.triangles.to_vec())?)
}

/// The Hamming-windowed Chebyshev coefficients of the ideal low-pass filter, its cut-off
/// moved (Newton's method, as VTK does) so that the filter passes exactly 1 at the pass band.
fn coefficients(n: usize, passband: f64) -> Vec<f64> {
    use std::f64::consts::PI;
    let theta = (1.0 - 0.5 * passband).acos();
    let w: Vec<f64> =
        (0..=n).map(|i| 0.54 + 0.46 * (i as f64 * PI / (n + 1) as f64).cos()).collect();
    let at = |sigma: f64| -> Vec<f64> {
        (0..=n)
            .map(|i| {
                if i == 0 {
                    w[0] * (theta + sigma) / PI
                } else {
                    2.0 * w[i] * (i as f64 * (theta + sigma)).sin() / (i as f64 * PI)
                }
            })
            .collect()
    };
    // The filter at the pass band, f(θ) = Σ c_i cos(i θ), and its derivative in σ.
    let response =
        |c: &[f64]| c.iter().enumerate().map(|(i, ci)| ci * (i as f64 * theta).cos()).sum::<f64>();
    let mut sigma = 0.0;
    for _ in 0..500 {
        let c = at(sigma);
        let f = response(&c);
        if n < 2 || (f - 1.0).abs() < 1e-3 {
            break;
        }
        let h = 1e-7;
        let slope = (response(&at(sigma + h)) - f) / h;
        if slope == 0.0 || !slope.is_finite() {
            break;
        }
        sigma -= (f - 1.0) / slope;
    }
    at(sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filter_passes_one_at_the_pass_band_and_little_beyond() {
        for (n, k) in [(20, 0.01), (20, 0.1), (10, 0.05)] {
            let c = coefficients(n, k);
            let response = |kappa: f64| {
                let t = (1.0 - 0.5 * kappa).acos();
                c.iter().enumerate().map(|(i, ci)| ci * (i as f64 * t).cos()).sum::<f64>()
            };
            assert!((response(k) - 1.0).abs() < 1e-3, "{n} {k}: {}", response(k));
            // Constant positions (frequency 0) are kept; the highest are cut.
            assert!((response(0.0) - 1.0).abs() < 0.05, "{}", response(0.0));
            assert!(response(1.5).abs() < 0.05, "{}", response(1.5));
        }
    }
}
