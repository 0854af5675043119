//! Newmark time integration constants.
//!
//! With displacement d, velocity v, acceleration a at t_n and step dt, Newmark's method takes
//!
//! ```text
//! d₁ = d + dt·v + dt²·((1/2 − β)·a + β·a₁)
//! v₁ = v + dt·((1 − γ)·a + γ·a₁)
//! ```
//!
//! Solving for a₁ and v₁ in terms of d₁ gives the effective system
//! `(K + c_m·M + c_c·C)·d₁ = F₁ + M·(c_m·d + c_mv·v + c_ma·a) + C·(c_c·d + c_cv·v + c_ca·a)`,
//! with the coefficients named in [`NewmarkCoefficients`].
use super::error::{Param, PhysicsError};

/// Newmark's parameters β and γ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParams {
    /// β: weight of the end acceleration in the displacement update.
    pub beta: f64,
    /// γ: weight of the end acceleration in the velocity update.
    pub gamma: f64,
}

impl NewmarkParams {
    /// The average-acceleration (trapezoidal) rule, β = 1/4, γ = 1/2: unconditionally stable,
    /// second order, no numerical damping. The contract's default.
    pub const AVERAGE_ACCELERATION: NewmarkParams = NewmarkParams {
        beta: 0.25,
        gamma: 0.5,
    };

    /// Accepts the unconditionally stable range of linear problems: γ ≥ 1/2 and
    /// β ≥ (γ + 1/2)²/4, with γ ≤ 1 and β ≤ 1 (larger values only add damping and error).
    pub fn validate(&self) -> Result<(), PhysicsError> {
        let NewmarkParams { beta, gamma } = *self;
        if !(gamma.is_finite() && (0.5..=1.0).contains(&gamma)) {
            return Err(PhysicsError::ParamOutOfRange {
                param: Param::NewmarkGamma,
                value: gamma,
                allowed: ">= 0.5 and <= 1 (unconditional stability)",
            });
        }
        let beta_min = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        if !(beta.is_finite() && beta >= beta_min * (1.0 - 1e-12) && beta <= 1.0) {
            return Err(PhysicsError::ParamOutOfRange {
                param: Param::NewmarkBeta,
                value: beta,
                allowed: ">= (gamma + 1/2)^2 / 4 and <= 1 (unconditional stability)",
            });
        }
        Ok(())
    }

    /// The coefficients of the effective system for a step `dt`.
    pub fn coefficients(&self, dt: f64) -> NewmarkCoefficients {
        let NewmarkParams { beta, gamma } = *self;
        NewmarkCoefficients {
            dt,
            gamma,
            mass: 1.0 / (beta * dt * dt),
            mass_velocity: 1.0 / (beta * dt),
            mass_acceleration: 1.0 / (2.0 * beta) - 1.0,
            damping: gamma / (beta * dt),
            damping_velocity: gamma / beta - 1.0,
            damping_acceleration: dt * (gamma / (2.0 * beta) - 1.0),
        }
    }
}

/// Coefficients of the Newmark effective system for one step `dt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkCoefficients {
    /// Step length (s).
    pub dt: f64,
    /// γ.
    pub gamma: f64,
    /// c_m = 1/(β dt²): multiplies M in the effective stiffness and d in the mass predictor.
    pub mass: f64,
    /// c_mv = 1/(β dt): multiplies v in the mass predictor.
    pub mass_velocity: f64,
    /// c_ma = 1/(2β) − 1: multiplies a in the mass predictor.
    pub mass_acceleration: f64,
    /// c_c = γ/(β dt): multiplies C in the effective stiffness and d in the damping predictor.
    pub damping: f64,
    /// c_cv = γ/β − 1: multiplies v in the damping predictor.
    pub damping_velocity: f64,
    /// c_ca = dt·(γ/(2β) − 1): multiplies a in the damping predictor.
    pub damping_acceleration: f64,
}

impl NewmarkCoefficients {
    /// The mass predictor `c_m·d + c_mv·v + c_ma·a` of one DOF.
    #[inline]
    pub fn mass_predictor(&self, d: f64, v: f64, a: f64) -> f64 {
        self.mass * d + self.mass_velocity * v + self.mass_acceleration * a
    }

    /// The damping predictor `c_c·d + c_cv·v + c_ca·a` of one DOF.
    #[inline]
    pub fn damping_predictor(&self, d: f64, v: f64, a: f64) -> f64 {
        self.damping * d + self.damping_velocity * v + self.damping_acceleration * a
    }

    /// Given the new displacement `d1`, returns the new (velocity, acceleration) of one DOF
    /// from its old (d, v, a).
    #[inline]
    pub fn update(&self, d: f64, v: f64, a: f64, d1: f64) -> (f64, f64) {
        let a1 = self.mass * (d1 - d) - self.mass_velocity * v - self.mass_acceleration * a;
        let v1 = v + self.dt * ((1.0 - self.gamma) * a + self.gamma * a1);
        (v1, a1)
    }
}
