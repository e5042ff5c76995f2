//! How often marker IK's cold start (`SearchSettings::default()`, the beam search down the
//! chain) misses the fit that a whole-chain search finds, as the search before it was (2,000
//! poses drawn over every coordinate, the best 6 refined to convergence), on random poses of
//! MoBL-ARMS's 10 markers with noise, and the two's time per frame.
//!
//! `cargo run --release -p sinew-ik --example marker_ik_cold_starts [frames per noise] [seed]`

use sinew_ik::{MarkerIk, MarkerWeights, SearchSettings};
use sinew_model::embedded;
use std::path::Path;
use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let frames: usize = args.get(1).map_or(400, |a| a.parse().expect("frames per noise level"));
    let mut seed: u64 = args.get(2).map_or(12345, |a| a.parse().expect("a seed"));
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/marker_ik");
    let model = embedded::default_model();
    let weights = MarkerWeights::read(data.join("ik_tasks.xml")).expect("OpenSim's weights");
    let mut beam = MarkerIk::new(&model, &weights.weights).expect("MoBL-ARMS's markers");
    let mut whole = MarkerIk::new(&model, &weights.weights).expect("MoBL-ARMS's markers");
    whole.search = SearchSettings { first: 0, per_coordinate: 0, beam: 1, refined: 1, whole: (2000, 6), race: (whole.max_iterations, 7) };
    let ranges: Vec<[f64; 2]> = beam.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].range).collect();
    let weight: Vec<f64> = beam.markers().iter().map(|m| m.weight).collect();
    let mut uniform = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut worse, mut better, mut worst) = (0, 0, 1.0f64);
    let (mut time_beam, mut time_whole) = (Duration::ZERO, Duration::ZERO);
    for noise in [0.002, 0.01, 0.02] {
        for _ in 0..frames {
            let pose: Vec<f64> = ranges.iter().map(|r| r[0] + (r[1] - r[0]) * uniform()).collect();
            let mut gaussian = || (-2.0 * uniform().max(1e-300).ln()).sqrt() * (2.0 * std::f64::consts::PI * uniform()).cos();
            let measured: Vec<Option<[f64; 3]>> =
                beam.marker_positions(&pose).iter().map(|p| Some([p.x + noise * gaussian(), p.y + noise * gaussian(), p.z + noise * gaussian()])).collect();
            let solve = |ik: &mut MarkerIk, time: &mut Duration| {
                ik.reset();
                let start = Instant::now();
                let q = ik.solve(&measured).expect("every marker measured").free;
                *time += start.elapsed();
                ik.marker_positions(&q)
                    .iter()
                    .zip(&measured)
                    .zip(&weight)
                    .map(|((x, m), w)| w * (x - nalgebra::Vector3::from(m.unwrap())).norm_squared())
                    .sum::<f64>()
            };
            let (ours, theirs) = (solve(&mut beam, &mut time_beam), solve(&mut whole, &mut time_whole));
            // A fit counts as different when its weighted cost differs by more than 1e-6 of it.
            if ours > theirs * (1.0 + 1e-6) {
                worse += 1;
                worst = worst.max(ours / theirs);
            } else if ours < theirs * (1.0 - 1e-6) {
                better += 1;
            }
        }
    }
    let n = 3 * frames;
    println!("{n} random cold frames (2, 10, 20 mm noise): the beam search's fit worse at {worse} (cost up to {worst:.3} times), better at {better}");
    println!("time per frame: beam {:.3} ms, whole-chain {:.3} ms", time_beam.as_secs_f64() * 1e3 / n as f64, time_whole.as_secs_f64() * 1e3 / n as f64);
}
