//! The paper's section 5: the FE scheme against the semi-theoretical scheme (20 elements per
//! span, dt = 2e-5 s, Eps ≤ 1e-4) on all five validation cases, per channel, as the largest
//! difference relative to the reference channel's peak (the wheel and contact channels, and
//! the deck over a pier, through 20 ms window averages: `vbi_validation::study`).
//!
//! What the reference itself achieves (docs/validation.md, section 5): halving its dt changes
//! it by at most 2.7e-4 on the deck and body channels, 1.3e-4 on the wheel displacements,
//! 1.0e-3 over a pier, 5.7e-3 on the vertical and 8.1e-3 on the longitudinal contact forces.
//! No requirement below can be tighter than that.
//!
//! # What this does not check, and what does
//!
//! The semi-theoretical scheme shares the bridge mesh, the element matrices, the Hermite
//! shapes and the Cholesky factorization with the FE scheme, so a bug in the bridge assembly
//! would pass every comparison here. The bridge is checked independently by:
//! - [`example1_bridge_statics_match_slope_deflection`] below: the paper's example-1 frame
//!   under a midspan load against the closed form;
//! - `crates/physics/tests/verification_structure.rs` (the 40 m simply supported beam of the
//!   paper's section: frequencies and statics; a cantilever pier; a portal frame's sway),
//!   `fryba_moving_force.rs` (moving forces: Fryba's series), `outputs_statics.rs` (bending
//!   moments and pier reactions against statics), `rayleigh_damping.rs` (the modal damping
//!   from the assembled matrices, with a dense eigen solve);
//! - `tests/python/test_against_reference.py`: the FMU on ex1 case 1 and ex2 case 3 against
//!   `reference_fe.py`, which assembles its own frame, mass and contact from the contract.
use std::sync::OnceLock;

use vbi_physics::assembly::BridgeMatrices;
use vbi_physics::mesh::{Mesh, W};
use vbi_physics::sparse::Cholesky;
use vbi_physics::{BridgeConfig, Section};
use vbi_validation::cases::PaperCase;
use vbi_validation::study::{relative_differences, run_fe, run_semi, Channel, Series};

/// Required agreement of the displacement channels (deck at the sensors off the piers, body,
/// and the 20 ms means of the wheel displacements) at the paper's setting: 2 % of the peak.
/// The paper calls the two schemes' deflections "almost identical" in its Figs. 5–7; a 2 %
/// difference is about the line width of those plots. The reference's own error (2.7e-4) is
/// 1/70 of it, so the budget is the FE scheme's discretization error at dt = 1e-3 s.
const DISPLACEMENTS: f64 = 2e-2;

/// Required agreement of every channel, contact forces and the deck over a pier included, when
/// the FE scheme resolves the 1 kHz wheel modes (20 elements per span, dt = 3.125e-5 s: the
/// wheel mode's ω·dt = √(K/m)·dt = 0.19, where Newmark's period error (ω·dt)²/12 is 0.3 %):
/// the same 2 % as [`DISPLACEMENTS`]. It leaves room for the reference's own error on the
/// longitudinal forces (8.1e-3), the largest of its channels.
const RESOLVED: f64 = 2e-2;

/// The FE step that resolves the wheel modes (a divisor of the 1 ms sampling).
const RESOLVING_DT: f64 = 3.125e-5;

/// The paper's step.
const PAPER_DT: f64 = 1e-3;

/// Bound on the force channels and the deck over a pier at the paper's step, where they are
/// not resolved (a known limit, below): the axle loads arriving on and leaving the deck and
/// the a0 switch make the scheme first order in dt on these cases (docs/validation.md), so
/// the difference at dt = 1e-3 s may be up to 1e-3 / 3.125e-5 = 32 times [`RESOLVED`].
const FORCES_AT_PAPER_STEP: f64 = PAPER_DT / RESOLVING_DT * RESOLVED;

/// The reference runs of the five cases, computed once for all tests of this file.
fn reference(case: PaperCase) -> &'static Series {
    static RUNS: OnceLock<Vec<Series>> = OnceLock::new();
    let runs = RUNS.get_or_init(|| {
        PaperCase::ALL
            .iter()
            .map(|&c| run_semi(c, 20, 2e-5).expect("the reference converges at dt = 2e-5"))
            .collect()
    });
    let k = PaperCase::ALL.iter().position(|&c| c == case).unwrap();
    &runs[k]
}

/// Force-like channels: the contact forces, and the deck over a pier, whose vertical
/// displacement is the pier's axial shortening under the wheel force right above it.
fn force_like(channel: &Channel) -> bool {
    channel.name.starts_with("contact.") || (channel.windowed && channel.name.starts_with("sensor"))
}

/// Runs every case with the FE scheme and returns (case, channel, difference) for the
/// channels `select` picks.
fn differences(
    elements_per_span: usize,
    dt: f64,
    select: impl Fn(&Channel) -> bool,
) -> Vec<(PaperCase, String, f64)> {
    let mut out = Vec::new();
    for case in PaperCase::ALL {
        let fe = run_fe(case, elements_per_span, dt).unwrap();
        for (channel, diff) in relative_differences(case, &fe, reference(case)) {
            if select(&channel) {
                eprintln!("{} {:<12} {diff:.2e}", case.name(), channel.name);
                out.push((case, channel.name, diff));
            }
        }
    }
    out
}

