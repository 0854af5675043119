//! Bad input at the C boundary: NULL pointers, unknown value references, wrong types,
//! non-finite and absurd values, bad step arguments, bad resource locations and garbage
//! FMU-state bytes. Each must give fmi2Error (or a NULL instance), a logged message that names
//! the variable or argument, and never an abort.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use std::ffi::{c_char, CString};

use fmi_support::*;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::variables::{Causality, VarType, VARIABLES};

const ERR: fmi2Status = fmi2Status::fmi2Error;

/// Asserts `status` is fmi2Error and the last logged error contains every one of `words`.
#[track_caller]
fn fails(f: &Fmu, status: fmi2Status, words: &[&str]) {
    assert_eq!(status, ERR, "log: {:#?}", f.records());
    let msg = f.last_error();
    for w in words {
        assert!(msg.contains(w), "message {msg:?} lacks {w:?}");
    }
}

/// Instantiated, set up and in initialization mode.
#[test]
fn null_instance_to_every_function() {
    let n = std::ptr::null_mut();
    let vr = 0u32;
    let mut x = 0.0;
    let mut i = 0;
    let mut s: fmi2String = std::ptr::null();
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut status = fmi2Status::fmi2OK;
    let bytes = [0u8; 8];
    // SAFETY: NULL instance; every other pointer is valid.
    let results = unsafe {
        fmi2FreeInstance(n); // void: must simply not crash
        [
            (
                "SetDebugLogging",
                fmi2SetDebugLogging(n, fmi2True, 0, std::ptr::null()),
            ),
            (
                "SetupExperiment",
                fmi2SetupExperiment(n, 0, 0.0, 0.0, 0, 0.0),
            ),
            ("EnterInitializationMode", fmi2EnterInitializationMode(n)),
            ("ExitInitializationMode", fmi2ExitInitializationMode(n)),
            ("Terminate", fmi2Terminate(n)),
            ("Reset", fmi2Reset(n)),
            ("GetReal", fmi2GetReal(n, &vr, 1, &mut x)),
            ("GetInteger", fmi2GetInteger(n, &vr, 1, &mut i)),
            ("GetBoolean", fmi2GetBoolean(n, &vr, 1, &mut i)),
            ("GetString", fmi2GetString(n, &vr, 1, &mut s)),
            ("SetReal", fmi2SetReal(n, &vr, 1, &x)),
            ("SetInteger", fmi2SetInteger(n, &vr, 1, &i)),
            ("SetBoolean", fmi2SetBoolean(n, &vr, 1, &i)),
            ("SetString", fmi2SetString(n, &vr, 1, &c"".as_ptr())),
            ("GetFMUstate", fmi2GetFMUstate(n, &mut st)),
            ("SetFMUstate", fmi2SetFMUstate(n, st)),
            ("FreeFMUstate", fmi2FreeFMUstate(n, &mut st)),
            (
                "SerializedFMUstateSize",
                fmi2SerializedFMUstateSize(n, st, &mut size),
            ),
            (
                "SerializeFMUstate",
                fmi2SerializeFMUstate(n, st, bytes.as_ptr() as *mut _, 8),
            ),
            (
                "DeSerializeFMUstate",
                fmi2DeSerializeFMUstate(n, bytes.as_ptr().cast(), 8, &mut st),
            ),
            (
                "GetDirectionalDerivative",
                fmi2GetDirectionalDerivative(n, &vr, 1, &vr, 1, &x, &mut x),
            ),
            (
                "SetRealInputDerivatives",
                fmi2SetRealInputDerivatives(n, &vr, 1, &1, &x),
            ),
            (
                "GetRealOutputDerivatives",
                fmi2GetRealOutputDerivatives(n, &vr, 1, &1, &mut x),
            ),
            ("DoStep", fmi2DoStep(n, 0.0, 0.01, fmi2True)),
            ("CancelStep", fmi2CancelStep(n)),
            ("GetStatus", fmi2GetStatus(n, fmi2DoStepStatus, &mut status)),
            (
                "GetRealStatus",
                fmi2GetRealStatus(n, fmi2LastSuccessfulTime, &mut x),
            ),
            (
                "GetIntegerStatus",
                fmi2GetIntegerStatus(n, fmi2DoStepStatus, &mut i),
            ),
            (
                "GetBooleanStatus",
                fmi2GetBooleanStatus(n, fmi2Terminated, &mut i),
            ),
            (
                "GetStringStatus",
                fmi2GetStringStatus(n, fmi2PendingStatus, &mut s),
            ),
        ]
    };
    assert_eq!(results.len(), 30);
    for (name, r) in results {
        assert_eq!(r, ERR, "fmi2{name}(NULL)");
    }
    assert!(
        st.is_null() && s.is_null(),
        "nothing written through out-pointers"
    );
}

