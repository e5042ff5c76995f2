use sinew_model::embedded;
use sinew_path::fit::{FitOptions, FitProgress, FittedPaths, PathFit};
use sinew_path::PathSet;
fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let t = std::time::Instant::now();
    let fit = PathFit::fit(&model, &paths, &FitOptions::default(), |p| match p {
        FitProgress::Sampling { muscles, samples } => eprintln!("[{:.1}s] sampling {} muscles x {samples}", t.elapsed().as_secs_f64(), muscles.len()),
        FitProgress::Fitted { muscle, degree, report } => eprintln!(
            "[{:.1}s] {muscle:8} deg {degree:2} out {:3}/{:4} vout {:3}/{:4} L rms {:.4} max {:.4} mm  r rms {:.3} max {:.3} mm",
            t.elapsed().as_secs_f64(), report.outliers, report.samples, report.validation_outliers, report.validation_samples,
            report.length_rms * 1e3, report.length_max * 1e3, report.moment_arm_rms * 1e3, report.moment_arm_max * 1e3),
    }).unwrap();
    std::fs::write("/tmp/mobl_fit.json", fit.to_json()).unwrap();
    let fast = FittedPaths::new(&fit).unwrap();
    let mut st = fast.new_state();
    let q = [1.2, 0.9, 0.4, 1.2, 0.5, 0.1, -0.3];
    let n = 100000;
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..n { let mut qq = q; qq[0] += (i % 7) as f64 * 1e-3; fast.evaluate(&qq, &mut st); acc += st.lengths[3]; }
    println!("fast eval {:?} per call ({acc})", t.elapsed() / n);
}
