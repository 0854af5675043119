//! Fuzz target: random sequences of FMI 2.0 calls, each checked against a model of the
//! standard's state machine (tests/fmi_support/standard.rs: the table of FMI 2.0.4 section
//! 4.2.4 written from the standard, and the FMU's documented deviations).
//!
//! Input format (tests/fuzz_seeds.rs writes the committed seeds in it): one byte per call,
//! `byte % OPS.len()` picks the call; calls that need an argument (an FMU-state slot, an a0
//! value, a step size) take it from the next byte. Every call gets valid arguments except
//! `fmi2DoStep@wrongTime`, so the model can predict each outcome exactly:
//! - not allowed in the current state: fmi2Error, the message "<f> is not allowed in state
//!   <s>", and the instance in Error;
//! - allowed: the standard's outcome (`allowed_outcome`), with fmi2SetFMUstate restoring the
//!   FMI state and time of the slot's snapshot, and fmi2DoStep advancing the model's time.
//!
//! After every call the status, the FMI state read from the instance and the error message are
//! compared with the model; a mismatch panics (a crash for libFuzzer). FMU states are taken
//! into three slots; the instance is freed (leftover states included) at the end.
#![no_main]

#[path = "../../tests/fmi_support/mod.rs"]
mod fmi_support;

use fmi_support::sequence_ops::OPS;
use fmi_support::standard::{
    allowed_outcome, call_with_fixed_arguments, fmu_allows, phase, Allowed,
};
use fmi_support::*;
use libfuzzer_sys::fuzz_target;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::state_machine::state_name;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::Phase;

/// A snapshot the model knows about: the FMU's pointer and what restoring it must give.
#[derive(Clone, Copy)]
struct Slot {
    state: fmi2FMUstate,
    phase: Phase,
    time: f64,
}

/// The model: what the standard says the instance is.
struct Model {
    phase: Phase,
    time: f64,
    slots: [Option<Slot>; 3],
}

impl Model {
    fn new() -> Model {
        Model {
            phase: Phase::Instantiated,
            time: 0.0,
            slots: [None; 3],
        }
    }
}

/// What one call is expected to do.
struct Expect {
    status: fmi2Status,
    phase: Phase,
    message: Option<String>,
}

struct Run<'a> {
    fmu: Fmu,
    model: Model,
    bytes: std::slice::Iter<'a, u8>,
    trace: Vec<String>,
}

