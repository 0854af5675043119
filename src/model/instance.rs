//! One FMU instance in safe Rust: the variable values, the physics [`Simulation`], the
//! lifecycle [`Phase`] and the time bookkeeping. The methods are the operations an FMI
//! adapter maps its functions onto; every one returns a `Result`. The adapter checks a call
//! against its version's state machine before calling, and moves the instance to
//! [`Phase::Error`] (with [`Instance::fail`]) when a method fails.
//!
//! Choices where the standard leaves room:
//! - Outputs are readable from the start of initialization on. During initialization the
//!   simulation is built (and validated) from the current parameter values on the first read
//!   of an output, and rebuilt when a parameter changed since; the values read are those of
//!   the t = 0 state (vehicle in static equilibrium on rigid ground). Parameters and the
//!   input are readable in every phase the adapter allows reads in.
//! - Ending initialization (re)builds the simulation if a parameter changed since it was
//!   built (or it was never built); parameter errors are reported there.
//! - A step checks its communication point against the instance time within
//!   `1e-9 * max(|t|, h)`; a step of `h < 1e-9 * solver.dt` only advances the time; an input
//!   derivative applies to the next step only.
use super::contact_watch::ContactWatch;
use super::error::ModelError;
use super::fmu_state::Snapshot;
use super::layout::{Binding, Layout, Row};
use super::lifecycle::Phase;
use super::logging::{Level, LogCategory, LogSettings, Message};
use super::outputs::OutputPlan;
use super::params::{build_config_for, simulation_err};
use super::uri::file_uri_to_path;
use super::values::{Value, Values};
use super::variables::{Causality, VarType};
use std::path::PathBuf;
use std::sync::Arc;
use vbi_physics::{AccelerationInput, Simulation};

/// Relative tolerance on the communication point of a step.
pub const TIME_TOLERANCE: f64 = 1e-9;
/// Largest number of `solver.dt` substeps one communication step may ask for.
pub const MAX_SUBSTEPS_PER_STEP: f64 = 1e9;

/// The state of one FMU instance.
pub struct Instance {
    name: String,
    resources: Option<PathBuf>,
    phase: Phase,
    values: Values,
    sim: Option<Simulation>,
    sim_values: Option<Values>,
    /// The variable table of this FMU's build.
    layout: Arc<Layout>,
    /// Per slot, its vehicle's index in the simulation (`None`: empty), with the simulation.
    vehicle_of: Vec<Option<usize>>,
    /// Per vehicle of the simulation, its a0 input of the next step (filled in each step).
    inputs: Vec<AccelerationInput>,
    /// The output rows resolved against `sim` (built with it).
    plan: Option<OutputPlan>,
    /// The check of the contact forces after each step (built with `sim`).
    contact_watch: ContactWatch,
    /// The parameters the last build failed for, with its error: reading outputs again with
    /// the same parameters (a master polling them) returns the error at once instead of
    /// repeating a build that may take seconds (an eigen solve, a road synthesis). Refusals
    /// that came from reading a file are not kept.
    refused: Option<(Values, ModelError)>,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    /// Per slot, the a0 derivative set for the next step (reset to 0 after it).
    a0_slopes: Vec<f64>,
    /// Debug-logging switches, set by the adapter.
    pub log: LogSettings,
    messages: Vec<Message>,
}

impl Instance {
    /// A new instance in phase `Instantiated`. `resource_location` is the `file:` URI of the
    /// FMU's resources folder; an unusable one is reported as a warning: it matters only for
    /// a relative `road.profileFile`.
    pub fn new(name: &str, resource_location: Option<&str>, logging_on: bool) -> Instance {
        Instance::with_layout(
            name,
            resource_location,
            logging_on,
            Arc::new(Layout::default_fmu()),
        )
    }

