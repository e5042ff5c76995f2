//! One `mj_step` of an imported MJCF model in `sinew_engine::mjcf` (MyoSuite's MyoArm: 27 free
//! coordinates, 63 muscles, 67 tendons over 101 wrapping geoms), at 1 ms, running from a moving
//! state (1,000 steps of `mujoco_baseline.py`'s excitations, every muscle at
//! `0.5 + 0.5 sin(2π t + 2πk/63)`, from the reference pose); `sinew bench --model` measures the
//! same steps against MuJoCo.
//!
//! `cargo bench -p sinew-engine --bench mjcf`

use criterion::{criterion_group, criterion_main, Criterion};
use sinew_engine::mjcf::{MjcfArm, MjcfSimulation};
use std::f64::consts::TAU;
use std::sync::Arc;

fn controls(t: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| 0.5 + 0.5 * (TAU * t + TAU * k as f64 / n as f64).sin()).collect()
}

fn myoarm(c: &mut Criterion) {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");
    let model = sinew_mjcf::import_file(file).expect("MyoArm imports");
    let arm = Arc::new(MjcfArm::new(&model).expect("MyoArm compiles").with_timestep(1e-3).expect("1 ms"));
    let mut sim = MjcfSimulation::new(arm.clone());
    let n = arm.muscle_names().len();
    for _ in 0..1000 {
        sim.set_controls(&controls(sim.time(), n)).unwrap();
        sim.step().expect("the driven arm stays finite");
    }
    c.bench_function("mjcf/myoarm step", |b| {
        b.iter(|| {
            sim.set_controls(&controls(sim.time(), n)).unwrap();
            sim.step().expect("the driven arm stays finite");
        })
    });
}

criterion_group!(benches, myoarm);
criterion_main!(benches);
