//! Wheels crossing a deck end: the road under a wheel changes from rigid ground to the deck
//! (or back) inside a substep.
//!
//! - With `contact_continuous` (the contract's default) the contact spring keeps its force:
//!   its reference offset takes up the jump of the road displacement at the crossing. With it
//!   off, the paper's literal switching applies and the spring force jumps.
//! - Either way the load on the deck steps by ΔF (the spring force now acts on, or leaves,
//!   the deck end) at a fraction θ of the substep. The trapezoidal rule would spread the step
//!   as if it happened at mid-step, an O(dt) error in the impulse; starting the substep from
//!   accelerations raised by `(1 − 2θ)·M⁻¹·ΔF` makes the impulse `(1 − θ)·dt·ΔF` exact. The
//!   same holds for the wheel when its spring force jumps (literal switching).
use nalgebra::DMatrix;

use super::contact::{shape_at, ContactSpec};
use super::{AccelerationInput, Simulation, VehicleBlock};
use crate::assembly::BridgeMatrices;
use crate::error::PhysicsError;
use crate::sparse::Cholesky;
use crate::vehicle::Direction;

/// The inverse mass operators of the bridge (a sparse factor) and of each vehicle (dense).
#[derive(Debug)]
pub struct MassInverses {
    /// Cholesky factor of the bridge's consistent mass matrix.
    pub bridge: Cholesky,
    /// Inverse vehicle mass matrices; `None` for a vehicle with massless points (a singular
    /// mass matrix).
    pub vehicles: Vec<Option<DMatrix<f64>>>,
}

impl MassInverses {
    /// Factorizes the bridge mass and inverts the vehicle masses that are regular.
    pub fn new(
        bridge: &BridgeMatrices,
        vehicles: &[VehicleBlock],
    ) -> Result<MassInverses, PhysicsError> {
        let lower: Vec<_> = bridge.mass.lower_entries().collect();
        let factor = Cholesky::new(bridge.mass.n(), &lower, "bridge mass")?;
        let vehicles = vehicles
            .iter()
            .map(|v| v.model.mass.clone().try_inverse())
            .collect();
        Ok(MassInverses {
            bridge: factor,
            vehicles,
        })
    }
}

impl Simulation {
    /// Where to end a part of the `length` (s) that starts `tau` into the communication step
    /// so that the next part starts where a wheel crosses a deck end (the first crossing,
    /// found with the vehicles' averaged motion under `inputs` by bisection to 1e-12 of
    /// `length`, on the side before it), or at most `shortest` before it: no part is shorter
    /// than `shortest`. `None` when no wheel crosses, or the first crossing lies within
    /// `shortest` of the start (the part is taken whole; the crossing falls on its start as
    /// near as that).
    pub(super) fn next_crossing(
        &self,
        tau: f64,
        length: f64,
        shortest: f64,
        inputs: &[AccelerationInput],
    ) -> Option<f64> {
        let mesh = &self.model.mesh;
        let mut first: Option<f64> = None;
        for (k, (vehicle, input)) in self.state.vehicles.iter().zip(inputs).enumerate() {
            let front_axle_after = |s: f64| {
                let mut motion = vehicle.motion;
                motion.advance(input.a0 + input.slope * tau, input.slope, s);
                motion.x
            };
            let x_end = front_axle_after(length);
            let contacts = self.model.contacts.iter().zip(&self.state.contacts);
            for (spec, contact) in contacts.filter(|(spec, _)| spec.vehicle == k) {
                if mesh.is_on_deck(spec.wheel_x(x_end)) == contact.on_deck {
                    continue;
                }
                let (mut before, mut after) = (0.0, length);
                while after - before > 1e-12 * length {
                    let mid = 0.5 * (before + after);
                    if mesh.is_on_deck(spec.wheel_x(front_axle_after(mid))) == contact.on_deck {
                        before = mid;
                    } else {
                        after = mid;
                    }
                }
                // A crossing in the last `shortest` of the length ends the part `shortest`
                // before the end, so that the next part starts at most that long before it.
                let end = before.min(length - shortest);
                if before >= shortest && end >= shortest {
                    first = Some(first.map_or(end, |f| f.min(end)));
                }
            }
        }
        first
    }

