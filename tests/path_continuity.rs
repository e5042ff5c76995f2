//! Issue 3's continuity check on the exact path evaluator (`PathSet`, OpenSim's wrapping):
//! each free coordinate of MoBL-ARMS swept over its whole range in 0.1° steps, the others at
//! their defaults; every muscle-length step over 0.5 mm is a jump. The only jumps allowed are
//! the ones listed below, each with its reason (`docs/wrap_jumps.md` has the analysis: OpenSim
//! 4.6 itself shows every one of them at the same step and by the same size, to 1e-11 m).
//!
//! The list must be exact: a jump that is not on it fails, and so does an entry that no longer
//! jumps (remove it, and say why in the doc).

use sinew::model::embedded;
use sinew::path::sampling::coordinate_sweeps;
use sinew::path::{PathGeometry, PathSet, UnsettledPasses};

/// Jumps of more than this between neighbouring 0.1° samples are reported (the 0.5 mm).
const JUMP_M: f64 = 5e-4;

/// Why a jump is allowed.
#[derive(Debug)]
enum Reason {
    /// A conditional path point enters or leaves the path (the issue allows these).
    ConditionalPoint,
    /// A wrap with a quadrant engages or changes side as OpenSim's quadrant rules say: a
    /// segment on the wrong side is forced round the allowed side (a cylinder whose two ends
    /// are both on the inactive side wraps with no contact test), or a first contact on the
    /// inactive side is taken round the far side. OpenSim semantics a user may rely on.
    QuadrantRule,
    /// OpenSim's passes over several wraps switch between states (one wrap engaging or
    /// dropping out after another moved, over tangent points frozen at their first use):
    /// tightening or changing the pass rule moves these jumps, it does not remove them.
    PassState,
    /// A wrap of a finite cylinder or an ellipsoid switches branch: tangent points sliding
    /// past the cylinder's end, an end point entering or leaving the surface (OpenSim keeps the
    /// segment straight while one is inside), or the ellipsoid's wrap plane (hybrid method,
    /// quadrant-mirrored point c1) swinging.
    WrapBranch,
    /// OpenSim's torus wraps over a local cylinder 10 km long, so it accepts segments far from
    /// the torus. A guard against that would move EDCM off the branch OpenSim's reference
    /// sweeps are on at the default pose (85 mm), so it is kept.
    FarTorus,
    /// A cylinder wrap the long way round measured as 2π − θ with θ signed (the helix goes
    /// 1.5 turns): SUP's reference rows beyond pro_sup 4° are on that branch, so it is kept.
    HelixTurn,
    /// OpenSim's passes over several wraps do not settle (they cycle between states) and the
    /// 8th pass's state is kept, as OpenSim keeps it. `UnsettledPasses::Shortest` (opt-in)
    /// keeps the shortest state instead; see `shortest_state_calms_unsettled_passes`.
    Unsettled,
}
use Reason::*;

