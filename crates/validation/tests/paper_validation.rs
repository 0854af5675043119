//! The paper's section 5: the FE scheme (6 elements per span, dt = 1e-3 s) against the
//! semi-theoretical scheme (20 elements per span, dt = 2e-5 s, Eps ≤ 1e-4) on all five
//! validation cases, per channel, as the largest difference relative to the channel's peak
//! (wheel and contact channels, and the deck over a pier, through 20 ms window averages).
//!
//! Where the tolerances come from (docs/validation.md, `validation_study`): the
//! semi-theoretical reference is converged to ≤ 3e-4 on the deck and body channels and ≤ 8e-3
//! on the windowed contact forces (its dt-halving differences). The FE differences at the
//! paper's setting are the FE scheme's own discretization error: run on the reference's mesh
//! with dt refined to 3e-5 s they shrink to the reference's level. Measured at the paper's
//! setting, maximum over the five cases: deck and body channels ≤ 1.2e-2, wheel
//! displacements ≤ 1.4e-2, deck over a pier 2.4e-1, vertical contact forces ≤ 6.3e-2,
//! longitudinal contact forces ≤ 2.1e-1. Each tolerance is that figure with a margin of 1.5.
use vbi_validation::cases::PaperCase;
use vbi_validation::study::{relative_differences, run_fe, run_semi};

fn tolerance(channel: &str, windowed: bool) -> f64 {
    match channel {
        "contact.R1" | "contact.R2" => 0.1,
        "contact.R1x" | "contact.R2x" => 0.32,
        c if c.starts_with("sensor") && windowed => 0.36,
        _ => 0.021,
    }
}

#[test]
fn fe_scheme_matches_the_semi_theoretical_scheme_on_the_five_cases() {
    let mut failures = Vec::new();
    for case in PaperCase::ALL {
        let fe = run_fe(case, 6, 1e-3).unwrap();
        let semi = run_semi(case, 20, 2e-5).unwrap();
        for (channel, diff) in relative_differences(case, &fe, &semi) {
            let tol = tolerance(&channel.name, channel.windowed);
            eprintln!(
                "{} {:<12} {diff:.2e} (tolerance {tol:.2e})",
                case.name(),
                channel.name
            );
            if diff > tol {
                failures.push(format!(
                    "{} {}: {diff:e} > {tol:e}",
                    case.name(),
                    channel.name
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn fe_scheme_converges_to_the_semi_theoretical_solution() {
    // On the reference's mesh, halving dt twice from the paper's 1e-3 s must shrink the
    // largest deck and body difference at least threefold (measured: about fourfold).
    let case = PaperCase::Ex2Case3;
    let semi = run_semi(case, 20, 2e-5).unwrap();
    let worst = |dt: f64| {
        let fe = run_fe(case, 20, dt).unwrap();
        relative_differences(case, &fe, &semi)
            .into_iter()
            .filter(|(c, _)| !c.windowed)
            .map(|(_, d)| d)
            .fold(0.0_f64, f64::max)
    };
    let (coarse, fine) = (worst(1e-3), worst(2.5e-4));
    eprintln!("largest deck/body difference: {coarse:.2e} at dt = 1e-3, {fine:.2e} at dt = 2.5e-4");
    assert!(fine < coarse / 3.0, "{coarse:e} -> {fine:e}");
}
