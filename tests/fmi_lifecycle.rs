//! FMI 2.0 Co-Simulation lifecycle through the exported C functions: instantiation checks,
//! the normal call sequence, the state machine, argument checks, status functions.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use std::ffi::{CStr, CString};
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;

#[test]
fn instantiate_rejects_wrong_guid_name_and_model_exchange() {
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let log = Fmu::try_new("a", &wrong, None, false)
        .err()
        .expect("wrong GUID must give NULL");
    assert!(
        log.iter()
            .any(|r| r.message.contains("GUID mismatch") && r.status == fmi2Status::fmi2Error),
        "{log:?}"
    );

    let log = Fmu::try_new("", &guid(), None, false)
        .err()
        .expect("empty name must give NULL");
    assert!(
        log.iter().any(|r| r.message.contains("instanceName")),
        "{log:?}"
    );

    let l = Log::default();
    let cb = callbacks(&l);
    let (name, g) = (CString::new("me").unwrap(), guid());
    // SAFETY: valid arguments; the log outlives the call.
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2ModelExchange,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(l
        .0
        .lock()
        .unwrap()
        .iter()
        .any(|r| r.message.contains("ModelExchange")));
    // SAFETY: NULL instance name and GUID are checked, not dereferenced.
    let c = unsafe {
        fmi2Instantiate(
            std::ptr::null(),
            fmi2CoSimulation,
            std::ptr::null(),
            std::ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
fn null_callbacks_are_tolerated() {
    let (name, g) = (CString::new("quiet").unwrap(), guid());
    // SAFETY: NULL callbacks are allowed by this FMU: it then logs nothing.
    unsafe {
        let bad = CString::new("{x}").unwrap();
        assert!(fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            bad.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            1
        )
        .is_null());
        let c = fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 0), fmi2Status::fmi2Error); // logged to nobody
        fmi2FreeInstance(c);
    }
}

#[test]
fn version_and_platform() {
    // SAFETY: static strings.
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str(), Ok("2.0"));
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
    }
}

#[test]
fn full_lifecycle_moves_the_vehicle() {
    let f = Fmu::new("life");
    assert_eq!(f.set_real("vehicle.v0", 20.0), fmi2Status::fmi2OK); // before SetupExperiment
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2True, 1e-6, 0.0, fmi2True, 1.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(f.real("vehicle.x"), 0.0); // outputs readable in initialization mode
    assert_eq!(f.real("vehicle.v"), 20.0);
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    let h = 0.01;
    for k in 0..50 {
        f.ok(f.step(k as f64 * h, h));
    }
    let x = f.real("vehicle.x");
    assert!((x - 20.0 * 0.5).abs() < 1e-9, "x = {x}");
    assert_eq!(f.real("vehicle.v"), 20.0);
    assert_eq!(f.real("vehicle.v0"), 20.0);
    let mut t = 0.0;
    f.ok(unsafe { fmi2GetRealStatus(f.c, fmi2LastSuccessfulTime, &mut t) });
    assert!((t - 0.5).abs() < 1e-12);
    let mut terminated = fmi2True;
    f.ok(unsafe { fmi2GetBooleanStatus(f.c, fmi2Terminated, &mut terminated) });
    assert_eq!(terminated, fmi2False);
    assert_eq!(f.step(0.5, 0.6), fmi2Status::fmi2Error, "past stopTime");
    assert!(f.last_error().contains("stopTime"));
}

#[test]
fn braking_changes_speed_and_vehicle_a_feeds_through() {
    let f = Fmu::ready("brake");
    f.ok(f.set_real("a0", -5.0));
    assert_eq!(f.real("vehicle.a"), -5.0);
    for k in 0..10 {
        f.ok(f.step(k as f64 * 0.1, 0.1));
    }
    let v = f.real("vehicle.v");
    assert!((v - 25.0).abs() < 1e-9, "v = {v}");
    let mut d = [0.0; 2];
    let (vrs, orders) = ([vr("vehicle.x"), vr("vehicle.x")], [1, 2]);
    f.ok(unsafe {
        fmi2GetRealOutputDerivatives(f.c, vrs.as_ptr(), 2, orders.as_ptr(), d.as_mut_ptr())
    });
    assert_eq!(d[0], v);
    assert_eq!(d[1], -5.0);
}