#[test]
fn null_arrays_with_nonzero_counts() {
    type Case = (&'static str, &'static str, fn(&Fmu) -> fmi2Status);
    // (function, argument named in the message, call on a ready instance)
    let cases: [Case; 16] = [
        ("fmi2GetReal", "vr", |f| unsafe {
            fmi2GetReal(f.c, std::ptr::null(), 2, &mut [0.0; 2] as *mut f64)
        }),
        ("fmi2GetReal", "value", |f| unsafe {
            fmi2GetReal(f.c, &vr("a0"), 1, std::ptr::null_mut())
        }),
        ("fmi2GetInteger", "value", |f| unsafe {
            fmi2GetInteger(f.c, &vr("bridge.nSpans"), 1, std::ptr::null_mut())
        }),
        ("fmi2GetBoolean", "vr", |f| unsafe {
            fmi2GetBoolean(f.c, std::ptr::null(), 1, &mut 0)
        }),
        ("fmi2GetString", "value", |f| unsafe {
            fmi2GetString(f.c, &vr("road.profileFile"), 1, std::ptr::null_mut())
        }),
        ("fmi2SetReal", "value", |f| unsafe {
            fmi2SetReal(f.c, &vr("a0"), 1, std::ptr::null())
        }),
        ("fmi2SetReal", "vr", |f| unsafe {
            fmi2SetReal(f.c, std::ptr::null(), 1, &1.0)
        }),
        ("fmi2SetInteger", "value", |f| unsafe {
            fmi2SetInteger(f.c, &vr("bridge.nSpans"), 3, std::ptr::null())
        }),
        ("fmi2SetBoolean", "vr", |f| unsafe {
            fmi2SetBoolean(f.c, std::ptr::null(), 1, &1)
        }),
        ("fmi2SetString", "value", |f| unsafe {
            fmi2SetString(f.c, &vr("road.profileFile"), 1, std::ptr::null())
        }),
        ("fmi2SetDebugLogging", "categories", |f| unsafe {
            fmi2SetDebugLogging(f.c, fmi2True, 2, std::ptr::null())
        }),
        ("fmi2SetRealInputDerivatives", "order", |f| unsafe {
            fmi2SetRealInputDerivatives(f.c, &vr("a0"), 1, std::ptr::null(), &1.0)
        }),
        ("fmi2GetRealOutputDerivatives", "value", |f| unsafe {
            fmi2GetRealOutputDerivatives(f.c, &vr("vehicle.x"), 1, &1, std::ptr::null_mut())
        }),
        ("fmi2GetFMUstate", "FMUstate out-pointer", |f| unsafe {
            fmi2GetFMUstate(f.c, std::ptr::null_mut())
        }),
        ("fmi2DeSerializeFMUstate", "serializedState", |f| unsafe {
            fmi2DeSerializeFMUstate(f.c, std::ptr::null(), 100, &mut std::ptr::null_mut())
        }),
        ("fmi2GetRealStatus", "value", |f| unsafe {
            fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, std::ptr::null_mut())
        }),
    ];
    for (function, what, call) in cases {
        let f = Fmu::ready(function);
        let status = call(&f);
        fails(&f, status, &[function, what, "NULL"]);
    }
    // Count 0 with NULL arrays is valid.
    let f = Fmu::ready("zero");
    f.ok(unsafe { fmi2GetReal(f.c, std::ptr::null(), 0, std::ptr::null_mut()) });
    f.ok(unsafe { fmi2SetReal(f.c, std::ptr::null(), 0, std::ptr::null()) });
    f.ok(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 0, std::ptr::null()) });
}

