//! Time per step of the default FMU through its C ABI, as a master runs it: the built shared
//! library (`libvehicle_bridge.so` of the bench's own profile, `target/release/` for
//! `cargo bench`, after `cargo build --release --lib`; or the file `VBI_FMU_LIB` names, e.g.
//! the binary of an unzipped FMU) is opened with `dlopen`, and the paper's example 2 is run through
//! the exported functions found with `dlsym`: `fmi2Instantiate`, the initialization, one
//! `fmi2DoStep(0, 5)` (5,000 steps of 1 ms), `fmi2FreeInstance`. No Python in the timed loop.
//! The same case on the physics core (`Simulation::step`, the same 5,000 steps) is timed in
//! alternation in the same process, so the two figures see the same machine; the best of each
//! is printed, and their difference is the cost of the FMU layer.
//!
//! ```text
//! cargo build --release --lib && cargo bench --bench fmu_step   # 9 runs of each
//! cargo bench --bench fmu_step -- --quick   # or VB_BENCH_QUICK=1: 2 runs of 1 s of simulation
//! VBI_FMU_LIB=other.so VBI_FMU_GUID='{...}' cargo bench --bench fmu_step   # another build's
//! ```
use std::ffi::{c_char, c_void, CString};
use std::time::Instant;

use vbi_physics::{AccelerationInput, ModeIntegration, Simulation, SimulationConfig};
use vehicle_bridge::fmi2::types::*;

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type Setup = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> fmi2Status;
type Phase = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
type Free = unsafe extern "C" fn(fmi2Component);

/// The exported functions of the opened library.
struct Library {
    instantiate: Instantiate,
    setup: Setup,
    enter: Phase,
    exit: Phase,
    do_step: DoStep,
    free: Free,
}

/// A logger that drops the messages (the run logs none unless it fails, and then the status
/// says so). Defined with the one string argument the FMU passes after its "%s" format: the
/// same ABI as the variadic C declaration for that call.
extern "C" fn quiet(
    _env: *mut c_void,
    _name: *const c_char,
    _status: fmi2Status,
    _category: *const c_char,
    _format: *const c_char,
    _message: *const c_char,
) {
}

type Quiet = extern "C" fn(
    *mut c_void,
    *const c_char,
    fmi2Status,
    *const c_char,
    *const c_char,
    *const c_char,
);

impl Library {
    fn open(path: &str) -> Library {
        let c_path = CString::new(path).expect("path");
        // SAFETY: a NUL-terminated path; the handle is never closed (the process ends first).
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        assert!(
            !handle.is_null(),
            "cannot open {path}: build it first (cargo build --release --lib) or set VBI_FMU_LIB"
        );
        let symbol = |name: &str| {
            let c_name = CString::new(name).expect("name");
            // SAFETY: a live handle and a NUL-terminated name.
            let p = unsafe { libc::dlsym(handle, c_name.as_ptr()) };
            assert!(!p.is_null(), "{path} does not export {name}");
            p
        };
        // SAFETY: each symbol is the FMI 2.0 function of that name, with the C signature of
        // fmi2Functions.h that the types above spell out.
        unsafe {
            Library {
                instantiate: std::mem::transmute::<*mut c_void, Instantiate>(symbol(
                    "fmi2Instantiate",
                )),
                setup: std::mem::transmute::<*mut c_void, Setup>(symbol("fmi2SetupExperiment")),
                enter: std::mem::transmute::<*mut c_void, Phase>(symbol(
                    "fmi2EnterInitializationMode",
                )),
                exit: std::mem::transmute::<*mut c_void, Phase>(symbol(
                    "fmi2ExitInitializationMode",
                )),
                do_step: std::mem::transmute::<*mut c_void, DoStep>(symbol("fmi2DoStep")),
                free: std::mem::transmute::<*mut c_void, Free>(symbol("fmi2FreeInstance")),
            }
        }
    }

