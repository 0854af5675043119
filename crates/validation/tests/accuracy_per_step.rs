//! Accuracy per step: the paper cases at dt = 1 ms and 0.25 ms against the same model at
//! [`REFERENCE_DT`], per channel group (largest difference over time relative to the channel's
//! peak, sampled every 1 ms; `docs/validation.md`, "Accuracy per step").
//!
//! The targets are those the model is held to: body v3, phi, u3 within 0.2 % pointwise; deck w
//! and u within 0.5 % pointwise and 0.1 % through the 20 ms centred moving average. The
//! reference's own error is at most 0.0022 % on the body and 0.01 % on the deck, far inside
//! them.
//!
//! The paper's cases are undamped, and at 1 ms the trapezoidal rule misses the body target:
//! that limit has its own test, which also shows its cause. Stepping the bridge's resolved
//! modes exactly (`solver.modalIntegration = "exact"`) removes it.
use vbi_validation::accuracy::{errors_against, errors_at, errors_from, group, Variant, GROUPS};
use vbi_validation::cases::PaperCase;

/// The targets: (group, largest relative error).
const TARGETS: [(&str, f64); 7] = [
    ("v3", 2e-3),
    ("phi", 2e-3),
    ("u3", 2e-3),
    ("w", 5e-3),
    ("u", 5e-3),
    ("w_avg", 1e-3),
    ("u_avg", 1e-3),
];

fn assert_targets(case: PaperCase, variant: Variant, dt: f64, e: &[f64; GROUPS.len()]) {
    for (name, limit) in TARGETS {
        let value = e[group(name)];
        assert!(
            value <= limit,
            "{} {} at dt = {dt:e}: {name} is {:.4} % of its peak, the target {:.2} %",
            case.name(),
            variant.name(),
            100.0 * value,
            100.0 * limit
        );
    }
}

/// With 2 % Rayleigh damping (the first two modes) the free vibrations that the sudden wheel
/// loads start in the bridge die out within a few periods, and a 1 ms step meets every target.
#[test]
fn a_damped_bridge_meets_the_targets_at_one_millisecond() {
    for case in [PaperCase::Ex1Case1, PaperCase::Ex2Case3] {
        let e = errors_at(case, Variant::Damped, &[1e-3]).unwrap();
        assert_targets(case, Variant::Damped, 1e-3, &e[0]);
    }
}

/// On the damped bridge the smooth channels converge at the trapezoidal rule's second order:
/// the observed order between 1 ms and 0.25 ms is at least 1.8 (2 less a margin for the
/// crossings, which are first-order events in time).
#[test]
fn the_damped_bridge_converges_at_second_order() {
    let e = errors_at(PaperCase::Ex2Case3, Variant::Damped, &[1e-3, 2.5e-4]).unwrap();
    for name in ["v3", "w_avg"] {
        let order = (e[0][group(name)] / e[1][group(name)]).log2() / 2.0;
        assert!(order >= 1.8, "ex2-3 damped {name}: order {order:.2}");
    }
}

/// The paper's cases as they are meet every target at dt = 0.25 ms.
#[test]
fn the_paper_cases_meet_the_targets_at_a_quarter_millisecond() {
    for case in [PaperCase::Ex1Case2, PaperCase::Ex2Case1] {
        let e = errors_at(case, Variant::Paper, &[2.5e-4]).unwrap();
        assert_targets(case, Variant::Paper, 2.5e-4, &e[0]);
    }
}

/// Known limit: on the undamped paper cases at 1 ms the body's pitch is off by more than the
/// 0.2 % target. A wheel that rolls onto a deck end puts its load on the pier top at once; the
/// pier rings axially (71 Hz in example 1, 48 Hz in example 2) and, undamped, keeps ringing.
/// The trapezoidal rule's period error, (ω·dt)²/12, is 1.7 % per cycle at 71 Hz and 1 ms, so
/// after the 33 cycles before the rear axle arrives the ringing's phase is wrong by half a
/// cycle. The crossing keeps the
/// deck end's displacement in the wheel's spring offset (`contact.continuous`), so the rear
/// wheel carries that phase error, some 10–20 µm, for the rest of the run. Piers 100 times
/// stiffer, whose tops hardly move, remove it: the same case then meets the body target.
#[test]
fn known_limit_the_undamped_pier_ringing_reaches_the_body_through_the_crossing() {
    let case = PaperCase::Ex1Case1;
    let phi = group("phi");
    let paper = errors_at(case, Variant::Paper, &[1e-3]).unwrap()[0][phi];
    assert!(paper > 2e-3, "ex1-1 pitch at 1 ms: {:.4} %", 100.0 * paper);
    let stiff = errors_at(case, Variant::StiffPiers, &[1e-3]).unwrap()[0][phi];
    assert!(
        stiff <= 2e-3,
        "ex1-1 stiff piers pitch: {:.4} %",
        100.0 * stiff
    );
}

/// The bridge in all its modes, the resolved ones stepped exactly: at 1 ms every target is met
/// on the five paper cases, against the finite-element bridge's own converged solution
/// (trapezoidal rule at 1.25e-5 s: the same model by another scheme). The largest figures
/// (docs/validation.md): body u3 0.053 % (ex1-2), deck u 0.196 % pointwise and 0.033 % through
/// the average (ex1-2).
#[test]
fn exact_modal_steps_meet_the_targets_at_one_millisecond() {
    for case in PaperCase::ALL {
        let e = errors_against(case, Variant::ModalExact, &[1e-3], Variant::Paper).unwrap();
        assert_targets(case, Variant::ModalExact, 1e-3, &e[0]);
    }
}

/// The paper's cases start with the front wheel on the deck end, so that the wheels' crossings
/// fall on or near step ends. Started elsewhere, a crossing falls anywhere inside a step; the
/// exact rule lands it on a part's start (`Simulation::substep_landing`), and the targets hold
/// wherever it falls. Stepped across instead, ex2-1 started 0.37 m before the deck gave body
/// u3 0.25 % (its rear axle left the deck 0.2 µs before a step's end).
#[test]
fn exact_modal_steps_meet_the_targets_wherever_the_crossings_fall() {
    let case = PaperCase::Ex2Case1;
    for x0 in [-0.005, -0.13, -0.37, -0.5] {
        let e = errors_from(case, Variant::ModalExact, 1e-3, Variant::Paper, x0).unwrap();
        assert_targets(case, Variant::ModalExact, 1e-3, &e);
    }
}

/// With the crossings landed, the body's channels and the deck's u converge at second order on
/// the five cases: the observed order between 1 ms and 0.25 ms is at least 1.8 (1.85-3.04).
/// Deck w and the averaged channels are left out: by 0.25 ms their errors reach the
/// reference's own (about 0.002 %), where no order can be read.
#[test]
fn exact_modal_steps_converge_at_second_order() {
    for case in PaperCase::ALL {
        let e = errors_against(case, Variant::ModalExact, &[1e-3, 2.5e-4], Variant::Paper).unwrap();
        for name in ["v3", "phi", "u3", "u"] {
            let order = (e[0][group(name)] / e[1][group(name)]).log2() / 2.0;
            assert!(
                order >= 1.8,
                "{} exact {name}: order {order:.2}",
                case.name()
            );
        }
    }
}