    /// A new instance of the FMU of `layout` (see [`Instance::new`]).
    pub fn with_layout(
        name: &str,
        resource_location: Option<&str>,
        logging_on: bool,
        layout: Arc<Layout>,
    ) -> Instance {
        let layout_slots = layout.build.slot_count();
        let mut inst = Instance {
            values: Values::for_layout(&layout),
            layout,
            vehicle_of: Vec::new(),
            inputs: Vec::new(),
            name: name.to_string(),
            resources: None,
            phase: Phase::Instantiated,
            sim: None,
            sim_values: None,
            plan: None,
            contact_watch: ContactWatch::default(),
            refused: None,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            a0_slopes: vec![0.0; layout_slots],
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

    /// The variable table of this instance's build.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The resources folder, if `fmuResourceLocation` was a usable file URI.
    pub fn resources(&self) -> Option<&std::path::Path> {
        self.resources.as_deref()
    }

    /// The current lifecycle phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Moves to `Error` (after a failed call) or `Fatal` (after a panic).
    pub fn fail(&mut self, fatal: bool) {
        self.phase = if fatal { Phase::Fatal } else { Phase::Error };
    }

    /// Current communication point (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Last successful communication point (s).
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

    /// Sets the experiment's start time and, if defined, its stop time (s): the instance
    /// time starts at `start`, and no step may go past `stop`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), ModelError> {
        let arg = |reason: String| ModelError::Argument { reason };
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

    /// Enters initialization: parameters can still be set, outputs read their t = 0 values.
    pub fn enter_initialization_mode(&mut self) -> Result<(), ModelError> {
        self.phase = Phase::Initialization;
        self.note(LogCategory::Events, Level::Ok, || {
            "entered initialization mode".into()
        });
        Ok(())
    }

    /// Ends initialization: builds the simulation (validating the parameters) if needed, puts
    /// it at t = start time and enters phase `Stepping`.
    pub fn exit_initialization_mode(&mut self) -> Result<(), ModelError> {
        self.ensure_simulation()?;
        if let Some(sim) = self.sim.as_mut() {
            sim.reset();
            self.contact_watch.restart(sim);
        }
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        self.phase = Phase::Stepping;
        self.note(LogCategory::Events, Level::Ok, || {
            "initialization done, ready to step".into()
        });
        Ok(())
    }

    /// Ends the run: phase `Terminated`, where values can still be read.
    pub fn terminate(&mut self) -> Result<(), ModelError> {
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Back to phase `Instantiated` with the start values (logging settings kept).
    pub fn reset(&mut self) -> Result<(), ModelError> {
        self.values = Values::for_layout(&self.layout);
        self.uninstall();
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.last_successful_time = 0.0;
        self.a0_slopes.fill(0.0);
        self.phase = Phase::Instantiated;
        self.note(LogCategory::Events, Level::Ok, || {
            "reset to the instantiated state".into()
        });
        Ok(())
    }

    /// Takes `sim`, built from `values` with its slots' vehicles `vehicle_of`, with its
    /// output plan and its inputs.
    fn install(&mut self, sim: Simulation, values: Values, vehicle_of: Vec<Option<usize>>) {
        let plan = OutputPlan::with_slots(&self.layout, &sim, &values, &vehicle_of);
        self.inputs = vec![AccelerationInput::held(0.0); sim.config().vehicles.len()];
        self.plan = Some(plan);
        self.contact_watch = ContactWatch::new(&sim, &self.layout, &vehicle_of);
        self.vehicle_of = vehicle_of;
        self.sim = Some(sim);
        self.sim_values = Some(values);
    }

    /// Drops the simulation and its plan.
    fn uninstall(&mut self) {
        self.sim = None;
        self.sim_values = None;
        self.plan = None;
        self.vehicle_of.clear();
        self.inputs.clear();
    }

    fn ensure_simulation(&mut self) -> Result<(), ModelError> {
        let layout = &self.layout;
        let fresh =
            matches!(&self.sim_values, Some(v) if v.same_parameters_in(layout, &self.values));
        if self.sim.is_some() && fresh {
            return Ok(());
        }
        if let Some((values, error)) = &self.refused {
            if values.same_parameters(&self.values) {
                return Err(error.clone());
            }
        }
        let built = build_config_for(&self.layout, &self.values, self.resources.as_deref())
            .and_then(|(config, vehicle_of)| {
                let sim = Simulation::new(config)
                    .map_err(|e| simulation_err(&self.layout, &self.values, &vehicle_of, e))?;
                Ok((sim, vehicle_of))
            });
        let (sim, vehicle_of) = match built {
            Ok(built) => built,
            Err(error) => {
                // A file may be fixed between two reads: a refusal that came from reading
                // one is not remembered.
                if !matches!(error, ModelError::Resource { .. }) {
                    self.refused = Some((self.values.clone(), error.clone()));
                }
                return Err(error);
            }
        };
        let counters = sim.counters();
        self.install(sim, self.values.clone(), vehicle_of);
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

    /// The row of value reference `vr`, checked to be of type `ty`.
    fn lookup(&self, vr: u32, ty: VarType) -> Result<(usize, &Row), ModelError> {
        let layout = &self.layout;
        let row = layout
            .rows
            .get(vr as usize)
            .ok_or(ModelError::UnknownValueReference { vr, ty })?;
        if row.ty != ty {
            return Err(ModelError::WrongType {
                name: row.name.clone(),
                requested: ty,
                actual: row.ty,
            });
        }
        Ok((vr as usize, row))
    }

    /// The value of one Real variable; an output read before the simulation exists builds it
    /// (its t = 0 value for the current parameters).
    pub fn get_real(&mut self, vr: u32) -> Result<f64, ModelError> {
        let (v, row) = self.lookup(vr, VarType::Real)?;
        if row.causality != Causality::Output {
            return Ok(self.values.real_at(v));
        }
        if self.sim.is_none() || self.phase.parameters_settable() {
            // Outputs before initialization ends (also in Error reached before it): their
            // t = 0 values for the current parameters.
            self.ensure_simulation()?;
        }
        let (Some(sim), Some(plan)) = (self.sim.as_ref(), self.plan.as_ref()) else {
            return Err(ModelError::NoSimulation);
        };
        plan.value(v, sim, &self.values)
            .ok_or(ModelError::NoSimulation)
    }

    /// The value of one Integer variable.
    pub fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.lookup(vr, VarType::Integer)
            .map(|(v, _)| self.values.integer_at(v))
    }

    /// The value of one Boolean variable.
    pub fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        self.lookup(vr, VarType::Boolean)
            .map(|(v, _)| self.values.boolean_at(v))
    }

    /// The value of one String variable.
    pub fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        self.lookup(vr, VarType::String)
            .map(|(v, _)| self.values.string_at(v))
    }

    fn settable(&self, row: &Row) -> Result<(), ModelError> {
        let name = row.name.as_str();
        match row.causality {
            Causality::Output => Err(ModelError::NotSettable {
                name: name.to_string(),
                reason: "it is an output",
            }),
            Causality::Parameter if !self.phase.parameters_settable() => {
                Err(ModelError::NotSettable {
                    name: name.to_string(),
                    reason: "fixed parameters can only be set before initialization ends",
                })
            }
            _ => Ok(()),
        }
    }

    fn set(&mut self, vr: u32, ty: VarType, value: Value) -> Result<(), ModelError> {
        let (v, row) = self.lookup(vr, ty)?;
        self.settable(row)?;
        if let Value::Real(x) = value {
            if !x.is_finite() {
                return Err(ModelError::NotFinite {
                    name: row.name.clone(),
                    value: x,
                });
            }
        }
        self.values.set_at(v, value);
        Ok(())
    }

    /// Sets one Real variable (non-finite values are rejected).
    pub fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        self.set(vr, VarType::Real, Value::Real(value))
    }

