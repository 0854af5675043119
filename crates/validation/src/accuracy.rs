//! Accuracy per step: a paper case at a given dt against the same model at a converged dt, by
//! channel group, with one cause of error removed at a time ([`Variant`]). Used by the
//! `accuracy_study` binary and the accuracy test (`tests/accuracy_per_step.rs`).
use crate::cases::PaperCase;
use crate::study::{
    channels, moving_average, relative_difference, run_fe_with, Series, SAMPLE, WINDOW,
};
use vbi_physics::config::{
    BridgeModel, ModeIntegration, ModeSelection, SimulationConfig, MAX_MODES,
};
use vbi_physics::error::PhysicsError;

/// The step of the converged reference runs (s): 80 steps per millisecond. Halving it moves
/// the paper cases' body channels by at most 0.0022 % of their peaks, deck w and u by at most
/// 0.01 % (`accuracy_study --dts 1.25e-5 --ref-dt 6.25e-6`).
pub const REFERENCE_DT: f64 = 1.25e-5;

/// Runs `case` under `variant` with step `dt` (a divisor of [`SAMPLE`]), sampled every
/// [`SAMPLE`].
pub fn run(case: PaperCase, variant: Variant, dt: f64) -> Result<Series, PhysicsError> {
    run_fe_with(
        case,
        dt,
        |config| variant.adjust(config),
        |t| variant.a0(case, t),
    )
}

/// Per group of [`GROUPS`], the error of `case` under `variant` at each of `dts` against the
/// same at [`REFERENCE_DT`] (see [`errors`]).
pub fn errors_at(
    case: PaperCase,
    variant: Variant,
    dts: &[f64],
) -> Result<Vec<[f64; GROUPS.len()]>, PhysicsError> {
    errors_against(case, variant, dts, variant)
}

/// As [`errors_at`], against `reference` (another variant of the same model, e.g. another
/// scheme) at [`REFERENCE_DT`].
pub fn errors_against(
    case: PaperCase,
    variant: Variant,
    dts: &[f64],
    reference: Variant,
) -> Result<Vec<[f64; GROUPS.len()]>, PhysicsError> {
    let reference = run(case, reference, REFERENCE_DT)?;
    dts.iter()
        .map(|&dt| Ok(errors(case, &run(case, variant, dt)?, &reference)))
        .collect()
}

/// As [`errors_against`] at one `dt`, with the vehicle started at `x0` (m; the paper's cases
/// start the front axle on the deck end) in the run and the reference alike.
pub fn errors_from(
    case: PaperCase,
    variant: Variant,
    dt: f64,
    reference: Variant,
    x0: f64,
) -> Result<[f64; GROUPS.len()], PhysicsError> {
    let run = |variant: Variant, dt: f64| {
        let adjust = |config: &mut SimulationConfig| {
            variant.adjust(config);
            config.vehicles[0].x0 = x0;
        };
        run_fe_with(case, dt, adjust, |t| variant.a0(case, t))
    };
    Ok(errors(
        case,
        &run(variant, dt)?,
        &run(reference, REFERENCE_DT)?,
    ))
}

/// The index of group `name` in [`GROUPS`].
///
/// # Panics
/// If there is no such group (a caller's typo).
pub fn group(name: &str) -> usize {
    GROUPS
        .iter()
        .position(|g| *g == name)
        .unwrap_or_else(|| panic!("no channel group {name}"))
}

/// The compared channel groups, in the order [`errors`] returns them.
pub const GROUPS: [&str; 10] = [
    "v3",
    "phi",
    "u3",
    "w",
    "w_avg",
    "u",
    "u_avg",
    "pier_w_avg",
    "R_avg",
    "Rx_avg",
];

/// A change to a paper case that removes one candidate cause of error.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// The case as it is.
    Paper,
    /// a0 = 0 throughout: the case's bridge and vehicle at the initial speed.
    Steady,
    /// Contact springs of 3.85e8 N/m, whose wheel modes a 1 ms step resolves.
    Soft,
    /// 24 deck elements per span.
    Fine,
    /// 2 % Rayleigh damping on the first two modes (the paper's cases are undamped).
    Damped,
    /// The paper's literal switching at the deck ends (`contact_continuous = false`).
    Literal,
    /// Piers 100 times stiffer (E), whose tops hardly move: a crossing finds the deck end
    /// where it was.
    StiffPiers,
    /// The bridge in all its modes (`solver.bridge = "modal"`, every mode kept), stepped by
    /// Newmark's rule: the finite-element bridge in other coordinates.
    Modal,
    /// The bridge in all its modes, the resolved ones stepped exactly
    /// (`solver.modalIntegration = "exact"`).
    ModalExact,
}