impl Run<'_> {
    fn arg(&mut self) -> u8 {
        self.bytes.next().copied().unwrap_or(0)
    }

    fn fail(&self, what: String) -> ! {
        panic!(
            "after {}: {what}\nlog: {:#?}",
            self.trace.join(" -> "),
            self.fmu.records()
        );
    }

    /// Runs the call `op`; returns its status, or None when it was skipped (no snapshot in
    /// the slot), together with the model's expected outcome.
    fn call(&mut self, op: &str) -> Option<(fmi2Status, Expect)> {
        let name = op.split('@').next().expect("non-empty");
        let before = self.model.phase;
        let allowed = fmu_allows(name, before);
        let refused = Expect {
            status: fmi2Status::fmi2Error,
            phase: Phase::Error,
            message: Some(format!(
                "{name} is not allowed in state {}",
                state_name(before)
            )),
        };
        let mut expect = if allowed {
            match allowed_outcome(name, before) {
                Allowed::Ok(next) => Expect {
                    status: fmi2Status::fmi2OK,
                    phase: next.unwrap_or(before),
                    message: None,
                },
                Allowed::Fails(text) => Expect {
                    status: fmi2Status::fmi2Error,
                    phase: Phase::Error,
                    message: Some(text.to_string()),
                },
            }
        } else {
            refused
        };
        let c = self.fmu.c;
        let a0 = vr("a0");
        // SAFETY: every array below has the length passed; FMU states come from this instance.
        let status = unsafe {
            match op {
                "fmi2ExitInitializationMode" | "fmi2Reset" => {
                    if allowed {
                        self.model.time = 0.0;
                    }
                    call_with_fixed_arguments(op, c).expect("a fixed-argument call")
                }
                "fmi2SetReal" => {
                    let value = (f64::from(self.arg()) - 128.0) / 16.0;
                    fmi2SetReal(c, &a0, 1, &value)
                }
                "fmi2GetFMUstate" => {
                    let k = usize::from(self.arg()) % 3;
                    // The standard: a non-NULL *FMUstate is overwritten in place.
                    let mut state = self.model.slots[k].map_or(std::ptr::null_mut(), |s| s.state);
                    let s = fmi2GetFMUstate(c, &mut state);
                    if s == fmi2Status::fmi2OK {
                        let (phase, time) = (self.model.phase, self.model.time);
                        self.model.slots[k] = Some(Slot { state, phase, time });
                    }
                    s
                }
                "fmi2SetFMUstate" => {
                    let slot = self.model.slots[usize::from(self.arg()) % 3]?;
                    if allowed {
                        expect.phase = slot.phase;
                        self.model.time = slot.time;
                    }
                    fmi2SetFMUstate(c, slot.state)
                }
                "fmi2FreeFMUstate" => {
                    let k = usize::from(self.arg()) % 3;
                    let mut state = self.model.slots[k]?.state;
                    let s = fmi2FreeFMUstate(c, &mut state);
                    if s == fmi2Status::fmi2OK {
                        self.model.slots[k] = None;
                    }
                    s
                }
                "fmi2DeSerializeFMUstate" => {
                    // Serialize one slot and deserialize it into another (three calls, all
                    // with the same mask in the standard's table).
                    let (from, to) = (usize::from(self.arg()) % 3, usize::from(self.arg()) % 3);
                    let slot = self.model.slots[from]?;
                    let mut n = 0usize;
                    let s = fmi2SerializedFMUstateSize(c, slot.state, &mut n);
                    if s != fmi2Status::fmi2OK {
                        s
                    } else {
                        let mut buf = vec![0u8; n];
                        let s = fmi2SerializeFMUstate(c, slot.state, buf.as_mut_ptr().cast(), n);
                        if s != fmi2Status::fmi2OK {
                            s
                        } else {
                            let mut fresh = std::ptr::null_mut();
                            let s = fmi2DeSerializeFMUstate(c, buf.as_ptr().cast(), n, &mut fresh);
                            if s == fmi2Status::fmi2OK {
                                if let Some(old) = self.model.slots[to] {
                                    let mut old = old.state;
                                    self.fmu.ok(fmi2FreeFMUstate(c, &mut old));
                                }
                                self.model.slots[to] = Some(Slot {
                                    state: fresh,
                                    ..slot
                                });
                            }
                            s
                        }
                    }
                }
                "fmi2DoStep" => {
                    let h = 1e-3 * f64::from(1 + self.arg() % 4);
                    let t = self.model.time;
                    if allowed {
                        self.model.time = t + h;
                    }
                    fmi2DoStep(c, t, h, fmi2True)
                }
                "fmi2DoStep@wrongTime" => {
                    if allowed {
                        expect.status = fmi2Status::fmi2Error;
                        expect.phase = Phase::Error;
                        expect.message = Some("does not match the instance time".into());
                    }
                    fmi2DoStep(c, self.model.time + 1.0, 1e-3, fmi2True)
                }
                "fmi2FreeInstance" => {
                    // Frees the instance with its leftover FMU states; a new one takes over.
                    self.fmu = Fmu::new("fuzz_sequence");
                    self.model = Model::new();
                    expect = Expect {
                        status: fmi2Status::fmi2OK,
                        phase: Phase::Instantiated,
                        message: None,
                    };
                    fmi2Status::fmi2OK
                }
                other => call_with_fixed_arguments(other, c)
                    .unwrap_or_else(|| unreachable!("no call for {other}")),
            }
        };
        Some((status, expect))
    }
}

fuzz_target!(|data: &[u8]| {
    let mut run = Run {
        fmu: Fmu::new("fuzz_sequence"),
        model: Model::new(),
        bytes: data.iter(),
        trace: Vec::new(),
    };
    while let Some(b) = run.bytes.next() {
        let op = OPS[usize::from(*b) % OPS.len()];
        let errors_before = run.fmu.errors().len();
        let Some((status, expect)) = run.call(op) else {
            continue; // the slot was empty: nothing called
        };
        run.trace
            .push(format!("{op} [{}]", state_name(run.model.phase)));
        if status != expect.status {
            run.fail(format!(
                "{op}: status {status:?}, expected {:?}",
                expect.status
            ));
        }
        let got = phase(&run.fmu);
        if got != expect.phase {
            run.fail(format!("{op}: state {got:?}, expected {:?}", expect.phase));
        }
        let new_errors = run
            .fmu
            .errors()
            .split_off(errors_before.min(run.fmu.errors().len()));
        match &expect.message {
            Some(text) if !new_errors.iter().any(|m| m.contains(text.as_str())) => run.fail(
                format!("{op}: no error containing {text:?} in {new_errors:?}"),
            ),
            None if !new_errors.is_empty() => {
                run.fail(format!("{op}: unexpected errors {new_errors:?}"))
            }
            _ => {}
        }
        run.model.phase = got;
    }
    for slot in run.model.slots.iter().flatten() {
        let mut state = slot.state;
        // SAFETY: a state of this instance, freed once.
        run.fmu
            .ok(unsafe { fmi2FreeFMUstate(run.fmu.c, &mut state) });
    }
});
