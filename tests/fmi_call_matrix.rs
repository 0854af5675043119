//! The FMI 2.0 Co-Simulation calling-sequence matrix: every exported function that takes an
//! instance, called with valid arguments in every state of the standard's state machine that
//! this FMU can reach, against the status the standard prescribes.
//!
//! Reference: FMI 2.0.4, section 4.2.4 "State Machine of Calling Sequence from Master to
//! Slave" (the table of allowed calls per state), cross-checked with the `MASK_fmi2*` macros
//! of modelica/Reference-FMUs `src/fmi2Functions.c`. The expected table below is written
//! from the standard, NOT from the crate's own masks in `src/fmi2/state_machine.rs`; the FMU's documented
//! deviations (towards leniency) are listed separately in `DEVIATIONS`, each with its reason.
//!
//! States reached: instantiated, initializationMode, stepComplete, terminated, error.
//! Not reachable here: stepInProgress (canRunAsynchronuously = false), stepFailed and
//! stepCanceled (fmi2DoStep never returns fmi2Discard, fmi2CancelStep never succeeds), and
//! fatal (only an internal panic leads there; no input found that panics).
//!
//! For each case: a fresh instance is driven into the state, the function is called, the
//! status is compared with the table (a disallowed call must give fmi2Error and log
//! "<function> is not allowed in state <state>"), the state after the call is compared with
//! the standard's transition, and the instance is freed (fmi2FreeFMUstate of its FMU states,
//! then fmi2FreeInstance).
//!
//! The same expectations (`expected`) are written to tests/c/call_matrix.txt, which the C
//! driver (`fmu_driver matrix`, tests/c/fmu_matrix.c) runs against every shipped binary:
//! linux64 natively, aarch64-linux under qemu-user, win64 under Wine
//! (tests/python/test_cross_binaries.py). `committed_call_matrix_table_is_up_to_date` fails
//! when the committed file differs from what this file renders.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::standard::*;
use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::state_machine::state_name;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::Phase;

/// Per-case resources: an FMU state taken right after instantiation and its bytes.
struct Ctx {
    state: fmi2FMUstate,
    extra: fmi2FMUstate,
    bytes: Vec<u8>,
}

fn drive(f: &Fmu, to: Phase) {
    if to == Phase::Instantiated {
        return;
    }
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    if to == Phase::Initialization {
        return;
    }
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f.ok(f.step(0.0, 0.01));
    match to {
        Phase::Stepping => {}
        Phase::Terminated => f.ok(unsafe { fmi2Terminate(f.c) }),
        Phase::Error => {
            // A wrong communication point: a master error that moves the slave to Error.
            assert_eq!(f.step(5.0, 0.01), fmi2Status::fmi2Error);
        }
        _ => unreachable!(),
    }
    assert_eq!(phase(f), to);
}

/// Calls `name` on `f` with valid arguments; returns the status.
fn call(name: &str, f: &mut Fmu, ctx: &mut Ctx) -> fmi2Status {
    let c = f.c;
    // SAFETY: a live instance; the arrays below have the length passed; FMU states come from
    // this instance.
    unsafe {
        if let Some(status) = call_with_fixed_arguments(name, c) {
            return status;
        }
        match name {
            "fmi2FreeInstance" => {
                fmi2FreeInstance(c);
                f.c = std::ptr::null_mut(); // freed: Drop frees NULL (a no-op)
                fmi2Status::fmi2OK
            }
            "fmi2SetReal" => fmi2SetReal(c, &vr("a0"), 1, &-1.0),
            "fmi2GetFMUstate" => fmi2GetFMUstate(c, &mut ctx.extra),
            "fmi2SetFMUstate" => fmi2SetFMUstate(c, ctx.state),
            "fmi2FreeFMUstate" => fmi2FreeFMUstate(c, &mut ctx.state),
            "fmi2SerializedFMUstateSize" => fmi2SerializedFMUstateSize(c, ctx.state, &mut 0),
            "fmi2SerializeFMUstate" => {
                let mut buf = vec![0u8; ctx.bytes.len()];
                fmi2SerializeFMUstate(c, ctx.state, buf.as_mut_ptr().cast(), buf.len())
            }
            "fmi2DeSerializeFMUstate" => fmi2DeSerializeFMUstate(
                c,
                ctx.bytes.as_ptr().cast(),
                ctx.bytes.len(),
                &mut ctx.extra,
            ),
            "fmi2DoStep" => fmi2DoStep(c, 0.01, 0.01, fmi2True),
            other => panic!("no call for {other}"),
        }
    }
}

