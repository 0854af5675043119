//! The paper's validation cases (section 5, as fixed by the contract), read from the scenario
//! files `scenarios/ex1_case1.toml` … `ex2_case3.toml` (the files `vbi simulate` runs
//! through the FMU, so the cases are defined once): bridge, vehicle speed and the a0 schedule,
//! run from t = 0 (front wheel at x = 0) until the rear axle has left the deck, plus 0.5 s.
//!
//! A scenario sets FMU start values; the ones it leaves unset keep the FMU's defaults (for the
//! bridge and the vehicle [`SimulationConfig::paper_example2`], for the sensors
//! [`default_sensors`]). The start values become a configuration through the FMU's own mapping
//! (`vehicle_bridge::model::params::build_config`), not a copy of it. The files are compiled in
//! (`include_str!`), so editing one rebuilds this crate, and parsed once on first use.
use std::sync::OnceLock;

use vbi_physics::config::{BridgeConfig, SimulationConfig};
use vehicle_bridge::model::params::build_config;
use vehicle_bridge::model::values::{Value, Values};
use vehicle_bridge::model::variables::{self, Causality, VarType, Vr};

use crate::scenario::{Scenario, ScenarioError, Segment, Stop};

/// One of the five validation cases: a handle on the scenario file of the same name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperCase {
    /// Example 1 (one 40 m span, 10 m piers), v0 = 30, a0 = +5 until v = 40.
    Ex1Case1,
    /// Example 1, v0 = 30, a0 = +2 until v = 40.
    Ex1Case2,
    /// Example 2 (three 40 m spans, 15 m piers), v0 = 30, a0 = +5 until v = 45.
    Ex2Case1,
    /// Example 2, v0 = 30, a0 = +2 until v = 45.
    Ex2Case2,
    /// Example 2, v0 = 40, a0 = −5 until v = 30.
    Ex2Case3,
}

/// The FMU's deck sensor positions `sensor[1..4].x`.
const SENSORS: [Vr; 4] = [Vr::Sensor1X, Vr::Sensor2X, Vr::Sensor3X, Vr::Sensor4X];

/// The FMU's default deck sensor positions (m): the start values of `sensor[1..4].x`.
pub fn default_sensors() -> Vec<f64> {
    let values = Values::defaults();
    SENSORS.map(|vr| values.real(vr)).to_vec()
}

/// Events within this time of a phase end count as at it (s): a step grid that lands on a
/// switch time switches there.
const EPS_T: f64 = 1e-9;

/// One phase of a resolved a0 schedule: a0 held from `start` until `end` (s; infinite for
/// the last phase).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    /// Averaged acceleration (m/s²).
    pub a0: f64,
    /// Start time (s).
    pub start: f64,
    /// End time (s).
    pub end: f64,
}

/// A case resolved from its file: the configuration, the sensors, the a0 phases and the end.
#[derive(Debug, Clone)]
struct Resolved {
    scenario: Scenario,
    config: SimulationConfig,
    sensors: Vec<f64>,
    phases: Vec<Phase>,
    end_time: f64,
}

impl PaperCase {
    /// All five cases.
    pub const ALL: [PaperCase; 5] = [
        PaperCase::Ex1Case1,
        PaperCase::Ex1Case2,
        PaperCase::Ex2Case1,
        PaperCase::Ex2Case2,
        PaperCase::Ex2Case3,
    ];

    /// Parses `ex1-1` … `ex2-3`.
    pub fn from_name(name: &str) -> Option<PaperCase> {
        PaperCase::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The short name, `ex1-1` … `ex2-3`.
    pub fn name(self) -> &'static str {
        match self {
            PaperCase::Ex1Case1 => "ex1-1",
            PaperCase::Ex1Case2 => "ex1-2",
            PaperCase::Ex2Case1 => "ex2-1",
            PaperCase::Ex2Case2 => "ex2-2",
            PaperCase::Ex2Case3 => "ex2-3",
        }
    }