/// (muscle, coordinate, angle in degrees to 0.1, reason).
const ALLOWED: &[(&str, &str, f64, Reason)] = &[
    // elv_angle
    ("TMIN", "elv_angle", -85.1, PassState),       // TMIN/INFSP_and_TMIN_hum_head ellipsoids take over from TMINhum
    ("TMIN", "elv_angle", -57.4, PassState),       // TMIN ellipsoid drops out in pass 1
    ("TMIN", "elv_angle", -20.4, PassState),       // TMIN ellipsoid back in
    ("LAT1", "elv_angle", -9.9, ConditionalPoint), // point active for elv_angle <= -10°
    ("LAT2", "elv_angle", -9.9, ConditionalPoint),
    ("CORB", "elv_angle", 121.0, WrapBranch), // CORBhum: an end point comes inside the cylinder
    // shoulder_elv
    ("TMIN", "shoulder_elv", 41.5, QuadrantRule),    // TMINhum (+x) engages with a 0.8 mm arc
    ("TRIlong", "shoulder_elv", 56.4, QuadrantRule), // TRIlongglen (+x) engages, 3.6 mm arc
    ("LAT1", "shoulder_elv", 87.4, PassState),       // LAT_TMAJhh engages in pass 0, out in pass 1
    ("LAT1", "shoulder_elv", 89.3, PassState),       // ... and stays in
    ("TRIlong", "shoulder_elv", 95.6, PassState),    // TRIlonghh/TRI passes
    ("LAT2", "shoulder_elv", 107.2, PassState),      // TMAJ_LAThum / LAT_TMAJhh exchange
    ("LAT3", "shoulder_elv", 119.4, PassState),
    ("TMAJ", "shoulder_elv", 123.9, PassState),
    ("INFSP", "shoulder_elv", 129.4, Unsettled), // the 8th pass: infsp_new (-x) off, a 289 mm torus arc (+280 mm)
    ("INFSP", "shoulder_elv", 129.5, Unsettled),
    ("INFSP", "shoulder_elv", 129.6, Unsettled),
    ("INFSP", "shoulder_elv", 129.7, Unsettled),
    ("INFSP", "shoulder_elv", 129.8, Unsettled),
    ("INFSP", "shoulder_elv", 129.9, Unsettled),
    ("INFSP", "shoulder_elv", 130.1, Unsettled),
    ("INFSP", "shoulder_elv", 130.2, Unsettled),
    ("INFSP", "shoulder_elv", 130.3, Unsettled),
    ("INFSP", "shoulder_elv", 130.4, Unsettled),
    ("INFSP", "shoulder_elv", 130.5, Unsettled), // the cycle ends (-279 mm)
    ("PECM2", "shoulder_elv", 148.3, PassState),
    ("PECM2", "shoulder_elv", 148.4, PassState), // settles after one pass instead of four
    ("PECM1", "shoulder_elv", 179.2, Unsettled), // a 3-state cycle; the 8th pass lands on another state
    // shoulder_rot
    ("TRIlong", "shoulder_rot", -73.8, QuadrantRule), // TRIlongglen (+x) lets go
    ("SUBSC", "shoulder_rot", -70.4, WrapBranch),     // SUBSCAP ellipsoid (hybrid) plane swings
    ("DELT1", "shoulder_rot", -61.9, WrapBranch),     // DELT1hh: an end leaves the ellipsoid (Inside -> Mandatory, 11 mm)
    ("LAT3", "shoulder_rot", 10.0, ConditionalPoint), // active for shoulder_rot >= 10°
    ("TMAJ", "shoulder_rot", 15.0, ConditionalPoint), // >= 15°
    ("LAT2", "shoulder_rot", 20.0, ConditionalPoint), // >= 20°
    ("LAT1", "shoulder_rot", 30.0, ConditionalPoint), // >= 30°
    ("CORB", "shoulder_rot", 73.9, WrapBranch),       // CORBhum: a tangent point past the cylinder's end
    ("CORB", "shoulder_rot", 77.8, WrapBranch),       // ... back
    ("TMIN", "shoulder_rot", 84.6, PassState),        // not traced further
    ("TMIN", "shoulder_rot", 86.1, QuadrantRule),     // TMINhum (+x): both ends inactive, forced round (77 mm)
    ("DELT3", "shoulder_rot", 99.1, WrapBranch),      // delt3hum ellipsoid (+x, hybrid): c1 mirrored, plane swings
    ("DELT3", "shoulder_rot", 99.2, WrapBranch),
    ("DELT3", "shoulder_rot", 99.3, WrapBranch),
    ("DELT3", "shoulder_rot", 99.4, WrapBranch),
    ("DELT3", "shoulder_rot", 99.5, WrapBranch),
    ("DELT3", "shoulder_rot", 99.6, WrapBranch),
    ("DELT3", "shoulder_rot", 99.7, WrapBranch),
    // pro_sup
    ("SUP", "pro_sup", 3.9, HelixTurn), // SUP cylinder: θ = π flips to −π, arc 41 -> 82 mm
    // deviation
    ("EDCM", "deviation", -9.4, FarTorus),
    ("EDCM", "deviation", 1.0, FarTorus),
    // flexion
    ("ECRB", "flexion", -65.1, FarTorus),  // the torus over the humerus-radius segment lets go
    ("ECRL", "flexion", -50.5, PassState), // on the far-torus branch; not traced further
    ("ECRL", "flexion", -22.2, FarTorus),  // torus moves from humerus-radius (921 mm) to the wrist segment
    ("EDCM", "flexion", -13.9, FarTorus),
    ("EDCM", "flexion", -10.7, FarTorus),
    ("EDCM", "flexion", 0.4, FarTorus),
];

