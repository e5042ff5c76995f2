//! No allocation in a tick (issue 17): once its buffers are sized, a tick of the engine (computed
//! muscle control choosing the excitations, then the step) allocates nothing, on fitted paths
//! and on exact ones, and with the elastic-tendon Millard law (its fibre states stepped in the
//! tick), under the default integrator (the generalized-α method), RK4, Verlet and the kick,
//! and [`Integrator::IMPLICIT_FAST`]. Counted by a global allocator that counts while armed.

use sinew_engine::{ControllerChoice, Integrator, MuscleLaw, PathModel, Simulation, SimulationOptions, TargetFrame};
use sinew_model::embedded;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;

static ARMED: AtomicBool = AtomicBool::new(false);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is passed on to the system allocator unchanged; the counter is atomic.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ARMED.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ARMED.load(Ordering::Relaxed) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by `f`.
fn counted(f: impl FnOnce()) -> usize {
    ALLOCATIONS.store(0, Ordering::Relaxed);
    ARMED.store(true, Ordering::Relaxed);
    f();
    ARMED.store(false, Ordering::Relaxed);
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// Allocations in 500 ticks of MoBL-ARMS on `path_model` under `integrator`, computed muscle control following a
/// moving target (period π s), after one whole period that sizes every buffer: the exact paths'
/// work buffers grow (by doubling) to the most wrap candidates any pose of the motion asks for,
/// so a tick allocates nothing once the motion has been through its poses.
fn allocations_in_ticks(path_model: PathModel, muscle_law: MuscleLaw, integrator: Integrator) -> usize {
    let model = embedded::default_model();
    let mut sim = Simulation::new(&model, SimulationOptions { path_model, muscle_law, integrator, ..SimulationOptions::default() }).unwrap();
    let mut controller = ControllerChoice::default().build(&sim);
    let n = sim.coordinates().len();
    let mut frame = TargetFrame::still(sim.coordinates());
    let mut excitations = vec![0.0; sim.muscle_names().len()];
    let rest = sim.coordinates().to_vec();
    let mut tick = |sim: &mut Simulation, k: usize| {
        let t = k as f64 * 1e-3;
        for j in 0..n {
            frame.pose[j] = rest[j] + 0.3 * (2.0 * t + j as f64).sin();
            frame.velocity[j] = 0.6 * (2.0 * t + j as f64).cos();
        }
        controller.excite(sim, &frame, &mut excitations);
        sim.set_excitations(&excitations).unwrap();
        sim.step().unwrap();
    };
    let period = (std::f64::consts::PI / 1e-3).ceil() as usize;
    for k in 0..period {
        tick(&mut sim, k);
    }
    counted(|| {
        for k in period..period + 500 {
            tick(&mut sim, k);
        }
    })
}

// One test: the counter is global, and tests of one binary run on parallel threads.
#[test]
fn a_tick_allocates_nothing() {
    let default = Integrator::default();
    let fitted = allocations_in_ticks(PathModel::Fitted, MuscleLaw::MuJoCo, default);
    let exact = allocations_in_ticks(PathModel::Exact, MuscleLaw::MuJoCo, default);
    let elastic = allocations_in_ticks(PathModel::Fitted, MuscleLaw::Millard2012Elastic, default);
    let verlet = allocations_in_ticks(PathModel::Fitted, MuscleLaw::MuJoCo, Integrator::VERLET_KICK);
    let implicit_fast = allocations_in_ticks(PathModel::Fitted, MuscleLaw::MuJoCo, Integrator::IMPLICIT_FAST);
    let rk4 = allocations_in_ticks(PathModel::Fitted, MuscleLaw::MuJoCo, Integrator::RUNGE_KUTTA_4);
    assert_eq!(
        (fitted, exact, elastic, verlet, implicit_fast, rk4),
        (0, 0, 0, 0, 0, 0),
        "allocations in 500 ticks on fitted, exact paths, with elastic tendons (the default integrator), under Verlet and the kick, implicit fast, RK4"
    );
}