/// What one case must give, from the standard's table with the FMU's deviations
/// (`fmu_allows`) and the outcome of an allowed call (`allowed_outcome`). Shared by
/// `run_case` and by the table that the C driver runs on every shipped binary
/// (tests/c/call_matrix.txt), so that both check the same expectations.
struct Expected {
    status: fmi2Status,
    /// The state afterwards (None: fmi2FreeInstance, there is no instance left).
    state: Option<Phase>,
    /// Text that a message logged with fmi2Error must contain (None: no error is logged).
    text: Option<String>,
}

fn expected(name: &str, state: Phase) -> Expected {
    let (status, state, text) = if name == "fmi2FreeInstance" {
        (fmi2Status::fmi2OK, None, None)
    } else if !fmu_allows(name, state) {
        (
            fmi2Status::fmi2Error,
            Some(Phase::Error),
            Some(format!(
                "{name} is not allowed in state {}",
                state_name(state)
            )),
        )
    } else {
        match allowed_outcome(name, state) {
            Allowed::Ok(next) => (fmi2Status::fmi2OK, Some(next.unwrap_or(state)), None),
            Allowed::Fails(text) => (
                fmi2Status::fmi2Error,
                Some(Phase::Error),
                Some(text.to_string()),
            ),
        }
    };
    Expected {
        status,
        state,
        text,
    }
}

/// Runs one case; returns a description of the mismatch, if any.
fn run_case(name: &str, state: Phase) -> Option<String> {
    let mut f = Fmu::new("matrix");
    let mut ctx = Ctx {
        state: std::ptr::null_mut(),
        extra: std::ptr::null_mut(),
        bytes: Vec::new(),
    };
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut ctx.state) });
    let mut n = 0usize;
    f.ok(unsafe { fmi2SerializedFMUstateSize(f.c, ctx.state, &mut n) });
    ctx.bytes = vec![0u8; n];
    f.ok(unsafe { fmi2SerializeFMUstate(f.c, ctx.state, ctx.bytes.as_mut_ptr().cast(), n) });
    drive(&f, state);
    let errors_before = f.errors().len();

    let status = call(name, &mut f, &mut ctx);
    let mut problems = Vec::new();
    let new_errors: Vec<String> = if name == "fmi2FreeInstance" {
        Vec::new()
    } else {
        f.errors()[errors_before..].to_vec()
    };
    let Expected {
        status: want_status,
        state: want_state,
        text: want_text,
    } = expected(name, state);
    if status != want_status {
        problems.push(format!("status {status:?}, expected {want_status:?}"));
    }
    if let Some(text) = &want_text {
        if !new_errors.iter().any(|m| m.contains(text.as_str())) {
            problems.push(format!(
                "no error message containing {text:?}: {new_errors:?}"
            ));
        }
    } else if !new_errors.is_empty() {
        problems.push(format!("unexpected errors {new_errors:?}"));
    }
    if let Some(want) = want_state {
        let got = phase(&f);
        if got != want {
            problems.push(format!("state afterwards {got:?}, expected {want:?}"));
        }
    }
    // Cleanup: FMU states are freeable in every reachable state, then the instance.
    if !f.c.is_null() {
        for s in [&mut ctx.state, &mut ctx.extra] {
            if !s.is_null() {
                let st = unsafe { fmi2FreeFMUstate(f.c, s) };
                if st != fmi2Status::fmi2OK || !s.is_null() {
                    problems.push(format!("fmi2FreeFMUstate afterwards: {st:?}"));
                }
            }
        }
    }
    drop(f); // fmi2FreeInstance
    (!problems.is_empty())
        .then(|| format!("{name} in {}: {}", state_name(state), problems.join("; ")))
}

