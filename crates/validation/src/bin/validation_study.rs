//! The convergence study behind `docs/validation.md`: for each of the paper's five cases, the
//! FE scheme at the paper's setting (6 elements per span, dt = 1e-3 s), and on the
//! semi-theoretical scheme's mesh (20 elements per span) with dt = 1e-3 … 1.25e-4 s, against
//! the semi-theoretical scheme (20 elements per span, small dt), plus the semi-theoretical
//! scheme's own dt convergence.
//!
//! ```text
//! validation_study [--semi-dt 2e-5] [--case ex2-1] [--fe-dts 1e-3,5e-4] [--quick]
//!                  [--rule auto|newmark|exact] [--out-dir out/validation]
//! ```
//! `--rule` is the FE scheme's `solver.modalIntegration` (default `auto`, the FMU's: the
//! paper's bridges in all their modes, stepped exactly; `newmark` is the paper's scheme).
//! Writes one CSV of sampled channels per run and `summary.csv` (case, run, channel,
//! difference relative to the channel's peak), and prints the summary.
use std::fmt::Write as _;

use vbi_physics::ModeIntegration;
use vbi_validation::cases::PaperCase;
use vbi_validation::study::{relative_differences, run_fe_with, run_semi, write_series, Series};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str, default: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
            .unwrap_or(default.to_string())
    };
    let semi_dt: f64 = arg("--semi-dt", "2e-5").parse().unwrap_or(2e-5);
    let dir = arg("--out-dir", "out/validation");
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("validation_study: {dir}: {e}");
        std::process::exit(2);
    }
    let only = arg("--case", "all");
    // --quick: only the reference and the paper's FE setting (what the figure scripts need).
    let quick = args.iter().any(|a| a == "--quick");
    let fe_dts: Vec<f64> = arg("--fe-dts", "1e-3,5e-4,2.5e-4,1.25e-4")
        .split(',')
        .filter_map(|d| d.parse().ok())
        .collect();
    let rule_name = arg("--rule", "auto");
    let rule = ModeIntegration::from_name(&rule_name).unwrap_or_else(|| {
        eprintln!("validation_study: --rule {rule_name}: auto, newmark or exact");
        std::process::exit(2);
    });
    let run_fe = |case: PaperCase, elements_per_span: usize, dt: f64| {
        run_fe_with(
            case,
            dt,
            |config| {
                config.bridge.elements_per_span = elements_per_span;
                config.mode_integration = rule;
            },
            |t| case.acceleration_at(t),
        )
    };
    let mut summary = String::from("case,run,channel,relative_difference\n");
    for case in PaperCase::ALL
        .into_iter()
        .filter(|c| only == "all" || c.name() == only)
    {
        let run = |label: &str, s: Result<Series, _>| -> Series {
            let s = s.unwrap_or_else(|e| {
                eprintln!("validation_study: {} {label}: {e}", case.name());
                std::process::exit(1)
            });
            let _ = write_series(&format!("{dir}/{}_{label}.csv", case.name()), case, &s);
            s
        };
        let t0 = std::time::Instant::now();
        let reference = run("semi", run_semi(case, 20, semi_dt));
        let semi_half = (!quick).then(|| run("semi_half_dt", run_semi(case, 20, semi_dt / 2.0)));
        let semi_seconds = t0.elapsed().as_secs_f64();
        // The paper's FE setting, then the FE scheme on the semi-theoretical scheme's mesh
        // with dt refined: it must converge to the semi-theoretical solution.
        let mut fe = vec![(
            "fe_6_1e-3".to_string(),
            run("fe_6_1e-3", run_fe(case, 6, 1e-3)),
        )];
        for &dt in fe_dts.iter().filter(|_| !quick) {
            let label = format!("fe_20_{dt:e}");
            let series = run(&label, run_fe(case, 20, dt));
            fe.push((label, series));
        }
        println!(
            "{} (semi-theoretical runs: {semi_seconds:.1} s)",
            case.name()
        );
        let mut rows: Vec<(String, Vec<(String, f64)>)> = Vec::new();
        if let Some(semi_half) = &semi_half {
            rows.push((
                "semi dt/2".into(),
                relative_differences(case, semi_half, &reference)
                    .into_iter()
                    .map(|(c, d)| (c.name, d))
                    .collect(),
            ));
        }
        for (label, s) in &fe {
            rows.push((
                label.to_string(),
                relative_differences(case, s, &reference)
                    .into_iter()
                    .map(|(c, d)| (c.name, d))
                    .collect(),
            ));
        }
        for (label, diffs) in &rows {
            let line: Vec<String> = diffs.iter().map(|(n, d)| format!("{n} {d:.2e}")).collect();
            println!("  {label:>14}: {}", line.join(", "));
            for (n, d) in diffs {
                let _ = writeln!(summary, "{},{label},{n},{d:.6e}", case.name());
            }
        }
    }
    let _ = std::fs::write(format!("{dir}/summary.csv"), summary);
}