    /// The scenario file's stem under `scenarios/`.
    pub fn file_stem(self) -> &'static str {
        match self {
            PaperCase::Ex1Case1 => "ex1_case1",
            PaperCase::Ex1Case2 => "ex1_case2",
            PaperCase::Ex2Case1 => "ex2_case1",
            PaperCase::Ex2Case2 => "ex2_case2",
            PaperCase::Ex2Case3 => "ex2_case3",
        }
    }

    fn text(self) -> &'static str {
        macro_rules! scenario {
            ($stem:literal) => {
                include_str!(concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../scenarios/",
                    $stem,
                    ".toml"
                ))
            };
        }
        match self {
            PaperCase::Ex1Case1 => scenario!("ex1_case1"),
            PaperCase::Ex1Case2 => scenario!("ex1_case2"),
            PaperCase::Ex2Case1 => scenario!("ex2_case1"),
            PaperCase::Ex2Case2 => scenario!("ex2_case2"),
            PaperCase::Ex2Case3 => scenario!("ex2_case3"),
        }
    }

    fn resolved(self) -> &'static Resolved {
        static CASES: OnceLock<Vec<Resolved>> = OnceLock::new();
        let cases = CASES.get_or_init(|| {
            PaperCase::ALL
                .iter()
                .map(|c| {
                    resolve(c.file_stem(), c.text())
                        .unwrap_or_else(|e| panic!("scenario file of the paper's case: {e}"))
                })
                .collect()
        });
        &cases[PaperCase::ALL.iter().position(|c| *c == self).unwrap_or(0)]
    }

    /// The parsed scenario file.
    pub fn scenario(self) -> &'static Scenario {
        &self.resolved().scenario
    }

    /// The FE-scheme configuration (6 elements per span, dt = 1e-3 s): the contract's
    /// defaults with the scenario's parameters applied.
    pub fn config(self) -> SimulationConfig {
        self.resolved().config.clone()
    }

    /// The bridge of the case.
    pub fn bridge(self) -> BridgeConfig {
        self.resolved().config.bridge.clone()
    }

    /// The a0 schedule resolved in time: segment ends by speed, position or time located in
    /// closed form from the averaged motion (a0 constant within a segment).
    pub fn phases(self) -> &'static [Phase] {
        &self.resolved().phases
    }

    /// a0 at time t (m/s²): that of the phase containing t. Times within 1e-9 s of a phase end
    /// count as after it, so that a step grid that lands on it switches there.
    pub fn acceleration_at(self, t: f64) -> f64 {
        let phases = self.phases();
        phases
            .iter()
            .find(|p| t < p.end - EPS_T)
            .or(phases.last())
            .map_or(0.0, |p| p.a0)
    }

    /// The stop time: the time at which the rear axle leaves the deck plus the tail (0.5 s).
    pub fn end_time(self) -> f64 {
        self.resolved().end_time
    }

    /// The output interval of the scenario (s).
    pub fn output_interval(self) -> f64 {
        self.scenario().output_interval
    }

    /// Deck sensor positions (m) of this case: `sensor[1..4].x` of the scenario, else the
    /// defaults (example 1 sets the midspan, the quarter points and the far pier).
    pub fn sensors(self) -> Vec<f64> {
        self.resolved().sensors.clone()
    }
}

/// Reads one scenario and resolves it against the defaults.
fn resolve(stem: &str, text: &str) -> Result<Resolved, ScenarioError> {
    let scenario = Scenario::parse(stem, text)?;
    let err = |message: String| ScenarioError {
        source: stem.to_string(),
        message,
    };
    let (config, sensors) = fmu_config(&scenario.parameters).map_err(err)?;
    let (x0, v0) = (config.vehicles[0].x0, config.vehicles[0].v0);
    let phases = phases(&scenario.segments, x0, v0).map_err(err)?;
    let end_time = match scenario.stop {
        Stop::Time(t) => t,
        Stop::RearOffDeck { tail, max_time } => {
            // The rear axle leaves the deck when the front axle is a wheel base past its end.
            let distance = config.bridge.deck_length() + rear_offset(&config) - x0;
            (time_to_travel(&phases, v0, distance) + tail).min(max_time)
        }
    };
    Ok(Resolved {
        scenario,
        config,
        sensors,
        phases,
        end_time,
    })
}

/// Distance from the front axle back to the rearmost axle (m): D1 + D2 of the paper's vehicle.
fn rear_offset(config: &SimulationConfig) -> f64 {
    config.vehicles[0].length()
}

/// The configuration and sensor positions that the FMU builds from these start values: each
/// name is looked up in the FMU's variable table and the configuration is made by the FMU's own
/// [`build_config`] (its checks and messages included), so a scenario means the same here as
/// through the FMU. Only numeric parameters can be set (what the Rust scenario reader parses).
fn fmu_config(parameters: &[(String, f64)]) -> Result<(SimulationConfig, Vec<f64>), String> {
    let mut values = Values::defaults();
    for (name, value) in parameters {
        let variable =
            variables::by_name(name).ok_or(format!("`{name}` is not a variable of the FMU"))?;
        if variable.spec.causality != Causality::Parameter {
            return Err(format!("`{name}` is not a parameter of the FMU"));
        }
        let value = match variable.spec.ty {
            VarType::Real => Value::Real(*value),
            VarType::Integer if value.fract() == 0.0 && value.abs() <= f64::from(i32::MAX) => {
                Value::Integer(*value as i32)
            }
            VarType::Integer => return Err(format!("`{name}` must be an integer, not {value}")),
            other => return Err(format!("`{name}` is of type {other:?}, not a number")),
        };
        values.set(variable.vr, value);
    }
    let config = build_config(&values, None).map_err(|e| e.to_string())?;
    Ok((config, SENSORS.map(|vr| values.real(vr)).to_vec()))
}

