//! Regression tests for the defects the fuzz targets found (fuzz/fuzz_targets/, run by
//! scripts/fuzz.sh; docs/reliability.md lists them). Each replays the failing calls through
//! the C API and asserts the polite outcome: fmi2Error with a message naming the variable,
//! never fmi2Fatal (a panic caught at the boundary).
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;
use std::ffi::CString;
use vehicle_bridge::fmi2::exports::*;
use vehicle_bridge::fmi2::types::*;

/// Sets road.profileFile in initialization mode; returns the instance and the status of
/// fmi2ExitInitializationMode.
fn exit_with_profile(file: &str) -> (Fmu, fmi2Status) {
    let f = Fmu::in_init("regression_profile");
    f.ok(f.set_string("road.profileFile", file));
    let status = f.exit_init();
    (f, status)
}

fn refused_naming(f: &Fmu, status: fmi2Status, words: &[&str]) {
    assert_eq!(status, fmi2Status::fmi2Error, "{:#?}", f.records());
    let message = f.last_error();
    for w in words {
        assert!(message.contains(w), "{message:?} lacks {w:?}");
    }
}

/// parameters target, 2026-12-16: a road.profileFile whose first five bytes end inside a
/// multi-byte character (",$$" then U+FFFD, as a lossy-decoded non-UTF-8 byte becomes)
/// panicked in the `file:` scheme test (`s[..5]` across a char boundary) at
/// fmi2ExitInitializationMode: fmi2Fatal.
#[test]
fn profile_file_with_multibyte_character_near_the_start() {
    for text in [",$$\u{FFFD}", "file\u{e9}", "\u{1F600}x", "fil\u{e9}:/x"] {
        let (f, status) = exit_with_profile(text);
        refused_naming(&f, status, &["road.profileFile"]);
    }
    // The raw bytes of the crash input: a non-UTF-8 byte in the string.
    let f = Fmu::in_init("regression_uri_bytes");
    let name = CString::new(vec![b',', b'$', b'$', 0x80, b'K']).unwrap();
    // SAFETY: one-element arrays; the string lives across the call.
    let set = unsafe { fmi2SetString(f.c, &vr("road.profileFile"), 1, &name.as_ptr()) };
    let exit = f.exit_init();
    assert!(
        set == fmi2Status::fmi2Error || exit == fmi2Status::fmi2Error,
        "{:#?}",
        f.records()
    );
    assert_ne!(exit, fmi2Status::fmi2Fatal);
}

/// parameters target, 2026-12-16: road.profileFile = "file:///proc/self/maps" (a regular file
/// that is no profile table) was refused with "bad road profile: line 2: ..." naming neither
/// the variable nor the file.
#[test]
fn bad_profile_table_names_the_variable_and_the_file() {
    let path = std::env::temp_dir().join(format!("vb_bad_profile_{}.csv", std::process::id()));
    std::fs::write(&path, "0,0\n8fff7000-2008fff7000 ---p 00000000 00:00 0\n").unwrap();
    let file = path.to_str().unwrap();
    let (f, status) = exit_with_profile(file);
    std::fs::remove_file(&path).unwrap();
    refused_naming(&f, status, &["road.profileFile", file, "line 2"]);
}

/// parameters target, 2026-12-16: road.profileFile = "file://host/road.csv" was refused with
/// 'bad file URI "file://host/road.csv": only local files ...', not naming the variable.
#[test]
fn unusable_profile_uri_names_the_variable() {
    for uri in [
        "file://host/road.csv",
        "file:relative.csv",
        "file:///bad%zz",
    ] {
        let (f, status) = exit_with_profile(uri);
        refused_naming(&f, status, &["road.profileFile", uri]);
    }
}

/// parameters target, 2026-12-16: road.Gd = 1.6e-5 with road.nMin = 1.7e-313 (a denormal,
/// "> 0" passed) and road.nMax = 3.3e-271: the PSD Gd (n / n0)^-2 overflowed and the road
/// was NaN, refused only as "bad road profile: point 1 is not finite" without a name.
#[test]
fn tiny_road_frequencies_are_refused_by_name() {
    let rough = |n_min: f64, n_max: f64, gd: f64| {
        let f = Fmu::in_init("regression_road_n");
        f.ok(f.set_real("road.Gd", gd));
        f.ok(f.set_real("road.nMin", n_min));
        f.ok(f.set_real("road.nMax", n_max));
        let status = f.exit_init();
        (f, status)
    };
    for (n_min, n_max, name) in [
        (1.7e-313, 3.3e-271, "road.nMin"),
        (1e-4, 10.0, "road.nMin"),
        (0.01, 500.0, "road.nMax"),
    ] {
        let (f, status) = rough(n_min, n_max, 1.6e-5);
        refused_naming(&f, status, &[name]);
    }
    // The smallest frequency allowed with the largest Gd gives a finite road.
    let (f, status) = rough(1e-3, 1.0, 1.0);
    f.ok(status);
}

