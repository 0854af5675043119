//! The outputs of a layout read from a built simulation through their bindings.
//!
//! [`OutputPlan::new`] resolves every output row once, when the simulation is built: a
//! vehicle channel to its [`ChannelId`], a sensor to its position, a pier to its index. A read
//! ([`OutputPlan::value`], [`OutputPlan::kin`]) is then an index into the plan, no lookup by
//! name. A channel the vehicle does not have (an axle beyond its last), a pier the bridge does
//! not have (k > nSpans + 1) and a slot without a vehicle read 0.
use super::layout::{Binding, Layout, MotionQ, PierQ, SensorQ};
use super::values::Values;
use vbi_physics::kinematics::effective_acceleration;
use vbi_physics::vehicle::ChannelId;
use vbi_physics::{Kin, Simulation};

/// What one output row reads, resolved against a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reader {
    /// Vehicle `slot`'s averaged motion (`slot`: the vehicle's index in the simulation).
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
    /// Resolves the output rows of the default FMU's `layout` (its one vehicle in slot 0)
    /// against `sim`, built from `values`.
    pub fn new(layout: &Layout, sim: &Simulation, values: &Values) -> OutputPlan {
        OutputPlan::with_slots(layout, sim, values, &[Some(0)])
    }

    /// Resolves the output rows of `layout` against `sim`, built from `values`; `vehicle_of`
    /// gives each slot's vehicle in the simulation (`None`: empty, its outputs read 0).
    pub fn with_slots(
        layout: &Layout,
        sim: &Simulation,
        values: &Values,
        vehicle_of: &[Option<usize>],
    ) -> OutputPlan {
        let vehicle = |slot: usize| vehicle_of.get(slot).copied().flatten();
        let mut a0 = vec![None; sim.config().vehicles.len()];
        let mut sensor_x = Vec::new();
        for (i, row) in layout.rows.iter().enumerate() {
            match row.binding {
                Binding::SlotA0(k) => {
                    if let Some(v) = vehicle(k) {
                        a0[v] = Some(i);
                    }
                }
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
                Binding::Motion { slot, q } => {
                    Some(vehicle(*slot).map_or(Reader::Zero, |v| Reader::Motion { slot: v, q: *q }))
                }
                Binding::Channel {
                    slot,
                    channel,
                    acceleration,
                } => Some(
                    vehicle(*slot)
                        .and_then(|v| {
                            let id = sim.vehicle(v).model().channel_id(channel)?;
                            Some(Reader::Channel {
                                slot: v,
                                id,
                                acceleration: *acceleration,
                            })
                        })
                        .unwrap_or(Reader::Zero),
                ),
                Binding::Sensor { sensor, q } => Some(Reader::Sensor {
                    x: sensor_x.get(*sensor).copied().unwrap_or(f64::NAN),
                    q: *q,
                }),
                Binding::Pier { pier, q } if *pier < sim.pier_count() => {
                    Some(Reader::Pier { pier: *pier, q: *q })
                }
                Binding::Pier { .. } => Some(Reader::Zero),
                _ => None,
            })
            .collect();
        OutputPlan { readers, a0 }
    }

    /// The a0 input of vehicle `k` of the simulation (0 if its slot has no a0 row).
    pub fn a0_of(&self, k: usize, values: &Values) -> f64 {
        self.a0
            .get(k)
            .copied()
            .flatten()
            .map_or(0.0, |i| values.real_at(i))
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
                    MotionQ::A => effective_acceleration(m.v, self.a0_of(slot, values)),
                    MotionQ::Length => sim.vehicle(slot).model().length(),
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

    /// A slot build with the two-axle vehicle in slot 1 and the other slots empty reads, on
    /// the same run (example 2, case 3's braking), what the default FMU's outputs read.
    #[test]
    fn slot_build_outputs_are_the_default_outputs() {
        use super::super::build::Build;
        use super::super::layout::{default_layout, default_to_slot_outputs, shared};
        use super::super::params::{build_config, build_config_for};
        use super::super::values::Value;
        use super::super::variables::Vr;
        use vbi_physics::AccelerationInput;
        let slot = &shared(Build::with_slots(3, 4, 4)).unwrap();
        let at = |name: &str| slot.by_name(name).unwrap().0 as usize;
        let mut sv = Values::for_layout(slot);
        sv.set_at(at("vehicle[1].v0"), Value::Real(40.0));
        sv.set_at(at("vehicle[1].a0"), Value::Real(-5.0));
        let mut dv = Values::defaults();
        dv.set(Vr::VehicleV0, Value::Real(40.0));
        dv.set(Vr::A0, Value::Real(-5.0));
        let (cfg, vehicle_of) = build_config_for(slot, &sv, None).unwrap();
        assert_eq!(cfg, build_config(&dv, None).unwrap());
        let mut sim = Simulation::new(cfg).unwrap();
        let pairs = default_to_slot_outputs(slot);
        let default = default_layout();
        for step in 0..300 {
            if step > 0 {
                sim.step(1e-2, &[AccelerationInput::held(-5.0)]).unwrap();
            }
            let dp = OutputPlan::new(default, &sim, &dv);
            let sp = OutputPlan::with_slots(slot, &sim, &sv, &vehicle_of);
            for &(d, s) in &pairs {
                let a = dp.value(d, &sim, &dv).unwrap();
                let b = sp.value(s, &sim, &sv).unwrap();
                let name = &default.rows[d].name;
                assert_eq!(a.to_bits(), b.to_bits(), "{name} at step {step}");
                assert_eq!(dp.kin(d, &sim), sp.kin(s, &sim), "{name}");
            }
            for empty in [
                "vehicle[2].x",
                "vehicle[3].axle[1].R",
                "vehicle[1].axle[3].Rx",
            ] {
                assert_eq!(sp.value(at(empty), &sim, &sv), Some(0.0), "{empty}");
            }
            let base = sim.pier_base(1).axial;
            assert_eq!(sp.value(at("pier[2].N"), &sim, &sv), Some(base));
        }
    }
}
