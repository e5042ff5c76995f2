//! The skeleton's equations of motion for 8 people of MoBL-ARMS (7 free coordinates, 11 bodies):
//! one by one through the single-person functions against all 8 at once on lanes, stage by
//! stage (kinematics, kinematics + assembly, the Cholesky solve, all of `q̈`), and all of `q̈`
//! in the lanes' portable version (without AVX2), the copy of each person's results into a
//! single-person `Workspace` (`copy_person_into`), and kinematics and all of `q̈` with the
//! sines and cosines by polynomial on all lanes (`Sines::Polynomial`).
//!
//! `cargo bench -p sinew-dynamics --bench lanes -- --warm-up-time 1 --measurement-time 3`
//!
//! Every case handles the same 8 people (seeded poses over the coordinate ranges, speeds in
//! ±6 rad/s) per iteration, so criterion's time per iteration over 8 is the time per person
//! (its throughput line counts people). The assembly alone is the second stage's time less the
//! first's.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sinew_dynamics::RigidBodies;
use sinew_model::kinematics::BodyMotion;
use sinew_model::lanes::{Lanes, Sines};
use sinew_model::{embedded, Skeleton};
use std::hint::black_box;

const PEOPLE: usize = 8;

/// A small deterministic generator: uniform in [0, 1).
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

fn equations_of_motion(c: &mut Criterion) {
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).expect("the default model compiles");
    let bodies = RigidBodies::new(&model);
    let n = skeleton.free_coordinates().len();
    let mut seed = 11u64;
    let q: Vec<Lanes<PEOPLE>> = skeleton
        .free_coordinates()
        .iter()
        .map(|&i| {
            let [low, high] = model.coordinates[i].range;
            Lanes::from_fn(|_| low + (high - low) * uniform(&mut seed))
        })
        .collect();
    let v: Vec<Lanes<PEOPLE>> = (0..n).map(|_| Lanes::from_fn(|_| 12.0 * uniform(&mut seed) - 6.0)).collect();
    let tau: Vec<Lanes<PEOPLE>> = (0..n).map(|_| Lanes::from_fn(|_| 2.0 * uniform(&mut seed) - 1.0)).collect();
    let person = |values: &[Lanes<PEOPLE>], p: usize| -> Vec<f64> { values.iter().map(|x| x.0[p]).collect() };
    let people: Vec<[Vec<f64>; 3]> = (0..PEOPLE).map(|p| [person(&q, p), person(&v, p), person(&tau, p)]).collect();
    let everyone: Vec<usize> = (0..n).collect();

    let mut group = c.benchmark_group("mobl_arms 8 people");
    group.throughput(Throughput::Elements(PEOPLE as u64));
    let mut state = skeleton.new_state();
    let mut motions = vec![BodyMotion::default(); skeleton.body_names().len()];
    let mut workspace = bodies.workspace(&skeleton);
    let mut out = vec![0.0; n];
    group.bench_function("one by one: kinematics (update_with_motion)", |b| {
        b.iter(|| {
            for [q, v, _] in &people {
                skeleton.update_with_motion(black_box(q), v, &mut state, &mut motions);
            }
        })
    });
    group.bench_function("one by one: kinematics + assembly (equations_of_motion)", |b| {
        b.iter(|| {
            for [q, v, _] in &people {
                black_box(bodies.equations_of_motion(&skeleton, black_box(q), v, &mut workspace).mass_matrix());
            }
        })
    });
    group.bench_function("one by one: solve (Workspace::solve)", |b| {
        let mut workspaces: Vec<_> = people
            .iter()
            .map(|[q, v, _]| {
                let mut w = bodies.workspace(&skeleton);
                bodies.equations_of_motion(&skeleton, q, v, &mut w);
                w
            })
            .collect();
        b.iter(|| {
            for (w, [_, _, tau]) in workspaces.iter_mut().zip(&people) {
                black_box(w.solve(&everyone, black_box(tau), &mut out));
            }
        })
    });
    group.bench_function("one by one: all of q̈ (accelerations_into)", |b| {
        b.iter(|| {
            for [q, v, tau] in &people {
                black_box(bodies.accelerations_into(&skeleton, black_box(q), v, tau, &mut workspace, &mut out));
            }
        })
    });

    let mut lanes = skeleton.new_lane_state::<PEOPLE>();
    let mut lane_workspace = bodies.lane_workspace::<PEOPLE>(&skeleton);
    let mut lane_out = vec![Lanes::ZERO; n];
    group.bench_function("lanes: kinematics (update_with_motion_lanes)", |b| {
        b.iter(|| {
            skeleton.update_with_motion_lanes(black_box(&q), &v, &mut lanes);
            black_box(&lanes);
        })
    });
    group.bench_function("lanes: kinematics + assembly (equations_of_motion_lanes)", |b| {
        b.iter(|| {
            bodies.equations_of_motion_lanes(&skeleton, black_box(&q), &v, &mut lane_workspace);
        })
    });
    group.bench_function("lanes: solve (WorkspaceLanes::solve)", |b| {
        bodies.equations_of_motion_lanes(&skeleton, &q, &v, &mut lane_workspace);
        b.iter(|| black_box(lane_workspace.solve(&everyone, black_box(&tau), &mut lane_out)))
    });
    group.bench_function("lanes: all of q̈ (accelerations_lanes)", |b| {
        b.iter(|| black_box(bodies.accelerations_lanes(&skeleton, black_box(&q), &v, &tau, &mut lane_workspace, &mut lane_out)))
    });
    group.bench_function("lanes: each person copied into a Workspace (copy_person_into)", |b| {
        bodies.equations_of_motion_lanes(&skeleton, &q, &v, &mut lane_workspace);
        b.iter(|| {
            for p in 0..PEOPLE {
                lane_workspace.copy_person_into(p, &mut workspace);
                black_box(&workspace);
            }
        })
    });
    lanes.set_sines(Sines::Polynomial);
    group.bench_function("lanes, polynomial sines: kinematics (update_with_motion_lanes)", |b| {
        b.iter(|| {
            skeleton.update_with_motion_lanes(black_box(&q), &v, &mut lanes);
            black_box(&lanes);
        })
    });
    lane_workspace.set_sines(Sines::Polynomial);
    group.bench_function("lanes, polynomial sines: all of q̈ (accelerations_lanes)", |b| {
        b.iter(|| black_box(bodies.accelerations_lanes(&skeleton, black_box(&q), &v, &tau, &mut lane_workspace, &mut lane_out)))
    });
    lane_workspace.set_sines(Sines::Libm);
    let widest = sinew_model::lanes::widest_registers();
    sinew_model::lanes::use_registers(sinew_model::lanes::Registers::Portable);
    group.bench_function("lanes, portable version: all of q̈ (accelerations_lanes)", |b| {
        b.iter(|| black_box(bodies.accelerations_lanes(&skeleton, black_box(&q), &v, &tau, &mut lane_workspace, &mut lane_out)))
    });
    sinew_model::lanes::use_registers(widest);
    group.finish();
}

criterion_group!(benches, equations_of_motion);
criterion_main!(benches);