/// deserialize_state target, 2026-12-16: a state in initialization mode with
/// bridge.nSpans = 16387 (98k deck + 66k pier elements, under the 250k limit) timed out
/// (> 30 s) at the fmi2GetReal that builds the simulation: the DOF numbering searched the list
/// of fixed DOFs for every DOF, quadratic in the bridge size. Now linear: this bridge builds
/// and steps in 3.3 s natively (release). Checked here: it is built, with the right number of
/// free DOFs (3 per node, less 3 per fixed pier base), and steps.
#[test]
fn a_very_long_viaduct_is_numbered_in_linear_time() {
    let spans = 16387;
    let f = Fmu::in_init("regression_long_viaduct");
    f.ok(f.set_integer("bridge.nSpans", spans));
    let x = f.real("vehicle.x"); // builds the simulation, as in the crash
    assert_eq!(x, 0.0);
    f.ok(f.exit_init());
    f.ok(f.step(0.0, 1e-3));
    assert!(f.real("sensor[1].w").is_finite());

    use vbi_physics::config::BridgeConfig;
    use vbi_physics::mesh::Mesh;
    let cfg = BridgeConfig {
        n_spans: spans as usize,
        ..BridgeConfig::paper_example2()
    };
    let mesh = Mesh::viaduct(&cfg);
    let nodes =
        (spans as usize) * cfg.elements_per_span + 1 + (spans as usize + 1) * cfg.elements_per_pier;
    assert_eq!(mesh.n_free, 3 * nodes - 3 * (spans as usize + 1));
}

/// Found while writing the deserialize target (code review of `Instance::restore`): a
/// snapshot whose parameters describe another bridge but whose physics state does not fit it
/// built the new simulation, failed to restore the state, and left the instance with the new
/// simulation under the old parameters. Now the simulation is built aside: after the refused
/// restore the instance continues its own run exactly.
#[test]
fn a_snapshot_that_fails_to_restore_leaves_the_run_as_it_was() {
    use vehicle_bridge::model::values::Value;
    use vehicle_bridge::model::variables::Vr;
    use vehicle_bridge::model::Instance;
    let ready = || {
        let mut i = Instance::new("restore", None, false);
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        i.do_step(0.0, 0.01).unwrap();
        i
    };
    let (mut forged_into, mut reference) = (ready(), ready());
    // A one-span bridge's parameters with the three-span bridge's physics state.
    let mut forged = forged_into.snapshot();
    forged.values.set(Vr::BridgeNSpans, Value::Integer(1));
    for (k, vr) in [Vr::Sensor1X, Vr::Sensor2X, Vr::Sensor3X, Vr::Sensor4X]
        .into_iter()
        .enumerate()
    {
        forged.values.set(vr, Value::Real(5.0 + 10.0 * k as f64));
    }
    let err = forged_into.restore(&forged).unwrap_err().to_string();
    assert!(err.contains("bridge DOFs"), "{err}");
    for i in [&mut forged_into, &mut reference] {
        i.do_step(0.01, 0.01).unwrap();
    }
    for vr in [Vr::Sensor4W, Vr::VehicleV3, Vr::ContactR1] {
        let (a, b) = (
            forged_into.get_real(vr as u32).unwrap(),
            reference.get_real(vr as u32).unwrap(),
        );
        assert_eq!(a.to_bits(), b.to_bits(), "{vr:?}");
    }
}

