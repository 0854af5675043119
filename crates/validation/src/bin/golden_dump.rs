//! golden_dump: recomputes the Rust-side runs of the golden baseline in tests/golden/ with
//! the current code, for `scripts/golden/compare_csv.py` (run by tests/python/test_golden_baseline.py).
//!
//! This is the port of scripts/golden/fryba_dump.rs (the program that made the baseline at
//! 6d2e968) to the current API: each run is defined exactly as there; only the calls changed.
//!
//! ```text
//! cargo run --release -p vbi-validation --bin golden_dump -- OUT_DIR
//! ```
//!
//! It writes, into OUT_DIR:
//!
//! 1. `fryba_<label>.csv` and `fryba_summary.csv`: the runs of tests/fryba_moving_force.rs
//!    (`peaks(alpha, elements, dt)`), i.e. a simply supported 40 m beam (Section::PAPER) built
//!    with `Mesh::beam` + `Simulation::with_mesh`, crossed at constant speed by the paper's
//!    vehicle reduced to two constant forces (almost massless wheels, very soft suspension).
//! 2. `physics_<case>.csv`: the five paper cases through `physics::cases` exactly as the
//!    baseline's src/bin/vbi_run.rs ran them (a fixed h = dt = 1e-3 s; today's vbi_run steps
//!    between the grid points k * 1e-3 s like an FMI master; a0 = case.acceleration_at(t)),
//!    channels = `channels::Channels` (the FMU's outputs but the feedthrough `vehicle.a`).
//! 3. `physics_semi_<case>.csv`: the same five cases through the semi-theoretical scheme,
//!    `validation::run_semi(case, 20, 2e-5)`, the reference of tests/paper_validation.rs
//!    (20 elements per span, dt = 2e-5 s, sampled every 1e-3 s by run_semi).
//!
//! Every value is written with `{:?}` (Rust's shortest round-trip representation of an f64,
//! like Python's repr), so the CSVs hold the exact f64 values.
//!
//! Porting to a new API: keep each run's definition (beam, load, speed, mesh, dt, number of
//! steps, sampled steps and columns) exactly as below; only the calls may change.
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use vbi_physics::mesh::{BeamSupports, Mesh};
use vbi_physics::{
    AccelerationInput, Section, Simulation, SimulationConfig, TwoAxleParams, VehicleConfig,
    VehicleKind,
};
use vbi_validation::cases::PaperCase;
use vbi_validation::channels::Channels;
use vbi_validation::study as validation;

// ---------------------------------------------------------------------------------------------
// 1. Fryba moving-force runs (tests/fryba_moving_force.rs at 6d2e968)
// ---------------------------------------------------------------------------------------------

/// Beam length (m) of every Fryba run.
const LENGTH: f64 = 40.0;
/// Beam section: E = 2e11 Pa, A = 0.2 m2, I = 0.03 m4, m = 4e3 kg/m (the paper's deck).
const SECTION: Section = Section::PAPER;

/// Natural circular frequency of mode n of the simply supported beam (rad/s).
fn omega(n: f64) -> f64 {
    (n * std::f64::consts::PI / LENGTH).powi(2)
        * (SECTION.e * SECTION.inertia / SECTION.mass_per_length).sqrt()
}

/// The paper's vehicle (D1 = D2 = 7 m) reduced to two constant forces: wheel masses 1 kg,
/// body 2e4 kg, I = 1e5 kg m2, all suspension springs 1 N/m, no suspension damping,
/// contact springs as the paper's (3.85e10 N/m); v0 = speed, x0 = 0 (front axle entering).
fn force_vehicle(speed: f64) -> VehicleConfig {
    let params = TwoAxleParams {
        m1: 1.0,
        m2: 1.0,
        m3: 2e4,
        inertia: 1e5,
        k1: 1.0,
        k2: 1.0,
        kx1: 1.0,
        kx2: 1.0,
        c1: 0.0,
        c2: 0.0,
        cx1: 0.0,
        cx2: 0.0,
        ..TwoAxleParams::paper()
    };
    VehicleConfig {
        kind: VehicleKind::TwoAxle(params),
        x0: 0.0,
        v0: speed,
    }
}

/// One Fryba run: the combinations (alpha, elements, dt) that the test's `peaks` is called with.
struct FrybaRun {
    /// File label: fryba_<label>.csv.
    label: &'static str,
    /// Speed parameter alpha = c / (2 f1 L); speed c = alpha * omega1 * L / pi.
    alpha: f64,
    /// Number of equal beam elements over the 40 m.
    elements: usize,
    /// Time step (s); also the step handed to `sim.step`.
    dt: f64,
    /// Write every `every`-th step (plus step 0 and the last step): every 2 ms.
    every: usize,
}

