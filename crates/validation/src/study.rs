//! Running the paper's validation cases with the FE scheme and with the semi-theoretical
//! scheme, and comparing them channel by channel (used by the validation test and the study
//! in `docs/validation.md`).
//!
//! Channels that carry the fast (≈1 kHz) wheel modes — the wheel displacements and the
//! contact forces — alias when sampled every millisecond, so, as the contract says, they are
//! compared through centred moving averages over [`WINDOW`] seconds; the deck and body
//! channels are compared sample by sample. A channel's difference is its largest absolute
//! difference over the run divided by the reference channel's peak magnitude.
use crate::cases::PaperCase;
use crate::semi_analytical::{SemiAnalytical, SemiAnalyticalConfig};
use vbi_physics::config::SimulationConfig;
use vbi_physics::coupled::{AccelerationInput, Simulation};
use vbi_physics::error::PhysicsError;
use vbi_physics::outputs::DeckResponse;
use vbi_physics::TwoAxleResponse;

/// Averaging window for the wheel and contact channels (s).
pub const WINDOW: f64 = 0.02;

/// Sampling interval of the compared series (s).
pub const SAMPLE: f64 = 1e-3;

/// A compared channel: its name and whether it is compared through window averages.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Name, as the FMU output.
    pub name: String,
    /// True for the fast wheel and contact channels.
    pub windowed: bool,
}

/// Sampled channels of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// One vector per channel, same order as [`channels`].
    pub values: Vec<Vec<f64>>,
}

/// The compared channels of a case: deck w and u at each sensor (w windowed for a sensor over
/// a pier), the body's v3, phi, u3, then the windowed wheel channels v1, v2, u1, u2 and
/// contact forces R1, R2, R1x, R2x.
pub fn channels(case: PaperCase) -> Vec<Channel> {
    let mut out = Vec::new();
    let span = case.bridge().span_length;
    for (k, x) in case.sensors().into_iter().enumerate() {
        // Over a pier the deck's vertical displacement is the pier's axial shortening under
        // the wheel force right above it, so it carries the wheel's fast modes too.
        let on_pier = (x / span - (x / span).round()).abs() < 1e-9;
        out.push(Channel {
            name: format!("sensor[{}].w", k + 1),
            windowed: on_pier,
        });
        out.push(Channel {
            name: format!("sensor[{}].u", k + 1),
            windowed: false,
        });
    }
    for name in ["vehicle.v3", "vehicle.phi", "vehicle.u3"] {
        out.push(Channel {
            name: name.into(),
            windowed: false,
        });
    }
    for name in [
        "vehicle.v1",
        "vehicle.v2",
        "vehicle.u1",
        "vehicle.u2",
        "contact.R1",
        "contact.R2",
        "contact.R1x",
        "contact.R2x",
    ] {
        out.push(Channel {
            name: name.into(),
            windowed: true,
        });
    }
    out
}

fn sample(deck: impl Fn(f64) -> DeckResponse, v: &TwoAxleResponse, sensors: &[f64]) -> Vec<f64> {
    let mut row = Vec::new();
    for &x in sensors {
        let d = deck(x);
        row.push(d.w.d);
        row.push(d.u.d);
    }
    row.extend([
        v.v3.d, v.phi.d, v.u3.d, v.v1.d, v.v2.d, v.u1.d, v.u2.d, v.r1, v.r2, v.r1x, v.r2x,
    ]);
    row
}

fn push(series: &mut Series, t: f64, row: Vec<f64>) {
    series.times.push(t);
    for (c, v) in series.values.iter_mut().zip(row) {
        c.push(v);
    }
}

/// Accumulates the samples of one [`SAMPLE`] interval: point values for the deck and body
/// channels, the mean over the interval's steps for the windowed ones (so that their window
/// averages are those of the full-rate signal, not of an aliased 1 kHz sampling).
struct Sampler {
    windowed: Vec<bool>,
    sum: Vec<f64>,
    count: usize,
}

impl Sampler {
    fn new(case: PaperCase) -> Sampler {
        let windowed: Vec<bool> = channels(case).iter().map(|c| c.windowed).collect();
        Sampler {
            sum: vec![0.0; windowed.len()],
            windowed,
            count: 0,
        }
    }

    fn add(&mut self, row: &[f64]) {
        for (s, v) in self.sum.iter_mut().zip(row) {
            *s += v;
        }
        self.count += 1;
    }

    /// The sample at the end of the interval: `row` for point channels, the interval mean for
    /// windowed ones.
    fn finish(&mut self, row: Vec<f64>) -> Vec<f64> {
        let n = self.count.max(1) as f64;
        let out = row
            .iter()
            .zip(&self.sum)
            .zip(&self.windowed)
            .map(|((v, s), w)| if *w && self.count > 0 { s / n } else { *v })
            .collect();
        self.sum.iter_mut().for_each(|s| *s = 0.0);
        self.count = 0;
        out
    }
}

