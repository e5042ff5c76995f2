use sinew_model::embedded;
use sinew_path::PathSet;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let muscle: usize = args[1].parse().unwrap();
    let coord: usize = args[2].parse().unwrap();
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let sk = paths.skeleton();
    let free = sk.free_coordinates().to_vec();
    let r0 = model.coordinates[free[coord]].range; let mg: f64 = std::env::var("MARGIN").map(|s| s.parse().unwrap()).unwrap_or(0.0); let range = [r0[0] - mg, r0[1] + mg];
    let mut state = sk.new_state();
    let mut r = sinew_path::PathResult::default();
    let base: Vec<f64> = args[3..].iter().map(|s| s.parse().unwrap()).collect();
    let n = 400;
    let mut prev: Option<(f64, f64)> = None;
    for i in 0..=n {
        let mut q = base.clone();
        q[coord] = range[0] + (range[1] - range[0]) * i as f64 / n as f64;
        sk.update(&q, &mut state);
        paths.evaluate(&state, muscle, &mut r);
        let (l, a) = (r.length, r.moment_arms[coord]);
        if let Some((pl, pa)) = prev {
            let h = (range[1] - range[0]) / n as f64;
            let fd = -(l - pl) / h;
            if (fd - 0.5 * (a + pa)).abs() > 2e-3 || (l - pl).abs() > 5e-4 {
                println!("{:7.2}° L {:.5} dL {:+.5} mm  r {:+.5} fd {:+.5}", q[coord].to_degrees(), l, (l - pl) * 1e3, a, fd);
            }
        }
        if i % 40 == 0 { println!("  {:7.2}° L {:.5} r {:+.5}", q[coord].to_degrees(), l, a); }
        prev = Some((l, a));
    }
}
