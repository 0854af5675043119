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

use nalgebra::Matrix4;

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
    /// The step `h` of a mode of circular frequency `omega` (≥ 0) and damping term
    /// `two_zeta_omega` = 2ζω (≥ 0; a Rayleigh mode has a + b·ω²).
    ///
    /// The coefficients are the exponential of the mode's state matrix augmented by the load
    /// and its slope (Van Loan's construction), in the step's own time s = t/h and with the
    /// state scaled to `[q, h·v, h²·p, h²·(p₁ − p₀)]`, so that every entry is 1, (ω·h)² or
    /// 2ζω·h:
    ///
    /// ```text
    /// d/ds [q, hv, h²p, h²Δp] = [[0, 1, 0, 0], [−(ωh)², −2ζωh, 1, 0], [0, 0, 0, 1], 0]·[…]
    /// ```
    ///
    /// One formula for every mode: no cancellation where ω·h is small (the closed form's
    /// (1 − cos ωh)/ω² loses all its digits below ω·h ≈ 1e-8), and a mode of zero frequency
    /// (a bridge with next to no bending stiffness) steps as the free mass it is.
    pub fn new(omega: f64, two_zeta_omega: f64, h: f64) -> ExactStep {
        let wh = omega * h;
        let state = Matrix4::new(
            0.0,
            1.0,
            0.0,
            0.0,
            -wh * wh,
            -two_zeta_omega * h,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
        );
        let e = state.exp();
        // q₁ = e₀₀ q₀ + e₀₁ h v₀ + e₀₂ h² p₀ + e₀₃ h² (p₁ − p₀), and h v₁ likewise from row 1.
        let h2 = h * h;
        ExactStep {
            a_qq: e[(0, 0)],
            a_qv: e[(0, 1)] * h,
            a_vq: e[(1, 0)] / h,
            a_vv: e[(1, 1)],
            b0: (e[(0, 2)] - e[(0, 3)]) * h2,
            b1: e[(0, 3)] * h2,
            c0: (e[(1, 2)] - e[(1, 3)]) * h,
            c1: e[(1, 3)] * h,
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

    /// The undamped mode's closed form, from the hold and ramp responses of the module docs.
    fn undamped(omega: f64, h: f64) -> ExactStep {
        let (x, w2) = (omega * h, omega * omega);
        let (c, s) = (x.cos(), x.sin());
        let (q_hold, v_hold) = ((1.0 - c) / w2, s / omega);
        let (q_ramp, v_ramp) = ((h - s / omega) / (w2 * h), (1.0 - c) / (w2 * h));
        ExactStep {
            a_qq: c,
            a_qv: s / omega,
            a_vq: -omega * s,
            a_vv: c,
            b0: q_hold - q_ramp,
            b1: q_ramp,
            c0: v_hold - v_ramp,
            c1: v_ramp,
        }
    }

    fn coefficients(s: &ExactStep) -> [f64; 8] {
        [s.a_qq, s.a_qv, s.a_vq, s.a_vv, s.b0, s.b1, s.c0, s.c1]
    }

    /// Each coefficient against its reference, in the units of the step's own time (1, h,
    /// 1/h, 1, h², h², h, h), so that one that vanishes with ω still counts.
    fn assert_close(found: &ExactStep, expected: &ExactStep, omega: f64, h: f64, tol: f64) {
        let scale = [1.0, h, 1.0 / h, 1.0, h * h, h * h, h, h];
        for (k, ((f, e), s)) in coefficients(found)
            .iter()
            .zip(coefficients(expected))
            .zip(scale)
            .enumerate()
        {
            let err = (f - e).abs() / s;
            assert!(err < tol, "ω {omega}, h {h}: coefficient {k}: {f} vs {e}");
        }
    }

    #[test]
    fn matches_the_closed_form_of_an_undamped_mode() {
        // Where the closed form keeps its digits (ω·h ≥ 0.05: 1 − cos loses under 4 of them);
        // the exponential's own error is a few units of 1e-16.
        let h = 1e-3;
        for x in [0.05, 0.2, 0.5, 1.0, 2.0] {
            let omega = x / h;
            assert_close(
                &ExactStep::new(omega, 0.0, h),
                &undamped(omega, h),
                omega,
                h,
                1e-12,
            );
        }
    }

    #[test]
    fn a_mode_of_zero_frequency_steps_as_a_free_mass() {
        // q̈ = p linear over the step: q₁ = q₀ + h v₀ + h²(p₀/3 + p₁/6), v₁ = v₀ + h(p₀ + p₁)/2.
        let h = 2e-3;
        let particle = ExactStep {
            a_qq: 1.0,
            a_qv: h,
            a_vq: 0.0,
            a_vv: 1.0,
            b0: h * h / 3.0,
            b1: h * h / 6.0,
            c0: h / 2.0,
            c1: h / 2.0,
        };
        // ω = 0 (an eigenvalue clamped at zero) and ω·h = 1e-150, where the closed form's
        // (1 − cos ωh)/ω² is 0/1e-294.
        for omega in [0.0, 1e-147] {
            assert_close(&ExactStep::new(omega, 0.0, h), &particle, omega, h, 1e-15);
        }
        // Small ω·h: the closed form's leading correction, b₁ = h²/6·(1 − (ωh)²/20).
        let (omega, h) = (1e-2, 1e-4);
        let b1 = ExactStep::new(omega, 0.0, h).b1;
        let series = h * h / 6.0 * (1.0 - (omega * h).powi(2) / 20.0);
        assert!((b1 - series).abs() < 1e-15 * h * h, "{b1} vs {series}");
    }

    #[test]
    fn a_damped_mode_of_zero_frequency_matches_a_fine_integration() {
        // q̈ + c·q̇ = p: a free mass under mass-proportional damping, light and heavy.
        let h = 1e-3;
        for c in [5.0, 5e3] {
            let s = ExactStep::new(0.0, c, h);
            let (q0, v0, p0, p1) = (1e-3, -0.2, 50.0, -80.0);
            let q1 = s.free_displacement(q0, v0, p0) + s.b1 * p1;
            let v1 = s.velocity(q0, v0, p0, p1);
            let (qr, vr) = rk4(0.0, c, h, q0, v0, p0, p1);
            assert!((q1 - qr).abs() < 1e-9 * qr.abs(), "c {c}: q {q1} vs {qr}");
            assert!((v1 - vr).abs() < 1e-9 * vr.abs(), "c {c}: v {v1} vs {vr}");
        }
    }
}
