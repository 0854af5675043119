//! The floor of a step of example 2 under the FMU's default time rule (all 93 modes, each
//! stepped exactly where ω·dt ≤ 1), timed at this machine's rates next to the step itself in
//! alternated rounds.
//!
//! ```text
//! cargo bench --bench floor               # 9 rounds (about 10 s)
//! cargo bench --bench floor -- --quick    # 2 rounds
//! ```
//!
//! Whatever its arrangement, a step of the modal bridge with J shape DOFs under its wheels
//! (12 for a two-axle vehicle whose wheels stand in different elements: w, θ at two nodes for
//! the vertical contact, u at two for the longitudinal one) must
//! 1. form every mode's free end displacement from its start state (d, v, a, three
//!    coefficients) and project it on the J DOFs (their rows of Φ): 6 + J loads, 1 store and
//!    5 + 2J flops per mode;
//! 2. once the contact system is solved, spread the contact loads back over the modes through
//!    the same rows and update the state (the free displacement, the compliance and six more
//!    coefficients): 10 + J loads, 3 stores and 12 + 2J flops per mode.
//!
//! The contact system lies between them, so they are two passes. The floor is those two passes
//! (the projections four rows at a time, in four-lane partial sums; the spread a balanced sum;
//! no bounds checks) on synthetic values of the same sizes, and nothing else: the contact
//! system, the vehicle's products and the wheels' shapes are left out, so no step reaches it.
use std::hint::black_box;
use std::time::Instant;

use vbi_physics::{AccelerationInput, ModeIntegration, Simulation, SimulationConfig};

/// Shape DOFs under the paper vehicle's two wheels.
const J: usize = 12;

/// The data of the two passes for `r` modes.
struct Floor {
    r: usize,
    state: [Vec<f64>; 3],
    end: [Vec<f64>; 3],
    free_coefficients: [Vec<f64>; 3],
    update_coefficients: [Vec<f64>; 7],
    rows: Vec<Vec<f64>>,
    free: Vec<f64>,
}

fn values(r: usize, seed: usize) -> Vec<f64> {
    (0..r)
        .map(|i| 0.5 + ((i * 7919 + seed * 104_729) % 1000) as f64 * 1e-3)
        .collect()
}

/// `Σ_k rows[k]·x` for four rows in one pass, four modes apart.
fn project4(rows: [&[f64]; 4], x: &[f64]) -> [f64; 4] {
    let mut sums = [[0.0; 4]; 4];
    let whole = x.len() / 4 * 4;
    for i in (0..whole).step_by(4) {
        for (sum, row) in sums.iter_mut().zip(&rows) {
            for l in 0..4 {
                sum[l] += row[i + l] * x[i + l];
            }
        }
    }
    sums.map(|s| (s[0] + s[1]) + (s[2] + s[3]))
}

impl Floor {
    fn new(r: usize) -> Floor {
        Floor {
            r,
            state: [values(r, 1), values(r, 2), values(r, 3)],
            end: [vec![0.0; r], vec![0.0; r], vec![0.0; r]],
            free_coefficients: [values(r, 4), values(r, 5), values(r, 6)],
            update_coefficients: std::array::from_fn(|k| values(r, 7 + k)),
            rows: (0..J).map(|k| values(r, 20 + k)).collect(),
            free: vec![0.0; r],
        }
    }

    /// Pass 1: the free displacement, then its projections on the J DOFs four rows at a
    /// time (more sums at once than the registers hold would spill).
    fn project(&mut self) -> [f64; J] {
        let r = self.r;
        let [d, v, a] = &self.state;
        let [c0, c1, c2] = &self.free_coefficients;
        let (d, v, a, c0, c1, c2) = (&d[..r], &v[..r], &a[..r], &c0[..r], &c1[..r], &c2[..r]);
        let free = &mut self.free[..r];
        for i in 0..r {
            free[i] = c0[i] * d[i] + c1[i] * v[i] + c2[i] * a[i];
        }
        let mut out = [0.0; J];
        for (k, group) in out.chunks_exact_mut(4).enumerate() {
            let rows = std::array::from_fn(|j| &self.rows[4 * k + j][..r]);
            group.copy_from_slice(&project4(rows, free));
        }
        out
    }