#[test]
fn every_function_in_every_reachable_state() {
    let mut cases = 0;
    let mut failures = Vec::new();
    for (name, _) in STANDARD {
        for state in STATES {
            cases += 1;
            if let Some(problem) = run_case(name, state) {
                failures.push(problem);
            }
        }
    }
    println!("call matrix: {cases} cases, {} failures", failures.len());
    assert_eq!(cases, 31 * 5);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn deviations_are_the_documented_ones_only() {
    // Every deviation entry must really be a place where the standard says no (otherwise it
    // is not a deviation and the list hides nothing).
    for (name, state, why) in DEVIATIONS {
        assert!(!standard_allows(name, *state), "{name} {state:?}: {why}");
    }
}

// ---- The same matrix on every shipped binary, through the C driver. ----

/// Where the table for `fmu_driver matrix` (tests/c/fmu_driver.c, tests/c/fmu_matrix.c) is
/// committed, and how to rewrite it.
const TABLE_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/c/call_matrix.txt");
const UPDATE_TABLE: &str = "UPDATE_CALL_MATRIX=1 cargo test --release --test fmi_call_matrix \
                            committed_call_matrix_table_is_up_to_date";

/// The variables that `call` and `call_with_fixed_arguments` pass; the C driver reads their
/// value references from the table.
const CALL_VARIABLES: &[&str] = &[
    "a0",
    "vehicle.x",
    "vehicle.v0",
    "bridge.nSpans",
    "contact.continuous",
    "road.profileFile",
];

/// The expectations of `every_function_in_every_reachable_state`, as text for the C driver:
/// one line per case, in the same order, from `expected`.
fn call_matrix_table() -> String {
    let mut t = String::new();
    t.push_str(
        "# The FMI 2.0 Co-Simulation calling-sequence matrix that `fmu_driver matrix` (tests/c/)\n\
         # runs on every shipped binary (tests/python/test_cross_binaries.py): the expectations\n\
         # of tests/fmi_call_matrix.rs, written by it from the standard's table and the FMU's\n\
         # deviations (tests/fmi_support/standard.rs: STANDARD, DEVIATIONS, fmu_allows,\n\
         # allowed_outcome). Do not edit; regenerate with\n",
    );
    t.push_str(&format!("#   {UPDATE_TABLE}\n"));
    t.push_str(
        "#\n\
         # vr NAME VALUE_REFERENCE       a variable that the calls pass\n\
         # FUNCTION STATE ok             the call returns fmi2OK and logs no error\n\
         # FUNCTION STATE error TEXT     the call returns fmi2Error and logs an error containing TEXT\n\
         # (fmi2FreeInstance returns nothing: ok means it was called.)\n",
    );
    for name in CALL_VARIABLES {
        t.push_str(&format!("vr {name} {}\n", vr(name)));
    }
    for (name, _) in STANDARD {
        for state in STATES {
            let e = expected(name, state);
            let status = match e.status {
                fmi2Status::fmi2OK => "ok",
                fmi2Status::fmi2Error => "error",
                other => panic!("{name}: no table word for {other:?}"),
            };
            t.push_str(&format!("{name} {} {status}", state_name(state)));
            if let Some(text) = &e.text {
                assert_eq!(
                    e.status,
                    fmi2Status::fmi2Error,
                    "{name}: text without error"
                );
                t.push_str(&format!(" {text}"));
            }
            t.push('\n');
        }
    }
    t
}

#[test]
fn committed_call_matrix_table_is_up_to_date() {
    let table = call_matrix_table();
    let cases = table
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("vr "))
        .count();
    assert_eq!(cases, STANDARD.len() * STATES.len());
    if std::env::var_os("UPDATE_CALL_MATRIX").is_some() {
        std::fs::write(TABLE_PATH, &table).unwrap();
    }
    let committed = std::fs::read_to_string(TABLE_PATH).unwrap_or_default();
    assert!(
        committed == table,
        "{TABLE_PATH} is stale: run `{UPDATE_TABLE}`"
    );
}

// ---- The known master mistakes, as explicit sequences. ----

#[test]
fn get_after_set_without_do_step() {
    let f = Fmu::ready("get_after_set");
    f.ok(f.step(0.0, 0.01));
    let x = f.real("vehicle.x");
    f.ok(f.set_real("a0", 2.5));
    assert_eq!(f.real("a0"), 2.5);
    assert_eq!(
        f.real("vehicle.a"),
        2.5,
        "vehicle.a is direct feedthrough of a0"
    );
    assert_eq!(
        f.real("vehicle.x"),
        x,
        "the state must not move without fmi2DoStep"
    );
    f.ok(f.step(0.01, 0.01));
    assert!(f.real("vehicle.x") > x);
    assert_eq!(phase(&f), Phase::Stepping);
}