const FRYBA_RUNS: [FrybaRun; 5] = [
    // alpha = 0.1 (c = 9.62 m/s), 20 elements, dt = 1e-4 s
    FrybaRun {
        label: "alpha0.1_e20_dt1e-4",
        alpha: 0.1,
        elements: 20,
        dt: 1e-4,
        every: 20,
    },
    // alpha = 0.3 (c = 28.9 m/s), 20 elements, dt = 1e-4 s
    FrybaRun {
        label: "alpha0.3_e20_dt1e-4",
        alpha: 0.3,
        elements: 20,
        dt: 1e-4,
        every: 20,
    },
    // alpha = 0.5 (c = 48.1 m/s), 20 elements, dt = 1e-4 s
    FrybaRun {
        label: "alpha0.5_e20_dt1e-4",
        alpha: 0.5,
        elements: 20,
        dt: 1e-4,
        every: 20,
    },
    // alpha = 1.0 (c = 96.2 m/s), 20 elements, dt = 1e-4 s
    FrybaRun {
        label: "alpha1.0_e20_dt1e-4",
        alpha: 1.0,
        elements: 20,
        dt: 1e-4,
        every: 20,
    },
    // the test's refined run: alpha = 0.5, 40 elements, dt = 5e-5 s
    FrybaRun {
        label: "alpha0.5_e40_dt5e-5",
        alpha: 0.5,
        elements: 40,
        dt: 5e-5,
        every: 40,
    },
];

/// Runs one Fryba case as `peaks` in the test does; writes fryba_<label>.csv
/// (step, time, midspan w: d, v, a) and returns the summary row.
fn fryba_run(run: &FrybaRun, out: &Path) -> String {
    // speed from alpha, exactly as the test computes it
    let speed = run.alpha * omega(1.0) * LENGTH / std::f64::consts::PI;
    let vehicle = force_vehicle(speed);
    // configuration: the paper's example 2 (Newmark 0.25/0.5, g = 9.81), this vehicle, this dt
    let mut config = SimulationConfig::paper_example2();
    config.vehicles = vec![vehicle.clone()];
    config.dt = run.dt;
    // mesh: simply supported beam (pinned at x = 0, roller at x = 40), `elements` elements
    let mesh = Mesh::beam(LENGTH, run.elements, SECTION, BeamSupports::SimplySupported);
    let mut sim = Simulation::with_mesh(config, mesh).unwrap();
    // the static axle loads the test feeds to the series (contacts 0 and 2: vertical, front
    // and rear); all contacts' static forces are recorded in the summary
    let statics: Vec<f64> = sim.contacts().iter().map(|c| c.static_force).collect();
    assert_eq!(
        statics.len(),
        4,
        "fryba_summary.csv has four static-force columns"
    );
    let d = vehicle.length();
    // duration: both forces across the beam, then one period of mode 1 of free vibration
    let end = (LENGTH + d) / speed + 2.0 * std::f64::consts::PI / omega(1.0);
    let steps = (end / run.dt).round() as usize;

    let mut text = String::from("step,time,mid.w,mid.w_v,mid.w_a\n");
    let row = |i: usize, sim: &Simulation, text: &mut String| {
        let m = sim.deck(LENGTH / 2.0);
        writeln!(
            text,
            "{i},{:?},{:?},{:?},{:?}",
            sim.time(),
            m.w.d,
            m.w.v,
            m.w.a
        )
        .unwrap();
    };
    row(0, &sim, &mut text);
    // the test's FE peak: max of -w(L/2) over every step (not only the written ones)
    let (mut fe_peak, mut t_peak) = (0.0_f64, 0.0_f64);
    for i in 1..=steps {
        sim.step(run.dt, &[AccelerationInput::held(0.0)]).unwrap();
        let w = sim.deck(LENGTH / 2.0).w.d;
        if -w > fe_peak {
            fe_peak = -w;
            t_peak = sim.time();
        }
        if i % run.every == 0 || i == steps {
            row(i, &sim, &mut text);
        }
    }
    write(out, &format!("fryba_{}.csv", run.label), &text);
    let statics: Vec<String> = statics.iter().map(|p| format!(",{p:?}")).collect();
    format!(
        "{},{:?},{},{:?},{:?},{:?},{}{},{:?},{:?}",
        run.label,
        run.alpha,
        run.elements,
        run.dt,
        speed,
        end,
        steps,
        statics.concat(),
        fe_peak,
        t_peak
    )
}