    /// Locates every wheel at the end of the substep (the start positions are in
    /// `work.positions`), handles deck-end crossings and sets the contact shapes and targets.
    pub(super) fn update_contacts(&mut self) {
        let mut crossed = false;
        for c in 0..self.model.contacts.len() {
            let spec = self.model.contacts[c];
            let x = spec.wheel_x(self.state.vehicles[spec.vehicle].motion.x);
            let shape = shape_at(&self.model.mesh, x, spec.direction);
            if shape.is_some() != self.state.contacts[c].on_deck {
                self.cross_deck_end(c, &spec, x, shape.is_some());
                crossed = true;
            }
            self.work.shapes[c] = shape.unwrap_or_default();
            self.work.targets[c] = self.state.contacts[c].offset + self.roughness(&spec, x);
        }
        if crossed {
            self.model.add_mass_solve(
                &mut self.masses,
                &mut self.work.crossing_force,
                &mut self.state.bridge.a,
            );
            self.work.crossing_force.iter_mut().for_each(|f| *f = 0.0);
        }
    }

    /// The road's own profile under contact `spec` at `x`: the roughness elevation for a
    /// vertical contact, nothing longitudinally.
    fn roughness(&self, spec: &ContactSpec, x: f64) -> f64 {
        match spec.direction {
            Direction::Vertical => self.model.config.roughness.elevation(x),
            Direction::Longitudinal => 0.0,
        }
    }

    /// Contact `c`'s wheel has crossed a deck end within the substep, from `work.positions[c]`
    /// to `x`, and is now `on_deck` or off it: moves the spring's offset (continuous contact),
    /// and raises the start accelerations of the deck end (into `work.crossing_force`, solved
    /// by the caller) and of the wheel so that the trapezoidal rule gives the force's step its
    /// exact impulse.
    fn cross_deck_end(&mut self, c: usize, spec: &ContactSpec, x: f64, on_deck: bool) {
        let deck_length = self.model.mesh.deck_length();
        let x_start = self.work.positions[c];
        let end = if x < 0.5 * deck_length {
            0.0
        } else {
            deck_length
        };
        let end_shape = shape_at(&self.model.mesh, end, spec.direction).unwrap_or_default();
        let deck = self.model.road_under(&end_shape, &self.state.bridge.d);
        // Road displacement under the wheel before and after, and the spring elongation
        // before, all at the substep start.
        let (road_before, road_after) = if on_deck { (0.0, deck) } else { (deck, 0.0) };
        let roughness = self.roughness(spec, end);
        let wheel = self.state.vehicles[spec.vehicle].dofs.d[spec.local_dof];
        let contact = &mut self.state.contacts[c];
        let g_before = wheel - road_before - contact.offset - roughness;
        if self.model.config.contact_continuous {
            contact.offset += road_before - road_after;
        }
        let g_after = wheel - road_after - contact.offset - roughness;
        contact.on_deck = on_deck;
        // The fraction of the substep at which the wheel crossed.
        let theta = if x != x_start {
            ((end - x_start) / (x - x_start)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let weight = 1.0 - 2.0 * theta;
        // The load on the deck end along its shape row steps on or off.
        let delta_deck = if on_deck {
            spec.road_load(spec.force(g_after))
        } else {
            -spec.road_load(spec.force(g_before))
        };
        end_shape.scatter(weight * delta_deck, &mut self.work.crossing_force);
        // The wheel's own force −k·g (+P) jumps only with literal switching. A vehicle with
        // massless points has no inverse mass: a massless wheel has no acceleration of its own
        // to correct, and the jump reaches the masses through the suspension within the
        // substep (the O(dt) impulse error of the plain trapezoidal rule, for that crossing
        // only).
        let delta_wheel = -spec.k * (g_after - g_before);
        if let (true, Some(inv)) = (delta_wheel != 0.0, &self.masses.vehicles[spec.vehicle]) {
            let dofs = &mut self.state.vehicles[spec.vehicle].dofs;
            for (i, a) in dofs.a.iter_mut().enumerate() {
                *a += inv[(i, spec.local_dof)] * weight * delta_wheel;
            }
        }
    }
}
