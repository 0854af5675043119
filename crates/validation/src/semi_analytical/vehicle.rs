//! The 7-DOF two-axle vehicle of the paper's Eq. 14, written literally in the paper's frame
//! (z **down**, pitch φ positive **front-down**), and its Newmark integrator.
//!
//! DOF order (Eq. 14): φ, v3, v1, v2, u3, u1, u2 (body pitch, body/front/rear vertical, then
//! body/front/rear longitudinal relative to the averaged motion, Eqs. 16–18). The damping and
//! stiffness matrices are the ones printed in Eq. 14; they are the Hessians of
//! `½k1·e1² + ½k2·e2² + ½kx1·e3² + ½kx2·e4²` with the spring elongations
//! `e1 = v3 + D1·φ − v1`, `e2 = v3 − D2·φ − v2`, `e3 = u3 − Hc·φ − u1`, `e4 = u3 − Hc·φ − u2`
//! (the contract: the OCR of Eq. 3 lost a sign, the matrices are right).
//!
//! The load vector is Eq. 20: `P̄_F = {0, 0, P1 + P31 − R1, P2 + P32 − R2, −m3·a0,
//! −R1x − m1·a0, −R2x − m2·a0}` with `P_i = m_i·g` and `P_3i = m3·g·D_j/D` (j the other axle).
//! Gravity on the body appears only through `P_3i` because the DOFs are measured from the
//! static equilibrium on rigid ground, where the suspension springs already carry the body.
use nalgebra::{SMatrix, SVector};

use vbi_physics::error::PhysicsError;
use vbi_physics::newmark::NewmarkCoefficients;
use vbi_physics::TwoAxleParams;

/// Number of vehicle DOFs.
pub const N_DOF: usize = 7;
/// Body pitch φ (rad, positive front-down).
pub const PHI: usize = 0;
/// Body-centre vertical displacement v3 (m, down).
pub const V3: usize = 1;
/// Front wheel vertical displacement v1 (m, down).
pub const V1: usize = 2;
/// Rear wheel vertical displacement v2 (m, down).
pub const V2: usize = 3;
/// Body longitudinal displacement u3 relative to the averaged motion (m, +X).
pub const U3: usize = 4;
/// Front wheel longitudinal displacement u1 relative to the averaged motion (m, +X).
pub const U1: usize = 5;
/// Rear wheel longitudinal displacement u2 relative to the averaged motion (m, +X).
pub const U2: usize = 6;
/// The vertical DOF of each wheel, front first.
pub const WHEEL_V: [usize; 2] = [V1, V2];
/// The longitudinal DOF of each wheel, front first.
pub const WHEEL_U: [usize; 2] = [U1, U2];
/// The longitudinal DOFs of all three masses (they carry the inertia load −m·a0).
pub const LONGITUDINAL: [usize; 3] = [U3, U1, U2];

/// A 7×7 vehicle matrix.
pub type Mat7 = SMatrix<f64, N_DOF, N_DOF>;
/// A vehicle vector in the DOF order of Eq. 14.
pub type Vec7 = SVector<f64, N_DOF>;

/// The mass matrix of Eq. 14: `diag(I, m3, m1, m2, m3, m1, m2)`.
pub fn mass_matrix(v: &TwoAxleParams) -> Mat7 {
    Mat7::from_diagonal(&Vec7::from_column_slice(&[
        v.inertia, v.m3, v.m1, v.m2, v.m3, v.m1, v.m2,
    ]))
}

/// The damping matrix [C] of Eq. 14 (the suspension dampers c1, c2, cx1, cx2).
pub fn damping_matrix(v: &TwoAxleParams) -> Mat7 {
    suspension_matrix(v, [v.c1, v.c2, v.cx1, v.cx2])
}

/// The stiffness matrix [K] of Eq. 14 (the suspension springs k1, k2, kx1, kx2).
pub fn stiffness_matrix(v: &TwoAxleParams) -> Mat7 {
    suspension_matrix(v, [v.k1, v.k2, v.kx1, v.kx2])
}

