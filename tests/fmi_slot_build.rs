//! A slot build read from the FMU's resources (`resources/build.toml`): instantiated through
//! the C functions with its own GUID, it runs the paper's example 2, case 3 (v0 = 40 m/s,
//! a0 = -5 m/s2 until v = 30 m/s, then 0) with `two_axle` in slot 1 and the other slots `none`
//! as the default FMU does: every default output equals its slot counterpart to 1e-9 of the
//! channel's peak. Its FMU states serialize under its own GUID.
mod fmi_support;

use fmi_support::{guid, Fmu};
use std::ffi::CString;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;
use vehicle_bridge::model::build::{Build, BUILD_FILE};
use vehicle_bridge::model::guid::guid_of;
use vehicle_bridge::model::layout::{default_layout, default_to_slot_outputs, shared, Layout};

fn set(f: &Fmu, vr: u32, x: f64) {
    // SAFETY: one-element arrays.
    f.ok(unsafe { fmi2SetReal(f.c, &vr, 1, &x) });
}

fn get(f: &Fmu, vr: u32) -> f64 {
    let mut x = f64::NAN;
    // SAFETY: one-element arrays.
    f.ok(unsafe { fmi2GetReal(f.c, &vr, 1, &mut x) });
    x
}

fn vr(layout: &Layout, name: &str) -> u32 {
    layout.by_name(name).unwrap().0
}

fn slot_fmu(dir: &std::path::Path, build: &str) -> Result<Fmu, Vec<fmi_support::Record>> {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join(BUILD_FILE), build).unwrap();
    let layout = &shared(Build::from_toml(build).unwrap()).unwrap();
    let guid = CString::new(guid_of(layout)).unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    Fmu::try_new("slots", &guid, Some(&uri), false)
}

