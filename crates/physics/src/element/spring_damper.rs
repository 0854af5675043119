//! The spring-damper element of the paper's Eq. 27: between two points along one direction,
//! `[s −s; −s s]` with s = k for the stiffness and s = c for the damping matrix.
use nalgebra::SMatrix;

/// The 2×2 matrix `[s −s; −s s]` of a two-point element of constant `s` (Eq. 27).
pub fn two_point_matrix(s: f64) -> SMatrix<f64, 2, 2> {
    SMatrix::<f64, 2, 2>::new(s, -s, -s, s)
}

/// A spring-damper along one direction, with stiffness `k` (N/m) and damping `c` (N s/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDamper {
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N s/m).
    pub c: f64,
}

impl SpringDamper {
    /// Stiffness matrix over the two end displacements (Eq. 27 with s = k).
    pub fn stiffness(&self) -> SMatrix<f64, 2, 2> {
        two_point_matrix(self.k)
    }

    /// Damping matrix over the two end velocities (Eq. 27 with s = c).
    pub fn damping(&self) -> SMatrix<f64, 2, 2> {
        two_point_matrix(self.c)
    }
}
