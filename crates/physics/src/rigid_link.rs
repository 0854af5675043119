//! Rigid links (paper section 4.3, Eqs. 29–31): a slave point rigidly attached to a master
//! node moves with the master's translation and rotation.
//!
//! In the X–Z plane, a slave point at offset (Δx, Δz) from a master with (u, w, θ) moves
//! `u_s = u − Δz·θ`, `w_s = w + Δx·θ` (small counter-clockwise rotation θ). A force F_X at the
//! slave gives the master the moment `−Δz·F_X`, a force F_Z the moment `Δx·F_Z` (Eq. 30 with
//! our rotation sense); a slave element matrix transforms as `Tᵀ S T` (Eq. 31).

/// The offset of a slave point from its master node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidLink {
    /// Δx (m): slave minus master along X.
    pub dx: f64,
    /// Δz (m): slave minus master along Z.
    pub dz: f64,
}

impl RigidLink {
    /// The weights of the master (u, w, θ) in the slave's displacement along X.
    pub fn along_x(&self) -> [f64; 3] {
        [1.0, 0.0, -self.dz]
    }

    /// The weights of the master (u, w, θ) in the slave's displacement along Z.
    pub fn along_z(&self) -> [f64; 3] {
        [0.0, 1.0, self.dx]
    }
}
