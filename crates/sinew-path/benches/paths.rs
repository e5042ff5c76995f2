//! All 50 MoBL-ARMS muscle paths: kinematics (poses and Jacobians), wrapping, lengths,
//! lengthening speeds and moment arms (OpenSim-exact), the fitted paths the engine runs on
//! (lengths, speeds, moment arms from the embedded polynomial fit), and geometry only (lengths, OpenSim's
//! lengthening speeds, generalized forces of a tension), at three poses in turn.
//!
//! Then the fitted paths per person, one at a time against batches of people in SIMD lanes.
//!
//! `cargo bench -p sinew-path --bench paths`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sinew_model::embedded;
use sinew_model::lanes::{self as registers, Registers};
use sinew_path::{PathGeometry, PathSet};
use std::hint::black_box;

const POSES: [[f64; 7]; 3] = [
    [std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_6, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.2, 0.9, 0.4, 1.2, 0.5, 0.1, -0.3],
    [0.3, 1.4, -0.6, 2.0, -1.0, -0.1, 0.6],
];

fn all_paths(c: &mut Criterion) {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).expect("the default model compiles");
    let skeleton = paths.skeleton();
    let mut state = skeleton.new_state();
    let mut results = paths.new_results();
    let speeds = [0.5, -0.3, 0.2, 1.0, -0.4, 0.1, 0.2];
    let mut k = 0;
    let mut group = c.benchmark_group("mobl_arms");
    group.sample_size(20);
    group.bench_function("kinematics", |b| {
        b.iter(|| {
            k += 1;
            skeleton.update(black_box(&POSES[k % 3]), &mut state);
        })
    });
    group.bench_function("50 paths: lengths, speeds, moment arms (OpenSim-exact)", |b| {
        b.iter(|| {
            k += 1;
            skeleton.update(black_box(&POSES[k % 3]), &mut state);
            paths.evaluate_all(&state, &mut results);
            black_box(results.iter().map(|r| r.lengthening_speed(&speeds)).sum::<f64>())
        })
    });
    let mut geometry = vec![PathGeometry::default(); paths.names().len()];
    let mut tau = vec![0.0; speeds.len()];
    group.bench_function("50 paths geometry: lengths, speeds, generalized forces (f64)", |b| {
        b.iter(|| {
            k += 1;
            skeleton.update(black_box(&POSES[k % 3]), &mut state);
            tau.fill(0.0);
            let mut total = 0.0;
            for (m, g) in geometry.iter_mut().enumerate() {
                paths.evaluate_geometry(&state, m, g);
                total += g.length + g.lengthening_speed(&state, &speeds);
                g.add_generalized_forces(&state, 100.0, &mut tau);
            }
            black_box((total, &tau));
        })
    });
    group.bench_function("50 paths geometry on 2 threads: lengths, speeds, generalized forces (f64)", |b| {
        b.iter(|| {
            k += 1;
            skeleton.update(black_box(&POSES[k % 3]), &mut state);
            tau.fill(0.0);
            paths.evaluate_geometry_all(&state, &mut geometry, 2);
            let mut total = 0.0;
            for g in &geometry {
                total += g.length + g.lengthening_speed(&state, &speeds);
                g.add_generalized_forces(&state, 100.0, &mut tau);
            }
            black_box((total, &tau));
        })
    });
    let fitted = sinew_path::fit::embedded_fit(&model).expect("the embedded fit belongs to the default model");
    let mut fitted_state = fitted.new_state();
    group.bench_function("50 fitted paths: lengths, speeds, moment arms", |b| {
        b.iter(|| {
            k += 1;
            fitted.evaluate(black_box(&POSES[k % 3]), &mut fitted_state);
            let n = speeds.len();
            black_box(
                (0..fitted.muscle_count())
                    .map(|m| fitted_state.lengths[m] - fitted_state.moment_arms[m * n..(m + 1) * n].iter().zip(&speeds).map(|(r, v)| r * v).sum::<f64>())
                    .sum::<f64>(),
            )
        })
    });
    group.finish();
}

/// The fitted paths (mixed precision, as the engine runs them) per person: one person at a time
/// (`FittedPaths::evaluate`) against batches of 8 and 64 people in SIMD lanes
/// (`FittedPaths::evaluate_batch`). Each batch's throughput is counted in people, so criterion
/// reports people per second; the time per person is the time per iteration over the batch.
fn fitted_batches(c: &mut Criterion) {
    let model = embedded::default_model();
    let fitted = sinew_path::fit::embedded_fit(&model).expect("the embedded fit belongs to the default model");
    let n = POSES[0].len();
    let mut group = c.benchmark_group("mobl_arms fitted paths per person");
    group.sample_size(20);
    let mut k = 0;
    let mut single = fitted.new_state();
    group.throughput(Throughput::Elements(1));
    group.bench_function("1 person (single evaluation)", |b| {
        b.iter(|| {
            k += 1;
            fitted.evaluate(black_box(&POSES[k % 3]), &mut single);
            black_box(single.lengths[0])
        })
    });
    for people in [1, 8, 64] {
        // Person p at pose p mod 3, shifted a little per person.
        let mut free = vec![0.0; n * people];
        for p in 0..people {
            for j in 0..n {
                free[j * people + p] = POSES[p % 3][j] + 0.01 * (p / 3) as f64;
            }
        }
        let mut batch = fitted.new_batch_state(people);
        group.throughput(Throughput::Elements(people as u64));
        // Each width the processor has, widest first (the engine's default), then narrower.
        let widest = registers::widest_registers();
        for width in [Registers::Avx512, Registers::Avx2].into_iter().filter(|&width| width <= widest) {
            registers::use_registers(width);
            group.bench_function(format!("{people} people batched ({width:?})"), |b| {
                b.iter(|| {
                    fitted.evaluate_batch(black_box(&free), &mut batch);
                    black_box(batch.lengths[0])
                })
            });
        }
        registers::use_registers(widest);
    }
    group.finish();
}

criterion_group!(benches, all_paths, fitted_batches);
criterion_main!(benches);
