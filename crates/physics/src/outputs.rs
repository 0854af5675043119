//! Response quantities read from a simulation (all in the contract's frame: Z up, X along
//! travel, pitch nose-up).

/// A kinematic triple: displacement, velocity, acceleration (units of the quantity, per s, per s²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kin {
    /// Displacement (m or rad).
    pub d: f64,
    /// Velocity (m/s or rad/s).
    pub v: f64,
    /// Acceleration (m/s² or rad/s²).
    pub a: f64,
}

/// The deck response at a point x.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DeckResponse {
    /// Vertical displacement w (m, up), Hermite-interpolated, with velocity and acceleration.
    pub w: Kin,
    /// Longitudinal displacement u (m, +X), linearly interpolated.
    pub u: Kin,
    /// Bending moment M = EI w'' (N m, sagging positive).
    pub moment: f64,
}

/// Support reactions at a pier base (forces the foundation exerts on the pier).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PierBaseForces {
    /// Horizontal base shear (N, +X).
    pub shear: f64,
    /// Vertical base reaction (N, +Z).
    pub axial: f64,
    /// Base moment (N m, counter-clockwise positive about Y with X right and Z up).
    pub moment: f64,
}
