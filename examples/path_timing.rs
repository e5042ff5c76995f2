//! Rough timing of all 50 MoBL-ARMS muscle paths (lengths and moment arms) at a few poses.
//! The proper benchmark is `cargo bench -p sinew-path`; this prints a quick figure.

use sinew::model::embedded;
use sinew::path::PathSet;
use std::time::Instant;

fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).expect("the default model compiles");
    let skeleton = paths.skeleton();
    let mut state = skeleton.new_state();
    let mut results = paths.new_results();
    let poses = [
        [std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_6, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.2, 0.9, 0.4, 1.2, 0.5, 0.1, -0.3],
        [0.3, 1.4, -0.6, 2.0, -1.0, -0.1, 0.6],
    ];
    if let Some(name) = std::env::args().nth(1) {
        // Profile one muscle: `cargo run --release --example path_timing -- EDCR`.
        for k in 0..60 {
            skeleton.update(&poses[k % poses.len()], &mut state);
            match paths.names().iter().position(|n| *n == name) {
                Some(m) => paths.evaluate(&state, m, &mut results[m]),
                None => paths.evaluate_all(&state, &mut results), // e.g. `all`
            }
        }
        return;
    }
    let rounds = 2000;
    let start = Instant::now();
    for k in 0..rounds {
        skeleton.update(&poses[k % poses.len()], &mut state);
        paths.evaluate_all(&state, &mut results);
    }
    let per = start.elapsed().as_secs_f64() / rounds as f64;
    println!("{:.1} us per evaluation of all {} paths (kinematics included)", per * 1e6, results.len());
    for (m, name) in paths.names().iter().enumerate() {
        let start = Instant::now();
        for k in 0..200 {
            skeleton.update(&poses[k % poses.len()], &mut state);
            paths.evaluate(&state, m, &mut results[m]);
        }
        let t = start.elapsed().as_secs_f64() / 200.0 * 1e6;
        if t > 2.0 {
            println!("  {name:>8}: {t:.1} us");
        }
    }
}