/// Steps a model through `case` with step `dt` (a divisor of [`SAMPLE`]) and a0 from `a0(t)`,
/// sampling every [`SAMPLE`]: `step(model, dt, a0)` advances it by dt, `row(model)` reads its
/// channels.
fn sampled_run<M>(
    case: PaperCase,
    dt: f64,
    model: &mut M,
    a0: impl Fn(f64) -> f64,
    mut step: impl FnMut(&mut M, f64, f64) -> Result<(), PhysicsError>,
    row: impl Fn(&M) -> Vec<f64>,
) -> Result<Series, PhysicsError> {
    let per_sample = (SAMPLE / dt).round() as usize;
    let mut series = Series {
        times: Vec::new(),
        values: vec![Vec::new(); channels(case).len()],
    };
    let mut sampler = Sampler::new(case);
    let n = (case.end_time() / SAMPLE).round() as usize;
    push(&mut series, 0.0, row(model));
    for i in 0..n {
        for j in 0..per_sample {
            let t = i as f64 * SAMPLE + j as f64 * dt;
            step(model, dt, a0(t))?;
            sampler.add(&row(model));
        }
        let values = sampler.finish(row(model));
        push(&mut series, (i + 1) as f64 * SAMPLE, values);
    }
    Ok(series)
}

/// Runs the FE scheme on `case` with `elements_per_span` and step `dt` (a divisor of
/// [`SAMPLE`]), sampled every [`SAMPLE`].
pub fn run_fe(case: PaperCase, elements_per_span: usize, dt: f64) -> Result<Series, PhysicsError> {
    run_fe_with(
        case,
        dt,
        |config| config.bridge.elements_per_span = elements_per_span,
        |t| case.acceleration_at(t),
    )
}

/// Runs the FE scheme on `case` with step `dt` (a divisor of [`SAMPLE`]) after `adjust` has
/// changed its configuration, with a0 from `a0(t)` (for studies that remove one cause of error
/// at a time), sampled every [`SAMPLE`].
pub fn run_fe_with(
    case: PaperCase,
    dt: f64,
    adjust: impl FnOnce(&mut SimulationConfig),
    a0: impl Fn(f64) -> f64,
) -> Result<Series, PhysicsError> {
    let mut config: SimulationConfig = case.config();
    adjust(&mut config);
    config.dt = dt;
    let mut sim = Simulation::new(config)?;
    let sensors = case.sensors();
    sampled_run(
        case,
        dt,
        &mut sim,
        a0,
        |sim, dt, a0| sim.step(dt, &[AccelerationInput::held(a0)]),
        |sim| sample(|x| sim.deck(x), &sim.vehicle(0).two_axle(), &sensors),
    )
}

/// Runs the semi-theoretical scheme on `case` with `elements_per_span` and step `dt` (a
/// divisor of [`SAMPLE`]), sampled every [`SAMPLE`].
pub fn run_semi(
    case: PaperCase,
    elements_per_span: usize,
    dt: f64,
) -> Result<Series, PhysicsError> {
    let fe = case.config();
    let mut config = SemiAnalyticalConfig::paper_example2();
    config.bridge = fe.bridge.clone();
    config.bridge.elements_per_span = elements_per_span;
    let vehicle = &fe.vehicles[0];
    config.vehicle = vehicle
        .two_axle()
        .expect("the paper cases are two-axle")
        .clone();
    config.x0 = vehicle.x0;
    config.v0 = vehicle.v0;
    config.dt = dt;
    let mut semi = SemiAnalytical::new(config)?;
    let sensors = case.sensors();
    sampled_run(
        case,
        dt,
        &mut semi,
        |t| case.acceleration_at(t),
        |semi, _, a0| semi.step(a0).map(|_| ()),
        |semi| sample(|x| semi.deck(x), &semi.vehicle(), &sensors),
    )
}

/// Centred moving average over `window` seconds (shorter at the ends).
pub fn moving_average(values: &[f64], dt: f64, window: f64) -> Vec<f64> {
    let half = ((window / dt) / 2.0).round() as usize;
    let n = values.len();
    let mut prefix = vec![0.0; n + 1];
    for (i, v) in values.iter().enumerate() {
        prefix[i + 1] = prefix[i] + v;
    }
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(n));
            (prefix[hi] - prefix[lo]) / (hi - lo) as f64
        })
        .collect()
}

/// Writes the sampled channels of a run as CSV: time, then one column per channel of
/// [`channels`].
pub fn write_series(path: &str, case: PaperCase, s: &Series) -> std::io::Result<()> {
    use std::fmt::Write as _;
    let mut text = String::from("time");
    for c in channels(case) {
        text.push(',');
        text.push_str(&c.name);
    }
    text.push('\n');
    for (i, t) in s.times.iter().enumerate() {
        let _ = write!(text, "{t:.6}");
        for col in &s.values {
            let _ = write!(text, ",{:.10e}", col[i]);
        }
        text.push('\n');
    }
    std::fs::write(path, text)
}

/// The largest |a − b| over the samples, relative to b's peak magnitude (absolute when b is
/// zero throughout).
pub fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let peak = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    if peak > 0.0 {
        diff / peak
    } else {
        diff
    }
}

/// Per channel: the largest difference between `run` and `reference`, relative to the
/// reference channel's peak magnitude.
pub fn relative_differences(
    case: PaperCase,
    run: &Series,
    reference: &Series,
) -> Vec<(Channel, f64)> {
    channels(case)
        .into_iter()
        .enumerate()
        .map(|(c, channel)| {
            let (a, b) = if channel.windowed {
                (
                    moving_average(&run.values[c], SAMPLE, WINDOW),
                    moving_average(&reference.values[c], SAMPLE, WINDOW),
                )
            } else {
                (run.values[c].clone(), reference.values[c].clone())
            };
            (channel, relative_difference(&a, &b))
        })
        .collect()
}