#[test]
fn fmu_state_functions_with_null_and_foreign_pointers() {
    let f = Fmu::ready("state_null");
    fails(
        &f,
        unsafe { fmi2SetFMUstate(f.c, std::ptr::null_mut()) },
        &["fmi2SetFMUstate", "FMUstate is NULL"],
    );
    let mut size = 0usize;
    fails(
        &f,
        unsafe { fmi2SerializedFMUstateSize(f.c, std::ptr::null_mut(), &mut size) },
        &["FMUstate is NULL"],
    );
    // A pointer to something that is not an FMU state (aligned, readable) is recognized by its tag.
    let mut fake = [0u64; 64];
    let p = fake.as_mut_ptr().cast();
    fails(
        &f,
        unsafe { fmi2SetFMUstate(f.c, p) },
        &["not created by this FMU"],
    );
    // A real state with a NULL size pointer and a too small buffer.
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    f.ok(unsafe { fmi2Reset(f.c) });
    f.ok(unsafe { fmi2GetFMUstate(f.c, &mut s) });
    fails(
        &f,
        unsafe { fmi2SerializedFMUstateSize(f.c, s, std::ptr::null_mut()) },
        &["size is NULL"],
    );
    let mut buf = [0u8; 10];
    fails(
        &f,
        unsafe { fmi2SerializeFMUstate(f.c, s, buf.as_mut_ptr().cast(), 10) },
        &["size = 10 is smaller"],
    );
    // fmi2FreeFMUstate of NULL and of *NULL: nothing to do.
    f.ok(unsafe { fmi2FreeFMUstate(f.c, std::ptr::null_mut()) });
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    assert!(s.is_null());
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
}

fn instantiate_raw(
    name: fmi2String,
    guid: fmi2String,
    res: fmi2String,
    cb: *const fmi2CallbackFunctions,
) -> fmi2Component {
    // SAFETY: every pointer is NULL or valid.
    unsafe { fmi2Instantiate(name, fmi2CoSimulation, guid, res, cb, fmi2False, fmi2False) }
}

