//! A Newmark step on the production (low-rank) path allocates nothing: the factorization,
//! the column cache and every scratch vector are built once at construction. Checked with a
//! counting global allocator over a run in which the wheels enter the deck, cross many
//! elements (new columns of the inverse), brake, and one wheel leaves the deck.
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use vehicle_bridge::physics::{AccelerationInput, Simulation, SimulationConfig};

struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: delegates to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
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
    COUNTING.store(true, Ordering::SeqCst);
    for _ in 0..3500 {
        sim.step(1e-3, &braking).unwrap();
    }
    COUNTING.store(false, Ordering::SeqCst);
    let n = ALLOCATIONS.load(Ordering::SeqCst);
    let v = sim.vehicle(0);
    assert!(
        v.motion.d > 120.0,
        "the front wheel should have left the deck: x = {}",
        v.motion.d
    );
    assert!(sim.counters().column_solves > 20);
    assert_eq!(n, 0, "{n} allocations in 3500 steps");
}
