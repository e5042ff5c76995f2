//! Prints a muscle's fitted and exact length and moment arm over one coordinate's range:
//! `cargo run --release -p sinew-path --example fit_curve -- <fit.json> <muscle> <coordinate index>`.
use sinew_model::embedded;
use sinew_path::fit::{FittedPaths, PathFit};
use sinew_path::PathSet;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let model = embedded::default_model();
    let paths = PathSet::new(&model).expect("the default model compiles");
    let fit = PathFit::from_json(&std::fs::read_to_string(&args[1]).expect("a fit file"), &args[1]).expect("a valid fit");
    let fast = FittedPaths::new(&fit).expect("a usable fit");
    let m = paths.names().iter().position(|n| *n == args[2]).expect("a muscle name");
    let j: usize = args[3].parse().expect("a coordinate index");
    let skeleton = paths.skeleton();
    let free = skeleton.free_coordinates().to_vec();
    let mut q: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let [low, high] = model.coordinates[free[j]].range;
    let (mut state, mut kinematics, mut exact) = (fast.new_state(), skeleton.new_state(), sinew_path::PathResult::default());
    for k in 0..=36 {
        q[j] = low + (high - low) * k as f64 / 36.0;
        fast.evaluate(&q, &mut state);
        skeleton.update(&q, &mut kinematics);
        paths.evaluate(&kinematics, m, &mut exact);
        println!(
            "{:8.2}°  fitted {:.5} m r {:+.5}   exact {:.5} m r {:+.5}",
            q[j].to_degrees(),
            state.lengths[m],
            state.moment_arms[m * q.len() + j],
            exact.length,
            exact.moment_arms[j]
        );
    }
}
