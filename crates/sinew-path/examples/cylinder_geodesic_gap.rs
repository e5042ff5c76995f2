//! How far OpenSim's cylinder wrap is from the true shortest path over the same side of the
//! cylinder (`sinew_path::wrap::geodesic`), on random segments that cross an unconstrained
//! cylinder.
//!
//! `cargo run --release -p sinew-path --example cylinder_geodesic_gap`

use nalgebra::Vector3;
use sinew_path::wrap::real::{Real, V3};
use sinew_path::wrap::{cylinder, geodesic};
use std::f64::consts::TAU;

fn main() {
    let radius = 0.02;
    let mut seed = 12345u64;
    let mut random = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut gaps, mut count) = (Vec::new(), 0);
    while count < 20_000 {
        let point = |r: &mut dyn FnMut() -> f64| {
            let (angle, distance, z) = (r() * TAU, radius * (1.05 + 4.0 * r()), (r() - 0.5) * 0.1);
            Vector3::new(distance * angle.cos(), distance * angle.sin(), z)
        };
        let (p1, p2) = (point(&mut random), point(&mut random));
        let Ok(w) = cylinder::wrap::<f64>(radius, 1.0, (0, 0.0), &V3::from_value(&p1), &V3::from_value(&p2), true) else { continue };
        let opensim = (p1 - w.r1.value()).norm() + w.arc.v() + (w.r2.value() - p2).norm();
        let Some(g) = geodesic::cylinder::<f64>(radius, &V3::from_value(&p1), &V3::from_value(&p2)) else { continue };
        let shortest = (p1 - g.r1.value()).norm() + g.arc + (g.r2.value() - p2).norm();
        gaps.push(opensim - shortest);
        count += 1;
    }
    gaps.sort_by(f64::total_cmp);
    let pick = |q: f64| gaps[((gaps.len() - 1) as f64 * q) as usize] * 1e3;
    println!(
        "{} wrapping segments, radius {radius} m, points 1.05-5 radii from the axis, heights within ±5 cm:\n\
         OpenSim length − shortest length (mm): min {:.4}, median {:.4}, 95% {:.4}, 99% {:.4}, max {:.4}",
        gaps.len(),
        pick(0.0),
        pick(0.5),
        pick(0.95),
        pick(0.99),
        pick(1.0)
    );
}
