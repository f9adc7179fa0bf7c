//! NIfTI's qform: a rotation as the quaternion (b, c, d) with a = sqrt(1 - b² - c² - d²),
//! spacing, the handedness factor qfac and an offset; to and from an index-to-world matrix.
//!
//! The formulas are nifti1.h's ("Method 2") and nifti1_io.c's `nifti_quatern_to_mat44` and
//! `nifti_mat44_to_quatern`.

use crate::volume::det3;

/// A qform's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Qform {
    /// quatern_b, quatern_c, quatern_d.
    pub quatern: [f64; 3],
    /// 1 or -1 (pixdim[0]): whether the k axis is flipped after the rotation.
    pub qfac: f64,
    /// Positive voxel sizes along i, j, k.
    pub spacing: [f64; 3],
    /// World position of voxel (0, 0, 0).
    pub offset: [f64; 3],
}

/// The rotation of the unit quaternion whose vector part is `bcd`. Past the unit sphere,
/// `bcd` is scaled onto it and a = 0, as nifti1_io does.
pub(crate) fn rotation(bcd: [f64; 3]) -> [[f64; 3]; 3] {
    let [mut b, mut c, mut d] = bcd;
    let mut a = 1.0 - (b * b + c * c + d * d);
    if a < 1e-7 {
        let s = 1.0 / (b * b + c * c + d * d).sqrt();
        (b, c, d, a) = (b * s, c * s, d * s, 0.0);
    } else {
        a = a.sqrt();
    }
    [
        [a * a + b * b - c * c - d * d, 2. * (b * c - a * d), 2. * (b * d + a * c)],
        [2. * (b * c + a * d), a * a + c * c - b * b - d * d, 2. * (c * d - a * b)],
        [2. * (b * d - a * c), 2. * (c * d + a * b), a * a + d * d - c * c - b * b],
    ]
}

impl Qform {
    /// The index-to-world matrix: rotation times diag(spacing, with qfac on k), then offset.
    pub fn to_affine(self) -> [[f64; 4]; 3] {
        let r = rotation(self.quatern);
        let s = [self.spacing[0], self.spacing[1], self.spacing[2] * self.qfac];
        std::array::from_fn(|row| {
            [r[row][0] * s[0], r[row][1] * s[1], r[row][2] * s[2], self.offset[row]]
        })
    }

    /// The qform nearest `m`: spacing from the column lengths, the rotation from the
    /// orthogonal matrix nearest the unit columns (a qform cannot shear; the sform keeps the
    /// exact matrix), qfac -1 when the axes are left-handed.
    pub fn from_affine(m: &[[f64; 4]; 3]) -> Self {
        let mut r = [[0.0; 3]; 3];
        let mut spacing = [1.0; 3];
        for c in 0..3 {
            let len = (0..3).map(|row| m[row][c] * m[row][c]).sum::<f64>().sqrt();
            if len > 0.0 && len.is_finite() {
                spacing[c] = len;
                for row in 0..3 {
                    r[row][c] = m[row][c] / len;
                }
            } else {
                r[c][c] = 1.0;
            }
        }
        let mut r = polar(r);
        let qfac = if det3(r) > 0.0 { 1.0 } else { -1.0 };
        if qfac < 0.0 {
            for row in &mut r {
                row[2] = -row[2];
            }
        }
        let [[r11, r12, r13], [r21, r22, r23], [r31, r32, r33]] = r;
        let trace = r11 + r22 + r33 + 1.0;
        let (a, b, c, d) = if trace > 0.5 {
            let a = 0.5 * trace.sqrt();
            (a, 0.25 * (r32 - r23) / a, 0.25 * (r13 - r31) / a, 0.25 * (r21 - r12) / a)
        } else {
            let xd = 1.0 + r11 - (r22 + r33);
            let yd = 1.0 + r22 - (r11 + r33);
            let zd = 1.0 + r33 - (r11 + r22);
            if xd > 1.0 {
                let b = 0.5 * xd.sqrt();
                (0.25 * (r32 - r23) / b, b, 0.25 * (r12 + r21) / b, 0.25 * (r13 + r31) / b)
            } else if yd > 1.0 {
                let c = 0.5 * yd.sqrt();
                (0.25 * (r13 - r31) / c, 0.25 * (r12 + r21) / c, c, 0.25 * (r23 + r32) / c)
            } else {
                let d = 0.5 * zd.sqrt();
                (0.25 * (r21 - r12) / d, 0.25 * (r13 + r31) / d, 0.25 * (r23 + r32) / d, d)
            }
        };
        // a >= 0 is the convention that lets a be recomputed from b, c, d.
        let [b, c, d] = if a < 0.0 { [-b, -c, -d] } else { [b, c, d] };
        Self { quatern: [b, c, d], qfac, spacing, offset: [m[0][3], m[1][3], m[2][3]] }
    }
}