    /// Pass 2: the contact loads spread over the modes (a balanced sum), and the update into
    /// `end` (the start state is left as it is, so that every repetition does the same).
    fn update(&mut self, loads: &[f64; J]) {
        let r = self.r;
        let [d, v, a] = &self.state;
        let (d, v, a) = (&d[..r], &v[..r], &a[..r]);
        let [d1, v1, a1] = &mut self.end;
        let (d1, v1, a1) = (&mut d1[..r], &mut v1[..r], &mut a1[..r]);
        let [inverse, vq, vv, va, vp, damping, w2] = &self.update_coefficients;
        let (inverse, vq, vv, va) = (&inverse[..r], &vq[..r], &vv[..r], &va[..r]);
        let (vp, damping, w2) = (&vp[..r], &damping[..r], &w2[..r]);
        let free = &self.free[..r];
        let rows: [&[f64]; J] = std::array::from_fn(|k| &self.rows[k][..r]);
        for i in 0..r {
            let t: [f64; J] = std::array::from_fn(|k| loads[k] * rows[k][i]);
            let p1 = (((t[0] + t[1]) + (t[2] + t[3])) + ((t[4] + t[5]) + (t[6] + t[7])))
                + ((t[8] + t[9]) + (t[10] + t[11]));
            let q1 = free[i] + inverse[i] * p1;
            let v_end = vq[i] * d[i] + vv[i] * v[i] + va[i] * a[i] + vp[i] * p1;
            (d1[i], v1[i], a1[i]) = (q1, v_end, p1 - damping[i] * v_end - w2[i] * q1);
        }
    }

    /// The two passes `steps` times (µs per step).
    fn time(&mut self, steps: usize) -> f64 {
        let t = Instant::now();
        for _ in 0..steps {
            black_box(&mut self.state);
            let y = self.project();
            self.update(black_box(&y));
            black_box(&self.end);
        }
        t.elapsed().as_secs_f64() * 1e6 / steps as f64
    }
}

/// Example 2's 5 s case under the default time rule, a fresh simulation (µs per step).
fn time_step(config: &SimulationConfig) -> f64 {
    let mut sim = Simulation::new(config.clone()).expect("build");
    let inputs = [AccelerationInput::held(-2.0)];
    let steps = 5000;
    let t = Instant::now();
    for _ in 0..steps {
        sim.step(config.dt, &inputs).expect("step");
    }
    black_box(sim.state().bridge.d[0]);
    t.elapsed().as_secs_f64() * 1e6 / steps as f64
}

fn main() {
    let quick =
        std::env::args().any(|a| a == "--quick") || std::env::var_os("VB_BENCH_QUICK").is_some();
    let rounds = if quick { 2 } else { 9 };
    let mut config = SimulationConfig::paper_example2();
    config.mode_integration = ModeIntegration::from_name("auto").expect("a rule");
    let probe = Simulation::new(config.clone()).expect("build");
    let r = probe.state().bridge.d.len();
    let mut floor = Floor::new(r);
    let (mut best_floor, mut best_step) = (f64::MAX, f64::MAX);
    time_step(&config); // warm-up
    for _ in 0..rounds {
        best_floor = best_floor.min(floor.time(5000));
        best_step = best_step.min(time_step(&config));
    }
    // Pass 1 as timed reads the free displacement once more per group of four rows.
    let loads = (6 + J + J / 4) + (10 + J);
    let flops = (5 + 2 * J) + (12 + 2 * J);
    println!(
        "# floor: example 2, {r} modes, J = {J} shape DOFs, best of {rounds} alternated rounds"
    );
    println!(
        "per step: {} loads and {} stores of 8 bytes ({:.1} kB), {} flops",
        r * loads,
        r * 4,
        (r * (loads + 4) * 8) as f64 / 1e3,
        r * flops
    );
    println!("| floor µs/step | step µs/step | step ÷ floor |");
    println!("|---:|---:|---:|");
    println!(
        "| {best_floor:.3} | {best_step:.3} | {:.2} |",
        best_step / best_floor
    );
}