/// Resolves the segments into phases. Within a segment the averaged motion is
/// x = x_s + v_s·h + a0·h²/2, v = v_s + a0·h, so each end condition has a closed-form time.
fn phases(segments: &[Segment], x0: f64, v0: f64) -> Result<Vec<Phase>, String> {
    let (mut t, mut x, mut v) = (0.0_f64, x0, v0);
    let mut out = Vec::with_capacity(segments.len());
    for (i, s) in segments.iter().enumerate() {
        let last = i + 1 == segments.len();
        let a = s.a0;
        let mut h = f64::INFINITY;
        if !last {
            if let Some(target) = s.until_time {
                h = h.min((target - t).max(0.0));
            }
            if let Some(target) = s.until_speed {
                if (a > 0.0 && target >= v) || (a < 0.0 && target <= v) {
                    h = h.min((target - v) / a);
                }
            }
            if let Some(target) = s.until_position {
                h = h.min(time_within(a, v, target - x));
            }
            if !h.is_finite() {
                return Err(format!("segment {} never ends", i + 1));
            }
        }
        if a < 0.0 && v + a * h < 0.0 {
            return Err(format!(
                "segment {}: the vehicle stops (the Rust cases do not model a stop)",
                i + 1
            ));
        }
        out.push(Phase {
            a0: a,
            start: t,
            end: t + h,
        });
        if !last {
            x += v * h + 0.5 * a * h * h;
            v += a * h;
            t += h;
        }
    }
    Ok(out)
}

/// Time to travel `d` ≥ 0 from speed v under a constant a (∞ if never).
fn time_within(a: f64, v: f64, d: f64) -> f64 {
    if a == 0.0 {
        if v > 0.0 {
            d / v
        } else {
            f64::INFINITY
        }
    } else {
        let disc = v * v + 2.0 * a * d;
        if disc < 0.0 {
            f64::INFINITY
        } else {
            (-v + disc.sqrt()) / a
        }
    }
}

/// Time at which the averaged motion starting at speed v0 has travelled `distance`.
fn time_to_travel(phases: &[Phase], v0: f64, distance: f64) -> f64 {
    let (mut s, mut v) = (0.0_f64, v0);
    for p in phases {
        let h = p.end - p.start;
        let s_end = if h.is_finite() {
            s + v * h + 0.5 * p.a0 * h * h
        } else {
            f64::INFINITY
        };
        if s_end >= distance {
            return p.start + time_within(p.a0, v, distance - s);
        }
        s = s_end;
        v += p.a0 * h;
    }
    f64::INFINITY
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(pairs: &[(&str, f64)]) -> Result<(SimulationConfig, Vec<f64>), String> {
        let owned: Vec<(String, f64)> = pairs.iter().map(|(n, v)| (n.to_string(), *v)).collect();
        fmu_config(&owned)
    }

    #[test]
    fn no_start_values_give_the_fmu_defaults() {
        let (config, sensors) = set(&[]).unwrap();
        // The FMU steps the bridge in its modes where they are at hand ("auto"); the core's
        // default is Newmark's rule.
        let fmu_default = SimulationConfig {
            mode_integration: vbi_physics::ModeIntegration::Auto,
            ..SimulationConfig::paper_example2()
        };
        assert_eq!(config, fmu_default);
        assert_eq!(sensors, vec![20.0, 60.0, 100.0, 120.0]);
    }

    #[test]
    fn start_values_reach_the_configuration_as_through_the_fmu() {
        let (config, sensors) = set(&[
            ("bridge.nSpans", 4.0),
            ("bridge.spanLength", 35.0),
            ("vehicle.v0", 25.0),
            ("sensor[4].x", 140.0),
        ])
        .unwrap();
        assert_eq!(
            (config.bridge.n_spans, config.bridge.span_length),
            (4, 35.0)
        );
        assert_eq!(config.vehicles[0].v0, 25.0);
        assert_eq!(sensors, vec![20.0, 60.0, 100.0, 140.0]);
    }

    #[test]
    fn bad_start_values_get_the_fmus_messages() {
        let cases: [(&[(&str, f64)], &str); 5] = [
            (
                &[("vehicle.vo", 40.0)],
                "`vehicle.vo` is not a variable of the FMU",
            ),
            (
                &[("vehicle.x", 4.0)],
                "`vehicle.x` is not a parameter of the FMU",
            ),
            (
                &[("bridge.nSpans", 2.5)],
                "`bridge.nSpans` must be an integer, not 2.5",
            ),
            (&[("bridge.nSpans", 0.0)], "bridge.nSpans = 0"),
            // a sensor beyond the 120 m deck: the FMU's own check
            (&[("sensor[4].x", 130.0)], "sensor[4].x = 130"),
        ];
        for (pairs, needle) in cases {
            let message = set(pairs).unwrap_err();
            assert!(
                message.contains(needle),
                "{message:?} should contain {needle:?}"
            );
        }
    }
}
