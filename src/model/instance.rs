//! One FMU instance in safe Rust: the variable values, the physics [`Simulation`], the
//! FMI state and the time bookkeeping. Every method returns a `Result`; the C layer checks
//! the call against the state machine before calling, and moves the instance to `Error`
//! when a method fails.
//!
//! Choices where the standard leaves room:
//! - Outputs are readable from `fmi2EnterInitializationMode` on. In initialization mode the
//!   simulation is built (and validated) from the current parameter values on the first read
//!   of an output, and rebuilt when a parameter changed since; the values read are those of
//!   the t = 0 state (vehicle in static equilibrium on rigid ground). Parameters and the
//!   input are readable in every readable state.
//! - `fmi2ExitInitializationMode` (re)builds the simulation if a parameter changed since it
//!   was built (or it was never built); parameter errors are reported there.
//! - `fmi2DoStep` checks `currentCommunicationPoint` against the instance time within
//!   `1e-9 * max(|t|, h)`; a step of `h < 1e-9 * solver.dt` only advances the time; the
//!   input derivative set by `fmi2SetRealInputDerivatives` applies to the next step only.
use super::error::ModelError;
use super::fmu_state::Snapshot;
use super::logging::{Level, LogCategory, LogSettings, Message};
use super::outputs::{output_kin, output_value};
use super::params::build_config;
use super::state_machine::FmiState;
use super::uri::file_uri_to_path;
use super::values::{Value, Values};
use super::variables::{Causality, VarType, Vr};
use std::path::PathBuf;
use vbi_physics::{AccelerationInput, Simulation};

/// Relative tolerance on the communication point in `fmi2DoStep`.
pub const TIME_TOLERANCE: f64 = 1e-9;
/// Largest number of `solver.dt` substeps one `fmi2DoStep` may ask for.
pub const MAX_SUBSTEPS_PER_STEP: f64 = 1e9;

/// The state of one FMU instance.
pub struct Instance {
    name: String,
    resources: Option<PathBuf>,
    phase: FmiState,
    values: Values,
    sim: Option<Simulation>,
    sim_values: Option<Values>,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    a0_slope: f64,
    /// Debug-logging switches (`fmi2SetDebugLogging`).
    pub log: LogSettings,
    messages: Vec<Message>,
}

impl Instance {
    /// A new instance in state `Instantiated`. An unusable `resource_location` is reported
    /// as a warning: it matters only for a relative `road.profileFile`.
    pub fn new(name: &str, resource_location: Option<&str>, logging_on: bool) -> Instance {
        let mut inst = Instance {
            name: name.to_string(),
            resources: None,
            phase: FmiState::Instantiated,
            values: Values::defaults(),
            sim: None,
            sim_values: None,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            a0_slope: 0.0,
            log: LogSettings::new(logging_on),
            messages: Vec::new(),
        };
        match resource_location
            .filter(|s| !s.is_empty())
            .map(file_uri_to_path)
        {
            Some(Ok(dir)) => inst.resources = Some(dir),
            Some(Err(e)) => inst.note(LogCategory::StatusWarning, Level::Warning, || {
                format!("fmuResourceLocation ignored: {e}")
            }),
            None => {}
        }
        inst
    }

    /// The instance name given to `fmi2Instantiate`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The resources folder, if `fmuResourceLocation` was a usable file URI.
    pub fn resources(&self) -> Option<&std::path::Path> {
        self.resources.as_deref()
    }

    /// The current FMI state.
    pub fn phase(&self) -> FmiState {
        self.phase
    }

    /// Moves to `Error` (after a failed call) or `Fatal` (after a panic).
    pub fn fail(&mut self, fatal: bool) {
        self.phase = if fatal {
            FmiState::Fatal
        } else {
            FmiState::Error
        };
    }