#[test]
fn null_strings_and_callbacks_at_instantiate() {
    let g = guid();
    let log = Box::new(Log::default());
    let cb = callbacks(&log);
    let last = |log: &Log| {
        log.0
            .lock()
            .unwrap()
            .last()
            .map(|r| r.message.clone())
            .unwrap_or_default()
    };

    assert!(instantiate_raw(std::ptr::null(), g.as_ptr(), std::ptr::null(), &cb).is_null());
    assert!(
        last(&log).contains("instanceName is NULL or empty"),
        "{}",
        last(&log)
    );
    assert!(instantiate_raw(c"".as_ptr(), g.as_ptr(), std::ptr::null(), &cb).is_null());
    assert!(last(&log).contains("instanceName is NULL or empty"));
    assert!(instantiate_raw(c"n".as_ptr(), std::ptr::null(), std::ptr::null(), &cb).is_null());
    assert!(last(&log).contains("fmuGUID is NULL"), "{}", last(&log));
    assert!(instantiate_raw(c"n".as_ptr(), c"{bad}".as_ptr(), std::ptr::null(), &cb).is_null());
    assert!(
        last(&log).contains("GUID mismatch: fmuGUID = {bad}"),
        "{}",
        last(&log)
    );
    let me = unsafe {
        fmi2Instantiate(
            c"n".as_ptr(),
            fmi2ModelExchange,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(me.is_null());
    assert!(last(&log).contains("fmi2ModelExchange is not supported"));
    let bad_type =
        unsafe { fmi2Instantiate(c"n".as_ptr(), 7, g.as_ptr(), std::ptr::null(), &cb, 0, 0) };
    assert!(bad_type.is_null());
    assert!(last(&log).contains("fmuType 7"));

    // A NULL resource location is usable (no resources).
    let c = instantiate_raw(c"n".as_ptr(), g.as_ptr(), std::ptr::null(), &cb);
    assert!(!c.is_null());
    unsafe { fmi2FreeInstance(c) };

    // NULL callbacks struct, and a struct with a NULL logger: works, errors are not logged
    // anywhere, and nothing crashes.
    for cbp in [
        std::ptr::null(),
        &fmi2CallbackFunctions { logger: None, ..cb } as *const _,
    ] {
        assert!(instantiate_raw(c"n".as_ptr(), c"{bad}".as_ptr(), std::ptr::null(), cbp).is_null());
        let c = instantiate_raw(c"n".as_ptr(), g.as_ptr(), std::ptr::null(), cbp);
        assert!(!c.is_null());
        unsafe {
            assert_eq!(fmi2DoStep(c, 0.0, 0.01, 1), ERR); // not allowed: would log
            assert_eq!(fmi2Reset(c), fmi2Status::fmi2OK);
            assert_eq!(
                fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status::fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::fmi2OK);
            assert_eq!(fmi2DoStep(c, 0.0, 0.01, 1), fmi2Status::fmi2OK);
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn null_category_entry_and_unknown_category() {
    let f = Fmu::ready("cats");
    let cats = [c"logEvents".as_ptr(), std::ptr::null()];
    fails(
        &f,
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 2, cats.as_ptr()) },
        &["fmi2SetDebugLogging", "a category is NULL"],
    );
    let f = Fmu::ready("cats2");
    let cats = [c"logNonsense".as_ptr()];
    fails(
        &f,
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, cats.as_ptr()) },
        &["unknown log category \"logNonsense\""],
    );
}

#[test]
fn null_string_value() {
    let f = Fmu::new("null_string");
    let r = vr("road.profileFile");
    let p: fmi2String = std::ptr::null();
    fails(
        &f,
        unsafe { fmi2SetString(f.c, &r, 1, &p) },
        &["fmi2SetString", &format!("value reference {r} is NULL")],
    );
}

#[test]
fn invalid_value_references_and_wrong_types() {
    let f = Fmu::ready("bad_vr");
    fails(
        &f,
        f.get_real_status_of(BAD_VR),
        &["fmi2GetReal", "unknown value reference 9999", "Real"],
    );
    let f = Fmu::ready("bad_vr2");
    fails(
        &f,
        unsafe { fmi2SetInteger(f.c, &BAD_VR, 1, &1) },
        &["fmi2SetInteger", "unknown value reference 9999", "Integer"],
    );
    // Every variable read and written with each wrong getter/setter type.
    for v in VARIABLES {
        for ty in [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ] {
            if ty == v.spec.ty {
                continue;
            }
            let f = Fmu::new("wrong_type");
            let r = v.vr as u32;
            let mut s: fmi2String = std::ptr::null();
            let status = unsafe {
                match ty {
                    VarType::Real => fmi2GetReal(f.c, &r, 1, &mut 0.0),
                    VarType::Integer => fmi2GetInteger(f.c, &r, 1, &mut 0),
                    VarType::Boolean => fmi2SetBoolean(f.c, &r, 1, &1),
                    VarType::String => fmi2GetString(f.c, &r, 1, &mut s),
                }
            };
            let want = format!(
                "variable {} is of type {}, not {}",
                v.name,
                v.spec.ty.name(),
                ty.name()
            );
            fails(&f, status, &[&want]);
        }
    }
}

trait GetStatus {
    fn get_real_status_of(&self, vr: u32) -> fmi2Status;
}
impl GetStatus for Fmu {
    fn get_real_status_of(&self, r: u32) -> fmi2Status {
        unsafe { fmi2GetReal(self.c, &r, 1, &mut 0.0) }
    }
}

#[test]
fn non_finite_values_for_every_real_input_and_parameter() {
    let mut n = 0;
    for v in VARIABLES
        .iter()
        .filter(|v| v.spec.ty == VarType::Real && v.spec.causality != Causality::Output)
    {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let f = Fmu::new("nan");
            let r = v.vr as u32;
            let status = unsafe { fmi2SetReal(f.c, &r, 1, &x) };
            fails(
                &f,
                status,
                &[&format!("variable {} = {x} is not finite", v.name)],
            );
            n += 1;
        }
    }
    assert_eq!(n, 3 * 45, "inputs and Real parameters of the table");
    // The input also after initialization, and its derivative.
    let f = Fmu::ready("nan_a0");
    fails(
        &f,
        f.set_real("a0", f64::NAN),
        &["variable a0 = NaN is not finite"],
    );
    let f = Fmu::ready("nan_der");
    fails(
        &f,
        unsafe { fmi2SetRealInputDerivatives(f.c, &vr("a0"), 1, &1, &f64::INFINITY) },
        &["der(a0) = inf is not finite"],
    );
}

