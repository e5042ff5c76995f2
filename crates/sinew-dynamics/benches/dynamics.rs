//! The skeleton's equations of motion in the free coordinates (MoBL-ARMS, 7 free coordinates,
//! 11 bodies): one evaluation of q̈ = M⁻¹(τ − C − ∂V/∂q), with the kinematics it needs.
//!
//! `cargo bench -p sinew-dynamics --bench dynamics`
//!
//! The first case is the separate functions (allocating, 3×3 jets); the second the engine's
//! path, one pass into a reused [`sinew_dynamics::Workspace`].

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DVector;
use sinew_dynamics::RigidBodies;
use sinew_model::{embedded, Skeleton};
use std::hint::black_box;

fn equations_of_motion(c: &mut Criterion) {
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).expect("the default model compiles");
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let q = [1.2, 0.7, 0.3, 1.0, 0.2, 0.15, -0.4];
    let v = [0.8, -0.5, 1.1, -1.5, 2.0, 0.7, -1.2];
    let tau = DVector::zeros(7);
    let mut group = c.benchmark_group("mobl_arms");
    group.bench_function("kinematics + jets + M + C + G + Cholesky solve", |b| {
        b.iter(|| {
            skeleton.update(black_box(&q), &mut state);
            let jets = skeleton.frame_jets(&q, &v);
            black_box(bodies.accelerations(&state, &jets, &tau))
        })
    });
    let mut workspace = bodies.workspace(&skeleton);
    let (tau_free, mut qddot) = ([0.0; 7], [0.0; 7]);
    group.bench_function("one pass, allocation-free (accelerations_into)", |b| {
        b.iter(|| black_box(bodies.accelerations_into(&skeleton, black_box(&q), &v, &tau_free, &mut workspace, &mut qddot)))
    });
    group.bench_function("kinematics + motion alone (update_with_motion)", |b| {
        let mut motions = workspace.motions().to_vec();
        b.iter(|| skeleton.update_with_motion(black_box(&q), &v, &mut state, &mut motions))
    });
    group.bench_function("frame jets alone", |b| b.iter(|| black_box(skeleton.frame_jets(black_box(&q), &v))));
    group.bench_function("mass matrix alone", |b| {
        skeleton.update(&q, &mut state);
        b.iter(|| black_box(bodies.mass_matrix(&state)))
    });
    group.finish();
}

criterion_group!(benches, equations_of_motion);
criterion_main!(benches);
