//! Frames of the Euler-angle sequence Z, −Y, −X used by the rail industry (P1-2).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Unit tangent t = [cosψ cosθ, sinψ cosθ, sinθ] (P1-2); it does not depend on the bank angle.
pub fn tangent(psi: f64, theta: f64) -> Vector3<f64> {
    let (sp, cp) = psi.sin_cos();
    let (st, ct) = theta.sin_cos();
    Vector3::new(cp * ct, sp * ct, st)
}

/// Second column n of A(ψ, θ, φ) (P1-2): the Frenet normal when φ is the Frenet bank angle.
pub fn normal(psi: f64, theta: f64, phi: f64) -> Vector3<f64> {
    let [p, t, f] = [psi, theta, phi].map(super::quantities::Angle::new);
    normal_of(&p, &t, &f)
}

/// [`normal`] of angles whose sines and cosines are known.
pub fn normal_of(
    psi: &super::quantities::Angle,
    theta: &super::quantities::Angle,
    phi: &super::quantities::Angle,
) -> Vector3<f64> {
    let (sp, cp) = (psi.sin, psi.cos);
    let (st, ct) = (theta.sin, theta.cos);
    let (sf, cf) = (phi.sin, phi.cos);
    Vector3::new(-sp * cf + cp * st * sf, cp * cf + sp * st * sf, -ct * sf)
}

/// [`quaternion`] of angles whose sines and cosines are known: from the
/// rotation matrix they give, which needs no further trigonometry.
pub fn quaternion_of(
    psi: &super::quantities::Angle,
    theta: &super::quantities::Angle,
    phi: &super::quantities::Angle,
) -> UnitQuaternion<f64> {
    let [w, i, j, k] = quaternion_components(psi, theta, phi);
    UnitQuaternion::new_unchecked(Quaternion::new(w, i, j, k))
}

/// [`quaternion_of`] as [w, x, y, z], w ≥ 0.
///
/// nalgebra's `UnitQuaternion::from_rotation_matrix` (the robust branch on
/// the trace, euclideanspace.com) written out on scalars, operation for
/// operation, so it gives the same bits without building the matrix.
/// Always inlined: returned through memory, its four values stall the
/// caller's wider loads of them.
#[inline(always)]
pub fn quaternion_components(
    psi: &super::quantities::Angle,
    theta: &super::quantities::Angle,
    phi: &super::quantities::Angle,
) -> [f64; 4] {
    let (sp, cp) = (psi.sin, psi.cos);
    let (st, ct) = (theta.sin, theta.cos);
    let (sf, cf) = (phi.sin, phi.cos);
    // Rows of A(ψ, θ, φ) (P1-2), whose columns are t, n, b = t × n.
    let (m00, m01, m02) = (cp * ct, -sp * cf + cp * st * sf, -sp * sf - cp * st * cf);
    let (m10, m11, m12) = (sp * ct, cp * cf + sp * st * sf, cp * sf - sp * st * cf);
    let (m20, m21, m22) = (st, -ct * sf, ct * cf);
    let tr = m00 + m11 + m22;
    let q = if tr > 0.0 {
        let denom = (tr + 1.0).sqrt() * 2.0;
        [
            0.25 * denom,
            (m21 - m12) / denom,
            (m02 - m20) / denom,
            (m10 - m01) / denom,
        ]
    } else if m00 > m11 && m00 > m22 {
        let denom = (1.0 + m00 - m11 - m22).sqrt() * 2.0;
        [
            (m21 - m12) / denom,
            0.25 * denom,
            (m01 + m10) / denom,
            (m02 + m20) / denom,
        ]
    } else if m11 > m22 {
        let denom = (1.0 + m11 - m00 - m22).sqrt() * 2.0;
        [
            (m02 - m20) / denom,
            (m01 + m10) / denom,
            0.25 * denom,
            (m12 + m21) / denom,
        ]
    } else {
        let denom = (1.0 + m22 - m00 - m11).sqrt() * 2.0;
        [
            (m10 - m01) / denom,
            (m02 + m20) / denom,
            (m12 + m21) / denom,
            0.25 * denom,
        ]
    };
    if q[0] < 0.0 {
        q.map(|c| -c)
    } else {
        q
    }
}

