//! How well the seven Kinect arm joints determine MoBL-ARMS's coordinates under noise, from
//! positions alone and from positions and joint orientations: random poses within the ranges,
//! Gaussian noise of the given 3-D RMS on every joint position and a random rotation of the
//! given RMS angle on every joint orientation, cold starts.
//!
//! `cargo run --release -p sinew-ik --example ik_noise -- [position noise mm, default 10]
//! [orientation noise deg, default 5] [poses, default 300]`

#[path = "../tests/recovers_poses.rs"]
#[allow(dead_code)]
mod recovery;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let noise_mm: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let noise_deg: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5.0);
    let poses: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(300);
    let noise = recovery::Noise { position: noise_mm * 1e-3, orientation: noise_deg.to_radians() };
    println!("{poses} random poses, {noise_mm} mm RMS position noise, {noise_deg} deg RMS orientation noise per joint");
    use recovery::Setup;
    let setups = [
        ("positions only, thorax from the trunk", Setup { orientations: false, fit_thorax: false }),
        ("positions only, thorax and arm together", Setup { orientations: false, fit_thorax: true }),
        ("positions and orientations, thorax from the trunk", Setup { orientations: true, fit_thorax: false }),
        ("positions and orientations, thorax and arm together", Setup { orientations: true, fit_thorax: true }),
    ];
    for (label, setup) in setups {
        let started = std::time::Instant::now();
        let r = recovery::recover(poses, noise, setup, 2026);
        let per_frame = started.elapsed().as_secs_f64() / poses as f64;
        recovery::print(&format!("\n{label} (cold starts, {:.2} ms per frame):", per_frame * 1e3), &r);
    }
}
