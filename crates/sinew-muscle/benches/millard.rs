//! OpenSim's Millard 2012 muscle on MoBL-ARMS's 50 muscles, at the musculotendon lengths and
//! speeds of `tests/data/reference/millard_equilibria.csv` (pose `shoulder_elv90_elbow20`,
//! moving, activation 0.25): per iteration, all 50 muscles; divide by 50 for one muscle.
//!
//! `cargo bench -p sinew-muscle --bench millard`
//!
//! - elastic-tendon equilibrium: OpenSim's `estimateMuscleFiberState` from its own start (a
//!   1%-stretched tendon) and the muscle's state at the solution;
//! - elastic-tendon state at a given fibre length: the per-tick cost of the equilibrium
//!   formulation (lengths, curves, the damped fibre-velocity Newton solve, forces);
//! - rigid-tendon state: lengths, curves and forces from the musculotendon length and speed;
//! - elastic-tendon tick: what `MuscleLaw::Millard2012Elastic` does per muscle per tick (the
//!   tendon force at the fibre length, the stiffness over the step, and the backward-Euler fibre
//!   step from a fibre 1% off equilibrium, Newton warm-started at the previous velocity).

use criterion::{criterion_group, criterion_main, Criterion};
use sinew_model::embedded;
use sinew_muscle::millard::{Millard2012, Tendon};
use std::hint::black_box;

/// `(name, musculotendon length, speed, activation)` of the bench's rows.
fn inputs() -> Vec<(String, f64, f64, f64)> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/reference/millard_equilibria.csv");
    let mut reader = csv::Reader::from_path(path).expect("the reference table is in the repository");
    let headers = reader.headers().expect("a header").clone();
    let column = |name: &str| headers.iter().position(|h| h == name).expect("a column");
    let (length, speed, activation) = (column("mtu_length_m"), column("mtu_speed_mps"), column("activation"));
    reader
        .records()
        .map(|r| r.expect("a row"))
        .filter(|r| &r[0] == "compliant" && &r[1] == "shoulder_elv90_elbow20" && &r[2] == "moving" && &r[4] == "0.250000")
        .map(|r| (r[3].to_string(), r[length].parse().unwrap(), r[speed].parse().unwrap(), r[activation].parse().unwrap()))
        .collect()
}

fn millard(c: &mut Criterion) {
    let model = embedded::default_model();
    let rows = inputs();
    assert_eq!(rows.len(), 50);
    let build = |tendon: Tendon| -> Vec<Millard2012> {
        rows.iter().map(|(name, ..)| Millard2012::new(model.muscles.iter().find(|m| &m.name == name).unwrap(), tendon).unwrap()).collect()
    };
    let (elastic, rigid) = (build(Tendon::Elastic), build(Tendon::Rigid));
    let fibers: Vec<f64> = elastic.iter().zip(&rows).map(|(m, (_, l, _, a))| m.equilibrium(*l, 0.0, *a).unwrap().state.fiber_length).collect();
    let mut group = c.benchmark_group("millard_50_muscles");
    group.bench_function("elastic-tendon equilibrium (estimateMuscleFiberState)", |b| {
        b.iter(|| {
            for (m, (_, l, _, a)) in elastic.iter().zip(&rows) {
                black_box(m.equilibrium(black_box(*l), 0.0, *a).unwrap());
            }
        })
    });
    group.bench_function("elastic-tendon state at a fibre length (damped velocity solve)", |b| {
        b.iter(|| {
            for ((m, (_, l, v, a)), fiber) in elastic.iter().zip(&rows).zip(&fibers) {
                black_box(m.elastic(black_box(1.01 * fiber), *l, *v, *a).unwrap());
            }
        })
    });
    group.bench_function("elastic-tendon tick (tendon force, backward-Euler fibre step)", |b| {
        b.iter(|| {
            for ((m, (_, l, v, a)), fiber) in elastic.iter().zip(&rows).zip(&fibers) {
                let start = black_box(1.01 * fiber);
                black_box(m.tendon_force(start, *l));
                let step = m.step_fiber(start, *l + 1e-3 * v, *a, 1e-3, 0.0).unwrap();
                black_box(m.tendon_stiffness_over_step(&step));
            }
        })
    });
    group.bench_function("rigid-tendon state", |b| {
        b.iter(|| {
            for (m, (_, l, v, a)) in rigid.iter().zip(&rows) {
                black_box(m.rigid(black_box(*l), *v, *a));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, millard);
criterion_main!(benches);
