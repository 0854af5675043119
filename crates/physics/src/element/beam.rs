//! The 2-D Euler–Bernoulli frame element: axial (EA) and bending (EI) stiffness and the
//! consistent mass (axial and transverse, no rotary inertia).
//!
//! Local DOFs `(u₁, w₁, θ₁, u₂, w₂, θ₂)` with u along the element, w transverse
//! (counter-clockwise normal) and θ = dw/ds. Global matrices are `Tᵀ k T` with the rotation
//! [`rotation`] of the element's direction (cos α, sin α) in the X–Z plane.
use nalgebra::SMatrix;

/// A 6×6 element matrix.
pub type Mat6 = SMatrix<f64, 6, 6>;

/// The local stiffness matrix of a frame element of length `l`:
/// EA/l·[1 −1; −1 1] on (u₁, u₂) and EI/l³·[12 6l −12 6l; 6l 4l² −6l 2l²; …] on (w₁, θ₁, w₂, θ₂).
pub fn local_stiffness(ea: f64, ei: f64, l: f64) -> Mat6 {
    let a = ea / l;
    let b = ei / (l * l * l);
    let (l2, l1) = (l * l, l);
    Mat6::from_row_slice(&[
        a,
        0.0,
        0.0,
        -a,
        0.0,
        0.0, //
        0.0,
        12.0 * b,
        6.0 * l1 * b,
        0.0,
        -12.0 * b,
        6.0 * l1 * b, //
        0.0,
        6.0 * l1 * b,
        4.0 * l2 * b,
        0.0,
        -6.0 * l1 * b,
        2.0 * l2 * b, //
        -a,
        0.0,
        0.0,
        a,
        0.0,
        0.0, //
        0.0,
        -12.0 * b,
        -6.0 * l1 * b,
        0.0,
        12.0 * b,
        -6.0 * l1 * b, //
        0.0,
        6.0 * l1 * b,
        2.0 * l2 * b,
        0.0,
        -6.0 * l1 * b,
        4.0 * l2 * b,
    ])
}

/// The local consistent mass matrix of a frame element of length `l` and mass per length
/// `m`: m·l/6·[2 1; 1 2] axially and m·l/420·[156 22l 54 −13l; …] transversely.
pub fn local_consistent_mass(m: f64, l: f64) -> Mat6 {
    let a = m * l / 6.0;
    let b = m * l / 420.0;
    let l2 = l * l;
    Mat6::from_row_slice(&[
        2.0 * a,
        0.0,
        0.0,
        a,
        0.0,
        0.0, //
        0.0,
        156.0 * b,
        22.0 * l * b,
        0.0,
        54.0 * b,
        -13.0 * l * b, //
        0.0,
        22.0 * l * b,
        4.0 * l2 * b,
        0.0,
        13.0 * l * b,
        -3.0 * l2 * b, //
        a,
        0.0,
        0.0,
        2.0 * a,
        0.0,
        0.0, //
        0.0,
        54.0 * b,
        13.0 * l * b,
        0.0,
        156.0 * b,
        -22.0 * l * b, //
        0.0,
        -13.0 * l * b,
        -3.0 * l2 * b,
        0.0,
        -22.0 * l * b,
        4.0 * l2 * b,
    ])
}

/// The rotation from global (u, w, θ) to local DOFs of an element with direction cosines
/// (c, s): u' = c·u + s·w, w' = −s·u + c·w, θ' = θ.
pub fn rotation(c: f64, s: f64) -> Mat6 {
    let mut t = Mat6::zeros();
    for k in 0..2 {
        let o = 3 * k;
        t[(o, o)] = c;
        t[(o, o + 1)] = s;
        t[(o + 1, o)] = -s;
        t[(o + 1, o + 1)] = c;
        t[(o + 2, o + 2)] = 1.0;
    }
    t
}

/// Global stiffness and consistent mass `(Tᵀ k T, Tᵀ m T)` of an element.
pub fn global_matrices(
    ea: f64,
    ei: f64,
    mass_per_length: f64,
    l: f64,
    c: f64,
    s: f64,
) -> (Mat6, Mat6) {
    let t = rotation(c, s);
    let k = t.transpose() * local_stiffness(ea, ei, l) * t;
    let m = t.transpose() * local_consistent_mass(mass_per_length, l) * t;
    (k, m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    #[test]
    fn matrices_are_symmetric_and_rigid_modes_are_force_free() {
        let (l, c, s) = (3.7, 0.6, 0.8);
        let (k, m) = global_matrices(2e11 * 0.2, 2e11 * 0.03, 4e3, l, c, s);
        assert!((k - k.transpose()).norm() <= 1e-12 * k.norm());
        assert!((m - m.transpose()).norm() <= 1e-12 * m.norm());
        // Rigid translations along X and Z, and a rigid rotation about node 1.
        let (dx, dz) = (c * l, s * l);
        let modes = [
            SVector::<f64, 6>::from_row_slice(&[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
            SVector::<f64, 6>::from_row_slice(&[0.0, 1.0, 0.0, 0.0, 1.0, 0.0]),
            SVector::<f64, 6>::from_row_slice(&[0.0, 0.0, 1.0, -dz, dx, 1.0]),
        ];
        for mode in modes {
            assert!(
                (k * mode).norm() <= 1e-9 * k.norm(),
                "rigid mode gives force {}",
                (k * mode).norm()
            );
        }
    }

    #[test]
    fn consistent_mass_rows_sum_to_element_mass() {
        // A unit rigid translation has kinetic-energy mass equal to the element mass, in
        // every direction (axial and transverse terms).
        let (l, m_per_l) = (2.5, 4e3);
        for (c, s) in [(1.0, 0.0), (0.0, 1.0), (0.6, 0.8)] {
            let (_, m) = global_matrices(1.0, 1.0, m_per_l, l, c, s);
            for dir in [0, 1] {
                let mut e = SVector::<f64, 6>::zeros();
                e[dir] = 1.0;
                e[dir + 3] = 1.0;
                let total = (e.transpose() * m * e)[0];
                assert!((total - m_per_l * l).abs() < 1e-9 * m_per_l * l);
            }
        }
    }
}