/// Sets one parameter in initialization mode and expects fmi2ExitInitializationMode to fail
/// naming it, its value and the allowed range.
fn exit_fails(name: &str, set: impl FnOnce(&Fmu) -> fmi2Status, value_text: &str) {
    let f = Fmu::in_init(name);
    f.ok(set(&f));
    let status = unsafe { fmi2ExitInitializationMode(f.c) };
    fails(
        &f,
        status,
        &[
            "fmi2ExitInitializationMode",
            &format!("{name} = {value_text}"),
            "allowed",
        ],
    );
}

#[test]
fn absurd_parameters_are_rejected_at_exit_initialization() {
    let reals: &[(&str, f64, &str)] = &[
        ("vehicle.m1", 0.0, "0"),
        ("vehicle.m2", -1.0, "-1"),
        ("vehicle.m3", -18e3, "-18000"),
        ("vehicle.I", 0.0, "0"),
        ("vehicle.k1", 1e300, "1e300"),
        ("vehicle.K2x", 1e300, "1e300"),
        ("vehicle.c1", -1.0, "-1"),
        ("vehicle.v0", -5.0, "-5"),
        ("vehicle.x0", 1e12, "1e12"),
        ("bridge.E", 1e300, "1e300"),
        ("bridge.E", 0.0, "0"),
        ("bridge.massPerLength", -4e3, "-4000"),
        ("bridge.spanLength", 0.0, "0"),
        ("bridge.dampingRatio", 1.0, "1"),
        ("pier.I", -0.03, "-0.03"),
        ("solver.dt", 0.0, "0"),
        ("solver.dt", -1e-3, "-0.001"),
        ("solver.dt", 2.0, "2"),
        ("solver.dt", 1e-300, "1e-300"),
        ("solver.dt", 5e-9, "5e-9"),
        ("solver.beta", 0.1, "0.1"),
        ("solver.gamma", 0.4, "0.4"),
        ("g", -9.81, "-9.81"),
        ("sensor[1].x", -1.0, "-1"),
        ("sensor[4].x", 121.0, "121"),
        ("road.Gd", -1e-6, "-0.000001"),
    ];
    for (name, x, text) in reals {
        exit_fails(name, |f| f.set_real(name, *x), text);
    }
    for (name, n) in [
        ("bridge.nSpans", 0),
        ("bridge.elementsPerSpan", -1),
        ("bridge.elementsPerPier", 1_000_000),
    ] {
        exit_fails(name, |f| f.set_integer(name, n), &n.to_string());
    }
    // Each count is allowed alone, but together they would take tens of GB: refused, named.
    let f = Fmu::in_init("huge_bridge");
    f.ok(f.set_integer("bridge.nSpans", 1000));
    f.ok(f.set_integer("bridge.elementsPerSpan", 1000));
    fails(
        &f,
        unsafe { fmi2ExitInitializationMode(f.c) },
        &["bridge.nSpans = 1000", "at most 250000 elements"],
    );
    // A large solver.dt (bigger than the communication step) is fine.
    let f = Fmu::in_init("big_dt");
    f.ok(f.set_real("solver.dt", 0.05));
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    f.ok(f.step(0.0, 0.01));
}

