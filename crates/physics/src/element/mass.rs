//! The lumped mass element of the paper's Eq. 28: a diagonal matrix of the translational
//! masses and the rotary inertia. In the X–Z plane only m (along X and Z) and I_y remain.

/// A lumped mass with optional rotary inertia about Y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LumpedMass {
    /// Translational mass (kg), along X and Z.
    pub m: f64,
    /// Rotary inertia about Y (kg m²); 0 for a wheel (its node has no rotation DOF).
    pub iy: f64,
}

impl LumpedMass {
    /// Diagonal entries for the node DOFs (u, w, θ) (Eq. 28 restricted to the plane).
    pub fn diagonal(&self) -> [f64; 3] {
        [self.m, self.m, self.iy]
    }
}
