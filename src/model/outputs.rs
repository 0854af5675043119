//! The outputs of a layout read from a built simulation through their bindings.
//!
//! [`OutputPlan::new`] resolves every output row once, when the simulation is built: a
//! vehicle channel to its [`ChannelId`], a sensor to its position, a pier to its index. A read
//! ([`OutputPlan::value`], [`OutputPlan::kin`]) is then an index into the plan, no lookup by
//! name. A channel the vehicle does not have (an axle beyond its last), a pier the bridge does
//! not have (k > nSpans + 1) and a slot without a vehicle read 0.
use super::layout::{Binding, Layout, MotionQ, PierQ, SensorQ};
use super::values::Values;
use vbi_physics::vehicle::ChannelId;
use vbi_physics::{Kin, Simulation};

/// The effective averaged acceleration for the current input: `a0`, or 0 while the vehicle
/// stands still with `a0 <= 0` (the contract: the speed never goes negative).
pub fn effective_acceleration(speed: f64, a0: f64) -> f64 {
    if speed <= 0.0 && a0 <= 0.0 {
        0.0
    } else {
        a0
    }
}

/// What one output row reads, resolved against a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reader {
    /// Vehicle `slot`'s averaged motion.
    Motion { slot: usize, q: MotionQ },
    /// Vehicle `slot`'s channel (its acceleration when `acceleration`).
    Channel {
        slot: usize,
        id: ChannelId,
        acceleration: bool,
    },
    /// The deck at `x`.
    Sensor { x: f64, q: SensorQ },
    /// Pier `pier`'s base.
    Pier { pier: usize, q: PierQ },
    /// Nothing there: reads 0.
    Zero,
}

/// The output rows of a layout resolved against one simulation (rebuilt with it).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputPlan {
    /// Per value reference: the reader of an output row, `None` for other rows.
    readers: Vec<Option<Reader>>,
    /// Per vehicle: the row of its a0 input (the value reference of `vehicle.a` reads it).
    a0: Vec<Option<usize>>,
}

impl OutputPlan {
    /// Resolves the output rows of `layout` against `sim`, built from `values`.
    pub fn new(layout: &Layout, sim: &Simulation, values: &Values) -> OutputPlan {
        let slots = sim.config().vehicles.len();
        let mut a0 = vec![None; slots];
        let mut sensor_x = Vec::new();
        for (i, row) in layout.rows.iter().enumerate() {
            match row.binding {
                Binding::SlotA0(k) if k < slots => a0[k] = Some(i),
                Binding::SensorX(s) => {
                    sensor_x.resize(sensor_x.len().max(s + 1), 0.0);
                    sensor_x[s] = values.real_at(i);
                }
                _ => {}
            }
        }
        let readers = layout
            .rows
            .iter()
            .map(|row| match &row.binding {
                Binding::Motion { slot, q } if *slot < slots => {
                    Some(Reader::Motion { slot: *slot, q: *q })
                }
                Binding::Channel {
                    slot,
                    channel,
                    acceleration,
                } if *slot < slots => Some(sim.vehicle(*slot).model().channel_id(channel).map_or(
                    Reader::Zero,
                    |id| Reader::Channel {
                        slot: *slot,
                        id,
                        acceleration: *acceleration,
                    },
                )),
                Binding::Sensor { sensor, q } => Some(Reader::Sensor {
                    x: sensor_x.get(*sensor).copied().unwrap_or(f64::NAN),
                    q: *q,
                }),
                Binding::Pier { pier, q } if *pier < sim.pier_count() => {
                    Some(Reader::Pier { pier: *pier, q: *q })
                }
                Binding::Motion { .. } | Binding::Channel { .. } | Binding::Pier { .. } => {
                    Some(Reader::Zero)
                }
                _ => None,
            })
            .collect();
        OutputPlan { readers, a0 }
    }

    fn reader(&self, vr: usize) -> Option<Reader> {
        self.readers.get(vr).copied().flatten()
    }

    /// The kinematic triple (displacement, velocity, acceleration) of a displacement output,
    /// for `fmi2GetRealOutputDerivatives`; `None` for outputs that are not displacements
    /// (speeds, accelerations, forces, moments) and for rows that are not outputs.
    pub fn kin(&self, vr: usize, sim: &Simulation) -> Option<Kin> {
        match self.reader(vr)? {
            Reader::Motion {
                slot,
                q: MotionQ::X,
            } => Some(sim.vehicle(slot).motion()),
            Reader::Channel {
                slot,
                id,
                acceleration: false,
            } => sim.vehicle(slot).channel_kin(id),
            Reader::Sensor { x, q: SensorQ::W } => Some(sim.deck(x).w),
            Reader::Sensor { x, q: SensorQ::U } => Some(sim.deck(x).u),
            _ => None,
        }
    }

    /// The value of output `vr`; `None` if `vr` is not an output. `values` gives the slots'
    /// a0 inputs (for the effective acceleration).
    pub fn value(&self, vr: usize, sim: &Simulation, values: &Values) -> Option<f64> {
        Some(match self.reader(vr)? {
            Reader::Motion { slot, q } => {
                let m = sim.vehicle(slot).motion();
                match q {
                    MotionQ::X => m.d,
                    MotionQ::V => m.v,
                    MotionQ::A => {
                        let a0 = self.a0[slot].map_or(0.0, |i| values.real_at(i));
                        effective_acceleration(m.v, a0)
                    }
                }
            }
            Reader::Channel {
                slot,
                id,
                acceleration,
            } => {
                let view = sim.vehicle(slot);
                if acceleration {
                    view.channel_kin(id).map_or(0.0, |k| k.a)
                } else {
                    view.channel(id)
                }
            }
            Reader::Sensor { x, q } => {
                let deck = sim.deck(x);
                match q {
                    SensorQ::W => deck.w.d,
                    SensorQ::U => deck.u.d,
                    SensorQ::A => deck.w.a,
                    SensorQ::M => deck.moment,
                }
            }
            Reader::Pier { pier, q } => {
                let base = sim.pier_base(pier);
                match q {
                    PierQ::V => base.shear,
                    PierQ::M => base.moment,
                    PierQ::N => base.axial,
                }
            }
            Reader::Zero => 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::variables::{Causality, VARIABLES};
    use super::*;
    use vbi_physics::SimulationConfig;

    #[test]
    fn every_output_is_mapped_and_nothing_else() {
        let sim = Simulation::new(SimulationConfig::paper_example2()).unwrap();
        let values = Values::defaults();
        let plan = OutputPlan::new(super::super::layout::default_layout(), &sim, &values);
        for v in VARIABLES {
            let mapped = plan.value(v.vr as usize, &sim, &values).is_some();
            assert_eq!(mapped, v.spec.causality == Causality::Output, "{}", v.name);
        }
    }

    #[test]
    fn stopped_vehicle_does_not_accelerate_backwards() {
        assert_eq!(effective_acceleration(0.0, -5.0), 0.0);
        assert_eq!(effective_acceleration(0.0, 2.0), 2.0);
        assert_eq!(effective_acceleration(10.0, -5.0), -5.0);
    }
}
