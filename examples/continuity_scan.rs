//! Sweeps each free coordinate of MoBL-ARMS over its whole range in 0.1° steps (the others at
//! their defaults) and prints every muscle-length jump over 0.5 mm between neighbouring samples.
//! OpenSim's own wrapping has such jumps; this lists them (about 80 s).
//!
//! `cargo run --release --example continuity_scan`

use sinew::model::embedded;
use sinew::path::PathSet;
fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let sk = paths.skeleton();
    let defaults: Vec<f64> = sk.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
    let mut st = sk.new_state();
    let mut res = paths.new_results();
    let t0 = std::time::Instant::now();
    let mut count = 0;
    for (j, &ci) in sk.free_coordinates().iter().enumerate() {
        let c = &model.coordinates[ci];
        let steps = ((c.range[1] - c.range[0]).to_degrees() / 0.1).floor() as usize;
        let mut prev: Option<Vec<f64>> = None;
        for k in 0..=steps {
            let mut q = defaults.clone();
            q[j] = c.range[0] + (k as f64 * 0.1).to_radians();
            sk.update(&q, &mut st);
            paths.evaluate_all(&st, &mut res);
            let lengths: Vec<f64> = res.iter().map(|r| r.length).collect();
            if let Some(p) = &prev {
                for m in 0..lengths.len() {
                    let jump = (lengths[m] - p[m]).abs();
                    if jump.is_nan() || jump > 5e-4 {
                        count += 1;
                        println!("{} {} at {:.1} deg: {:.3} mm", c.name, paths.names()[m], q[j].to_degrees(), jump * 1e3);
                    }
                }
            }
            prev = Some(lengths);
        }
    }
    println!("{count} jumps, {:.1} s", t0.elapsed().as_secs_f64());
}
