//! How far OpenSim's cylinder wrap is from the true shortest path over the same side of the
//! cylinder, on random segments that cross an unconstrained cylinder. The shortest path is
//! closed form: unroll the cylinder, and the path is a straight line in the plane whose
//! horizontal extent is (tangent length from p1) + R·Δθ + (tangent length to p2).
//!
//! `cargo run --release -p sinew-path --example cylinder_geodesic_gap`

use nalgebra::Vector3;
use sinew_path::wrap::cylinder;
use sinew_path::wrap::real::{Real, V3};
use std::f64::consts::TAU;

/// Shortest length from `p1` to `p2` around the cylinder of `radius` (axis z) in the turning
/// sense of OpenSim's chosen arc (`ccw`), with the arc angle.
fn geodesic(radius: f64, p1: &Vector3<f64>, p2: &Vector3<f64>, ccw: bool) -> (f64, f64) {
    let (r1, r2) = (p1.xy().norm(), p2.xy().norm());
    let (a1, a2) = (p1.y.atan2(p1.x), p2.y.atan2(p2.x));
    let (g1, g2) = ((radius / r1).acos(), (radius / r2).acos());
    let turn = if ccw { ((a2 - g2) - (a1 + g1)).rem_euclid(TAU) } else { ((a1 - g1) - (a2 + g2)).rem_euclid(TAU) };
    let horizontal = (r1 * r1 - radius * radius).sqrt() + radius * turn + (r2 * r2 - radius * radius).sqrt();
    ((horizontal * horizontal + (p2.z - p1.z).powi(2)).sqrt(), turn)
}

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
        // The sense OpenSim turns: the sign of the arc's swept angle from r1 to r2.
        let ccw = w.r1.value().xy().perp(&w.r2.value().xy()) > 0.0;
        let (shortest, _) = geodesic(radius, &p1, &p2, ccw);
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
