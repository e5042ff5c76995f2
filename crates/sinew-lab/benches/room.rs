//! The living lab's tick with the room (issue 17's per-stage breakdown, the room's part): the
//! door task of `sinew/Door-v0` (`assets/scenarios/door_task.ron`: MoBL-ARMS on the fitted
//! paths, the hand holding a 20 kg sliding door's handle), every muscle at excitation 0.1.
//!
//! `cargo bench -p sinew-lab --bench room`
//!
//! - the person's half, `Person::act`: Activation, MuscleForce, ExternalForce (the grasp
//!   spring's and contacts' loads on the hand) and the skeleton's Step;
//! - the room's half, `step_room`: the hand proxy driven, rapier's step of the room (door on
//!   its rail, friction, latch), the reaction read back;
//! - the whole tick (`Lab::step` is the two halves), as `sinew/Door-v0` runs ten of them an
//!   environment step.
//!
//! Each is timed over running ticks (the state moves on, as in use); the lab starts over from
//! the task's pose every 300 ticks (0.3 s, an episode of the environment at its ten ticks a
//! step), the reset not timed.

use criterion::{criterion_group, criterion_main, Criterion};
use sinew_lab::{step_room, Lab};
use std::time::{Duration, Instant};

/// Ticks between restarts.
const EPISODE: u64 = 300;

fn door_task() -> (Lab, Vec<f64>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/scenarios/door_task.ron");
    let loaded = sinew_lab::load(path).expect("the door task loads");
    let model = sinew_model::embedded::default_model();
    let sim = sinew_engine::Simulation::new(&model, loaded.scenario.simulation_options()).expect("the default model simulates");
    let (free, defaults) = (sim.coordinate_names().to_vec(), sim.coordinates().to_vec());
    let start = sinew_lab::motion::TargetMotion::new(&loaded, &model, &free, &defaults).expect("the task's motion").at(0.0);
    let lab = Lab::new(&loaded, &model, sim, &start).expect("the task's room");
    (lab, start)
}

/// Which halves of the tick are timed.
#[derive(Clone, Copy)]
struct Timed {
    person: bool,
    room: bool,
}

/// Runs `iters` ticks of `lab` at excitations `u`, restarting every [`EPISODE`] ticks; the
/// time spent in the halves `timed` asks for.
fn ticks(lab: &mut Lab, start: &[f64], u: &[f64], iters: u64, timed: Timed) -> Duration {
    let mut spent = Duration::ZERO;
    for i in 0..iters {
        if i % EPISODE == 0 {
            lab.reset(start).expect("the task starts over");
        }
        let (person, scene) = lab.parts_mut();
        let began = Instant::now();
        person.act(scene, u).expect("the arm stays finite");
        let acted = Instant::now();
        step_room(scene, &mut [person]).expect("the room steps");
        let stepped = Instant::now();
        if timed.person {
            spent += acted - began;
        }
        if timed.room {
            spent += stepped - acted;
        }
    }
    spent
}

fn room(c: &mut Criterion) {
    let (mut lab, start) = door_task();
    let u = vec![0.1; lab.simulation().muscle_names().len()];
    let mut group = c.benchmark_group("lab_tick_door_task");
    for (name, timed) in [
        ("person's half (Person::act)", Timed { person: true, room: false }),
        ("room's half (step_room: rapier)", Timed { person: false, room: true }),
        ("whole tick (Lab::step)", Timed { person: true, room: true }),
    ] {
        group.bench_function(name, |b| b.iter_custom(|iters| ticks(&mut lab, &start, &u, iters, timed)));
    }
    group.finish();
}

criterion_group!(benches, room);
criterion_main!(benches);
