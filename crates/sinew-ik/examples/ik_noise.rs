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
    let started = std::time::Instant::now();
    let positions = recovery::recover(poses, noise, false, 2026);
    let positions_time = started.elapsed().as_secs_f64() / poses as f64;
    let started = std::time::Instant::now();
    let both = recovery::recover(poses, noise, true, 2026);
    let both_time = started.elapsed().as_secs_f64() / poses as f64;
    recovery::print(&format!("positions only (cold start {:.2} ms per frame):", positions_time * 1e3), &positions);
    recovery::print(&format!("positions and orientations (cold start {:.2} ms per frame):", both_time * 1e3), &both);
}