/// [C] and [K] of Eq. 14 share one pattern; `s = [s1, s2, sx1, sx2]` are the dampers or the
/// springs. Written row by row exactly as printed.
fn suspension_matrix(v: &TwoAxleParams, s: [f64; 4]) -> Mat7 {
    let [s1, s2, sx1, sx2] = s;
    let (d1, d2, hc) = (v.d1, v.d2, v.hc);
    let sx = sx1 + sx2;
    #[rustfmt::skip]
    let rows = [
        d1 * d1 * s1 + d2 * d2 * s2 + hc * hc * sx, d1 * s1 - d2 * s2, -d1 * s1, d2 * s2, -hc * sx, hc * sx1, hc * sx2,
        d1 * s1 - d2 * s2, s1 + s2, -s1, -s2, 0.0, 0.0, 0.0,
        -d1 * s1, -s1, s1, 0.0, 0.0, 0.0, 0.0,
        d2 * s2, -s2, 0.0, s2, 0.0, 0.0, 0.0,
        -hc * sx, 0.0, 0.0, 0.0, sx, -sx1, -sx2,
        hc * sx1, 0.0, 0.0, 0.0, -sx1, sx1, 0.0,
        hc * sx2, 0.0, 0.0, 0.0, -sx2, 0.0, sx2,
    ];
    Mat7::from_row_slice(&rows)
}

/// The static axle loads `P_i + P_3i = (m_i + m3·D_j/D)·g` (N), front first: the contact
/// forces of the vehicle at rest on rigid ground.
pub fn static_axle_loads(v: &TwoAxleParams, g: f64) -> [f64; 2] {
    let d = v.wheel_base();
    [(v.m1 + v.m3 * v.d2 / d) * g, (v.m2 + v.m3 * v.d1 / d) * g]
}

/// The load vector P̄_F of Eqs. 14 and 20 for the total contact forces `r` (vertical,
/// compression positive, including the static share, front first), `rx` (longitudinal force
/// of each wheel on the road, +X) and the averaged acceleration `a0` (m/s²).
pub fn load_vector(v: &TwoAxleParams, g: f64, r: [f64; 2], rx: [f64; 2], a0: f64) -> Vec7 {
    let static_loads = static_axle_loads(v, g);
    let mut p = Vec7::zeros();
    for wheel in 0..2 {
        p[WHEEL_V[wheel]] = static_loads[wheel] - r[wheel];
        p[WHEEL_U[wheel]] = -rx[wheel];
    }
    p[U3] -= v.m3 * a0;
    p[U1] -= v.m1 * a0;
    p[U2] -= v.m2 * a0;
    p
}

/// Newmark integration of Eq. 19 for a fixed step: the effective matrix
/// `K + c_m·M + c_c·C` is factorized once at construction.
#[derive(Debug, Clone)]
pub struct VehicleIntegrator {
    mass: Mat7,
    damping: Mat7,
    effective: nalgebra::Cholesky<f64, nalgebra::Const<N_DOF>>,
    coefficients: NewmarkCoefficients,
    /// Displacements at the last committed step (paper frame).
    pub d: Vec7,
    /// Velocities at the last committed step.
    pub v: Vec7,
    /// Accelerations at the last committed step.
    pub a: Vec7,
    a_start: Vec7,
    history: Vec7,
}

impl VehicleIntegrator {
    /// Builds the matrices of Eq. 14 and factorizes the effective matrix; the vehicle starts
    /// at rest in its static equilibrium (all DOFs zero).
    pub fn new(v: &TwoAxleParams, coefficients: NewmarkCoefficients) -> Result<Self, PhysicsError> {
        let (mass, damping, stiffness) = (mass_matrix(v), damping_matrix(v), stiffness_matrix(v));
        let effective = (stiffness + mass * coefficients.mass + damping * coefficients.damping)
            .cholesky()
            .ok_or(PhysicsError::NotPositiveDefinite {
                matrix: "vehicle effective",
            })?;
        Ok(VehicleIntegrator {
            mass,
            damping,
            effective,
            coefficients,
            d: Vec7::zeros(),
            v: Vec7::zeros(),
            a: Vec7::zeros(),
            a_start: Vec7::zeros(),
            history: Vec7::zeros(),
        })
    }

