//! The geometry-only evaluation (`PathSet::evaluate_geometry`) against the exact one
//! (`PathSet::evaluate`) on all 50 MoBL-ARMS paths at 200 seeded random poses within the
//! coordinates' ranges: same length and nodes; OpenSim's lengthening speed equal to the
//! moment arms' `−Σ r q̇` where the path's length is stationary in its tangent points; and the
//! generalized forces of a tension doing exactly the work of that lengthening speed, but for
//! the segments on one body that OpenSim's force application skips (moving points).

use nalgebra::{Isometry3, Point3};
use sinew_model::{embedded, KinematicState, Model, PathPointKind, WrapShape};
use sinew_path::{PathGeometry, PathSet};

const POSES: usize = 200;

/// A seeded linear congruential generator, uniform in [0, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Free-coordinate values uniform within their ranges, and speeds uniform in ±2 per second.
fn poses(model: &Model, paths: &PathSet) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut random = Random(20261213);
    let free = paths.skeleton().free_coordinates();
    (0..POSES)
        .map(|_| {
            let q = free.iter().map(|&c| {
                let [low, high] = model.coordinates[c].range;
                low + (high - low) * random.next()
            });
            let q: Vec<f64> = q.collect();
            let qdot = free.iter().map(|_| 4.0 * random.next() - 2.0).collect();
            (q, qdot)
        })
        .collect()
}

/// What a path has engaged at one pose, for sorting the lengthening-speed comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Class {
    /// Straight, or over spheres only, no moving points: stationary in its tangent points.
    Stationary,
    /// A cylinder wrap engaged (no ellipsoid or torus, no moving point).
    Cylinder,
    /// Sphere wraps only, but a tangent point is not tangent: OpenSim keeps a tangent point's
    /// ground position from the first pass that used it, so a later pass can leave it stale,
    /// and the length is then not stationary in it.
    StaleSphereTangent,
    /// A moving path point (no ellipsoid or torus).
    Moving,
    /// An ellipsoid or torus wrap engaged.
    EllipsoidOrTorus,
}

/// Whether the straight segments at both ends of every sphere arc touch the sphere
/// tangentially (to 1e-9 of the segment's length).
fn sphere_tangents_are_tangent(model: &Model, state: &KinematicState, geometry: &PathGeometry) -> bool {
    let nodes = &geometry.nodes;
    (0..nodes.len()).all(|k| {
        let Some(s) = nodes[k].wraps_to_next else { return true };
        let surface = &model.wrap_surfaces[s];
        let WrapShape::Sphere { radius } = surface.shape else { return true };
        let body = nodes[k].body.map_or_else(Isometry3::identity, |b| state.poses[b]);
        let centre = (body * surface.placement.isometry() * Point3::origin()).coords;
        let touches = |tangent: usize, other: usize| {
            let (t, p) = (nodes[tangent].position, nodes[other].position);
            (t - centre).dot(&(p - t)).abs() <= 1e-9 * radius * (p - t).norm()
        };
        (k == 0 || touches(k, k - 1)) && (k + 2 >= nodes.len() || touches(k + 1, k + 2))
    })
}

fn class(model: &Model, state: &KinematicState, muscle: usize, geometry: &PathGeometry) -> Class {
    let shapes: Vec<&WrapShape> = geometry.nodes.iter().filter_map(|n| n.wraps_to_next).map(|s| &model.wrap_surfaces[s].shape).collect();
    if shapes.iter().any(|s| matches!(s, WrapShape::Ellipsoid { .. } | WrapShape::Torus { .. })) {
        Class::EllipsoidOrTorus
    } else if model.muscles[muscle].path.points.iter().any(|p| matches!(p.kind, PathPointKind::Moving { .. })) {
        Class::Moving
    } else if shapes.iter().any(|s| matches!(s, WrapShape::Cylinder { .. })) {
        Class::Cylinder
    } else if !sphere_tangents_are_tangent(model, state, geometry) {
        Class::StaleSphereTangent
    } else {
        Class::Stationary
    }
}

/// `Σ |v|` over the nodes, with the bodies' material velocities: the size of the terms the
/// speed and the power sum.
fn node_speeds(state: &KinematicState, geometry: &PathGeometry, qdot: &[f64]) -> f64 {
    geometry
        .nodes
        .iter()
        .filter_map(|n| n.body.map(|b| (n, b)))
        .map(|(n, b)| {
            let origin = state.poses[b].translation.vector;
            state.twists(b).iter().zip(qdot).map(|(t, v)| t.point_rate(&n.position, &origin) * *v).sum::<nalgebra::Vector3<f64>>().norm()
        })
        .sum()
}

