//! The exact step of one damped mode under a load linear over the step.
//!
//! A mode `q̈ + 2ζω·q̇ + ω²·q = p(t)` with `p` linear from `p₀` to `p₁` over a step `h` has the
//! exact solution (the piecewise-exact method of Nigam and Jennings)
//!
//! ```text
//! q₁ = a_qq·q₀ + a_qv·v₀ + b₀·p₀ + b₁·p₁
//! v₁ = a_vq·q₀ + a_vv·v₀ + c₀·p₀ + c₁·p₁
//! ```
//!
//! No phase or amplitude error, at any ω·h: the free vibration of a mode keeps its period
//! however coarse the step, where the trapezoidal rule lengthens it by (ω·h)²/12. The end
//! displacement is linear in the end load with coefficient `b₁`, so a mode enters the coupled
//! step as the trapezoidal rule's does, with `b₁` in place of `1/A`.

/// The coefficients of one mode's exact step (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactStep {
    /// ∂q₁/∂q₀.
    pub a_qq: f64,
    /// ∂q₁/∂v₀.
    pub a_qv: f64,
    /// ∂v₁/∂q₀.
    pub a_vq: f64,
    /// ∂v₁/∂v₀.
    pub a_vv: f64,
    /// ∂q₁/∂p₀.
    pub b0: f64,
    /// ∂q₁/∂p₁: the mode's compliance to the end-of-step load.
    pub b1: f64,
    /// ∂v₁/∂p₀.
    pub c0: f64,
    /// ∂v₁/∂p₁.
    pub c1: f64,
}

impl ExactStep {
    /// The step `h` of a mode of circular frequency `omega` (> 0) and damping term
    /// `two_zeta_omega` = 2ζω (≥ 0; a Rayleigh mode has a + b·ω²).
    pub fn new(omega: f64, two_zeta_omega: f64, h: f64) -> ExactStep {
        let w2 = omega * omega;
        let sigma = 0.5 * two_zeta_omega;
        // The free response: the state transition e^{A h} of [q, v].
        let free = |t: f64| -> [f64; 4] {
            let (c, s) = cos_sin_over(omega, sigma, t);
            let e = (-sigma * t).exp();
            [e * (c + sigma * s), e * s, -w2 * e * s, e * (c - sigma * s)]
        };
        let [pqq, pqv, pvq, pvv] = free(h);
        // A unit load held from 0: the particular solution 1/ω² and the free response that
        // starts the mode at rest.
        let (q_hold, v_hold) = ((1.0 - pqq) / w2, -pvq / w2);
        // A load rising from 0 to 1 over the step: the particular solution A + B·t with
        // B = 1/(ω² h), A = −2ζω·B/ω², and the free response that starts the mode at rest.
        let slope = 1.0 / (w2 * h);
        let start = -two_zeta_omega * slope / w2;
        let q_ramp = start + slope * h - (pqq * start + pqv * slope);
        let v_ramp = slope - (pvq * start + pvv * slope);
        let q_ramp = small_step_series(omega, sigma, h).unwrap_or(q_ramp);
        ExactStep {
            a_qq: pqq,
            a_qv: pqv,
            a_vq: pvq,
            a_vv: pvv,
            b0: q_hold - q_ramp,
            b1: q_ramp,
            c0: v_hold - v_ramp,
            c1: v_ramp,
        }
    }

    /// The end displacement's free part `a_qq·q₀ + a_qv·v₀ + b₀·p₀`.
    #[inline]
    pub fn free_displacement(&self, q: f64, v: f64, p0: f64) -> f64 {
        self.a_qq * q + self.a_qv * v + self.b0 * p0
    }

    /// The end velocity for the start (q₀, v₀, p₀) and the end load p₁.
    #[inline]
    pub fn velocity(&self, q: f64, v: f64, p0: f64, p1: f64) -> f64 {
        self.a_vq * q + self.a_vv * v + self.c0 * p0 + self.c1 * p1
    }
}

/// `(cos ω_d t, sin(ω_d t)/ω_d)` with ω_d = √(ω² − σ²), continued to the critically damped
/// (t) and overdamped (cosh, sinh) cases.
fn cos_sin_over(omega: f64, sigma: f64, t: f64) -> (f64, f64) {
    let d2 = omega * omega - sigma * sigma;
    if d2 > 1e-12 * omega * omega {
        let wd = d2.sqrt();
        ((wd * t).cos(), (wd * t).sin() / wd)
    } else if d2 < -1e-12 * omega * omega {
        let wd = (-d2).sqrt();
        ((wd * t).cosh(), (wd * t).sinh() / wd)
    } else {
        (1.0, t)
    }
}

