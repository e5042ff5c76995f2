//! Times the geometry-only evaluation of all 50 MoBL-ARMS paths (length, OpenSim's lengthening
//! speed, generalized forces of a tension) at the bench's three poses: the best of 30 rounds of
//! 200 evaluations, which is steadier than a median on a shared machine.
//!
//! `cargo run --release -p sinew-path --example geometry_timing`

use sinew_model::embedded;
use sinew_path::{PathGeometry, PathSet};
use std::hint::black_box;
use std::time::Instant;

const POSES: [[f64; 7]; 3] = [
    [std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_6, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.2, 0.9, 0.4, 1.2, 0.5, 0.1, -0.3],
    [0.3, 1.4, -0.6, 2.0, -1.0, -0.1, 0.6],
];

fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).expect("the default model compiles");
    let skeleton = paths.skeleton();
    let states: Vec<_> = POSES
        .iter()
        .map(|q| {
            let mut state = skeleton.new_state();
            skeleton.update(q, &mut state);
            state
        })
        .collect();
    let speeds = [0.5, -0.3, 0.2, 1.0, -0.4, 0.1, 0.2];
    let mut geometry = vec![PathGeometry::default(); paths.names().len()];
    let mut tau = [0.0; 7];
    let mut best = f64::INFINITY;
    for _ in 0..30 {
        let start = Instant::now();
        for k in 0..200 {
            let state = &states[k % 3];
            let mut total = 0.0;
            for (m, g) in geometry.iter_mut().enumerate() {
                paths.evaluate_geometry(state, m, g);
                total += g.length + g.lengthening_speed(state, &speeds);
                g.add_generalized_forces(state, 100.0, &mut tau);
            }
            black_box(total);
        }
        best = best.min(start.elapsed().as_secs_f64() / 200.0);
    }
    println!("all 50 paths, geometry only: best {:.1} µs per evaluation", best * 1e6);
    // Per muscle: the best of 30 rounds of 30 evaluations at each pose.
    let mut costs: Vec<(f64, &str)> = (0..paths.names().len())
        .map(|m| {
            let mut best = f64::INFINITY;
            for _ in 0..30 {
                let start = Instant::now();
                for k in 0..90 {
                    paths.evaluate_geometry(&states[k % 3], m, &mut geometry[m]);
                    black_box(geometry[m].length);
                }
                best = best.min(start.elapsed().as_secs_f64() / 90.0);
            }
            (best, paths.names()[m].as_str())
        })
        .collect();
    costs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let listed: Vec<String> = costs.iter().take(12).map(|(t, name)| format!("{name} {:.1}", t * 1e6)).collect();
    println!("costliest paths (µs): {}", listed.join(", "));
}
