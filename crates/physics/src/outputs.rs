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

/// The response of one vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleResponse {
    /// Front-axle position x (m), speed v (m/s) and effective averaged acceleration (m/s²;
    /// 0 while stopped).
    pub motion: Kin,
    /// Body-centre vertical displacement v3 (m, up).
    pub v3: Kin,
    /// Body pitch phi (rad, nose-up).
    pub phi: Kin,
    /// Front wheel vertical displacement v1 (m, up).
    pub v1: Kin,
    /// Rear wheel vertical displacement v2 (m, up).
    pub v2: Kin,
    /// Body longitudinal displacement relative to the averaged motion u3 (m, +X).
    pub u3: Kin,
    /// Front wheel longitudinal displacement relative to the averaged motion u1 (m, +X).
    pub u1: Kin,
    /// Rear wheel longitudinal displacement relative to the averaged motion u2 (m, +X).
    pub u2: Kin,
    /// Front vertical contact force R1, compression positive (N); static value = axle load.
    pub r1: f64,
    /// Rear vertical contact force R2 (N).
    pub r2: f64,
    /// Front longitudinal force of the wheel on the road R1x (N, +X).
    pub r1x: f64,
    /// Rear longitudinal force of the wheel on the road R2x (N, +X).
    pub r2x: f64,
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
