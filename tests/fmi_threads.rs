//! Concurrency: 8 instances stepping at the same time in 8 threads (each instance used by one
//! thread only, as FMI 2.0 requires) give bit-identical outputs to the same runs done one
//! after another. The FMU has no global mutable state and runs the solver with `Par::Seq`.
#![cfg(not(all(target_vendor = "apple", target_arch = "aarch64")))]
mod fmi_support;

use fmi_support::*;

const N: usize = 8;
const STEPS: usize = 150;
const H: f64 = 0.01;

/// One run: instance `k` has its own speed and braking pattern; returns every output's bits
/// after every step.
fn run(k: usize) -> Vec<Vec<u64>> {
    let f = Fmu::new(&format!("thread{k}"));
    f.ok(f.set_real("vehicle.v0", 20.0 + k as f64));
    unsafe {
        use vehicle_bridge::fmi2::exports::*;
        f.ok(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0));
        f.ok(fmi2EnterInitializationMode(f.c));
        f.ok(fmi2ExitInitializationMode(f.c));
    }
    (0..STEPS)
        .map(|i| {
            let a0 = if (i / 20 + k) % 2 == 0 { -3.0 } else { 1.5 };
            f.ok(f.set_real("a0", a0));
            f.ok(f.step(i as f64 * H, H));
            f.output_bits()
        })
        .collect()
}

#[test]
fn concurrent_instances_match_sequential_runs_bit_for_bit() {
    let sequential: Vec<_> = (0..N).map(run).collect();
    let barrier = std::sync::Arc::new(std::sync::Barrier::new(N));
    let handles: Vec<_> = (0..N)
        .map(|k| {
            let b = barrier.clone();
            std::thread::spawn(move || {
                b.wait();
                run(k)
            })
        })
        .collect();
    let concurrent: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    for k in 0..N {
        assert_eq!(concurrent[k], sequential[k], "instance {k} differs");
    }
    // The runs differ from each other (the comparison is not trivially equal).
    assert_ne!(sequential[0], sequential[1]);
}
