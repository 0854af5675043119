//! `solver.bridge = "modal"` through the C API: with every mode kept the FMU's outputs are
//! those of the finite-element bridge; with `solver.modalIntegration = "exact"` they are
//! closer to the converged solution at the same step; its parameters are checked at
//! fmi2ExitInitializationMode with messages that name them; its state serializes and
//! restores like the finite-element one.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{Causality, VARIABLES};

/// Example 2's bridge has 93 free DOFs.
const ALL_MODES: i32 = 93;

/// The FMU in initialization mode with the modal bridge of `modes` modes, stepped by
/// Newmark's rule.
fn modal(name: &str, modes: i32) -> Fmu {
    let f = newmark(name);
    f.ok(f.set_string("solver.bridge", "modal"));
    f.ok(f.set_integer("solver.modes", modes));
    f
}

/// The FMU in initialization mode with Newmark's rule (the paper's scheme) in place of the
/// default "auto".
fn newmark(name: &str) -> Fmu {
    let f = Fmu::in_init(name);
    f.ok(f.set_string("solver.modalIntegration", "newmark"));
    f
}

/// The names of the outputs.
fn output_names() -> Vec<&'static str> {
    VARIABLES
        .iter()
        .filter(|v| v.spec.causality == Causality::Output)
        .map(|v| v.name)
        .collect()
}

/// Every output at every 10 ms over 3 s of braking at 4 m/s².
fn outputs(f: &Fmu) -> Vec<Vec<f64>> {
    f.ok(f.set_real("a0", -4.0));
    let names = output_names();
    (0..300)
        .map(|k| {
            f.ok(f.step(k as f64 * 0.01, 0.01));
            names.iter().map(|n| f.real(n)).collect()
        })
        .collect()
}

#[test]
fn every_mode_kept_gives_the_finite_element_outputs() {
    let fe = newmark("fe");
    fe.ok(fe.exit_init());
    let m = modal("modal_all", ALL_MODES);
    m.ok(m.exit_init());
    let (a, b) = (outputs(&fe), outputs(&m));
    for (c, name) in output_names().into_iter().enumerate() {
        let peak = a.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        let diff = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x[c] - y[c]).abs())
            .fold(0.0, f64::max);
        // A change of coordinates: round-off only, within the bound of the exact solve paths
        // against each other (crates/physics/tests/modal_bridge.rs), 1e-10 of the peak. An
        // acceleration is Newmark's 4/dt² times a difference of displacements, so it carries
        // their rounding times 4/dt² · (displacement peak / acceleration peak): 4e6 · 1e-2
        // m / (1 m/s²) at dt = 1 ms here, a bound of 4e-6 of its peak.
        let acceleration = name.ends_with(".a") || name.ends_with(".a3");
        let bound = if acceleration { 4e-6 } else { 1e-10 };
        assert!(diff <= bound * peak, "{name}: {diff:e} of {peak:e}");
    }
}