    /// Starts a step: when the averaged acceleration changes by `delta_a0` at the step start,
    /// the relative accelerations of the longitudinal DOFs jump by `−delta_a0` (the absolute
    /// ones are continuous, Eq. 18); then the Newmark history `M·(c_m d + c_mv v + c_ma a) +
    /// C·(c_c d + c_cv v + c_ca a)` of the step is formed. The committed state is untouched
    /// until [`Self::commit`].
    pub fn begin_step(&mut self, delta_a0: f64) {
        self.a_start = self.a;
        for dof in LONGITUDINAL {
            self.a_start[dof] -= delta_a0;
        }
        let (c, a) = (&self.coefficients, &self.a_start);
        let mass_part = self.d * c.mass + self.v * c.mass_velocity + a * c.mass_acceleration;
        let damping_part =
            self.d * c.damping + self.v * c.damping_velocity + a * c.damping_acceleration;
        self.history = self.mass * mass_part + self.damping * damping_part;
    }

    /// The end-of-step displacements under the end-of-step load `load` (P̄_F of Eq. 20).
    pub fn trial(&self, load: &Vec7) -> Vec7 {
        self.effective.solve(&(load + self.history))
    }

    /// Accepts `d1` as the end-of-step displacements and updates velocities and accelerations
    /// from the step-start state of [`Self::begin_step`].
    pub fn commit(&mut self, d1: &Vec7) {
        for i in 0..N_DOF {
            let (v1, a1) = self
                .coefficients
                .update(self.d[i], self.v[i], self.a_start[i], d1[i]);
            self.d[i] = d1[i];
            self.v[i] = v1;
            self.a[i] = a1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The contract: [K] of Eq. 14 is Σ k_j b_j b_jᵀ with the elongations e_j = b_j · q.
    #[test]
    fn eq14_stiffness_is_the_hessian_of_the_spring_energy() {
        let v = TwoAxleParams {
            k1: 1.0e6,
            k2: 2.0e6,
            kx1: 3.0e6,
            kx2: 5.0e6,
            d1: 6.0,
            d2: 8.0,
            hc: 1.5,
            ..TwoAxleParams::paper()
        };
        let mut elongations = [Vec7::zeros(); 4];
        (elongations[0][V3], elongations[0][PHI], elongations[0][V1]) = (1.0, v.d1, -1.0);
        (elongations[1][V3], elongations[1][PHI], elongations[1][V2]) = (1.0, -v.d2, -1.0);
        (elongations[2][U3], elongations[2][PHI], elongations[2][U1]) = (1.0, -v.hc, -1.0);
        (elongations[3][U3], elongations[3][PHI], elongations[3][U2]) = (1.0, -v.hc, -1.0);
        let springs = [v.k1, v.k2, v.kx1, v.kx2];
        let hessian: Mat7 = (0..4)
            .map(|j| elongations[j] * elongations[j].transpose() * springs[j])
            .sum();
        assert!((stiffness_matrix(&v) - hessian).abs().max() < 1e-6);
    }

    #[test]
    fn static_loads_balance_the_weight_and_the_pitch() {
        let v = TwoAxleParams {
            d1: 5.0,
            d2: 9.0,
            ..TwoAxleParams::paper()
        };
        let [p1, p2] = static_axle_loads(&v, 9.81);
        assert!((p1 + p2 - v.total_mass() * 9.81).abs() < 1e-9);
        // Moments of the body weight's share about the body centre.
        assert!(((p1 - v.m1 * 9.81) * v.d1 - (p2 - v.m2 * 9.81) * v.d2).abs() < 1e-6);
    }
}
