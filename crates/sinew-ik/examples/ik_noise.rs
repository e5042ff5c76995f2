//! How well the seven Kinect arm joints determine MoBL-ARMS's coordinates under noise: random
//! poses within the ranges, Gaussian noise of the given 3-D RMS on every joint, cold starts.
//!
//! `cargo run --release -p sinew-ik --example ik_noise -- [noise mm, default 10] [poses, default 300]`

#[path = "../tests/recovers_poses.rs"]
#[allow(dead_code)]
mod recovery;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let noise_mm: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let poses: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(300);
    let (rms, worst_regular, worst_residual) = recovery::recover(poses, noise_mm * 1e-3 / 3f64.sqrt(), 2026);
    println!("{poses} random poses, {noise_mm} mm RMS noise per joint:");
    for (name, r) in &rms {
        println!("{name:>14}: RMS {r:6.2} deg");
    }
    let overall = (rms.iter().map(|(_, r)| r * r).sum::<f64>() / rms.len() as f64).sqrt();
    println!("all coordinates: RMS {overall:.2} deg; worst away from singular poses {worst_regular:.1} deg; worst joint residual {:.1} mm", worst_residual * 1e3);
}