/// A(ψ, θ, φ) = R_z(ψ)·R_y(−θ)·R_x(−φ) as a unit quaternion with w ≥ 0.
pub fn quaternion(psi: f64, theta: f64, phi: f64) -> UnitQuaternion<f64> {
    // nalgebra's Euler angles compose as R_z(yaw)·R_y(pitch)·R_x(roll).
    let q = UnitQuaternion::from_euler_angles(-phi, -theta, psi);
    if q.w < 0.0 {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn quaternion_columns_are_tangent_and_normal() {
        for &(psi, theta, phi) in &[(0.3, 0.05, -0.4), (-2.9, -0.1, 1.2), (4.0, 0.0, 0.0)] {
            let r: Rotation3<f64> = quaternion(psi, theta, phi).to_rotation_matrix();
            let m = r.matrix();
            let t = tangent(psi, theta);
            let n = normal(psi, theta, phi);
            assert!((m.column(0) - t).norm() < 1e-15);
            assert!((m.column(1) - n).norm() < 1e-15);
            assert!((m.column(2) - t.cross(&n)).norm() < 1e-15);
            assert!(quaternion(psi, theta, phi).w >= 0.0);
        }
    }

    #[test]
    fn the_quaternion_from_sines_and_cosines_is_the_same_rotation() {
        use crate::geometry::quantities::Angle;
        for &(psi, theta, phi) in &[
            (0.3, 0.05, -0.4),
            (-2.9, -0.1, 1.2),
            (4.0, 0.0, 0.0),
            (3.1, 0.0, 0.0),
        ] {
            let a = quaternion(psi, theta, phi);
            let b = quaternion_of(&Angle::new(psi), &Angle::new(theta), &Angle::new(phi));
            assert!(
                (a.into_inner() - b.into_inner()).norm() < 1e-15,
                "{a} vs {b}"
            );
            assert!(b.w >= 0.0);
        }
    }

    #[test]
    fn the_scalar_quaternion_is_nalgebras_bit_for_bit() {
        use crate::geometry::quantities::Angle;
        // Angles that reach every branch of the trace test.
        let angles = [-3.1, -2.0, -1.2, -0.3, -0.0, 0.0, 0.004, 0.7, 1.5, 2.4, 3.1];
        for &psi in &angles {
            for &theta in &angles {
                for &phi in &angles {
                    let [p, t, f] = [psi, theta, phi].map(Angle::new);
                    let (sp, cp, st, ct, sf, cf) = (p.sin, p.cos, t.sin, t.cos, f.sin, f.cos);
                    let m = nalgebra::Matrix3::new(
                        cp * ct,
                        -sp * cf + cp * st * sf,
                        -sp * sf - cp * st * cf,
                        sp * ct,
                        cp * cf + sp * st * sf,
                        cp * sf - sp * st * cf,
                        st,
                        -ct * sf,
                        ct * cf,
                    );
                    let mut q =
                        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
                    if q.w < 0.0 {
                        q = UnitQuaternion::new_unchecked(-q.into_inner());
                    }
                    let expected = [q.w, q.i, q.j, q.k].map(f64::to_bits);
                    let got = quaternion_components(&p, &t, &f).map(f64::to_bits);
                    assert_eq!(got, expected, "ψ {psi}, θ {theta}, φ {phi}");
                }
            }
        }
    }

    #[test]
    fn explicit_rotation_product_matches() {
        let (psi, theta, phi) = (0.7, 0.02, 0.1);
        let a = Rotation3::from_axis_angle(&Vector3::z_axis(), psi)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), -theta)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), -phi);
        let q = quaternion(psi, theta, phi).to_rotation_matrix();
        assert!((a.matrix() - q.matrix()).norm() < 1e-15);
    }
}
