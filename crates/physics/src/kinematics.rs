//! The averaged (prescribed) longitudinal motion of a vehicle (paper section 3, Eqs. 16–18).
//!
//! The input a0(t) is held (or linear) over a step and integrated exactly. The speed never goes
//! negative: a vehicle that brakes to v = 0 stops and stays stopped while a0 ≤ 0 (its
//! effective acceleration is then 0); a positive a0 starts it again.

/// Position x (m, front axle), speed v (m/s) and effective acceleration (m/s²) of the
/// averaged motion.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AveragedMotion {
    /// Front-axle position (m).
    pub x: f64,
    /// Speed (m/s, ≥ 0).
    pub v: f64,
    /// Effective averaged acceleration at the current time (m/s²): a0, or 0 while stopped.
    pub a: f64,
}

/// The stop rule: whether a vehicle at speed `v` with the input a0(τ) = `a0 + slope·τ`
/// stands still from now: it is at rest and a0 is negative, or zero and not rising. (A zero
/// a0 about to rise lets it move off at once.)
#[inline]
pub fn stays_stopped(v: f64, a0: f64, slope: f64) -> bool {
    v <= 0.0 && (a0 < 0.0 || (a0 == 0.0 && slope <= 0.0))
}

/// The effective averaged acceleration for the input `a0` at speed `v`: `a0`, or 0 while the
/// vehicle stands still with `a0 ≤ 0` (the speed never goes negative).
#[inline]
pub fn effective_acceleration(v: f64, a0: f64) -> f64 {
    // stays_stopped without a slope: a0 = 0 gives 0 either way.
    if stays_stopped(v, a0, 0.0) {
        0.0
    } else {
        a0
    }
}

impl AveragedMotion {
    /// Advances by `h` with a0(τ) = `a0 + slope·τ` for τ in [0, h], exactly, clamping the
    /// speed at zero.
    pub fn advance(&mut self, a0: f64, slope: f64, h: f64) {
        let mut tau = 0.0;
        // At most three phases: moving, stopped, moving again (a linear a0 changes sign once).
        for _ in 0..4 {
            if tau >= h {
                break;
            }
            let a_now = a0 + slope * tau;
            let rest = h - tau;
            if stays_stopped(self.v, a_now, slope) {
                // Stopped: stays until a0 turns positive.
                self.v = 0.0;
                let resume = if slope > 0.0 {
                    -a0 / slope
                } else {
                    f64::INFINITY
                };
                if resume >= h || resume <= tau {
                    tau = h;
                } else {
                    tau = resume;
                }
                continue;
            }
            // Moving: v(s) = v + a_now·s + slope·s²/2 for s in [0, rest]; find a stop.
            let stop = first_zero(self.v, a_now, 0.5 * slope, rest);
            let s = stop.unwrap_or(rest);
            self.x += self.v * s + 0.5 * a_now * s * s + slope * s * s * s / 6.0;
            self.v = if stop.is_some() {
                0.0
            } else {
                (self.v + a_now * s + 0.5 * slope * s * s).max(0.0)
            };
            tau += s;
            if stop.is_some() && s <= 0.0 {
                // Already at rest with a0 ≤ 0 handled above; guard against a zero-length loop.
                self.v = 0.0;
            }
        }
        self.a = effective_acceleration(self.v, a0 + slope * h);
    }
}

/// The first s in (0, s_max] where v + b·s + c·s² falls to zero from positive values.
fn first_zero(v: f64, b: f64, c: f64, s_max: f64) -> Option<f64> {
    if v <= 0.0 {
        return if b < 0.0 || (b == 0.0 && c < 0.0) {
            Some(0.0)
        } else {
            None
        };
    }
    let speed_end = v + b * s_max + c * s_max * s_max;
    if c == 0.0 {
        return if speed_end < 0.0 { Some(-v / b) } else { None };
    }
    let disc = b * b - 4.0 * c * v;
    if disc < 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    // Numerically stable roots of c s² + b s + v = 0.
    let q = -0.5 * (b + b.signum() * sq);
    let mut roots = [q / c, if q != 0.0 { v / q } else { f64::INFINITY }];
    roots.sort_by(f64::total_cmp);
    roots.into_iter().find(|&s| s > 0.0 && s <= s_max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stopped_vehicle_does_not_accelerate_backwards() {
        assert_eq!(effective_acceleration(0.0, -5.0), 0.0);
        assert_eq!(effective_acceleration(0.0, 0.0), 0.0);
        assert_eq!(effective_acceleration(0.0, 2.0), 2.0);
        assert_eq!(effective_acceleration(10.0, -5.0), -5.0);
        // At rest with a0 = 0: stopped unless a0 is about to rise.
        assert!(stays_stopped(0.0, 0.0, 0.0) && stays_stopped(0.0, 0.0, -1.0));
        assert!(!stays_stopped(0.0, 0.0, 1.0) && !stays_stopped(1e-9, -5.0, 0.0));
    }

    #[test]
    fn constant_acceleration_is_exact() {
        let mut m = AveragedMotion {
            x: 0.0,
            v: 30.0,
            a: 0.0,
        };
        for _ in 0..2000 {
            m.advance(5.0, 0.0, 1e-3);
        }
        assert!((m.v - 40.0).abs() < 1e-10);
        assert!((m.x - (30.0 * 2.0 + 0.5 * 5.0 * 4.0)).abs() < 1e-9);
    }

    #[test]
    fn braking_stops_and_stays() {
        let mut m = AveragedMotion {
            x: 0.0,
            v: 10.0,
            a: 0.0,
        };
        m.advance(-5.0, 0.0, 3.0);
        assert_eq!(m.v, 0.0);
        assert!(
            (m.x - 10.0).abs() < 1e-12,
            "stopping distance v²/2a = 10 m, got {}",
            m.x
        );
        assert_eq!(m.a, 0.0);
        m.advance(-5.0, 0.0, 1.0);
        assert_eq!((m.x, m.v), (10.0, 0.0));
        m.advance(2.0, 0.0, 1.0);
        assert!((m.v - 2.0).abs() < 1e-12 && (m.x - 11.0).abs() < 1e-12);
    }

    #[test]
    fn linear_input_is_cubic() {
        let mut m = AveragedMotion {
            x: 0.0,
            v: 20.0,
            a: 0.0,
        };
        m.advance(1.0, 2.0, 2.0);
        assert!((m.v - (20.0 + 2.0 + 4.0)).abs() < 1e-12);
        assert!((m.x - (40.0 + 2.0 + 8.0 / 3.0)).abs() < 1e-12);
    }

    #[test]
    fn linear_input_restarts_after_stop() {
        // v0 = 1, a0 = -2 + 2τ: v(τ) = 1 − 2τ + τ²  = (1 − τ)², touches zero at τ = 1 and
        // a0 turns positive there: the vehicle does not stop for longer than an instant.
        let mut m = AveragedMotion {
            x: 0.0,
            v: 1.0,
            a: 0.0,
        };
        m.advance(-2.0, 2.0, 2.0);
        assert!((m.v - 1.0).abs() < 1e-9, "v = {}", m.v);
        // Stop then restart: v0 = 1, a0 = -4 + 2τ: stops at τ = 2 − √3, restarts at τ = 2.
        let mut m = AveragedMotion {
            x: 0.0,
            v: 1.0,
            a: 0.0,
        };
        m.advance(-4.0, 2.0, 3.0);
        // after τ = 2: a0 = 2(τ−2), v = (τ−2)² = 1 at τ = 3.
        assert!((m.v - 1.0).abs() < 1e-9, "v = {}", m.v);
    }
}
