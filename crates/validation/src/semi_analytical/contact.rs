//! The contact springs of Eqs. 12–13 between each wheel and the road under it, in the paper's
//! frame (z down):
//!
//! ```text
//! R_i  = P_i + P_3i + K_i ·[v_i − ε_i·v(x_i, t) − r_i(x_i) + o_i]     (compression positive)
//! R_ix =              K_ix·[u_i − ε_i·u(x_i, t)             + o_ix]   (force of wheel on road, +X)
//! ```
//!
//! with the deck deflection `v = −w` and the road elevation `r_i = −r_up` converted from the
//! Z-up bridge, `ε_i` = 1 on the deck (0 ≤ x_i ≤ L) and 0 on rigid ground. `P_i + P_3i` is the
//! pre-compression of the static equilibrium (the vehicle DOFs are measured from it). The
//! offsets `o_i`, `o_ix` are zero in the paper; with the contract's `contact.continuous` they
//! take up the jump of the road displacement when a wheel crosses a deck end, so that the
//! spring forces stay continuous.
use super::bridge::DeckPoint;
use super::vehicle::{Vec7, WHEEL_U, WHEEL_V};
use vbi_physics::mesh::Mesh;
use vbi_physics::roughness::RoadProfile;

/// The four contact forces, front wheel first.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForces {
    /// R1, R2: vertical force of each wheel on the road, compression positive, including the
    /// static axle load (N).
    pub vertical: [f64; 2],
    /// R1x, R2x: longitudinal force of each wheel on the road (N, +X).
    pub longitudinal: [f64; 2],
}

impl ContactForces {
    /// Eq. 15: `Σ|R_n − R_{n−1}| / Σ|R_n|` over R1, R2, R1x, R2x, with `self` the new
    /// iterate and `previous` the last one (0 when both are zero).
    pub fn relative_change(&self, previous: &ContactForces) -> f64 {
        let pairs = self.all().into_iter().zip(previous.all());
        let (change, size) = pairs.fold((0.0, 0.0), |(c, s), (new, old)| {
            (c + (new - old).abs(), s + new.abs())
        });
        if change == 0.0 {
            0.0
        } else {
            change / size
        }
    }

    fn all(&self) -> [f64; 4] {
        [
            self.vertical[0],
            self.vertical[1],
            self.longitudinal[0],
            self.longitudinal[1],
        ]
    }
}

/// What a wheel stands on at a given position: the deck point under it (ε = 1) or rigid
/// ground (ε = 0), and the road elevation there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelSupport {
    /// Position of the contact point (m).
    pub x: f64,
    /// The deck point under the wheel, `None` on rigid ground.
    pub deck: Option<DeckPoint>,
    /// Road elevation r(x) (m, up).
    pub elevation: f64,
}

/// A displacement of the road surface under a wheel in the paper's frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadDisplacement {
    /// Vertical (m, down).
    pub down: f64,
    /// Longitudinal (m, +X).
    pub along: f64,
}

impl WheelSupport {
    /// The support of a wheel at `x` (m).
    pub fn at(mesh: &Mesh, roughness: &RoadProfile, x: f64) -> WheelSupport {
        WheelSupport {
            x,
            deck: DeckPoint::locate(mesh, x),
            elevation: roughness.elevation(x),
        }
    }

    /// The deck's share `ε·(v, u)` of the road displacement for the bridge displacements
    /// `bridge` (Z up): zero on rigid ground.
    pub fn deck_displacement(&self, bridge: &[f64]) -> RoadDisplacement {
        match &self.deck {
            Some(point) => RoadDisplacement {
                down: -point.vertical(bridge),
                along: point.longitudinal(bridge),
            },
            None => RoadDisplacement::default(),
        }
    }

    /// The whole road displacement `(ε·v + r_i, ε·u)` of Eqs. 12–13 (r_i = −r_up).
    pub fn road_displacement(&self, bridge: &[f64]) -> RoadDisplacement {
        let deck = self.deck_displacement(bridge);
        RoadDisplacement {
            down: deck.down - self.elevation,
            along: deck.along,
        }
    }
}

/// The two wheels' contact springs: stiffnesses, static pre-compression and reference offsets.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSprings {
    /// K1, K2 (N/m).
    pub vertical_stiffness: [f64; 2],
    /// K1x, K2x (N/m).
    pub longitudinal_stiffness: [f64; 2],
    /// Static axle loads P_i + P_3i (N).
    pub static_loads: [f64; 2],
    /// Reference offsets o_i, o_ix of each spring (m, paper frame).
    pub offsets: [RoadDisplacement; 2],
}

