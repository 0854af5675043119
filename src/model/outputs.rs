//! The mapping from output variables to the physics outputs.
//!
//! Output k of the table reads the one (two-axle) vehicle of the simulation by its DOF
//! indices and wheel numbers (no lookup per read), the deck at `sensor[k].x`
//! or the base of pier k (k = 1 is the pier at x = 0). Pier outputs of a pier that does not
//! exist (k > nSpans + 1) read 0.
use super::values::Values;
use super::variables::Vr;
use vbi_physics::vehicle::two_axle;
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

fn sensor_x(values: &Values, k: usize) -> f64 {
    let vr = [Vr::Sensor1X, Vr::Sensor2X, Vr::Sensor3X, Vr::Sensor4X][k];
    values.real(vr)
}

fn pier(sim: &Simulation, k: usize) -> Option<vbi_physics::PierBaseForces> {
    (k < sim.pier_count()).then(|| sim.pier_base(k))
}

/// The kinematic triple (displacement, velocity, acceleration) of a displacement output, for
/// `fmi2GetRealOutputDerivatives`; `None` for outputs that are not displacements.
pub fn output_kin(vr: Vr, sim: &Simulation, values: &Values) -> Option<Kin> {
    let veh = || sim.vehicle(0);
    let deck = |k| sim.deck(sensor_x(values, k));
    Some(match vr {
        Vr::VehicleX => veh().motion(),
        Vr::VehicleV3 => veh().dof(two_axle::V3),
        Vr::VehiclePhi => veh().dof(two_axle::PHI),
        Vr::VehicleV1 => veh().dof(two_axle::V1),
        Vr::VehicleV2 => veh().dof(two_axle::V2),
        Vr::VehicleU3 => veh().dof(two_axle::U3),
        Vr::VehicleU1 => veh().dof(two_axle::U1),
        Vr::VehicleU2 => veh().dof(two_axle::U2),
        Vr::Sensor1W => deck(0).w,
        Vr::Sensor2W => deck(1).w,
        Vr::Sensor3W => deck(2).w,
        Vr::Sensor4W => deck(3).w,
        Vr::Sensor1U => deck(0).u,
        Vr::Sensor2U => deck(1).u,
        Vr::Sensor3U => deck(2).u,
        Vr::Sensor4U => deck(3).u,
        _ => return None,
    })
}

/// The value of an output variable; `None` if `vr` is not an output.
pub fn output_value(vr: Vr, sim: &Simulation, values: &Values, a0: f64) -> Option<f64> {
    if let Some(kin) = output_kin(vr, sim, values) {
        return Some(kin.d);
    }
    let veh = || sim.vehicle(0);
    let deck = |k| sim.deck(sensor_x(values, k));
    let shear = |k| pier(sim, k).map_or(0.0, |p| p.shear);
    let moment = |k| pier(sim, k).map_or(0.0, |p| p.moment);
    Some(match vr {
        Vr::VehicleV => veh().motion().v,
        Vr::VehicleA => effective_acceleration(veh().motion().v, a0),
        Vr::VehicleA3 => veh().dof(two_axle::V3).a,
        Vr::ContactR1 => veh().wheel_force(0).0,
        Vr::ContactR2 => veh().wheel_force(1).0,
        Vr::ContactR1x => veh().wheel_force(0).1,
        Vr::ContactR2x => veh().wheel_force(1).1,
        Vr::Sensor1A => deck(0).w.a,
        Vr::Sensor2A => deck(1).w.a,
        Vr::Sensor3A => deck(2).w.a,
        Vr::Sensor4A => deck(3).w.a,
        Vr::Sensor1M => deck(0).moment,
        Vr::Sensor2M => deck(1).moment,
        Vr::Sensor3M => deck(2).moment,
        Vr::Sensor4M => deck(3).moment,
        Vr::Pier1V => shear(0),
        Vr::Pier2V => shear(1),
        Vr::Pier3V => shear(2),
        Vr::Pier4V => shear(3),
        Vr::Pier1M => moment(0),
        Vr::Pier2M => moment(1),
        Vr::Pier3M => moment(2),
        Vr::Pier4M => moment(3),
        _ => return None,
    })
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
        for v in VARIABLES {
            let mapped = output_value(v.vr, &sim, &values, 0.0).is_some();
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