#[test]
fn inputs_set_while_instantiated_are_used() {
    let f = Fmu::new("input_instantiated");
    f.ok(f.set_real("a0", -4.0));
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f.ok(f.step(0.0, 0.1));
    assert!((f.real("vehicle.v") - (30.0 - 0.4)).abs() < 1e-9);
}

#[test]
fn terminate_after_error_is_refused_reset_recovers() {
    let f = Fmu::ready("terminate_after_error");
    assert_eq!(f.step(1.0, 0.01), fmi2Status::fmi2Error);
    assert!(
        f.last_error().contains("does not match"),
        "{}",
        f.last_error()
    );
    assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2Status::fmi2Error);
    assert!(f
        .last_error()
        .contains("fmi2Terminate is not allowed in state error"));
    f.ok(unsafe { fmi2Reset(f.c) });
    assert_eq!(phase(&f), Phase::Instantiated);
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f.ok(f.step(0.0, 0.01));
    f.ok(unsafe { fmi2Terminate(f.c) });
}

#[test]
fn reset_after_error_gives_the_same_run_as_a_fresh_instance() {
    let fresh = Fmu::ready("fresh");
    f_run(&fresh);
    let reference = fresh.output_bits();

    let f = Fmu::ready("reset_after_error");
    f.ok(f.set_real("a0", 3.0));
    f.ok(f.step(0.0, 0.05));
    assert_eq!(f.set_real("vehicle.m1", 5.0), fmi2Status::fmi2Error); // fixed parameter
    assert_eq!(phase(&f), Phase::Error);
    f.ok(unsafe { fmi2Reset(f.c) });
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f_run(&f);
    assert_eq!(
        f.output_bits(),
        reference,
        "reset must restore the start values"
    );
}

fn f_run(f: &Fmu) {
    for k in 0..20 {
        f.ok(f.set_real("a0", -1.0));
        f.ok(f.step(k as f64 * 0.01, 0.01));
    }
}

#[test]
fn free_instance_null_is_harmless() {
    // SAFETY: NULL is a valid argument (nothing to free).
    unsafe { fmi2FreeInstance(std::ptr::null_mut()) };
    let f = Fmu::new("after_null_free");
    assert_eq!(phase(&f), Phase::Instantiated);
}

#[test]
fn calls_after_terminate() {
    let f = Fmu::ready("after_terminate");
    f.ok(f.step(0.0, 0.01));
    f.ok(unsafe { fmi2Terminate(f.c) });
    // Reads and status are fine after fmi2Terminate.
    let x = f.real("vehicle.x");
    let mut t = 0.0;
    f.ok(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) });
    assert_eq!(t, 0.01);
    assert_eq!(f.real("vehicle.x"), x);
    // Stepping again is not (and moves the instance to Error) ...
    assert_eq!(f.step(0.01, 0.01), fmi2Status::fmi2Error);
    assert!(f
        .last_error()
        .contains("fmi2DoStep is not allowed in state terminated"));
    assert_eq!(phase(&f), Phase::Error);
    // ... from which fmi2Reset recovers.
    f.ok(unsafe { fmi2Reset(f.c) });
    assert_eq!(phase(&f), Phase::Instantiated);
    // Terminating twice is refused too.
    let g = Fmu::ready("terminate_twice");
    g.ok(unsafe { fmi2Terminate(g.c) });
    assert_eq!(unsafe { fmi2Terminate(g.c) }, fmi2Status::fmi2Error);
    assert!(g
        .last_error()
        .contains("fmi2Terminate is not allowed in state terminated"));
}

#[test]
fn set_input_after_terminate_is_refused() {
    let f = Fmu::ready("set_after_terminate");
    f.ok(unsafe { fmi2Terminate(f.c) });
    assert_eq!(f.set_real("a0", 1.0), fmi2Status::fmi2Error);
    assert!(f
        .last_error()
        .contains("fmi2SetReal is not allowed in state terminated"));
    assert_eq!(phase(&f), Phase::Error);
}
