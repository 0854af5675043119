//! Time to synthesize an ISO 8608 random road (`RoadProfile::iso8608`, done once at
//! fmi2ExitInitializationMode), against the direct sum of 1000 cosines per sample it replaced.
//! Run: `cargo bench --bench road_synthesis` (docs/performance.md, "Road synthesis").
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;
use vbi_physics::roughness::{Iso8608, RoadProfile};

/// A class-C road (Gd = 64e-6 m³) sampled every 1/80 m (nMax = 10 cycle/m, the FMU's default).
fn spec(samples: usize) -> Iso8608 {
    Iso8608 {
        gd_n0: 64e-6,
        waviness: 2.0,
        n_min: 0.011,
        n_max: 10.0,
        seed: 3,
        x_start: 0.0,
        x_end: (samples - 1) as f64 / 80.0,
        dx: 1.0 / 80.0,
    }
}

/// Best of `reps` wall-clock times (s).
fn best(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    println!("| samples | road length | iso8608 | direct sum of cosines | ratio |");
    println!("|---------|-------------|---------|-----------------------|-------|");
    for samples in [10_000, 100_000, 1_000_000] {
        let s = spec(samples);
        let fast = best(3, || {
            black_box(RoadProfile::iso8608(&s).unwrap());
        });
        let harmonics = s.harmonics();
        // The direct sum is timed on at most 1e5 samples and scaled (it is linear in them).
        let n_direct = samples.min(100_000);
        let direct = best(1, || {
            let r: Vec<f64> = (0..n_direct)
                .map(|i| {
                    let x = i as f64 * s.dx;
                    harmonics
                        .iter()
                        .map(|&(n, amp, phase)| amp * (2.0 * PI * n * x + phase).cos())
                        .sum()
                })
                .collect();
            black_box(r);
        }) * samples as f64
            / n_direct as f64;
        println!(
            "| {samples:>7} | {:>8.0} m  | {:>5.3} s | {:>19.3} s | {:>4.0}x |",
            s.x_end,
            fast,
            direct,
            direct / fast
        );
    }
}