impl ContactSprings {
    /// The contact forces for the vehicle displacements `vehicle` (paper frame), the wheel
    /// supports and the bridge displacements `bridge`.
    pub fn forces(
        &self,
        vehicle: &Vec7,
        supports: &[WheelSupport; 2],
        bridge: &[f64],
    ) -> ContactForces {
        let mut forces = ContactForces::default();
        for wheel in 0..2 {
            let road = supports[wheel].road_displacement(bridge);
            let offset = self.offsets[wheel];
            let compression = vehicle[WHEEL_V[wheel]] - road.down + offset.down;
            let slip = vehicle[WHEEL_U[wheel]] - road.along + offset.along;
            forces.vertical[wheel] =
                self.static_loads[wheel] + self.vertical_stiffness[wheel] * compression;
            forces.longitudinal[wheel] = self.longitudinal_stiffness[wheel] * slip;
        }
        forces
    }

    /// `contact.continuous`: when a wheel goes from `old` to `new` across a deck end, its
    /// offsets take up the jump of the deck displacement at that end at the crossing time
    /// `θ·dt` after the step start (Taylor expansion `d + θdt·v + (θdt)²/2·a` of the bridge
    /// state `bridge` = (d, v, a) of the step start), so that its spring forces do not jump.
    pub fn take_up_crossings(
        &mut self,
        mesh: &Mesh,
        old: &[WheelSupport; 2],
        new: &[WheelSupport; 2],
        bridge: [&[f64]; 3],
        dt: f64,
    ) {
        let [d, v, a] = bridge;
        for wheel in 0..2 {
            let Some(crossing) = Crossing::between(mesh, &old[wheel], &new[wheel]) else {
                continue;
            };
            let h = crossing.fraction * dt;
            let end = crossing.end;
            let at_end = RoadDisplacement {
                down: -(end.vertical(d) + h * end.vertical(v) + 0.5 * h * h * end.vertical(a)),
                along: end.longitudinal(d)
                    + h * end.longitudinal(v)
                    + 0.5 * h * h * end.longitudinal(a),
            };
            // Entering: the road under the wheel jumps from 0 to the deck end's displacement;
            // leaving: from it back to 0.
            self.offsets[wheel].down += crossing.direction * at_end.down;
            self.offsets[wheel].along += crossing.direction * at_end.along;
        }
    }
}

/// A wheel crossing a deck end within a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// The deck end point crossed.
    pub end: DeckPoint,
    /// +1 entering the deck, −1 leaving it.
    pub direction: f64,
    /// θ: the fraction of the step at which the wheel is at the end (linear in x).
    pub fraction: f64,
}

impl Crossing {
    /// The crossing of a wheel going from `old` to `new`, if it changed between rigid ground
    /// and deck.
    pub fn between(mesh: &Mesh, old: &WheelSupport, new: &WheelSupport) -> Option<Crossing> {
        let (was_on, is_on) = (old.deck.is_some(), new.deck.is_some());
        if was_on == is_on {
            return None;
        }
        let x_end = crossed_end(mesh.deck_length(), old.x, new.x);
        let end = DeckPoint::locate(mesh, x_end)?;
        let fraction = ((x_end - old.x) / (new.x - old.x)).clamp(0.0, 1.0);
        Some(Crossing {
            end,
            direction: if is_on { 1.0 } else { -1.0 },
            fraction,
        })
    }
}

/// The deck end (0 or `length`) between the positions `from` and `to`.
fn crossed_end(length: f64, from: f64, to: f64) -> f64 {
    let (lo, hi) = if from <= to { (from, to) } else { (to, from) };
    if lo <= 0.0 && 0.0 <= hi {
        0.0
    } else {
        debug_assert!(
            lo <= length && length <= hi,
            "no deck end between {from} and {to}"
        );
        length
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq15_is_the_relative_l1_change() {
        let new = ContactForces {
            vertical: [100.0, 200.0],
            longitudinal: [-50.0, 50.0],
        };
        let old = ContactForces {
            vertical: [90.0, 210.0],
            longitudinal: [-50.0, 45.0],
        };
        assert!((new.relative_change(&old) - 25.0 / 400.0).abs() < 1e-15);
        assert_eq!(
            ContactForces::default().relative_change(&ContactForces::default()),
            0.0
        );
    }

    #[test]
    fn crossed_end_is_found_both_ways() {
        assert_eq!(crossed_end(40.0, -0.1, 0.2), 0.0);
        assert_eq!(crossed_end(40.0, 39.9, 40.2), 40.0);
        assert_eq!(crossed_end(40.0, 40.2, 39.9), 40.0);
    }
}