#[test]
fn exact_paths_jump_only_where_listed() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let skeleton = paths.skeleton();
    let free = skeleton.free_coordinates().to_vec();
    let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
    let defaults: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let mut kinematics = skeleton.new_state();
    let mut geometry = vec![PathGeometry::default(); paths.names().len()];
    let mut previous = vec![f64::NAN; paths.names().len()];
    let mut jumps = Vec::new();
    coordinate_sweeps(&ranges, &defaults, 0.1, |j, k, q| {
        let coordinate = &model.coordinates[free[j]].name;
        skeleton.update(q, &mut kinematics);
        paths.evaluate_geometry_all(&kinematics, &mut geometry, 2);
        for (m, g) in geometry.iter().enumerate() {
            assert!(g.length.is_finite(), "{} at {coordinate} {:.1} deg: length {}", paths.names()[m], q[j].to_degrees(), g.length);
            if k > 0 && (g.length - previous[m]).abs() > JUMP_M {
                let angle = (q[j].to_degrees() * 10.0).round() / 10.0;
                jumps.push((paths.names()[m].clone(), coordinate.clone(), angle, g.length - previous[m]));
            }
            previous[m] = g.length;
        }
    });
    let listed =
        |(muscle, coordinate, angle): (&str, &str, f64)| ALLOWED.iter().find(|(m, c, a, _)| *m == muscle && *c == coordinate && (a - angle).abs() < 0.05);
    let mut unexpected = Vec::new();
    println!("{} jumps over {} mm:", jumps.len(), JUMP_M * 1e3);
    for (muscle, coordinate, angle, size) in &jumps {
        match listed((muscle, coordinate, *angle)) {
            Some((.., reason)) => println!("  {muscle} at {coordinate} {angle:.1} deg: {:+.2} mm ({reason:?})", size * 1e3),
            None => unexpected.push(format!("{muscle} at {coordinate} {angle:.1} deg ({:+.2} mm)", size * 1e3)),
        }
    }
    let stale: Vec<String> = ALLOWED
        .iter()
        .filter(|(m, c, a, _)| !jumps.iter().any(|(jm, jc, ja, _)| jm == m && jc == c && (ja - a).abs() < 0.05))
        .map(|(m, c, a, _)| format!("{m} at {c} {a:.1} deg"))
        .collect();
    assert!(unexpected.is_empty(), "jumps not on the list: {}", unexpected.join("; "));
    assert!(stale.is_empty(), "listed jumps that no longer happen (update the list and docs/wrap_jumps.md): {}", stale.join("; "));
}

/// INFSP's jumps over shoulder elevation 129-131° (the others at their defaults) under `policy`:
/// (number of steps over 0.5 mm, the largest step in metres).
fn infsp_jumps(policy: UnsettledPasses) -> (usize, f64) {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap().with_unsettled_passes(policy);
    let skeleton = paths.skeleton();
    let free = skeleton.free_coordinates().to_vec();
    let elevation = free.iter().position(|&c| model.coordinates[c].name == "shoulder_elv").unwrap();
    let infsp = paths.names().iter().position(|n| n == "INFSP").unwrap();
    let mut q: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let mut kinematics = skeleton.new_state();
    let mut geometry = vec![PathGeometry::default(); paths.names().len()];
    let (mut count, mut largest, mut previous) = (0, 0.0_f64, f64::NAN);
    for k in 0..=200 {
        q[elevation] = (129.0 + 0.01 * k as f64).to_radians();
        skeleton.update(&q, &mut kinematics);
        paths.evaluate_geometry_all(&kinematics, &mut geometry, 1);
        let step = (geometry[infsp].length - previous).abs();
        if step > JUMP_M {
            count += 1;
            largest = largest.max(step);
        }
        previous = geometry[infsp].length;
    }
    (count, largest)
}

#[test]
fn shortest_state_calms_unsettled_passes() {
    // OpenSim's choice (the default) cycles through states between 129.4° and 130.5°: steps of
    // 0.01° see the 280 mm excursion and the drifting helix's small jumps (the 0.1° sweep above
    // lists 11). Keeping the shortest state visited leaves only the two switches of the far-way
    // cylinder wrap (92 mm each, docs/wrap_jumps.md). Bounds: the counts and sizes measured, with
    // room for where a 0.01° grid falls (at least 5 vs at most 2; over 0.2 m vs under 0.1 m).
    let (opensim_count, opensim_largest) = infsp_jumps(UnsettledPasses::LastPass);
    let (shortest_count, shortest_largest) = infsp_jumps(UnsettledPasses::Shortest);
    println!(
        "INFSP 129-131 deg in 0.01 deg steps: OpenSim's last pass {opensim_count} jumps (largest {:.1} mm), shortest state {shortest_count} (largest {:.1} mm)",
        opensim_largest * 1e3,
        shortest_largest * 1e3
    );
    assert!(opensim_count >= 5 && opensim_largest > 0.2, "OpenSim's unsettled passes at INFSP were expected to jump: {opensim_count}, {opensim_largest} m");
    assert!(shortest_count <= 2 && shortest_largest < 0.1, "shortest state: {shortest_count} jumps, largest {shortest_largest} m");
}