#[test]
fn wrong_call_order_is_an_error_and_the_instance_stays_freeable() {
    let f = Fmu::new("order");
    assert_eq!(f.step(0.0, 1e-3), fmi2Status::fmi2Error);
    let e = f.last_error();
    assert!(
        e.contains("fmi2DoStep") && e.contains("instantiated"),
        "{e}"
    );
    // Now in state Error: only reset, restore, reads, status and free.
    assert_eq!(f.set_real("a0", 1.0), fmi2Status::fmi2Error);
    assert!(f.last_error().contains("state error"), "{}", f.last_error());
    f.ok(unsafe { fmi2Reset(f.c) });
    f.ok(unsafe { fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(
        unsafe { fmi2EnterInitializationMode(f.c) },
        fmi2Status::fmi2Error
    );
    // Freed by Drop while in state Error.
}

#[test]
fn bad_parameter_is_named_at_exit_initialization_mode() {
    let f = Fmu::new("param");
    f.ok(f.set_real("vehicle.m1", -1.0));
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    assert_eq!(
        unsafe { fmi2ExitInitializationMode(f.c) },
        fmi2Status::fmi2Error
    );
    let e = f.last_error();
    assert!(
        e.contains("vehicle.m1") && e.contains("-1") && e.contains("allowed"),
        "{e}"
    );

    let g = Fmu::new("param2");
    g.ok(g.set_integer("bridge.nSpans", 0));
    g.ok(unsafe { fmi2EnterInitializationMode(g.c) });
    assert_eq!(
        unsafe { fmi2ExitInitializationMode(g.c) },
        fmi2Status::fmi2Error
    );
    assert!(
        g.last_error().contains("bridge.nSpans = 0"),
        "{}",
        g.last_error()
    );
}

#[test]
fn fixed_parameters_and_outputs_cannot_be_set_after_initialization() {
    let f = Fmu::ready("fixed");
    assert_eq!(f.set_real("vehicle.m3", 1.0), fmi2Status::fmi2Error);
    assert!(f.last_error().contains("vehicle.m3"));
    let g = Fmu::ready("out");
    assert_eq!(g.set_real("vehicle.x", 1.0), fmi2Status::fmi2Error);
    assert!(g.last_error().contains("output"));
}

#[test]
fn non_finite_input_is_rejected_at_set_real() {
    let f = Fmu::ready("nan");
    assert_eq!(f.set_real("a0", f64::NAN), fmi2Status::fmi2Error);
    assert!(f.last_error().contains("a0"), "{}", f.last_error());
}

#[test]
fn communication_point_and_step_size_are_checked() {
    let f = Fmu::ready("cp");
    assert_eq!(f.step(0.5, 1e-3), fmi2Status::fmi2Error);
    assert!(
        f.last_error().contains("currentCommunicationPoint = 0.5"),
        "{}",
        f.last_error()
    );
    for h in [0.0, -1e-3, f64::NAN, 1e30] {
        let g = Fmu::ready("h");
        assert_eq!(g.step(0.0, h), fmi2Status::fmi2Error, "h = {h}");
        assert!(
            g.last_error().contains("communicationStepSize"),
            "{}",
            g.last_error()
        );
    }
    let g = Fmu::ready("tiny");
    g.ok(g.step(0.0, 1e-15));
    g.ok(g.step(1e-15, 1e-3));
}

#[test]
fn invalid_value_reference_is_named() {
    let f = Fmu::ready("vr");
    let mut x = 0.0;
    assert_eq!(
        unsafe { fmi2GetReal(f.c, &BAD_VR, 1, &mut x) },
        fmi2Status::fmi2Error
    );
    assert!(f.last_error().contains("9999"), "{}", f.last_error());
    let g = Fmu::ready("type");
    let mut i = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(g.c, &vr("vehicle.m1"), 1, &mut i) },
        fmi2Status::fmi2Error
    );
    assert!(
        g.last_error().contains("vehicle.m1 is of type Real"),
        "{}",
        g.last_error()
    );
}