/// A slot build's FMU of the build text `build` in a temporary resources folder `tag`, in
/// initialization mode; the folder is removed by the caller.
fn slot_fmu_in_init(
    tag: &str,
    build: &str,
) -> (
    Fmu,
    vehicle_bridge::model::layout::Layout,
    std::path::PathBuf,
) {
    use vehicle_bridge::model::build::{Build, BUILD_FILE};
    use vehicle_bridge::model::guid::guid_of;
    use vehicle_bridge::model::layout::Layout;
    let dir = std::env::temp_dir().join(format!("vb_{tag}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(BUILD_FILE), build).unwrap();
    let layout = Layout::new(Build::from_toml(build).unwrap()).unwrap();
    let guid = CString::new(guid_of(&layout)).unwrap();
    let uri = format!("file://{}", dir.display()).replace(' ', "%20");
    let f = Fmu::try_new(tag, &guid, Some(&uri), false).unwrap_or_else(|r| panic!("{r:?}"));
    // SAFETY: a live instance.
    f.ok(unsafe { fmi2SetupExperiment(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
    f.ok(unsafe { fmi2EnterInitializationMode(f.c) });
    (f, layout, dir)
}

/// slot_build target, 2026-12-20 (its first 120 s run, after 431 executions;
/// fuzz/seeds/slot_build/every_slot_none.bin): a slot build with every slot's kind `none`
/// (slot 1 set to none, the others none from the start) was refused at
/// fmi2ExitInitializationMode with "parameter vehicle count = 0 is out of range (allowed: at
/// least one vehicle)", the physics' own check, naming no variable. Now the FMU names
/// vehicle[1].kind and says that one of the slots needs a vehicle (src/model/params.rs,
/// `build_config_for`); one slot with a kind initializes.
#[test]
fn a_slot_build_with_every_slot_empty_is_refused_by_name() {
    let set_kind =
        |f: &Fmu, layout: &vehicle_bridge::model::layout::Layout, k: usize, text: &str| {
            let vr = layout.by_name(&format!("vehicle[{k}].kind")).unwrap().0;
            let text = CString::new(text).unwrap();
            // SAFETY: one-element arrays; the string lives across the call.
            f.ok(unsafe { fmi2SetString(f.c, &vr, 1, &text.as_ptr()) });
        };
    let (f, layout, dir) = slot_fmu_in_init("regression_empty_slots", "vehicles = 4\n");
    set_kind(&f, &layout, 1, "none");
    let status = f.exit_init();
    refused_naming(
        &f,
        status,
        &["vehicle[1].kind = \"none\"", "at least one of the 4 slots"],
    );
    // A vehicle in slot 3 only is a vehicle.
    let (g, _, _) = slot_fmu_in_init("regression_empty_slots", "vehicles = 4\n");
    set_kind(&g, &layout, 1, "none");
    set_kind(&g, &layout, 3, "sprung_mass");
    g.ok(g.exit_init());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// slot_build target, 2026-12-20 (its second 120 s run, after about 1,600 executions;
/// fuzz/seeds/slot_build/subnormal_pier_height.bin): bridge.pierHeight = 6.3e-322 (a subnormal,
/// "> 0" passes) makes the pier elements' stiffness overflow, and fmi2ExitInitializationMode
/// was refused with "the bridge effective matrix is not positive definite; check the
/// parameters", naming none. Now such a refusal names the variables the matrix is made of:
/// the bridge's and pier's (and the solver's for an effective matrix), or the vehicles' slots
/// (src/model/params.rs, `simulation_err`).
#[test]
fn a_singular_bridge_matrix_names_the_bridge_variables() {
    // By default the bridge's modes are solved first (solver.modalIntegration = "auto").
    let f = Fmu::in_init("regression_singular");
    f.ok(f.set_real("bridge.pierHeight", 6.3e-322));
    let status = f.exit_init();
    refused_naming(
        &f,
        status,
        &["not positive definite", "bridge.pierHeight", "pier.I"],
    );
    // Newmark's rule on the finite-element bridge factorizes its effective matrix.
    let f = Fmu::in_init("regression_singular_newmark");
    f.ok(f.set_real("bridge.pierHeight", 6.3e-322));
    f.ok(f.set_string("solver.modalIntegration", "newmark"));
    let status = f.exit_init();
    refused_naming(
        &f,
        status,
        &[
            "the bridge effective matrix is not positive definite",
            "bridge.pierHeight",
            "pier.I",
            "solver.dt",
        ],
    );
    // Found with it: a tiny deck's length is printed in exponent form, not with 300 digits.
    let g = Fmu::in_init("regression_tiny_deck");
    g.ok(g.set_real("bridge.spanLength", 1e-300));
    let status = g.exit_init();
    refused_naming(&g, status, &["sensor[1].x = 20", "deck length = 3e-300 m"]);
}