    /// Sets one Integer variable.
    pub fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.set(vr, VarType::Integer, Value::Integer(value))
    }

    /// Sets one Boolean variable.
    pub fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        self.set(vr, VarType::Boolean, Value::Boolean(value))
    }

    /// Sets one String variable.
    pub fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        self.set(vr, VarType::String, Value::String(value.to_string()))
    }

    /// Sets a derivative of an input: order 1 of `a0` is its slope over the next step (reset
    /// to 0 after it).
    pub fn set_input_derivative(
        &mut self,
        vr: u32,
        order: i32,
        value: f64,
    ) -> Result<(), ModelError> {
        let arg = |reason: String| ModelError::Argument { reason };
        let (_, row) = self.lookup(vr, VarType::Real)?;
        let Binding::SlotA0(slot) = row.binding else {
            return Err(arg(format!("{} is not a Real input", row.name)));
        };
        let name = &row.name;
        if order != 1 {
            return Err(arg(format!("order {order} of {name}: only order 1 is used ({name} is extrapolated linearly over the step)")));
        }
        if !value.is_finite() {
            return Err(ModelError::NotFinite {
                name: format!("der({name})"),
                value,
            });
        }
        self.a0_slopes[slot] = value;
        Ok(())
    }

    /// A time derivative of one output: orders 1 and 2 of the displacement outputs
    /// (vehicle.x, vehicle.v3/phi/v1/v2/u3/u1/u2, sensor[k].w/u).
    /// Before initialization (in Error reached before it) the t = 0 derivatives, as for
    /// [`Instance::get_real`].
    pub fn output_derivative(&mut self, vr: u32, order: i32) -> Result<f64, ModelError> {
        let arg = |reason: String| ModelError::Argument { reason };
        let (v, row) = self.lookup(vr, VarType::Real)?;
        let name = row.name.clone();
        if self.sim.is_none() {
            self.ensure_simulation()?;
        }
        let (Some(sim), Some(plan)) = (self.sim.as_ref(), self.plan.as_ref()) else {
            return Err(ModelError::NoSimulation);
        };
        let kin = plan.kin(v, sim).ok_or_else(|| {
            arg(format!(
                "{name} has no output derivatives (only displacement outputs do)"
            ))
        })?;
        match order {
            1 => Ok(kin.v),
            2 => Ok(kin.a),
            _ => Err(arg(format!(
                "order {order} of {name}: only orders 1 and 2 are provided"
            ))),
        }
    }

    /// Advances the simulation from communication point `t` (which must be the instance
    /// time) by `h` seconds, in substeps of at most `solver.dt`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let arg = |reason: String| ModelError::Argument { reason };
        let dt = self
            .sim
            .as_ref()
            .map(|s| s.config().dt)
            .ok_or(ModelError::NoSimulation)?;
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
        let plan = self.plan.as_ref().ok_or(ModelError::NoSimulation)?;
        for (k, input) in self.inputs.iter_mut().enumerate() {
            *input = AccelerationInput {
                a0: plan.a0_of(k, &self.values),
                slope: 0.0,
            };
        }
        for (slot, vehicle) in self.vehicle_of.iter().enumerate() {
            if let Some(v) = *vehicle {
                self.inputs[v].slope = self.a0_slopes[slot];
            }
        }
        self.a0_slopes.fill(0.0);
        if h >= TIME_TOLERANCE * dt {
            let sim = self.sim.as_mut().ok_or(ModelError::NoSimulation)?;
            sim.step(h, &self.inputs)?;
            for warning in self.contact_watch.check(sim) {
                self.note(LogCategory::StatusWarning, Level::Warning, || warning);
            }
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

    /// A snapshot of everything needed to continue from here (an FMU state).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            phase: self.phase,
            values: self.values.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            last_successful_time: self.last_successful_time,
            a0_slopes: self.a0_slopes.clone(),
            physics: self.sim.as_ref().map(|s| s.state().clone()),
        }
    }

    /// [`Instance::snapshot`] into an existing snapshot, reusing its buffers.
    pub fn snapshot_into(&self, out: &mut Snapshot) {
        out.phase = self.phase;
        out.values.clone_from(&self.values);
        out.time = self.time;
        out.start_time = self.start_time;
        out.stop_time = self.stop_time;
        out.last_successful_time = self.last_successful_time;
        out.a0_slopes.clone_from(&self.a0_slopes);
        match (out.physics.as_mut(), self.sim.as_ref()) {
            (Some(state), Some(sim)) => state.clone_from(sim.state()),
            (_, sim) => out.physics = sim.map(|s| s.state().clone()),
        }
    }

    /// Continues from a snapshot (phase included), rebuilding the simulation first when the
    /// snapshot's parameters differ from those the current one was built from.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), ModelError> {
        // A state taken in the error phase may be that of a diverged step: it is restored as
        // it was taken, for reading (the phase refuses steps); any other must be finite.
        let install = |sim: &mut Simulation, state| match snap.phase {
            Phase::Error => sim.restore_failed(state),
            _ => sim.restore(state),
        };
        match &snap.physics {
            Some(state) => {
                let layout = &self.layout;
                let reuse = matches!(&self.sim_values, Some(v) if v.same_parameters_in(layout, &snap.values));
                match self.sim.as_mut() {
                    // Simulation::restore checks everything before it changes anything.
                    Some(sim) if reuse => {
                        install(sim, state)?;
                        self.contact_watch.restart(sim);
                    }
                    _ => {
                        // Built and restored aside: a snapshot that fails to restore leaves
                        // the instance's simulation and its parameters as they were.
                        let (config, vehicle_of) = build_config_for(
                            &self.layout,
                            &snap.values,
                            self.resources.as_deref(),
                        )?;
                        let mut sim = Simulation::new(config).map_err(|e| {
                            simulation_err(&self.layout, &snap.values, &vehicle_of, e)
                        })?;
                        install(&mut sim, state)?;
                        self.install(sim, snap.values.clone(), vehicle_of);
                    }
                }
            }
            None => self.uninstall(),
        }
        self.phase = snap.phase;
        self.values = snap.values.clone();
        self.time = snap.time;
        self.start_time = snap.start_time;
        self.stop_time = snap.stop_time;
        self.last_successful_time = snap.last_successful_time;
        self.a0_slopes.clone_from(&snap.a0_slopes);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::variables::Vr;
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
    fn a_refused_build_is_not_repeated_for_the_same_parameters() {
        let mut i = Instance::new("t", None, false);
        i.values.set(Vr::BridgeNSpans, Value::Integer(0));
        let first = i.ensure_simulation().unwrap_err();
        assert!(first.to_string().contains("bridge.nSpans"), "{first}");
        // A second read with the same parameters returns the remembered refusal.
        let marker = ModelError::NoSimulation;
        i.refused.as_mut().unwrap().1 = marker.clone();
        assert_eq!(i.ensure_simulation().unwrap_err(), marker);
        // Other parameters are built.
        i.values.set(Vr::BridgeNSpans, Value::Integer(3));
        assert!(i.ensure_simulation().is_ok());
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