#[test]
fn null_arrays_with_zero_count_are_valid() {
    let f = Fmu::ready("null");
    use std::ptr::{null as n, null_mut as m};
    // SAFETY: count 0 with NULL pointers is valid FMI.
    unsafe {
        f.ok(fmi2GetReal(f.c, n(), 0, m()));
        f.ok(fmi2SetReal(f.c, n(), 0, n()));
        f.ok(fmi2GetInteger(f.c, n(), 0, m()));
        f.ok(fmi2GetBoolean(f.c, n(), 0, m()));
        f.ok(fmi2GetString(f.c, n(), 0, m()));
        f.ok(fmi2SetString(f.c, n(), 0, n()));
        f.ok(fmi2SetRealInputDerivatives(f.c, n(), 0, n(), n()));
        f.ok(fmi2GetRealOutputDerivatives(f.c, n(), 0, n(), m()));
        f.ok(fmi2SetDebugLogging(f.c, fmi2False, 0, n()));
        // NULL with a non-zero count is an error, not a crash.
        assert_eq!(fmi2GetReal(f.c, n(), 1, m()), fmi2Status::fmi2Error);
    }
    assert!(f.last_error().contains("NULL"), "{}", f.last_error());
}

#[test]
fn strings_booleans_integers_round_trip() {
    let f = Fmu::new("types");
    let file = CString::new("road.csv").unwrap();
    let p = file.as_ptr();
    let mut out: fmi2String = std::ptr::null();
    let (mut b, mut i) = (fmi2True, 0);
    // SAFETY: one-element arrays; the returned string is read before the next call.
    unsafe {
        f.ok(fmi2SetString(f.c, &vr("road.profileFile"), 1, &p));
        f.ok(fmi2SetBoolean(
            f.c,
            &vr("contact.continuous"),
            1,
            &fmi2False,
        ));
        f.ok(fmi2SetInteger(f.c, &vr("road.seed"), 1, &7));
        f.ok(fmi2EnterInitializationMode(f.c));
        f.ok(fmi2GetString(f.c, &vr("road.profileFile"), 1, &mut out));
        assert_eq!(CStr::from_ptr(out).to_str(), Ok("road.csv"));
        f.ok(fmi2GetBoolean(f.c, &vr("contact.continuous"), 1, &mut b));
        f.ok(fmi2GetInteger(f.c, &vr("road.seed"), 1, &mut i));
    }
    assert_eq!((b, i), (fmi2False, 7));
}