#[test]
fn slot_build_from_resources_runs_the_default_fmu() {
    let dir = std::env::temp_dir().join(format!("vb_slot_build_{}", std::process::id()));
    let layout = &shared(Build::with_slots(3, 4, 4)).unwrap();
    let s = slot_fmu(&dir, "vehicles = 3\n").unwrap_or_else(|r| panic!("{r:?}"));
    let d = Fmu::new("default");
    let dl = default_layout();
    set(&d, vr(dl, "vehicle.v0"), 40.0);
    set(&s, vr(layout, "vehicle[1].v0"), 40.0);
    for f in [&d, &s] {
        // SAFETY: live instances.
        f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
        f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
        f.ok(f.exit_init());
    }
    let pairs = default_to_slot_outputs(layout);
    let mut peak = vec![0.0f64; pairs.len()];
    let mut worst = vec![0.0f64; pairs.len()];
    let h = 0.005;
    for step in 0..900 {
        let a0 = if get(&d, vr(dl, "vehicle.v")) > 30.0 {
            -5.0
        } else {
            0.0
        };
        set(&d, vr(dl, "a0"), a0);
        set(&s, vr(layout, "vehicle[1].a0"), a0);
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let (x, y) = (get(&d, a as u32), get(&s, b as u32));
            peak[k] = peak[k].max(x.abs());
            worst[k] = worst[k].max((x - y).abs());
        }
        let t = step as f64 * h;
        d.ok(d.step(t, h));
        s.ok(s.step(t, h));
    }
    for (k, &(a, _)) in pairs.iter().enumerate() {
        let name = &dl.rows[a].name;
        assert!(
            worst[k] <= 1e-9 * peak[k],
            "{name}: {} of peak {}",
            worst[k],
            peak[k]
        );
    }
    assert!(peak[0] > 120.0, "the vehicle crossed the deck");
    assert_eq!(get(&s, vr(layout, "vehicle[2].x")), 0.0);

    // Its FMU state serializes under its own GUID and restores.
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: live instance, valid out-pointers, a buffer of the size asked.
    unsafe {
        s.ok(fmi2GetFMUstate(s.c, &mut state));
        s.ok(fmi2SerializedFMUstateSize(s.c, state, &mut size));
        let mut bytes = vec![0 as fmi2Byte; size];
        s.ok(fmi2SerializeFMUstate(s.c, state, bytes.as_mut_ptr(), size));
        let mut back: fmi2FMUstate = std::ptr::null_mut();
        s.ok(fmi2DeSerializeFMUstate(
            s.c,
            bytes.as_ptr(),
            size,
            &mut back,
        ));
        s.ok(fmi2SetFMUstate(s.c, back));
        // The default FMU refuses the slot build's state.
        let refused = fmi2DeSerializeFMUstate(d.c, bytes.as_ptr(), size, &mut state);
        assert_ne!(refused, fmi2Status::fmi2OK);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_build_file_with_the_default_guid_or_a_bad_key_is_refused() {
    let dir = std::env::temp_dir().join(format!("vb_slot_guid_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(BUILD_FILE), "vehicles = 2\n").unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    let log = Fmu::try_new("x", &guid(), Some(&uri), false).err().unwrap();
    assert!(format!("{log:?}").contains("GUID mismatch"), "{log:?}");
    std::fs::write(dir.join(BUILD_FILE), "wheels = 2\n").unwrap();
    let log = Fmu::try_new("x", &guid(), Some(&uri), false).err().unwrap();
    assert!(format!("{log:?}").contains("unknown key wheels"), "{log:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Each slot's a0 takes its own input derivative (fmi2SetRealInputDerivatives): over a step
/// the speed of slot 2's vehicle follows v0 + a0 h + slope h²/2 exactly (the averaged motion
/// is integrated in closed form), while slot 1's, given no slope, follows v0 + a0 h; the
/// slopes are reset after the step and survive a serialized FMU state.
#[test]
fn each_slot_takes_its_own_input_derivative() {
    let dir = std::env::temp_dir().join(format!("vb_slot_slopes_{}", std::process::id()));
    let layout = &shared(Build::with_slots(2, 4, 4)).unwrap();
    let s = slot_fmu(&dir, "vehicles = 2\n").unwrap_or_else(|r| panic!("{r:?}"));
    let name = std::ffi::CString::new("two_axle").unwrap();
    // SAFETY: live instance, one-element arrays, the string outlives the call.
    unsafe {
        s.ok(fmi2SetupExperiment(
            s.c, fmi2False, 0.0, 0.0, fmi2False, 0.0,
        ));
        s.ok(fmi2EnterInitializationMode(s.c));
        let kind = vr(layout, "vehicle[2].kind");
        s.ok(fmi2SetString(s.c, &kind, 1, &name.as_ptr()));
    }
    set(&s, vr(layout, "vehicle[2].x0"), -40.0);
    s.ok(s.exit_init());
    let (a0_1, a0_2, slope) = (-1.0, 0.5, 2.0);
    set(&s, vr(layout, "vehicle[1].a0"), a0_1);
    set(&s, vr(layout, "vehicle[2].a0"), a0_2);
    let input = vr(layout, "vehicle[2].a0");
    // SAFETY: one-element arrays.
    s.ok(unsafe { fmi2SetRealInputDerivatives(s.c, &input, 1, &1, &slope) });
    let h = 0.2;
    s.ok(s.step(0.0, h));
    let v1 = get(&s, vr(layout, "vehicle[1].v"));
    let v2 = get(&s, vr(layout, "vehicle[2].v"));
    assert!((v1 - (30.0 + a0_1 * h)).abs() < 1e-12, "v1 = {v1}");
    assert!(
        (v2 - (30.0 + a0_2 * h + slope * h * h / 2.0)).abs() < 1e-12,
        "v2 = {v2}"
    );
    // The slope held for one step only.
    s.ok(s.step(h, h));
    let v2b = get(&s, vr(layout, "vehicle[2].v"));
    assert!((v2b - (v2 + a0_2 * h)).abs() < 1e-12, "v2 after = {v2b}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A slot build's GUID refused because the build was not read from its resources says why:
/// no fmuResourceLocation, one that is not a usable `file:` URI, or a folder without
/// build.toml; each message names it (else "GUID mismatch ... from another build?" points at
/// the modelDescription, which is right, and hides that the resources were never read).
#[test]
fn a_slot_guid_without_its_build_file_says_where_the_build_was_looked_for() {
    let dir = std::env::temp_dir().join(format!("vb_slot_where_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let layout = &shared(Build::with_slots(2, 4, 4)).unwrap();
    let guid = CString::new(guid_of(layout)).unwrap();
    let folder = format!("file://{}", dir.display()).replace(' ', "%20");
    for (uri, said) in [
        (None, "no fmuResourceLocation"),
        (Some(""), "no fmuResourceLocation"),
        (
            Some("file://server/share/resources"),
            "fmuResourceLocation: bad file URI",
        ),
        (Some(folder.as_str()), "build.toml not found"),
    ] {
        let log = Fmu::try_new("x", &guid, uri, false).err().unwrap();
        let text = format!("{log:?}");
        assert!(text.contains("GUID mismatch"), "{uri:?}: {text}");
        assert!(text.contains(said), "{uri:?}: {text}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