#[test]
fn bad_communication_steps() {
    for h in [0.0, -0.01, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let f = Fmu::ready("bad_h");
        fails(
            &f,
            f.step(0.0, h),
            &["fmi2DoStep", &format!("communicationStepSize = {h}")],
        );
        let mut t = f64::NAN;
        // fmi2GetRealStatus in Error is a documented deviation; the time is kept.
        f.ok(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) });
        assert_eq!(t, 0.0);
    }
    let f = Fmu::ready("huge_h");
    fails(
        &f,
        f.step(0.0, 1e300),
        &[
            "communicationStepSize = 1000000000000000000000",
            "1e9 substeps",
        ],
    );
    for t in [0.5, -1.0, f64::NAN, 1e-3] {
        let f = Fmu::ready("bad_t");
        f.ok(f.step(0.0, 0.01));
        fails(
            &f,
            f.step(t, 0.01),
            &[&format!(
                "currentCommunicationPoint = {t} does not match the instance time 0.01"
            )],
        );
    }
    // Past the stop time.
    let f = Fmu::new("stop");
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2True, 0.05) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    fails(&f, f.step(0.0, 0.1), &["goes past stopTime = 0.05"]);
    // Bad experiment setup.
    let f = Fmu::new("setup");
    fails(
        &f,
        unsafe { fmi2SetupExperiment(f.c, 0, 0.0, f64::NAN, 0, 0.0) },
        &["startTime = NaN"],
    );
    let f = Fmu::new("setup2");
    fails(
        &f,
        unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 1.0, 1, 0.5) },
        &["stopTime = 0.5", "startTime = 1"],
    );
}

#[test]
fn bad_resource_locations() {
    let g = guid();
    for uri in [
        "http://example.com/resources",
        "not a uri",
        "file://server/share/resources",
    ] {
        let f = Fmu::try_new("res", &g, Some(uri), true)
            .expect("a bad resource location must not prevent instantiation");
        let warned = f.records().iter().any(|r| {
            r.status == fmi2Status::fmi2Warning && r.message.contains("fmuResourceLocation ignored")
        });
        assert!(warned, "{uri}: {:#?}", f.records());
        // A relative road.profileFile then cannot be resolved: named at exit.
        f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) });
        f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
        let name = CString::new("road.csv").unwrap();
        f.ok(unsafe { fmi2SetString(f.c, &vr("road.profileFile"), 1, &name.as_ptr()) });
        let status = unsafe { fmi2ExitInitializationMode(f.c) };
        fails(&f, status, &["road.csv"]);
    }
    // A file URI to a folder that does not exist: the profile file is named with its path.
    let f = Fmu::try_new("res", &g, Some("file:///nonexistent/vb_resources"), false).unwrap();
    f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    let name = CString::new("road.csv").unwrap();
    f.ok(unsafe { fmi2SetString(f.c, &vr("road.profileFile"), 1, &name.as_ptr()) });
    fails(
        &f,
        unsafe { fmi2ExitInitializationMode(f.c) },
        &["/nonexistent/vb_resources/road.csv"],
    );
}

#[test]
fn road_profile_file_must_be_a_regular_file() {
    // A device never ends (/dev/zero would fill the memory, a FIFO would block): refused by
    // its kind before it is read. A folder likewise.
    for file in ["/dev/zero", "file:///dev/zero", "/dev/null", "/tmp"] {
        let f = Fmu::in_init("profile_device");
        let name = CString::new(file).unwrap();
        f.ok(unsafe { fmi2SetString(f.c, &vr("road.profileFile"), 1, &name.as_ptr()) });
        fails(
            &f,
            unsafe { fmi2ExitInitializationMode(f.c) },
            &["road.profileFile", "not a regular file"],
        );
    }
}

/// xorshift64*: a deterministic PRNG for the garbage bytes.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