#[test]
fn road_profile_file_is_read_from_the_resources_uri() {
    let dir = std::env::temp_dir().join(format!("vb fmi res {}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bump.csv"), "# x, r\n0, 0\n5, 0.01\n10, 0\n").unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    let f = Fmu::try_new("res", &guid(), Some(&uri), false).unwrap_or_else(|l| panic!("{l:?}"));
    let name = CString::new("bump.csv").unwrap();
    let p = name.as_ptr();
    f.ok(unsafe { fmi2SetString(f.c, &vr("road.profileFile"), 1, &p) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(unsafe { fmi2ExitInitializationMode(f.c) });
    let g = Fmu::try_new("res2", &guid(), Some(&uri), false).unwrap_or_else(|l| panic!("{l:?}"));
    let name = CString::new("missing.csv").unwrap();
    let p = name.as_ptr();
    g.ok(unsafe { fmi2SetString(g.c, &vr("road.profileFile"), 1, &p) });
    g.ok(unsafe { fmi2EnterInitializationMode(g.c) });
    assert_eq!(
        unsafe { fmi2ExitInitializationMode(g.c) },
        fmi2Status::fmi2Error
    );
    assert!(g.last_error().contains("missing.csv"), "{}", g.last_error());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn input_derivative_applies_to_one_step_only() {
    let ramp = Fmu::ready("ramp");
    let held = Fmu::ready("held");
    // SAFETY: one-element arrays.
    ramp.ok(unsafe { fmi2SetRealInputDerivatives(ramp.c, &vr("a0"), 1, &1, &2.0) });
    ramp.ok(ramp.step(0.0, 0.1));
    held.ok(held.step(0.0, 0.1));
    let (v_ramp, v_held) = (ramp.real("vehicle.v"), held.real("vehicle.v"));
    assert!(v_ramp > v_held, "{v_ramp} vs {v_held}");
    // The slope is reset after the step: the second step leaves the speed unchanged.
    ramp.ok(ramp.step(0.1, 0.1));
    assert_eq!(ramp.real("vehicle.v"), v_ramp);
    // Order 2 and inputs other than a0 are refused.
    assert_eq!(
        unsafe { fmi2SetRealInputDerivatives(held.c, &vr("a0"), 1, &2, &1.0) },
        fmi2Status::fmi2Error
    );
}

#[test]
fn output_derivatives_only_for_displacements() {
    let f = Fmu::ready("der");
    let mut d = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealOutputDerivatives(f.c, &vr("contact.R1"), 1, &1, &mut d) },
        fmi2Status::fmi2Error
    );
    assert!(f.last_error().contains("contact.R1"));
    let g = Fmu::ready("der3");
    assert_eq!(
        unsafe { fmi2GetRealOutputDerivatives(g.c, &vr("sensor[1].w"), 1, &3, &mut d) },
        fmi2Status::fmi2Error
    );
    assert!(g.last_error().contains("order 3"));
}

#[test]
fn status_and_unsupported_functions_report_errors() {
    let f = Fmu::ready("status");
    let mut s = fmi2Status::fmi2OK;
    assert_eq!(
        unsafe { fmi2GetStatus(f.c, fmi2DoStepStatus, &mut s) },
        fmi2Status::fmi2Error
    );
    assert!(
        f.last_error().contains("asynchronous"),
        "{}",
        f.last_error()
    );
    let g = Fmu::ready("dd");
    let n = std::ptr::null();
    assert_eq!(
        unsafe {
            fmi2GetDirectionalDerivative(g.c, n, 0, n, 0, std::ptr::null(), std::ptr::null_mut())
        },
        fmi2Status::fmi2Error
    );
    assert!(
        g.last_error().contains("providesDirectionalDerivative"),
        "{}",
        g.last_error()
    );
    let h = Fmu::ready("cancel");
    assert_eq!(unsafe { fmi2CancelStep(h.c) }, fmi2Status::fmi2Error);
    assert!(!h.last_error().is_empty());
}

#[test]
fn debug_logging_categories() {
    let f = Fmu::ready("log");
    assert!(f.records().is_empty(), "logging is off: {:?}", f.records());
    let cat = CString::new("logFmiCalls").unwrap();
    let p = cat.as_ptr();
    f.ok(unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, &p) });
    f.ok(f.step(0.0, 0.25));
    let calls: Vec<_> = f
        .records()
        .into_iter()
        .filter(|r| r.category == "logFmiCalls")
        .collect();
    assert!(
        calls.iter().any(|r| r
            .message
            .contains("fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.25")),
        "{calls:?}"
    );
    assert!(calls.iter().all(|r| r.instance == "log"));
    let bad = CString::new("logNothing").unwrap();
    let p = bad.as_ptr();
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, fmi2True, 1, &p) },
        fmi2Status::fmi2Error
    );
    assert!(f.last_error().contains("logNothing"));
}

#[test]
fn instances_are_independent() {
    let a = Fmu::ready("a");
    let b = Fmu::ready("b");
    a.ok(a.set_real("a0", 3.0));
    a.ok(a.step(0.0, 0.5));
    b.ok(b.step(0.0, 0.5));
    assert_ne!(a.real("vehicle.v"), b.real("vehicle.v"));
    assert_eq!(b.real("vehicle.v"), 30.0);
}