impl Variant {
    /// Every variant.
    pub const ALL: [Variant; 9] = [
        Variant::Paper,
        Variant::Steady,
        Variant::Soft,
        Variant::Fine,
        Variant::Damped,
        Variant::Literal,
        Variant::StiffPiers,
        Variant::Modal,
        Variant::ModalExact,
    ];

    /// The variant's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Paper => "paper",
            Variant::Steady => "steady",
            Variant::Soft => "soft",
            Variant::Fine => "fine",
            Variant::Damped => "damped",
            Variant::Literal => "literal",
            Variant::StiffPiers => "stiff-piers",
            Variant::Modal => "modal",
            Variant::ModalExact => "modal-exact",
        }
    }

    /// The variant named `name`.
    pub fn from_name(name: &str) -> Option<Variant> {
        Variant::ALL.into_iter().find(|v| v.name() == name)
    }

    /// Applies the variant to a case's configuration: each is stepped by Newmark's rule (the
    /// paper's scheme, whose causes of error the study separates) but
    /// [`ModalExact`](Variant::ModalExact), which is the FMU's default on the paper's bridges.
    pub fn adjust(self, config: &mut SimulationConfig) {
        config.mode_integration = ModeIntegration::Newmark;
        match self {
            Variant::Paper | Variant::Steady => {}
            Variant::Soft => {
                for v in &mut config.vehicles {
                    let p = v.two_axle_mut();
                    p.contact_k1 = 3.85e8;
                    p.contact_k2 = 3.85e8;
                    p.contact_kx1 = 3.85e8;
                    p.contact_kx2 = 3.85e8;
                }
            }
            Variant::Fine => config.bridge.elements_per_span = 24,
            Variant::Damped => config.bridge.damping_ratio = 0.02,
            Variant::Literal => config.contact_continuous = false,
            Variant::StiffPiers => config.bridge.pier.e *= 100.0,
            Variant::Modal => config.bridge_model = every_mode(),
            Variant::ModalExact => {
                config.bridge_model = every_mode();
                config.mode_integration = ModeIntegration::Exact;
            }
        }
    }

    /// a0 at time t under the variant.
    pub fn a0(self, case: PaperCase, t: f64) -> f64 {
        match self {
            Variant::Steady => 0.0,
            _ => case.acceleration_at(t),
        }
    }
}

/// A modal bridge with every mode (the count is capped at the DOF count).
fn every_mode() -> BridgeModel {
    BridgeModel::Modal(ModeSelection::Count(MAX_MODES))
}

/// Per group of [`GROUPS`]: the largest difference over time between `run` and `reference`
/// relative to the reference channel's peak, the worst channel of the group. Body channels
/// (v3, phi, u3) are compared sample by sample; deck w and u both sample by sample (`w`, `u`)
/// and through the [`WINDOW`] centred moving average (`w_avg`, `u_avg`), the worst sensor;
/// contact forces through the average. A deck w sensor over a pier is the pier's shortening,
/// which carries the wheel's fast modes: it has its own group, through the average
/// (`pier_w_avg`).
pub fn errors(case: PaperCase, run: &Series, reference: &Series) -> [f64; GROUPS.len()] {
    let mut out = [0.0_f64; GROUPS.len()];
    for (c, channel) in channels(case).iter().enumerate() {
        let point = || relative_difference(&run.values[c], &reference.values[c]);
        let averaged = || {
            relative_difference(
                &moving_average(&run.values[c], SAMPLE, WINDOW),
                &moving_average(&reference.values[c], SAMPLE, WINDOW),
            )
        };
        let name = channel.name.as_str();
        let mut worst = |name: &str, value: f64| {
            let i = group(name);
            out[i] = out[i].max(value);
        };
        match name {
            "vehicle.v3" => worst("v3", point()),
            "vehicle.phi" => worst("phi", point()),
            "vehicle.u3" => worst("u3", point()),
            "contact.R1" | "contact.R2" => worst("R_avg", averaged()),
            "contact.R1x" | "contact.R2x" => worst("Rx_avg", averaged()),
            _ if name.ends_with(".w") => {
                if channel.windowed {
                    worst("pier_w_avg", averaged());
                } else {
                    worst("w", point());
                    worst("w_avg", averaged());
                }
            }
            _ if name.ends_with(".u") => {
                worst("u", point());
                worst("u_avg", averaged());
            }
            _ => {}
        }
    }
    out
}