fn failures(diffs: &[(PaperCase, String, f64)], tolerance: f64) -> Vec<String> {
    diffs
        .iter()
        .filter(|(_, _, d)| *d > tolerance)
        .map(|(case, name, d)| format!("{} {name}: {d:.3e} > {tolerance:.1e}", case.name()))
        .collect()
}

#[test]
fn displacements_at_the_papers_setting_match_the_reference() {
    let diffs = differences(6, PAPER_DT, |c| !force_like(c));
    let failed = failures(&diffs, DISPLACEMENTS);
    assert!(failed.is_empty(), "{failed:#?}");
}

#[test]
fn every_channel_matches_the_reference_when_the_wheel_modes_are_resolved() {
    let diffs = differences(20, RESOLVING_DT, |_| true);
    let failed = failures(&diffs, RESOLVED);
    assert!(failed.is_empty(), "{failed:#?}");
}

/// Known limit: at the paper's step (ω·dt = 6.2 for the wheel modes) the contact forces and
/// the deck over a pier are not resolved: some differ from the reference by more than the
/// displacement requirement. They stay within the first-order bound
/// [`FORCES_AT_PAPER_STEP`]. Use dt ≤ 1e-4 s when contact forces matter.
#[test]
fn known_limit_contact_forces_are_unresolved_at_the_papers_step() {
    let diffs = differences(6, PAPER_DT, force_like);
    let worst = diffs.iter().map(|(_, _, d)| *d).fold(0.0_f64, f64::max);
    assert!(
        worst > DISPLACEMENTS,
        "the force channels now meet the displacement requirement ({worst:.2e}): retire this limit"
    );
    let failed = failures(&diffs, FORCES_AT_PAPER_STEP);
    assert!(failed.is_empty(), "{failed:#?}");
}

/// The differences at the paper's setting are the FE scheme's discretization error: on the
/// reference's mesh, dividing dt by 4 (1e-3 → 2.5e-4 s) must divide the largest deck and body
/// difference by at least 3. First order (the deck-end crossings and the a0 switch) predicts
/// 4; 3 leaves a quarter for the reference's own error (2.7e-4), which does not shrink.
#[test]
fn fe_scheme_converges_to_the_semi_theoretical_solution() {
    let case = PaperCase::Ex2Case3;
    let worst = |dt: f64| {
        let fe = run_fe(case, 20, dt).unwrap();
        relative_differences(case, &fe, reference(case))
            .into_iter()
            .filter(|(c, _)| !c.windowed)
            .map(|(_, d)| d)
            .fold(0.0_f64, f64::max)
    };
    let (coarse, fine) = (worst(PAPER_DT), worst(PAPER_DT / 4.0));
    eprintln!("largest deck/body difference: {coarse:.2e} at dt = 1e-3, {fine:.2e} at dt = 2.5e-4");
    assert!(fine < coarse / 3.0, "{coarse:e} -> {fine:e}");
}

/// The bridge of example 1 (one 40 m span on two 10 m piers fixed at their bases, rigid
/// joints), built as the case builds it, under a vertical load P at midspan, against
/// slope-deflection. By symmetry there is no sway and the joint rotations are ±θ:
/// beam end moment (2EI/L)·θ − PL/8, column top moment (4EI/h)·θ; joint equilibrium gives
/// θ = (PL/8)/(2EI/L + 4EI/h), the beam's hogging end moment M = PL/8 − (2EI/L)·θ, and the
/// midspan deflection PL³/(48EI) − M·L²/(8EI), plus the piers' shortening P·h/(2EA).
///
/// The closed form neglects the deck's axial shortening, which pulls the pier tops inward and
/// changes the pier moments by the relative amount 6·I·L/(h³·A) (the pier's sway stiffness
/// 12EI/h³ against the deck's axial EA/L): 3.6e-2 with the paper's A = 0.2 m². So the sections
/// here are the paper's with A = 1e4 m², which makes it 7.2e-7; the tolerance 1e-5 is that
/// with the rounding of the axially stiff system (A·L²/I = 5e8 times the bending terms).
#[test]
fn example1_bridge_statics_match_slope_deflection() {
    let mut bridge: BridgeConfig = PaperCase::Ex1Case1.config().bridge;
    let section = Section {
        area: 1e4,
        ..bridge.deck
    };
    bridge.deck = section;
    bridge.pier = section;
    let mesh = Mesh::viaduct(&bridge);
    let (l, h, p) = (bridge.span_length, bridge.pier_height, 1e5);
    let ei = section.e * section.inertia;
    // The deck node at midspan: the deck's nodes come first, one per element end.
    let mid = bridge.elements_per_span / 2;
    let matrices = BridgeMatrices::assemble(&mesh);
    let lower: Vec<_> = matrices.stiffness.lower_entries().collect();
    let mut factor = Cholesky::new(mesh.n_free, &lower, "stiffness").unwrap();
    let mut d = vec![0.0; mesh.n_free];
    d[mesh.dofs[mid][W].unwrap()] = -p;
    factor.solve_in_place(&mut d);
    let w = d[mesh.dofs[mid][W].unwrap()];

    let theta = (p * l / 8.0) / (2.0 * ei / l + 4.0 * ei / h);
    let end_moment = p * l / 8.0 - 2.0 * ei / l * theta;
    let exact = p * l.powi(3) / (48.0 * ei) - end_moment * l * l / (8.0 * ei)
        + p * h / (2.0 * section.e * section.area);
    assert!(
        (-w - exact).abs() < 1e-5 * exact,
        "midspan deflection {} m vs slope-deflection {exact} m",
        -w
    );
}
