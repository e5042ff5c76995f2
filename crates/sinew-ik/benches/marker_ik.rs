//! One frame of marker IK (`MarkerIk`) on the committed noisy trial of MoBL-ARMS's 10 markers
//! (`tests/data/marker_ik/trial.trc`, 100 Hz, OpenSim's weights): warm-started from the frame
//! before, as in a trial (the frames played forward then backward, so there is never a jump);
//! and a cold start (the seeded search, a first frame). `cargo bench -p sinew-ik --bench marker_ik`

use criterion::{criterion_group, criterion_main, Criterion};
use sinew_ik::{MarkerIk, MarkerWeights};
use sinew_input::TrcFile;
use sinew_model::embedded;
use std::hint::black_box;
use std::path::Path;

fn frame(c: &mut Criterion) {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/marker_ik");
    let model = embedded::default_model();
    let weights = MarkerWeights::read(data.join("ik_tasks.xml")).unwrap();
    let trial = TrcFile::read(data.join("trial.trc")).unwrap();
    let mut ik = MarkerIk::new(&model, &weights.weights).unwrap();
    let columns: Vec<usize> = ik.markers().iter().map(|m| trial.marker(&m.name).unwrap()).collect();
    let frames: Vec<Vec<Option<[f64; 3]>>> = trial.positions.iter().map(|f| columns.iter().map(|&c| f[c]).collect()).collect();
    // Forward then backward: 0, 1, …, n−1, n−2, …, 1.
    let order: Vec<usize> = (0..frames.len()).chain((1..frames.len() - 1).rev()).collect();
    ik.solve(&frames[0]).unwrap();
    let mut k = 0;
    c.bench_function("marker ik frame (warm start, 10 markers)", |b| {
        b.iter(|| {
            k += 1;
            black_box(ik.solve(&frames[order[k % order.len()]]).unwrap())
        })
    });
    c.bench_function("marker ik frame (cold start: seeded search)", |b| {
        b.iter(|| {
            ik.reset();
            black_box(ik.solve(&frames[0]).unwrap())
        })
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
