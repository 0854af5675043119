//! A Newmark step on the production (low-rank) path allocates nothing: the factorization,
//! the column cache and every scratch vector are built once at construction. Checked with a
//! counting global allocator over a run in which the wheels enter the deck, cross many
//! elements (new columns of the inverse), brake, and one wheel leaves the deck.
//!
//! The same holds with several vehicles of every kind (the mixed traffic of `mixed_traffic`:
//! entries from the approach, a stop on the deck, a ramped a0, a train of mixed cars).
//!
//! Only the test's own thread counts: an allocation on another thread (libtest's main thread,
//! say) could land inside the counted window; seen once in a CI run, 4 allocations in a run
//! that took 0.13 s instead of the usual 0.01 s. The solver runs on the calling thread (faer
//! without parallelism), so nothing of the step is missed.
mod mixed_traffic;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use vbi_physics::{AccelerationInput, Simulation, SimulationConfig};

struct Counting;

thread_local! {
    /// Whether allocations on this thread are counted (const-initialized: reading it never
    /// allocates, and it has no destructor).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    /// Allocations counted on this thread (per thread, so that the tests, which libtest runs
    /// on threads of their own, do not count each other's).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn counting() -> bool {
    COUNTING.try_with(Cell::get).unwrap_or(false)
}

fn count_one() {
    if counting() {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
    }
}

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: delegates to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steps_do_not_allocate() {
    let mut config = SimulationConfig::paper_example2();
    config.vehicles[0].v0 = 40.0;
    config.vehicles[0].x0 = -5.0; // enters the deck during the run
    let mut sim = Simulation::new(config).unwrap();
    let braking = [AccelerationInput::held(-2.0)];
    sim.step(1e-3, &braking).unwrap(); // first step outside the count
    COUNTING.with(|c| c.set(true));
    for _ in 0..3500 {
        sim.step(1e-3, &braking).unwrap();
    }
    COUNTING.with(|c| c.set(false));
    let n = allocations();
    let v = sim.vehicle(0).two_axle();
    assert!(
        v.motion.d > 120.0,
        "the front wheel should have left the deck: x = {}",
        v.motion.d
    );
    assert!(sim.counters().column_solves > 20);
    assert_eq!(n, 0, "{n} allocations in 3500 steps");
}

#[test]
fn steps_with_vehicles_of_every_kind_do_not_allocate() {
    let mut config = SimulationConfig::paper_example2();
    config.vehicles = mixed_traffic::fleet();
    let mut sim = Simulation::new(config).unwrap();
    let mut inputs = vec![AccelerationInput::default(); sim.vehicles().len()];
    mixed_traffic::inputs(0.0, &mut inputs);
    sim.step(1e-3, &inputs).unwrap(); // first step outside the count
    COUNTING.with(|c| c.set(true));
    for _ in 0..4000 {
        mixed_traffic::inputs(sim.time(), &mut inputs);
        sim.step(1e-3, &inputs).unwrap();
    }
    COUNTING.with(|c| c.set(false));
    let n = allocations();
    // The run did what it should: the moving force stopped on the deck, the train entered it.
    assert_eq!(sim.vehicle(2).motion().v, 0.0);
    assert!(sim.vehicle(3).motion().d > 20.0);
    assert!(sim.counters().column_solves > 20);
    assert_eq!(
        n,
        0,
        "{n} allocations in 4000 steps with {} vehicles",
        inputs.len()
    );
}

/// The exact time rule on the finite-element bridge (the FMU's default on example 2) allocates
/// nothing either while no wheel crosses a deck end. A substep in which one crosses builds the
/// step operators of its two parts (docs/model.md), so the run stays on the deck.
#[test]
fn exact_steps_between_crossings_do_not_allocate() {
    let mut config = SimulationConfig::paper_example2();
    config.mode_integration = vbi_physics::config::ModeIntegration::Exact;
    config.vehicles[0].x0 = 20.0; // both axles on the deck
    let mut sim = Simulation::new(config).unwrap();
    let braking = [AccelerationInput::held(-2.0)];
    sim.step(1e-3, &braking).unwrap(); // first step outside the count
    COUNTING.with(|c| c.set(true));
    for _ in 0..2500 {
        sim.step(1e-3, &braking).unwrap();
    }
    COUNTING.with(|c| c.set(false));
    let n = allocations();
    let x = sim.vehicle(0).motion().d;
    assert!((80.0..120.0).contains(&x), "the front axle at {x} m");
    assert_eq!(n, 0, "{n} allocations in 2500 exact steps");
}