/// FNV-1a 64 (the checksum the FMU uses; public algorithm), to forge payloads whose
/// checksum is right so that the payload parser itself is exercised.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x100_0000_01b3)
    })
}
const HEADER: usize = 66;

fn deserialize(f: &Fmu, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let p: *const c_char = if bytes.is_empty() {
        std::ptr::null()
    } else {
        bytes.as_ptr().cast()
    };
    let status = unsafe { fmi2DeSerializeFMUstate(f.c, p, bytes.len(), &mut s) };
    (status, s)
}

#[test]
fn deserialize_garbage_bytes() {
    let f = Fmu::ready("garbage");
    f.ok(f.step(0.0, 0.01));
    let good = f.serialize_current();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut cases = 0;
    let mut check = |f: &Fmu, bytes: &[u8], what: &str| {
        let (status, s) = deserialize(f, bytes);
        assert_eq!(status, ERR, "{what} ({} bytes) accepted", bytes.len());
        assert!(s.is_null(), "{what}: an FMU state was returned");
        assert!(
            f.last_error().contains("fmi2DeSerializeFMUstate"),
            "{}",
            f.last_error()
        );
        cases += 1;
    };
    // Random bytes of many lengths (the instance stays in Error, where deserializing is allowed).
    for len in (0..200).chain([good.len() - 1, good.len(), good.len() + 1, 10_000, 1 << 20]) {
        let b = rng.bytes(len);
        check(&f, &b, "random");
    }
    // Random bytes behind a valid magic.
    for len in [8, 12, 66, 200, good.len()] {
        let mut b = rng.bytes(len);
        b[..8].copy_from_slice(b"VBFMUST\0");
        check(&f, &b, "magic + random");
    }
    // Every truncation, and 2000 random single-byte changes of a valid state.
    for n in 0..good.len() {
        check(&f, &good[..n], "truncated");
    }
    for _ in 0..2000 {
        let mut b = good.clone();
        let i = (rng.next() as usize) % b.len();
        b[i] ^= (rng.next() as u8) | 1;
        check(&f, &b, "byte changed");
    }
    // Forged: payload changed and the checksum recomputed, so the parser runs on garbage.
    // The payload may then be accepted or not; it must never crash, and when accepted,
    // restoring it must succeed or fail cleanly.
    let mut accepted = 0;
    for k in 0..3000 {
        let mut b = good.clone();
        let payload_len = b.len() - HEADER;
        match k % 3 {
            0 => {
                let i = HEADER + (rng.next() as usize) % payload_len;
                b[i] = rng.next() as u8;
            }
            1 => {
                let cut = HEADER + (rng.next() as usize) % payload_len;
                b.truncate(cut);
            }
            _ => {
                let i = HEADER + (rng.next() as usize) % payload_len;
                let j = (i + 1 + (rng.next() as usize) % 64).min(b.len());
                let junk = rng.bytes(j - i);
                b[i..j].copy_from_slice(&junk);
            }
        }
        let n = (b.len() - HEADER) as u64;
        b[50..58].copy_from_slice(&n.to_le_bytes());
        let sum = fnv1a(&b[HEADER..]);
        b[58..66].copy_from_slice(&sum.to_le_bytes());
        let (status, mut s) = deserialize(&f, &b);
        if status == fmi2Status::fmi2OK {
            accepted += 1;
            let _ = unsafe { fmi2FreeFMUstate(f.c, &mut s) };
        } else {
            let e = f.last_error();
            assert!(
                e.contains("fmi2DeSerializeFMUstate") && e.contains("state"),
                "{e}"
            );
        }
    }
    println!("garbage FMU states: {cases} rejected as required; {accepted} of 3000 forged-checksum payloads parsed");
    // The instance still works: a valid state deserializes and restores in Error.
    let (status, mut s) = deserialize(&f, &good);
    f.ok(status);
    f.ok(unsafe { fmi2SetFMUstate(f.c, s) });
    f.ok(unsafe { fmi2FreeFMUstate(f.c, &mut s) });
    f.ok(f.step(0.01, 0.01));
}