/// The ramp response q₁ for a unit end load, by its Taylor series when ω·h is small (where the
/// closed form loses digits to cancellation): h²/6 − (2σ)·h³/24 + (4σ² − ω²)·h⁴/120 … for
/// an undamped or lightly damped mode; `None` when the closed form is accurate.
fn small_step_series(omega: f64, sigma: f64, h: f64) -> Option<f64> {
    if omega * h > 1e-2 || sigma * h > 1e-2 {
        return None;
    }
    // q̈ = p(t) − 2σ q̇ − ω² q from rest with p = t/h: the series of q(h) through h⁶.
    let (w2, s2) = (omega * omega, 2.0 * sigma);
    // Coefficients q_k of t^k: q_3 = 1/(6h), then q_{k+2} = −(s2·(k+1)·q_{k+1} + w2·q_k) /
    // ((k+2)(k+1)).
    let mut q = [0.0; 8];
    q[3] = 1.0 / (6.0 * h);
    for k in 2..6 {
        q[k + 2] =
            -(s2 * (k + 1) as f64 * q[k + 1] + w2 * q[k]) / ((k + 2) as f64 * (k + 1) as f64);
    }
    Some((3..8).rev().fold(0.0, |acc, k| acc * h + q[k]) * h * h * h)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates the mode with a fine RK4 as the reference.
    fn rk4(omega: f64, tzw: f64, h: f64, q0: f64, v0: f64, p0: f64, p1: f64) -> (f64, f64) {
        let n = 20_000;
        let dt = h / n as f64;
        let f = |t: f64, q: f64, v: f64| {
            let p = p0 + (p1 - p0) * t / h;
            (v, p - tzw * v - omega * omega * q)
        };
        let (mut q, mut v) = (q0, v0);
        for i in 0..n {
            let t = i as f64 * dt;
            let (k1q, k1v) = f(t, q, v);
            let (k2q, k2v) = f(t + dt / 2.0, q + dt / 2.0 * k1q, v + dt / 2.0 * k1v);
            let (k3q, k3v) = f(t + dt / 2.0, q + dt / 2.0 * k2q, v + dt / 2.0 * k2v);
            let (k4q, k4v) = f(t + dt, q + dt * k3q, v + dt * k3v);
            q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        (q, v)
    }

    #[test]
    fn matches_a_fine_integration_for_every_kind_of_mode() {
        let h = 1e-3;
        // Undamped slow and fast, light damping, critical, overdamped; ω·h from 6e-3 to 6.
        for (omega, zeta) in [
            (6.0, 0.0),
            (300.0, 0.0),
            (300.0, 0.05),
            (6000.0, 0.0),
            (2000.0, 1.0),
            (2000.0, 3.0),
        ] {
            let tzw = 2.0 * zeta * omega;
            let s = ExactStep::new(omega, tzw, h);
            let (q0, v0, p0, p1) = (1e-3, -0.2, 50.0, -80.0);
            let q1 = s.free_displacement(q0, v0, p0) + s.b1 * p1;
            let v1 = s.velocity(q0, v0, p0, p1);
            let (qr, vr) = rk4(omega, tzw, h, q0, v0, p0, p1);
            let scale_q = qr.abs().max(1e-12);
            let scale_v = vr.abs().max(1e-9);
            assert!(
                (q1 - qr).abs() / scale_q < 1e-9,
                "ω {omega} ζ {zeta}: q {q1} vs {qr}"
            );
            assert!(
                (v1 - vr).abs() / scale_v < 1e-9,
                "ω {omega} ζ {zeta}: v {v1} vs {vr}"
            );
        }
    }

    #[test]
    fn the_series_and_the_closed_form_agree_where_both_hold() {
        let (omega, h) = (9.9, 1e-3);
        let s = ExactStep::new(omega, 0.0, h);
        let x: f64 = omega * h;
        let closed = (1.0 - x.sin() / x) / (omega * omega);
        assert!((s.b1 - closed).abs() / closed < 1e-9);
    }
}
