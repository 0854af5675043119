//! The FMU's warning about contact forces the penalty contact cannot stand for: silent on the
//! paper's examples on their smooth road (their contact forces stay within 0 .. 3 x static:
//! docs/validation.md), and naming the time, the output and the value on the rough road of the
//! docs' example (`road.Gd = 1e-6`), where the contact force goes tensile.
mod fmi_support;

use fmi_support::{guid, Fmu};
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;

/// Example 2 case 3 (v0 = 40 m/s, braking at 5 m/s2 to 30 m/s) with `gd`, in 1 ms steps over
/// the crossing (4.6 s); the warnings logged.
fn warnings_of_example_2(gd: f64) -> Vec<String> {
    // Warnings reach the logger with logging on (loggingOn = true), as the FMU's others do.
    let f = Fmu::try_new("contact_watch", &guid(), None, true).unwrap();
    // SAFETY: a live instance.
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    f.ok(f.set_real("vehicle.v0", 40.0));
    f.ok(f.set_real("road.Gd", gd));
    f.ok(f.exit_init());
    let h = 1e-3;
    for step in 0..4600 {
        let a0 = if f.real("vehicle.v") > 30.0 {
            -5.0
        } else {
            0.0
        };
        f.ok(f.set_real("a0", a0));
        f.ok(f.step(step as f64 * h, h));
    }
    f.records()
        .into_iter()
        .filter(|r| r.status == fmi2Status::fmi2Warning)
        .map(|r| r.message)
        .collect()
}

#[test]
fn smooth_road_no_warning() {
    let w = warnings_of_example_2(0.0);
    assert!(w.is_empty(), "{w:#?}");
}

#[test]
fn rough_road_tensile_contact_is_warned_once_per_wheel() {
    let w = warnings_of_example_2(1e-6);
    let tensile: Vec<&String> = w
        .iter()
        .filter(|m| m.contains(", tensile (static"))
        .collect();
    assert!(!tensile.is_empty(), "{w:#?}");
    for m in &w {
        assert!(
            m.starts_with("t = ") && m.contains("averaged over the last 2"),
            "{m}"
        );
        assert!(m.contains("contact.R1") || m.contains("contact.R2"), "{m}");
    }
    // Once per wheel and kind of excess: at most 2 wheels x 2 kinds.
    assert!(w.len() <= 4, "{w:#?}");
    eprintln!("{w:#?}");
}