    /// Current communication point (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Last successful communication point (s), for `fmi2GetRealStatus`.
    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    /// The simulation, once built.
    pub fn simulation(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    /// Queues a message if its category is wanted; `text` is only evaluated then.
    pub fn note(&mut self, category: LogCategory, level: Level, text: impl FnOnce() -> String) {
        if self.log.wants(category, level) {
            self.messages.push(Message {
                category,
                level,
                text: text(),
            });
        }
    }

    /// Takes the queued messages (the C layer sends them to the logger after each call).
    pub fn take_messages(&mut self) -> Vec<Message> {
        std::mem::take(&mut self.messages)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ModelError> {
        let arg = |reason: String| ModelError::Argument {
            function: "fmi2SetupExperiment",
            reason,
        };
        if !start.is_finite() {
            return Err(arg(format!("startTime = {start} is not finite")));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(arg(format!(
                    "stopTime = {stop} must be finite and >= startTime = {start}"
                )));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.last_successful_time = start;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<(), ModelError> {
        self.phase = FmiState::InitializationMode;
        self.note(LogCategory::Events, Level::Ok, || {
            "entered initialization mode".into()
        });
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: builds the simulation (validating the parameters).
    pub fn exit_initialization_mode(&mut self) -> Result<(), ModelError> {
        self.ensure_simulation()?;
        if let Some(sim) = self.sim.as_mut() {
            sim.reset();
        }
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        self.phase = FmiState::StepComplete;
        self.note(LogCategory::Events, Level::Ok, || {
            "initialization done, ready to step".into()
        });
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), ModelError> {
        self.phase = FmiState::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to `Instantiated` with the start values (logging settings kept).
    pub fn reset(&mut self) -> Result<(), ModelError> {
        self.values = Values::defaults();
        self.sim = None;
        self.sim_values = None;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.last_successful_time = 0.0;
        self.a0_slope = 0.0;
        self.phase = FmiState::Instantiated;
        self.note(LogCategory::Events, Level::Ok, || {
            "reset to the instantiated state".into()
        });
        Ok(())
    }

    fn ensure_simulation(&mut self) -> Result<(), ModelError> {
        let fresh = matches!(&self.sim_values, Some(v) if v.same_parameters(&self.values));
        if self.sim.is_some() && fresh {
            return Ok(());
        }
        let config = build_config(&self.values, self.resources.as_deref())?;
        let sim = Simulation::new(config)?;
        let counters = sim.counters();
        self.sim = Some(sim);
        self.sim_values = Some(self.values.clone());
        self.note(LogCategory::Events, Level::Ok, || {
            "simulation built from the parameters".into()
        });
        self.note(LogCategory::Solver, Level::Ok, || {
            format!(
                "simulation built: {} numeric factorizations",
                counters.numeric_factorizations
            )
        });
        Ok(())
    }

    fn lookup(vr: u32, ty: VarType) -> Result<Vr, ModelError> {
        let v = Vr::try_from(vr).map_err(|vr| ModelError::UnknownValueReference { vr, ty })?;
        let actual = v.variable().spec.ty;
        if actual != ty {
            return Err(ModelError::WrongType {
                name: v.name(),
                requested: ty,
                actual,
            });
        }
        Ok(v)
    }

    /// `fmi2GetReal` of one variable.
    pub fn get_real(&mut self, vr: u32) -> Result<f64, ModelError> {
        let v = Self::lookup(vr, VarType::Real)?;
        if v.variable().spec.causality != Causality::Output {
            return Ok(self.values.real(v));
        }
        if self.sim.is_none()
            || matches!(
                self.phase,
                FmiState::Instantiated | FmiState::InitializationMode
            )
        {
            // Outputs before initialization (also in Error reached before it): their t = 0
            // values for the current parameters.
            self.ensure_simulation()?;
        }
        let sim = self.sim.as_ref().ok_or(ModelError::NoSimulation {
            function: "fmi2GetReal",
        })?;
        let a0 = self.values.real(Vr::A0);
        output_value(v, sim, &self.values, a0).ok_or(ModelError::NoSimulation {
            function: "fmi2GetReal",
        })
    }

    /// `fmi2GetInteger` of one variable.
    pub fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        Self::lookup(vr, VarType::Integer).map(|v| self.values.integer(v))
    }

    /// `fmi2GetBoolean` of one variable.
    pub fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        Self::lookup(vr, VarType::Boolean).map(|v| self.values.boolean(v))
    }

    /// `fmi2GetString` of one variable.
    pub fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        Self::lookup(vr, VarType::String).map(|v| self.values.string(v))
    }

    fn settable(&self, v: Vr) -> Result<(), ModelError> {
        let name = v.name();
        match v.variable().spec.causality {
            Causality::Output => Err(ModelError::NotSettable {
                name,
                reason: "it is an output",
            }),
            Causality::Parameter
                if !matches!(
                    self.phase,
                    FmiState::Instantiated | FmiState::InitializationMode
                ) =>
            {
                Err(ModelError::NotSettable {
                    name,
                    reason: "fixed parameters can only be set before fmi2ExitInitializationMode",
                })
            }
            _ => Ok(()),
        }
    }

    fn set(&mut self, vr: u32, ty: VarType, value: Value) -> Result<(), ModelError> {
        let v = Self::lookup(vr, ty)?;
        self.settable(v)?;
        if let Value::Real(x) = value {
            if !x.is_finite() {
                return Err(ModelError::NotFinite {
                    name: v.name(),
                    value: x,
                });
            }
        }
        self.values.set(v, value);
        Ok(())
    }

    /// `fmi2SetReal` of one variable (non-finite values are rejected).
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        self.set(vr, VarType::Real, Value::Real(value))
    }

    /// `fmi2SetInteger` of one variable.
    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.set(vr, VarType::Integer, Value::Integer(value))
    }

    /// `fmi2SetBoolean` of one variable.
    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        self.set(vr, VarType::Boolean, Value::Boolean(value))
    }