/// The orthogonal matrix nearest `m` (its polar factor), by Newton's iteration
/// X <- (X + X^-T) / 2, which converges in a few steps from unit columns.
fn polar(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut x = m;
    for _ in 0..50 {
        let d = det3(x);
        if d.abs() < 1e-12 {
            return x;
        }
        // X^-T is the cofactor matrix over the determinant.
        let cof = |r: usize, c: usize| {
            let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
            let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
            x[r1][c1] * x[r2][c2] - x[r1][c2] * x[r2][c1]
        };
        let next: [[f64; 3]; 3] =
            std::array::from_fn(|r| std::array::from_fn(|c| 0.5 * (x[r][c] + cof(r, c) / d)));
        let change: f64 = (0..9).map(|i| (next[i / 3][i % 3] - x[i / 3][i % 3]).abs()).sum();
        x = next;
        if change < 1e-15 {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oblique(qfac: f64) -> [[f64; 4]; 3] {
        let (s, c) = 30f64.to_radians().sin_cos();
        let sp = [0.7, 0.9, 1.3 * qfac];
        [
            [c * sp[0], -s * sp[1], 0.0, -10.5],
            [s * sp[0], c * sp[1], 0.0, 20.25],
            [0.0, 0.0, sp[2], 3.0],
        ]
    }

    fn close(a: &[[f64; 4]; 3], b: &[[f64; 4]; 3], tol: f64) -> bool {
        a.iter().flatten().zip(b.iter().flatten()).all(|(x, y)| (x - y).abs() < tol)
    }

    #[test]
    fn affine_to_qform_and_back_in_both_handednesses() {
        for qfac in [1.0, -1.0] {
            let m = oblique(qfac);
            let q = Qform::from_affine(&m);
            assert_eq!(q.qfac, qfac);
            assert!((q.spacing[2] - 1.3).abs() < 1e-12);
            assert!(close(&q.to_affine(), &m, 1e-12), "{:?}", q.to_affine());
        }
        // 30 degrees about z: (b, c, d) = (0, 0, sin 15 degrees).
        let q = Qform::from_affine(&oblique(1.0));
        assert!((q.quatern[2] - 15f64.to_radians().sin()).abs() < 1e-12);
    }

    #[test]
    fn half_turns_take_the_other_branches() {
        // 180 degrees about x, y and z: trace -1, each a different branch.
        for axis in 0..3 {
            let mut m = [[0.0; 4]; 3];
            for (i, row) in m.iter_mut().enumerate() {
                row[i] = if i == axis { 2.0 } else { -2.0 };
            }
            let q = Qform::from_affine(&m);
            assert!(close(&q.to_affine(), &m, 1e-12), "axis {axis}: {q:?}");
        }
    }

    #[test]
    fn polar_factor_of_a_sheared_matrix_is_orthogonal() {
        let r = polar([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                assert!((dot - f64::from(u8::from(i == j))).abs() < 1e-12);
            }
        }
    }
}
