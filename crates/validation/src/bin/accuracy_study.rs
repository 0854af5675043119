//! The accuracy study behind `docs/validation.md` (section 5a, "Accuracy per step"): each paper
//! case at dt = 1e-3 … 1.25e-4 s against the same model at a converged dt, per channel group,
//! and the observed orders, with one cause of error removed at a time (`--variant`).
//!
//! ```text
//! accuracy_study [--case all|ex2-1] [--variant paper] [--dts 1e-3,5e-4,2.5e-4,1.25e-4]
//!                [--ref-dt 1.25e-5] [--ref-variant V] [--x0 m] [--v0 m/s] [--series DIR]
//!                [--out summary.csv]
//! ```
//! Variants (`vbi_validation::accuracy::Variant`): `paper`, `steady` (a0 = 0), `soft`
//! (contact springs 3.85e8 N/m), `fine` (24 elements per span), `damped` (2 % Rayleigh),
//! `literal` (the paper's switching at the deck ends), `stiff-piers` (pier E × 100), `modal`
//! (every mode, Newmark's rule), `modal-exact` (every mode, the resolved ones stepped exactly).
//! The reference is the same variant unless `--ref-variant` names another. `--x0`
//! and `--v0` override the vehicle's start; `--series` writes every run's sampled channels as
//! CSV. Prints, per case and dt, the groups' errors (`accuracy::errors`) and the observed order
//! against the previous dt, and writes the summary (case, variant, dt, one column per group)
//! to `--out` or stdout.
use std::fmt::Write as _;

use vbi_physics::config::SimulationConfig;
use vbi_validation::accuracy::{errors, Variant, GROUPS, REFERENCE_DT};
use vbi_validation::cases::PaperCase;
use vbi_validation::study::{run_fe_with, write_series, Series};

fn fail(message: String) -> ! {
    eprintln!("accuracy_study: {message}");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let option = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let number = |name: &str| {
        option(name).map(|v| {
            v.parse::<f64>()
                .unwrap_or_else(|_| fail(format!("{name}: not a number: {v}")))
        })
    };
    let only = option("--case").unwrap_or_else(|| "all".into());
    let variant_name = option("--variant").unwrap_or_else(|| "paper".into());
    let variant = Variant::from_name(&variant_name)
        .unwrap_or_else(|| fail(format!("unknown --variant {variant_name}")));
    let dts: Vec<f64> = option("--dts")
        .unwrap_or_else(|| "1e-3,5e-4,2.5e-4,1.25e-4".into())
        .split(',')
        .map(|d| d.parse().unwrap_or_else(|_| fail(format!("bad dt {d}"))))
        .collect();
    let ref_dt = number("--ref-dt").unwrap_or(REFERENCE_DT);
    let reference_variant = match option("--ref-variant") {
        Some(name) => Variant::from_name(&name)
            .unwrap_or_else(|| fail(format!("unknown --ref-variant {name}"))),
        None => variant,
    };
    let (x0, v0) = (number("--x0"), number("--v0"));
    let series_dir = option("--series");

    let mut summary = String::from("case,variant,dt");
    for g in GROUPS {
        let _ = write!(summary, ",{g}");
    }
    summary.push('\n');
    let header = GROUPS.map(|g| format!("{g:>10}")).join(" ");
    eprintln!("{:<6} {:>8}  {header}", "case", "dt");
    for case in PaperCase::ALL
        .into_iter()
        .filter(|c| only == "all" || c.name() == only)
    {
        let run = |variant: Variant, dt: f64, label: &str| -> Series {
            let adjust = |config: &mut SimulationConfig| {
                variant.adjust(config);
                if let Some(x0) = x0 {
                    config.vehicles[0].x0 = x0;
                }
                if let Some(v0) = v0 {
                    config.vehicles[0].v0 = v0;
                }
            };
            let series = run_fe_with(case, dt, adjust, |t| variant.a0(case, t))
                .unwrap_or_else(|e| fail(format!("{} at dt = {dt:e}: {e}", case.name())));
            if let Some(dir) = &series_dir {
                let path = format!("{dir}/{}_{}_{label}.csv", case.name(), variant.name());
                if let Err(e) = write_series(&path, case, &series) {
                    eprintln!("accuracy_study: {path}: {e}");
                }
            }
            series
        };
        let reference = run(reference_variant, ref_dt, "ref");
        let mut previous: Option<[f64; GROUPS.len()]> = None;
        for &dt in &dts {
            let e = errors(case, &run(variant, dt, &format!("{dt:e}")), &reference);
            let cells = e.map(|v| format!("{:>9.3}%", 100.0 * v)).join(" ");
            eprintln!("{:<6} {dt:>8.2e}  {cells}", case.name());
            if let Some(p) = previous {
                let cells =
                    std::array::from_fn::<f64, { GROUPS.len() }, _>(|i| (p[i] / e[i]).log2())
                        .map(|o| format!("{o:>10.2}"))
                        .join(" ");
                eprintln!("{:<6} {:>8}  {cells}", "", "order");
            }
            previous = Some(e);
            let _ = write!(summary, "{},{},{dt:e}", case.name(), variant.name());
            for v in e {
                let _ = write!(summary, ",{v:.6e}");
            }
            summary.push('\n');
        }
    }
    if let Err(e) = vbi_validation::write_output(option("--out").as_deref(), &summary) {
        fail(e);
    }
}
