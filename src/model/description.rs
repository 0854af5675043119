//! What the model description says, independent of the FMI version: the model's identity,
//! its default experiment, its capabilities and its model structure, all derived from a
//! layout (the variable table of a build). Each FMI adapter writes them in its version's XML
//! ([`crate::fmi2::model_description`] for FMI 2.0).
//!
//! Model structure: every output is an initial unknown (being `initial="calculated"`), and at
//! initialization it may depend on every parameter. Between communication points the outputs
//! depend on the input `a0` only through the state, except the direct-feedthrough ones
//! (`vehicle.a`, which passes `a0` through, the stop logic being a switch).
use super::layout::{Binding, Layout, Row};
use super::variables::Start;

/// `modelIdentifier` of the Co-Simulation interface (the shared library's name).
pub const MODEL_IDENTIFIER: &str = "VehicleBridge";
/// The model's description text.
pub const MODEL_DESCRIPTION: &str = "Vehicle-bridge interaction with braking and acceleration (Ju & Lin 2007): 2-D frame bridge, two-axle 7-DOF vehicle, moving wheel elements";

/// The model's description in the modelDescription of a build: the default FMU's
/// [`MODEL_DESCRIPTION`], or for a slot build its slots and their kinds.
pub fn model_description_text(layout: &super::layout::Layout) -> String {
    match layout.build.slots {
        None => MODEL_DESCRIPTION.to_string(),
        Some(n) => format!(
            "Vehicle-bridge interaction with braking and acceleration (Ju & Lin 2007): 2-D frame \
             bridge, {n} vehicle slot{} (two-axle, sprung-mass, three-axle, tractor-semitrailer, \
             rail-car vehicles; moving forces and trains from vehicle files), moving wheel \
             elements",
            if n == 1 { "" } else { "s" }
        ),
    }
}
/// Default experiment start time (s).
pub const DEFAULT_START_TIME: f64 = 0.0;
/// Default experiment stop time (s): the paper's example 2, case 1, rear axle off + 0.5 s.
pub const DEFAULT_STOP_TIME: f64 = 5.5;
/// Default communication step size (s).
pub const DEFAULT_STEP_SIZE: f64 = 1e-3;

/// The Co-Simulation capabilities the model has; the adapters declare them under their
/// version's attribute names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capabilities {
    /// Communication steps of any size (split into substeps of at most `solver.dt`).
    pub variable_step_size: bool,
    /// The input `a0` is extrapolated linearly over a step with its derivative.
    pub interpolates_inputs: bool,
    /// Highest order of output derivatives provided (displacement outputs: velocity and
    /// acceleration).
    pub max_output_derivative_order: u32,
    /// Steps run asynchronously (never: a step returns when it is done).
    pub asynchronous_steps: bool,
    /// Only one instance per process (no: instances share nothing).
    pub one_instance_per_process: bool,
    /// The importer's memory callbacks are not needed (the FMU allocates with Rust's
    /// allocator).
    pub needs_no_memory_callbacks: bool,
    /// FMU states can be taken and restored.
    pub get_and_set_state: bool,
    /// FMU states can be serialized.
    pub serialize_state: bool,
    /// Directional derivatives are provided (no).
    pub directional_derivatives: bool,
}

/// This model's capabilities.
pub const CAPABILITIES: Capabilities = Capabilities {
    variable_step_size: true,
    interpolates_inputs: true,
    max_output_derivative_order: 2,
    asynchronous_steps: false,
    one_instance_per_process: false,
    needs_no_memory_callbacks: true,
    get_and_set_state: true,
    serialize_state: true,
    directional_derivatives: false,
};

/// The outputs of `layout` with their value references, in value-reference order.
pub fn outputs(layout: &Layout) -> impl Iterator<Item = (usize, &Row)> {
    super::layout::outputs_of(layout)
}

/// The value references of the inputs an output depends on directly at the same
/// communication point (empty: only through the state): a feedthrough output of a slot's
/// motion depends on that slot's a0.
pub fn direct_dependencies(layout: &Layout, output: &Row) -> Vec<usize> {
    let slot = match output.binding {
        Binding::Motion { slot, .. } if output.feedthrough => slot,
        _ => return Vec::new(),
    };
    layout
        .rows
        .iter()
        .position(|r| r.binding == Binding::SlotA0(slot))
        .into_iter()
        .collect()
}

/// A Real as written in the model description: Rust's shortest round-trip form (`40.0`,
/// `1e-3`, `38500000000.0`), a valid `xs:double`.
pub fn real_text(x: f64) -> String {
    format!("{x:?}")
}

/// A start value as written in the model description; `None` for no start value.
pub fn start_text(start: Start) -> Option<String> {
    match start {
        Start::Real(x) => Some(real_text(x)),
        Start::Integer(i) => Some(i.to_string()),
        Start::Boolean(b) => Some(b.to_string()),
        Start::String(s) => Some(s.to_string()),
        Start::None => None,
    }
}

#[cfg(test)]
mod tests {
    use super::super::build::Build;
    use super::super::layout::{default_layout, shared};
    use super::super::variables::Vr;
    use super::*;

    #[test]
    fn only_vehicle_a_feeds_a0_through() {
        let layout = default_layout();
        let through: Vec<_> = outputs(layout)
            .filter(|(_, r)| direct_dependencies(layout, r) == [Vr::A0 as usize])
            .map(|(_, r)| r.name.as_str())
            .collect();
        assert_eq!(through, ["vehicle.a"]);
        let slots = &shared(Build::with_slots(2, 1, 1)).unwrap();
        let a0 = |k| slots.by_name(&format!("vehicle[{k}].a0")).unwrap().0 as usize;
        let through: Vec<_> = outputs(slots)
            .map(|(_, r)| (r.name.as_str(), direct_dependencies(slots, r)))
            .filter(|(_, d)| !d.is_empty())
            .collect();
        assert_eq!(
            through,
            [("vehicle[1].a", vec![a0(1)]), ("vehicle[2].a", vec![a0(2)])]
        );
    }

    #[test]
    fn reals_round_trip_through_their_text() {
        for x in [0.0, 1e-3, 40.0, 3.85e10, -2.5, 1.0 / 3.0] {
            assert_eq!(real_text(x).parse::<f64>(), Ok(x));
        }
    }
}