    /// `fmi2SetString` of one variable.
    pub fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        self.set(vr, VarType::String, Value::String(value.to_string()))
    }

    /// `fmi2SetRealInputDerivatives` for one input: order 1 on `a0` sets its slope for the
    /// next step (reset to 0 after it).
    pub fn set_input_derivative(
        &mut self,
        vr: u32,
        order: i32,
        value: f64,
    ) -> Result<(), ModelError> {
        let arg = |reason: String| ModelError::Argument {
            function: "fmi2SetRealInputDerivatives",
            reason,
        };
        let v = Self::lookup(vr, VarType::Real)?;
        if v != Vr::A0 {
            return Err(arg(format!("{} is not a Real input", v.name())));
        }
        if order != 1 {
            return Err(arg(format!("order {order} of a0: only order 1 is used (a0 is extrapolated linearly over the step)")));
        }
        if !value.is_finite() {
            return Err(ModelError::NotFinite {
                name: "der(a0)",
                value,
            });
        }
        self.a0_slope = value;
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives` for one output: orders 1 and 2 of the displacement
    /// outputs (vehicle.x, vehicle.v3/phi/v1/v2/u3/u1/u2, sensor[k].w/u).
    /// Before initialization (in Error reached before it) the t = 0 derivatives, as for
    /// [`Instance::get_real`].
    pub fn output_derivative(&mut self, vr: u32, order: i32) -> Result<f64, ModelError> {
        let arg = |reason: String| ModelError::Argument {
            function: "fmi2GetRealOutputDerivatives",
            reason,
        };
        let v = Self::lookup(vr, VarType::Real)?;
        if self.sim.is_none() {
            self.ensure_simulation()?;
        }
        let sim = self.sim.as_ref().ok_or(ModelError::NoSimulation {
            function: "fmi2GetRealOutputDerivatives",
        })?;
        let kin = output_kin(v, sim, &self.values).ok_or_else(|| {
            arg(format!(
                "{} has no output derivatives (only displacement outputs do)",
                v.name()
            ))
        })?;
        match order {
            1 => Ok(kin.v),
            2 => Ok(kin.a),
            _ => Err(arg(format!(
                "order {order} of {}: only orders 1 and 2 are provided",
                v.name()
            ))),
        }
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let arg = |reason: String| ModelError::Argument {
            function: "fmi2DoStep",
            reason,
        };
        let dt = self
            .sim
            .as_ref()
            .map(|s| s.config().dt)
            .ok_or(ModelError::NoSimulation {
                function: "fmi2DoStep",
            })?;
        if !(h.is_finite() && h > 0.0) {
            return Err(arg(format!(
                "communicationStepSize = {h} must be finite and > 0"
            )));
        }
        if h > MAX_SUBSTEPS_PER_STEP * dt {
            return Err(arg(format!(
                "communicationStepSize = {h} s is more than 1e9 substeps of solver.dt = {dt} s"
            )));
        }
        if !(t.is_finite() && (t - self.time).abs() <= TIME_TOLERANCE * self.time.abs().max(h)) {
            return Err(arg(format!(
                "currentCommunicationPoint = {t} does not match the instance time {} (relative tolerance 1e-9)",
                self.time
            )));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + TIME_TOLERANCE * stop.abs().max(h) {
                return Err(arg(format!(
                    "step to {} goes past stopTime = {stop}",
                    t + h
                )));
            }
        }
        let input = AccelerationInput {
            a0: self.values.real(Vr::A0),
            slope: self.a0_slope,
        };
        self.a0_slope = 0.0;
        if h >= TIME_TOLERANCE * dt {
            let sim = self.sim.as_mut().ok_or(ModelError::NoSimulation {
                function: "fmi2DoStep",
            })?;
            sim.step(h, &[input])?;
        }
        self.time = t + h;
        self.last_successful_time = self.time;
        if self.log.wants(LogCategory::Solver, Level::Ok) {
            if let Some(c) = self.sim.as_ref().map(|s| s.counters()) {
                let time = self.time;
                self.note(LogCategory::Solver, Level::Ok, || {
                    format!(
                        "t = {time} s: {} substeps, {} numeric factorizations so far",
                        c.steps, c.numeric_factorizations
                    )
                });
            }
        }
        Ok(())
    }

    /// `fmi2GetFMUstate`: a snapshot of everything needed to continue from here.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            phase: self.phase,
            values: self.values.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            last_successful_time: self.last_successful_time,
            a0_slope: self.a0_slope,
            physics: self.sim.as_ref().map(|s| s.state().clone()),
        }
    }

    /// `fmi2GetFMUstate` into an existing snapshot: the same as [`Instance::snapshot`], reusing
    /// the snapshot's buffers.
    pub fn snapshot_into(&self, out: &mut Snapshot) {
        out.phase = self.phase;
        out.values.clone_from(&self.values);
        out.time = self.time;
        out.start_time = self.start_time;
        out.stop_time = self.stop_time;
        out.last_successful_time = self.last_successful_time;
        out.a0_slope = self.a0_slope;
        match (out.physics.as_mut(), self.sim.as_ref()) {
            (Some(state), Some(sim)) => state.clone_from(sim.state()),
            (_, sim) => out.physics = sim.map(|s| s.state().clone()),
        }
    }

    /// `fmi2SetFMUstate`: continues from a snapshot, rebuilding the simulation first when the
    /// snapshot's parameters differ from those the current one was built from.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), ModelError> {
        match &snap.physics {
            Some(state) => {
                let reuse = matches!(&self.sim_values, Some(v) if v.same_parameters(&snap.values));
                match self.sim.as_mut() {
                    // Simulation::restore checks everything before it changes anything.
                    Some(sim) if reuse => sim.restore(state)?,
                    _ => {
                        // Built and restored aside: a snapshot that fails to restore leaves
                        // the instance's simulation and its parameters as they were.
                        let config = build_config(&snap.values, self.resources.as_deref())?;
                        let mut sim = Simulation::new(config)?;
                        sim.restore(state)?;
                        self.sim = Some(sim);
                        self.sim_values = Some(snap.values.clone());
                    }
                }
            }
            None => {
                self.sim = None;
                self.sim_values = None;
            }
        }
        self.phase = snap.phase;
        self.values = snap.values.clone();
        self.time = snap.time;
        self.start_time = snap.start_time;
        self.stop_time = snap.stop_time;
        self.last_successful_time = snap.last_successful_time;
        self.a0_slope = snap.a0_slope;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn _instances_are_send() {
        fn send<T: Send>() {}
        send::<Instance>();
    }

    fn ready() -> Instance {
        let mut i = Instance::new("t", None, false);
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i
    }

    #[test]
    fn step_checks_communication_point() {
        let mut i = ready();
        i.do_step(0.0, 0.01).unwrap();
        assert!(i.do_step(0.0, 0.01).is_err());
        i.do_step(0.01 * (1.0 + 1e-12), 0.01).unwrap();
        for h in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
            assert!(i.do_step(i.time(), h).is_err(), "h = {h}");
        }
    }

    #[test]
    fn tiny_step_only_advances_time() {
        let mut i = ready();
        let before = i.simulation().unwrap().state().clone();
        i.do_step(0.0, 1e-14).unwrap();
        assert_eq!(i.time(), 1e-14);
        assert_eq!(i.simulation().unwrap().state(), &before);
    }

    #[test]
    fn parameters_fixed_after_initialization() {
        let mut i = ready();
        let err = i
            .set_real(Vr::VehicleM1 as u32, 2.0)
            .unwrap_err()
            .to_string();
        assert!(err.contains("vehicle.m1"), "{err}");
        i.set_real(Vr::A0 as u32, -2.0).unwrap();
        assert!(i.set_real(Vr::A0 as u32, f64::NAN).is_err());
        assert!(i.set_real(Vr::VehicleX as u32, 1.0).is_err());
    }

    #[test]
    fn vehicle_a_feeds_through() {
        let mut i = ready();
        i.set_real(Vr::A0 as u32, 1.5).unwrap();
        assert_eq!(i.get_real(Vr::VehicleA as u32).unwrap(), 1.5);
    }
}