#[test]
fn geometry_matches_the_exact_evaluation_and_its_power_balances() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let skeleton = paths.skeleton();
    let mut state = skeleton.new_state();
    let mut results = paths.new_results();
    let mut geometry = vec![PathGeometry::default(); paths.names().len()];
    // Worst |ΔL̇| / scale per class, and the number of cases in each; all absolute gaps.
    let mut speed_gap: std::collections::BTreeMap<Class, (f64, usize, String)> = Default::default();
    let mut absolute_gaps: std::collections::BTreeMap<Class, Vec<f64>> = Default::default();
    let (mut worst_length, mut worst_node, mut worst_power) = (0.0f64, 0.0f64, 0.0f64);
    let mut failures = Vec::new();
    for (pose, (q, qdot)) in poses(&model, &paths).iter().enumerate() {
        skeleton.update(q, &mut state);
        for m in 0..paths.names().len() {
            let name = &paths.names()[m];
            paths.evaluate(&state, m, &mut results[m]);
            paths.evaluate_geometry(&state, m, &mut geometry[m]);
            let (exact, fast) = (&results[m], &geometry[m]);
            // Lengths: the same algorithm in f64 with the same choices; dual numbers carry the
            // same values, so only rounding could separate them. 1e-12 m.
            let length_error = (exact.length - fast.length).abs();
            worst_length = worst_length.max(length_error);
            if length_error > 1e-12 {
                failures.push(format!("pose {pose} {name}: length {} vs {}", fast.length, exact.length));
            }
            if exact.nodes.len() != fast.nodes.len() {
                failures.push(format!("pose {pose} {name}: {} nodes vs {}", fast.nodes.len(), exact.nodes.len()));
                continue;
            }
            for (a, b) in exact.nodes.iter().zip(&fast.nodes) {
                worst_node = worst_node.max((a.position - b.position).norm());
                if (a.position - b.position).norm() > 1e-12 || a.body != b.body || a.wraps_to_next != b.wraps_to_next {
                    failures.push(format!("pose {pose} {name}: node {b:?} vs {a:?}"));
                }
            }
            // Lengthening speed against the exact moment arms, relative to Σ|r_j q̇_j|.
            let speed = fast.lengthening_speed(&state, qdot);
            let reference = exact.lengthening_speed(qdot);
            let scale = exact.moment_arms.iter().zip(qdot).map(|(r, v)| (r * v).abs()).sum::<f64>().max(1e-6);
            let gap = (speed - reference).abs() / scale;
            let kind = class(&model, &state, m, fast);
            absolute_gaps.entry(kind).or_default().push((speed - reference).abs());
            let entry = speed_gap.entry(kind).or_insert((0.0, 0, String::new()));
            entry.1 += 1;
            if gap > entry.0 {
                *entry = (gap, entry.1, format!("pose {pose} {name}: {speed:.6e} vs {reference:.6e} m/s"));
            }
            // Power: τ·q̇ = −T (L̇ − L̇_same), OpenSim's forces leaving out the segments on one
            // body (a moving point sliding along its own bone); both sums of the same per-node
            // terms T e·v, grouped differently; relative to T Σ|v_node| (the size of those
            // terms: their sum can cancel to far less), rounding leaves ~1e-15. 1e-12.
            let tension = 250.0;
            let tau = fast.generalized_forces(&state, tension);
            let power = tau.iter().zip(qdot).map(|(t, v)| t * v).sum::<f64>();
            let applied_speed = speed - fast.same_body_lengthening_speed(&state, qdot);
            let magnitude = tension * node_speeds(&state, fast, qdot);
            let power_error = (power + tension * applied_speed).abs() / magnitude.max(1e-300);
            worst_power = worst_power.max(power_error);
            if power_error > 1e-12 {
                failures.push(format!("pose {pose} {name}: τ·q̇ {power} vs −T (L̇ − L̇_same) {}", -tension * applied_speed));
            }
        }
    }
    println!("worst length difference {worst_length:.2e} m, node {worst_node:.2e} m, power {worst_power:.2e} (relative)");
    for (class, (gap, count, at)) in &speed_gap {
        println!("{class:?}: {count} cases, worst |L̇ − (−Σ r q̇)| / Σ|r q̇| = {gap:.2e} ({at})");
        let mut gaps = absolute_gaps[class].clone();
        gaps.sort_by(f64::total_cmp);
        let at = |f: f64| gaps[((gaps.len() - 1) as f64 * f) as usize];
        println!("    |ΔL̇| (m/s): median {:.2e}, 90% {:.2e}, 99% {:.2e}, max {:.2e}", at(0.5), at(0.9), at(0.99), at(1.0));
    }
    // Stationary paths: OpenSim's point-velocity speed is the exact derivative of the length.
    // Both are sums of the same ~10 terms computed two ways; 1e-9 relative.
    if let Some((gap, _, at)) = speed_gap.get(&Class::Stationary) {
        if *gap > 1e-9 {
            failures.push(format!("stationary path speed differs by {gap:.2e} relative: {at}"));
        }
    }
    assert!(speed_gap.get(&Class::Stationary).is_some_and(|e| e.1 > 1000), "the poses should exercise stationary paths");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.iter().take(40).cloned().collect::<Vec<_>>().join("\n"));
}

#[test]
fn two_threads_give_the_same_geometry_as_one() {
    // The same function on the same inputs: bit for bit.
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let skeleton = paths.skeleton();
    let mut state = skeleton.new_state();
    let mut one = vec![PathGeometry::default(); paths.names().len()];
    let mut two = one.clone();
    for (q, _) in poses(&model, &paths).iter().take(20) {
        skeleton.update(q, &mut state);
        paths.evaluate_geometry_all(&state, &mut one, 1);
        paths.evaluate_geometry_all(&state, &mut two, 2);
        for (a, b) in one.iter().zip(&two) {
            assert_eq!(a.length.to_bits(), b.length.to_bits());
            assert_eq!(a.nodes, b.nodes);
        }
    }
}
