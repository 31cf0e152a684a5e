//! The lecture's quaternion algebra, step by step: the 1, i, j, k multiplication table and the
//! sandwich `v' = q v q*` with its middle product.

use glam::{DQuat, DVec3};

use super::quaternion::Quaternion;

/// A basis unit of the quaternions.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unit {
    /// The real unit 1.
    One,
    /// The imaginary unit i.
    I,
    /// The imaginary unit j.
    J,
    /// The imaginary unit k.
    K,
}

impl Unit {
    /// The four units in the lecture table's order: 1, i, j, k.
    pub const ALL: [Unit; 4] = [Unit::One, Unit::I, Unit::J, Unit::K];

    /// `1`, `i`, `j` or `k`.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::One => "1",
            Unit::I => "i",
            Unit::J => "j",
            Unit::K => "k",
        }
    }

    /// The unit as a quaternion.
    pub fn quaternion(self) -> Quaternion {
        match self {
            Unit::One => Quaternion::ONE,
            Unit::I => Quaternion::I,
            Unit::J => Quaternion::J,
            Unit::K => Quaternion::K,
        }
    }
}

/// The product `a b` of two units as a sign (±1) and a unit, from the Hamilton product
/// (`i² = j² = k² = ijk = −1`): e.g. `(1.0, K)` for `i j` and `(-1.0, K)` for `j i`.
pub fn unit_product(a: Unit, b: Unit) -> (f64, Unit) {
    let p = a.quaternion() * b.quaternion();
    let parts = [p.w, p.x, p.y, p.z];
    // Exactly one component is ±1; the others are 0.
    let (index, value) = parts
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
        .map_or((0, 1.0), |(n, v)| (n, *v));
    (value.signum(), Unit::ALL[index])
}

/// The two products of the sandwich `v' = q v q*`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct SandwichSteps {
    /// The middle product `q v` (v as the pure quaternion `0 + v`): a full quaternion, its scalar
    /// part `−u · v` in general non-zero.
    pub qv: DQuat,
    /// `q v q*`: pure imaginary again (scalar part 0), its vector part the rotated `v`.
    pub result: DQuat,
}

/// The steps of rotating `v` by unit `q` as `q v q*`.
pub fn sandwich_steps(q: DQuat, v: DVec3) -> SandwichSteps {
    let q = Quaternion::from(q);
    let qv = q * Quaternion::pure(v);
    let result = qv * q.conjugate();
    SandwichSteps {
        qv: qv.into(),
        result: result.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{rotation_distance, unit_quat, vec3_in};
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn the_lecture_table() {
        use Unit::{I, J, K, One};
        // Rows are the left factor, columns the right factor, as printed in the lecture.
        let table = [
            [(1.0, One), (1.0, I), (1.0, J), (1.0, K)],
            [(1.0, I), (-1.0, One), (1.0, K), (-1.0, J)],
            [(1.0, J), (-1.0, K), (-1.0, One), (1.0, I)],
            [(1.0, K), (1.0, J), (-1.0, I), (-1.0, One)],
        ];
        for (row, a) in Unit::ALL.iter().enumerate() {
            for (col, b) in Unit::ALL.iter().enumerate() {
                assert_eq!(
                    unit_product(*a, *b),
                    table[row][col],
                    "{}{}",
                    a.symbol(),
                    b.symbol()
                );
            }
        }
        // ijk = −1.
        let (s, ij) = unit_product(I, J);
        let (s2, ijk) = unit_product(ij, K);
        assert_eq!((s * s2, ijk), (-1.0, One));
    }

    #[test]
    fn products_do_not_commute() {
        // The lecture's example, from its table: i j = k but j i = −k. As rotations (half turns
        // about x and y) these are the same half turn about z: q and −q.
        let (i, j) = (Quaternion::I, Quaternion::J);
        assert_ne!(i * j, j * i);
        assert_eq!(i * j, -(j * i));
        assert!(rotation_distance((i * j).into(), (j * i).into()) < 1e-15);
        // Quarter turns show the puzzle's point: Rx(90°) Ry(90°) = (½, ½, ½, ½) and
        // Ry(90°) Rx(90°) = (½, ½, ½, −½) are different rotations, 120° apart.
        let qx = DQuat::from_rotation_x(FRAC_PI_2);
        let qy = DQuat::from_rotation_y(FRAC_PI_2);
        let (xy, yx) = (qx * qy, qy * qx);
        assert!((xy - DQuat::from_xyzw(0.5, 0.5, 0.5, 0.5)).length() < 1e-15);
        assert!((yx - DQuat::from_xyzw(0.5, 0.5, -0.5, 0.5)).length() < 1e-15);
        assert!((rotation_distance(xy, yx) - 120f64.to_radians()).abs() < 1e-12);
        // And the model moves differently: the x axis goes to different places.
        assert!((xy * DVec3::X - yx * DVec3::X).length() > 1.0);
    }

    #[test]
    fn sandwich_middle_product_is_full_and_result_pure() {
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 1.2);
        let v = DVec3::new(0.5, -1.0, 2.0);
        let steps = sandwich_steps(q, v);
        // qv's scalar part is −u·v with u = sin(0.6)(1, 1, 0)/√2.
        let expected_w = -(0.6f64.sin() / 2f64.sqrt()) * (0.5 - 1.0);
        assert!((steps.qv.w - expected_w).abs() < 1e-15, "{:?}", steps.qv);
        assert!(steps.qv.w.abs() > 0.1);
        assert!(steps.result.w.abs() < 1e-15);
    }

    proptest! {
        #[test]
        fn sandwich_equals_glam_rotation(q in unit_quat(), v in vec3_in(10.0)) {
            let steps = sandwich_steps(q, v);
            prop_assert!(steps.result.w.abs() < 1e-13 * (1.0 + v.length()));
            prop_assert!((steps.result.xyz() - q * v).length() < 1e-13 * (1.0 + v.length()));
        }
    }
}