// ---------------------------------------------------------------------------------------------
// 2. + 3. The paper's five cases through the physics directly
// ---------------------------------------------------------------------------------------------

/// Scenario-style file name of a case (the FMU CSVs use the same: fmu_ex1_case1.csv, ...).
fn case_file_name(case: PaperCase) -> &'static str {
    match case {
        PaperCase::Ex1Case1 => "ex1_case1",
        PaperCase::Ex1Case2 => "ex1_case2",
        PaperCase::Ex2Case1 => "ex2_case1",
        PaperCase::Ex2Case2 => "ex2_case2",
        PaperCase::Ex2Case3 => "ex2_case3",
    }
}

/// Every 10th sample (0, 10, 20, ...) plus the last one.
const EVERY: usize = 10;

/// The FE scheme as the baseline's src/bin/vbi_run.rs ran it with its defaults (--dt 1e-3
/// --interval 1e-3, a fixed h):
/// config = case.config() (6 elements per span, dt 1e-3, v0 of the case), sensors =
/// case.sensors(), n = round(case.end_time() / 1e-3) steps of 1e-3 s, a0 =
/// case.acceleration_at(sim.time()) held over each step; row = time, channels::Channels.
fn physics_case(case: PaperCase, out: &Path) {
    let dt = 1e-3;
    let mut config: SimulationConfig = case.config();
    config.dt = dt;
    // The baseline's scheme: Newmark's rule (the FMU's default now steps the modes exactly).
    config.mode_integration = vbi_physics::ModeIntegration::Newmark;
    let channels = Channels::new(&case.sensors());
    let mut sim = Simulation::new(config).unwrap();
    let mut text = String::from("time");
    for name in channels.names() {
        text.push(',');
        text.push_str(name);
    }
    text.push('\n');
    let row = |sim: &Simulation, text: &mut String| {
        text.push_str(&format!("{:?}", sim.time()));
        for v in channels.sample(sim) {
            text.push_str(&format!(",{v:?}"));
        }
        text.push('\n');
    };
    let n = (case.end_time() / dt).round() as usize;
    row(&sim, &mut text);
    for i in 1..=n {
        let a0 = case.acceleration_at(sim.time());
        sim.step(dt, &[AccelerationInput::held(a0)]).unwrap();
        if i % EVERY == 0 || i == n {
            row(&sim, &mut text);
        }
    }
    write(out, &format!("physics_{}.csv", case_file_name(case)), &text);
}

/// The semi-theoretical scheme as tests/paper_validation.rs runs its reference:
/// validation::run_semi(case, 20 elements per span, dt = 2e-5 s), sampled every 1e-3 s by
/// run_semi (windowed channels: the mean over each 1 ms); columns = time,
/// validation::channels(case).
fn physics_semi_case(case: PaperCase, out: &Path) {
    let series = validation::run_semi(case, 20, 2e-5).unwrap();
    let names: Vec<String> = validation::channels(case)
        .into_iter()
        .map(|c| c.name)
        .collect();
    let mut text = format!("time,{}\n", names.join(","));
    let n = series.times.len();
    for i in 0..n {
        if i % EVERY == 0 || i == n - 1 {
            text.push_str(&format!("{:?}", series.times[i]));
            for c in &series.values {
                text.push_str(&format!(",{:?}", c[i]));
            }
            text.push('\n');
        }
    }
    write(
        out,
        &format!("physics_semi_{}.csv", case_file_name(case)),
        &text,
    );
}

fn write(dir: &Path, name: &str, text: &str) {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    eprintln!(
        "golden_dump: wrote {} ({} rows)",
        path.display(),
        text.lines().count() - 1
    );
}

fn main() {
    let out: PathBuf = std::env::args()
        .nth(1)
        .expect("usage: golden_dump OUT_DIR")
        .into();
    std::fs::create_dir_all(&out).unwrap();

    let mut summary = String::from(
        "label,alpha,elements,dt,speed,end_time,steps,contact[0].static_force,\
         contact[1].static_force,contact[2].static_force,contact[3].static_force,\
         fe_peak,t_fe_peak\n",
    );
    for run in &FRYBA_RUNS {
        summary.push_str(&fryba_run(run, &out));
        summary.push('\n');
    }
    write(&out, "fryba_summary.csv", &summary);

    for case in PaperCase::ALL {
        physics_case(case, &out);
        physics_semi_case(case, &out);
    }
}