    /// One run of example 2 to `stop` s in one communication step: (µs per Newmark step of the
    /// step alone, ms for instantiation and initialization).
    fn run(&self, stop: f64) -> (f64, f64) {
        let name = CString::new("bench").expect("name");
        // Another build's library (an earlier commit's, to compare) has its own GUID.
        let guid = std::env::var("VBI_FMU_GUID").unwrap_or_else(|_| vehicle_bridge::model::guid());
        let guid = CString::new(guid).expect("guid");
        // SAFETY: `quiet` has the ABI of the variadic logger for the FMU's calls (see there).
        let logger = unsafe {
            std::mem::transmute::<
                Quiet,
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(quiet)
        };
        let callbacks = fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let ok = |s: fmi2Status, what: &str| assert_eq!(s, fmi2Status::fmi2OK, "{what}");
        let t0 = Instant::now();
        // SAFETY: the library's functions with valid strings and callbacks, in the order the
        // standard asks; the instance is freed at the end.
        unsafe {
            let c = (self.instantiate)(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                fmi2False,
                fmi2False,
            );
            assert!(!c.is_null(), "fmi2Instantiate");
            ok(
                (self.setup)(c, fmi2False, 0.0, 0.0, fmi2True, stop),
                "setup",
            );
            ok((self.enter)(c), "enter");
            ok((self.exit)(c), "exit");
            let build_ms = t0.elapsed().as_secs_f64() * 1e3;
            let t = Instant::now();
            ok((self.do_step)(c, 0.0, stop, fmi2True), "fmi2DoStep");
            let us = t.elapsed().as_secs_f64() * 1e6 / (stop / 1e-3);
            (self.free)(c);
            (us, build_ms)
        }
    }
}

/// The same case on the physics core, stepped as the FMU's default steps it (its bridge in all
/// its modes, `ModeIntegration::Auto`): µs per step.
fn core_run(stop: f64) -> f64 {
    let config = SimulationConfig {
        mode_integration: ModeIntegration::Auto,
        ..SimulationConfig::paper_example2()
    };
    let mut sim = Simulation::new(config).expect("build");
    let steps = (stop / 1e-3).round() as usize;
    let inputs = [AccelerationInput::held(0.0)];
    let t = Instant::now();
    sim.step(stop, &inputs).expect("step");
    let us = t.elapsed().as_secs_f64() * 1e6 / steps as f64;
    std::hint::black_box(sim.state().bridge.d[0]);
    us
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let quick = args.iter().any(|a| a == "--quick")
        || std::env::var("VB_BENCH_QUICK").is_ok_and(|v| !v.is_empty() && v != "0");
    let (runs, stop) = if quick { (2, 1.0) } else { (9, 5.0) };
    // The library beside the bench's own profile folder (target/<profile>/deps/fmu_step-…).
    let exe = std::env::current_exe().expect("the bench's path");
    let beside = exe
        .parent()
        .and_then(|deps| deps.parent())
        .map(|profile| profile.join("libvehicle_bridge.so"));
    let path = std::env::var("VBI_FMU_LIB").unwrap_or_else(|_| {
        beside
            .as_ref()
            .map_or_else(String::new, |p| p.display().to_string())
    });
    // How old the library is, for the reader to check it is the build meant (cargo bench
    // itself builds only the rlib: `cargo build --lib` with the same profile makes the .so).
    let age = std::fs::metadata(&path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.elapsed().ok())
        .map_or_else(|| "?".into(), |d| format!("{:.0} s", d.as_secs_f64()));
    let library = Library::open(&path);
    let (mut fmu, mut core, mut build) = (f64::MAX, f64::MAX, f64::MAX);
    for _ in 0..runs {
        let (us, ms) = library.run(stop);
        fmu = fmu.min(us);
        build = build.min(ms);
        core = core.min(core_run(stop));
    }
    println!(
        "# fmu_step: example 2 (a0 = 0), one fmi2DoStep(0, {stop}) of {} steps of 1 ms, best of {runs} alternated runs",
        (stop / 1e-3).round()
    );
    println!("library: {path} (written {age} ago)");
    println!("| through the C ABI | physics core | FMU layer | instantiate + initialize |");
    println!("|------------------:|-------------:|----------:|-------------------------:|");
    println!(
        "| {fmu:>14.2} µs | {core:>9.2} µs | {:>+6.2} µs | {build:>21.2} ms |",
        fmu - core
    );
}