/// A parameter value to set.
enum Set {
    Text(&'static str, &'static str),
    Integer(&'static str, i32),
    Real(&'static str, f64),
}

#[test]
fn modal_parameters_are_checked_and_named() {
    use Set::*;
    const MODAL: Set = Text("solver.bridge", "modal");
    let cases: &[(&[Set], &[&str])] = &[
        (
            &[Text("solver.bridge", "Modal")],
            &["solver.bridge = \"Modal\"", "\"fe\" or \"modal\""],
        ),
        (&[MODAL], &["solver.modes = 0", "solver.fMax > 0"]),
        (
            &[MODAL, Integer("solver.modes", 2001)],
            &["solver.modes = 2001", "<= 2000"],
        ),
        (
            &[
                MODAL,
                Integer("solver.modes", 10),
                Real("solver.fMax", 20.0),
            ],
            &["solver.modes = 10", "0 when solver.fMax is set"],
        ),
        (
            &[MODAL, Real("solver.fMax", -1.0)],
            &["solver.fMax = -1", ">= 0 Hz"],
        ),
        (
            &[MODAL, Real("solver.fMax", 0.5)],
            &["solver.fMax = 0.5", "lowest natural frequency"],
        ),
        (
            &[
                MODAL,
                Integer("solver.modes", 10),
                Text("solver.modalIntegration", "Exact"),
            ],
            &[
                "solver.modalIntegration = \"Exact\"",
                "\"auto\", \"newmark\" or \"exact\"",
            ],
        ),
        (
            // 30 spans: 822 DOFs, too many to step in all their modes.
            &[
                Integer("bridge.nSpans", 30),
                Text("solver.modalIntegration", "exact"),
            ],
            &[
                "solver.modalIntegration = \"exact\"",
                "bridge of 822 free DOFs",
            ],
        ),
        (
            // 300 spans: 20,712 DOFs; 2000 modes exceed the eigensolve's work limit.
            &[
                MODAL,
                Integer("bridge.nSpans", 300),
                Integer("bridge.elementsPerSpan", 20),
                Integer("solver.modes", 2000),
            ],
            &["solver.modes = 2000", "work limit"],
        ),
    ];
    for (settings, words) in cases {
        let f = Fmu::in_init("modal_parameters");
        for setting in settings.iter() {
            f.ok(match *setting {
                Text(name, text) => f.set_string(name, text),
                Integer(name, i) => f.set_integer(name, i),
                Real(name, x) => f.set_real(name, x),
            });
        }
        let status = f.exit_init();
        assert_eq!(
            status,
            fmi2Status::fmi2Error,
            "{words:?}: {:#?}",
            f.records()
        );
        let msg = f.last_error();
        for w in words.iter() {
            assert!(msg.contains(w), "message {msg:?} lacks {w:?}");
        }
    }
    // The finite-element bridge ignores the modal parameters.
    let f = Fmu::in_init("fe_ignores");
    f.ok(f.set_integer("solver.modes", 5));
    f.ok(f.exit_init());
}

#[test]
fn modes_up_to_a_frequency() {
    let f = Fmu::in_init("f_max");
    f.ok(f.set_string("solver.bridge", "modal"));
    f.ok(f.set_real("solver.fMax", 30.0));
    f.ok(f.exit_init());
    f.ok(f.set_real("a0", -2.0));
    f.ok(f.step(0.0, 1.0));
    assert!(f.real("sensor[2].w").abs() > 1e-4);
}

#[test]
fn a_modal_state_serializes_and_restores_exactly() {
    let f = modal("modal_state", 24);
    f.ok(f.exit_init());
    f.ok(f.set_real("a0", -3.0));
    f.ok(f.step(0.0, 0.5));
    let bytes = f.serialize_current();
    f.ok(f.step(0.5, 0.5));
    let after = f.output_bits();
    // A new instance (finite-element by its parameters) takes the modal state whole: the
    // parameters come with it and the simulation is rebuilt.
    let g = Fmu::ready("modal_restore");
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    g.ok(unsafe { fmi2DeSerializeFMUstate(g.c, bytes.as_ptr().cast(), bytes.len(), &mut state) });
    g.ok(unsafe { fmi2SetFMUstate(g.c, state) });
    g.ok(g.step(0.5, 0.5));
    assert_eq!(g.output_bits(), after);
    g.ok(unsafe { fmi2FreeFMUstate(g.c, &mut state) });
}

/// Body pitch and deck deflection at every 10 ms over 3 s of braking at 4 m/s², with
/// `solver.dt` = `dt`.
fn pitch_and_deflection(f: &Fmu, dt: f64) -> Vec<[f64; 2]> {
    f.ok(f.set_real("solver.dt", dt));
    f.ok(f.exit_init());
    f.ok(f.set_real("a0", -4.0));
    (0..300)
        .map(|k| {
            f.ok(f.step(k as f64 * 0.01, 0.01));
            [f.real("vehicle.phi"), f.real("sensor[1].w")]
        })
        .collect()
}

/// The largest difference of each channel from `reference`, relative to its peak.
fn relative_errors(run: &[[f64; 2]], reference: &[[f64; 2]]) -> [f64; 2] {
    std::array::from_fn(|c| {
        let peak = reference.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        let diff = run
            .iter()
            .zip(reference)
            .map(|(a, b)| (a[c] - b[c]).abs())
            .fold(0.0, f64::max);
        diff / peak
    })
}

#[test]
fn exact_modal_steps_are_closer_to_the_converged_solution() {
    // The converged solution: the finite-element bridge at 80 steps per millisecond.
    let reference = pitch_and_deflection(&newmark("converged"), 1.25e-5);
    let newmark = modal("modal_newmark", ALL_MODES);
    let newmark = relative_errors(&pitch_and_deflection(&newmark, 1e-3), &reference);
    let exact = modal("modal_exact", ALL_MODES);
    exact.ok(exact.set_string("solver.modalIntegration", "exact"));
    let exact = relative_errors(&pitch_and_deflection(&exact, 1e-3), &reference);
    // The default ("auto"): the finite-element bridge in all its modes, stepped exactly.
    let default = relative_errors(
        &pitch_and_deflection(&Fmu::in_init("default"), 1e-3),
        &reference,
    );
    assert_eq!(
        default, exact,
        "the default steps example 2 in all its modes exactly"
    );
    // The accuracy targets at 1 ms (docs/validation.md, section 5a): pitch within 0.2 %,
    // deck deflection within 0.5 % pointwise.
    assert!(
        exact[0] <= 2e-3 && exact[1] <= 5e-3,
        "exact: {exact:?}, newmark: {newmark:?}"
    );
    assert!(
        exact[0] < newmark[0],
        "exact: {exact:?}, newmark: {newmark:?}"
    );
}
