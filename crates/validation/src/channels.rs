//! The columns of a run of the core written as a table (`vbi_run`, `golden_dump`): the FMU's
//! own outputs, read through the FMU model's output mapping (`vehicle_bridge::model::outputs`)
//! from the variable table, so a core run and an FMU run name and compute every channel the
//! same way and the list cannot drift from the modelDescription.
use vbi_physics::coupled::Simulation;
use vehicle_bridge::model::layout::default_layout;
use vehicle_bridge::model::outputs::OutputPlan;
use vehicle_bridge::model::values::{Value, Values};
use vehicle_bridge::model::variables::{Causality, Vr, VARIABLES};

/// The sensor-position parameters `sensor[1..4].x`, in order.
const SENSOR_X: [Vr; 4] = [Vr::Sensor1X, Vr::Sensor2X, Vr::Sensor3X, Vr::Sensor4X];

/// The outputs of a core run and the values they are read with.
#[derive(Debug, Clone)]
pub struct Channels {
    outputs: Vec<Vr>,
    values: Values,
}

impl Channels {
    /// Every output of the variable table in value-reference order, except the direct
    /// feedthrough of a0 (`vehicle.a`: its value at a communication point is the input the
    /// master set last, which a run of the core does not have); the deck sensors at `sensors`
    /// (the FMU's four `sensor[k].x`; positions not given keep the FMU's defaults).
    pub fn new(sensors: &[f64]) -> Self {
        assert!(
            sensors.len() <= SENSOR_X.len(),
            "the FMU has {} deck sensors, not {}",
            SENSOR_X.len(),
            sensors.len()
        );
        let mut values = Values::defaults();
        for (&vr, &x) in SENSOR_X.iter().zip(sensors) {
            values.set(vr, Value::Real(x));
        }
        let outputs = VARIABLES
            .iter()
            .filter(|v| v.spec.causality == Causality::Output && !v.spec.feedthrough)
            .map(|v| v.vr)
            .collect();
        Self { outputs, values }
    }

    /// The channel names (the FMU's variable names), in column order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.outputs.iter().map(|vr| vr.name())
    }

    /// The value of every channel in the current state of `sim`, in column order.
    pub fn sample(&self, sim: &Simulation) -> Vec<f64> {
        let plan = OutputPlan::new(default_layout(), sim, &self.values);
        self.outputs
            .iter()
            .map(|&vr| {
                // Only the feedthrough output reads a0, and it is not among the channels.
                plan.value(vr as usize, sim, &self.values)
                    .expect("the channels are outputs of the table")
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehicle_bridge::model::variables::by_name;

    #[test]
    fn channels_are_the_tables_outputs_without_the_feedthrough() {
        let channels = Channels::new(&[20.0, 60.0, 100.0, 120.0]);
        let names: Vec<&str> = channels.names().collect();
        let outputs = VARIABLES
            .iter()
            .filter(|v| v.spec.causality == Causality::Output)
            .count();
        assert_eq!(names.len(), outputs - 1);
        assert!(!names.contains(&"vehicle.a"));
        for name in [
            "vehicle.x",
            "vehicle.v3",
            "contact.R2x",
            "sensor[4].u",
            "pier[1].M",
        ] {
            assert!(names.contains(&name), "{name}");
        }
        assert!(names.iter().all(|n| by_name(n).is_some()));
    }

    /// The study compares a selection of channels by name: each must be an FMU output.
    #[test]
    fn study_channels_are_outputs_of_the_table() {
        for case in crate::cases::PaperCase::ALL {
            for channel in crate::study::channels(case) {
                let variable = by_name(&channel.name);
                assert!(
                    variable.is_some_and(|v| v.spec.causality == Causality::Output),
                    "{}",
                    channel.name
                );
            }
        }
    }
}
