//! Person-steps per second of many people of one model (MoBL-ARMS, 50 muscles on the fitted
//! paths, the default integrator) against one person alone: the running loop of
//! `sinew bench --people N` on one thread, without its threads. Each iteration is one 1 ms
//! tick of every person, its excitations set first (`sinew bench`'s pattern, person `p`'s
//! phase shifted by `0.37 p`, turned on by phasors as there), from 300 ticks in; criterion's
//! throughput is person-steps.
//!
//! `cargo bench -p sinew-engine --bench people`
//!
//! - one person, `Simulation::step`;
//! - 8, 32 and 64 people stepped together (`step_together` on batches of `batch_block_size`
//!   people, 16 with AVX-512, else 8; within them blocks of eight: fitted paths,
//!   MuscleForce and the generalized-α step in lanes of people, the end state's equations of
//!   motion in lanes);
//! - 64 people stepped together with only the paths and the end state's equations in lanes
//!   (`PeopleBatch::set_tick_in_lanes(false)`), and 64 people one by one.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sinew_engine::{batch_block_size, step_together, ArmModel, PeopleBatch, Simulation, SimulationOptions};
use std::f64::consts::TAU;
use std::sync::Arc;

/// A person and its excitation pattern's phasors `(cos, sin)` per muscle, turned by one tick's
/// angle each tick (so setting the excitations costs a few products, as in `sinew bench`).
struct Driven {
    people: Vec<Simulation>,
    phasors: Vec<Vec<(f64, f64)>>,
    turn: (f64, f64),
    excitations: Vec<f64>,
}

/// `count` people on one arm model, 300 ticks into the pattern.
fn people(count: usize) -> Driven {
    let model = sinew_model::embedded::default_model();
    let options = SimulationOptions::default();
    let arm = Arc::new(ArmModel::new(&model, options.path_model, options.muscle_law).expect("the default model builds"));
    let people: Vec<Simulation> = (0..count).map(|_| Simulation::on(arm.clone(), options).expect("the default model simulates")).collect();
    let n = people[0].muscle_names().len();
    let phasors = (0..count).map(|p| (0..n).map(|k| (TAU * k as f64 / n as f64 + 0.37 * p as f64).sin_cos()).map(|(s, c)| (c, s)).collect()).collect();
    let (sin, cos) = (TAU * options.dt).sin_cos();
    let mut driven = Driven { people, phasors, turn: (cos, sin), excitations: vec![0.0; n] };
    for _ in 0..300 {
        driven.excite();
        driven.people.iter_mut().for_each(|p| p.step().expect("the driven arm stays finite"));
    }
    driven
}

impl Driven {
    /// Every person's excitations `0.5 + 0.5 sin(2πt + 2πk/n + 0.37p)`, the phasors turned on.
    fn excite(&mut self) {
        let (cos, sin) = self.turn;
        for (person, phasors) in self.people.iter_mut().zip(&mut self.phasors) {
            for (u, z) in self.excitations.iter_mut().zip(phasors.iter_mut()) {
                *u = 0.5 + 0.5 * z.1;
                *z = (z.0 * cos - z.1 * sin, z.1 * cos + z.0 * sin);
            }
            person.set_excitations(&self.excitations).expect("excitations in [0, 1]");
        }
    }
}

/// One tick of `people` in batches of [`batch_block_size`] (as many people as the paths'
/// batch evaluates at once), each with its own batch.
fn step_blocks(people: &mut [Simulation], batches: &mut [PeopleBatch]) {
    for (block, batch) in people.chunks_mut(batch_block_size()).zip(batches.iter_mut()) {
        step_together(block, batch).unwrap_or_else(|(p, e)| panic!("person {p}: {e}"));
    }
}

fn batches(people: &[Simulation], tick_in_lanes: bool) -> Vec<PeopleBatch> {
    let fit = people[0].path_fit().expect("the embedded model has a path fit");
    people
        .chunks(batch_block_size())
        .map(|block| {
            let mut batch = PeopleBatch::new(fit.clone(), block.len());
            batch.set_tick_in_lanes(tick_in_lanes);
            batch
        })
        .collect()
}

fn many_people(c: &mut Criterion) {
    let mut group = c.benchmark_group("people_mobl_arms");
    group.throughput(Throughput::Elements(1));
    let mut one = people(1);
    group.bench_function("one person (Simulation::step)", |b| {
        b.iter(|| {
            one.excite();
            one.people[0].step().expect("finite")
        })
    });
    for (count, in_lanes) in [(8, true), (32, true), (64, true), (64, false)] {
        group.throughput(Throughput::Elements(count as u64));
        let mut many = people(count);
        let mut batches = batches(&many.people, in_lanes);
        let how = if in_lanes { "stepped together" } else { "stepped together, MuscleForce and Step one by one" };
        group.bench_function(format!("{count} people {how}"), |b| {
            b.iter(|| {
                many.excite();
                step_blocks(&mut many.people, &mut batches)
            })
        });
    }
    let mut many = people(64);
    group.bench_function("64 people one by one", |b| {
        b.iter(|| {
            many.excite();
            many.people.iter_mut().for_each(|p| p.step().expect("finite"))
        })
    });
    group.finish();
}

criterion_group!(benches, many_people);
criterion_main!(benches);
