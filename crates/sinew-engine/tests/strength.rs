//! Isometric strength ([`Simulation::isometric_strength`]) against torques rebuilt from
//! OpenSim 4.6's own numbers on MoBL-ARMS (the tables of `tests/data/reference/` at the
//! repository's root), and against the gravity torque a static hold needs.

mod common;

use sinew_engine::{PathModel, PathRefresh, SimulationOptions, StrengthProbe};
use sinew_path::PathGeometry;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// A reference table of the repository (`tests/data/reference/`, OpenSim 4.6's outputs).
fn reference(name: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e} (the reference tables are committed)", path.display()))
}

/// A CSV's rows as maps from column name to text (the reference tables hold no quoted commas).
fn csv_rows(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    lines.map(|line| header.iter().map(|h| h.to_string()).zip(line.split(',').map(str::to_string)).collect()).collect()
}

/// A strength probe of the default model, with the calibration a simulation of it uses.
fn probe() -> StrengthProbe {
    let (_, paths, calibration) = common::mobl();
    StrengthProbe::with_calibration(paths.clone(), calibration.clone()).unwrap()
}

/// The probe's free coordinates' names.
fn free_names(probe: &StrengthProbe) -> Vec<String> {
    let (model, _, _) = common::mobl();
    probe.paths().skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect()
}

/// Free coordinates `names` at the model defaults, with `overrides` (name, degrees).
fn pose(names: &[String], overrides: &[(&str, f64)]) -> Vec<f64> {
    let (model, _, _) = common::mobl();
    names
        .iter()
        .map(|name| match overrides.iter().find(|(n, _)| n == name) {
            Some((_, deg)) => deg.to_radians(),
            None => model.coordinates[model.coordinate_index(name).unwrap()].default_value,
        })
        .collect()
}

/// A CSV row: column name to text.
type Row = BTreeMap<String, String>;

/// The 28 poses of `mobl_arms_moment_arm_matrix.csv` (4 sweeps × 7 points; the other free
/// coordinates at the model defaults, pro_sup 0 in the elbow sweep, elbow 85° in the pro_sup
/// one), each with its rows (every muscle about every free coordinate).
fn matrix_poses(names: &[String]) -> Vec<(String, Vec<f64>, Vec<Row>)> {
    let mut by_pose: BTreeMap<(String, String), Vec<Row>> = BTreeMap::new();
    for row in csv_rows(&reference("mobl_arms_moment_arm_matrix.csv")) {
        by_pose.entry((row["sweep"].clone(), row["angle_deg"].clone())).or_default().push(row);
    }
    by_pose
        .into_iter()
        .map(|((sweep, angle), rows)| {
            let angle: f64 = angle.parse().unwrap();
            let (coordinate, mut overrides) = match sweep.as_str() {
                "pro_sup_at_elbow85" => ("pro_sup", vec![("elbow_flexion", 85.0)]),
                "elbow_flexion" => ("elbow_flexion", vec![("pro_sup", 0.0)]),
                other => (other, vec![]),
            };
            overrides.push((coordinate, angle));
            (format!("{sweep} {angle:.1}"), pose(names, &overrides), rows)
        })
        .collect()
}

#[test]
fn strength_is_opensims_moment_arms_times_sinews_forces() {
    // At the 28 poses of `mobl_arms_moment_arm_matrix.csv`, the strength rebuilt from OpenSim's
    // moment arms (−dL/dq by central differences, h = 1e-5 rad) and sinew's per-muscle forces,
    // against the probe's (sinew's exact −dL/dq). This checks the directions, the sums and the
    // moment arms as the strength uses them. sinew's −dL/dq differs from OpenSim's differences
    // by 0.38 mm at worst (measured; `tests/moment_arms.rs` bounds it by 1 mm: OpenSim's wrap
    // solutions are iterative), and the torques by 0.28 N m at worst (measured; bound 0.5 N m,
    // under 1 % of the shoulder's and elbow's strengths). Where OpenSim's difference straddles
    // a path discontinuity (one-sided differences of sinew's length disagree by more than 1 mm,
    // as `tests/moment_arms.rs` recognises them) the row is excepted and listed: its OpenSim
    // value is an average of two branches, not a moment arm.
    let mut probe = probe();
    let names = free_names(&probe);
    let poses = matrix_poses(&names);
    assert_eq!(poses.len(), 28);
    let (mut worst, mut worst_at, mut worst_arm, mut kinks) = (0.0f64, String::new(), 0.0f64, Vec::new());
    for (at, q, rows) in &poses {
        let strength = probe.at(q).unwrap();
        let mut rebuilt = vec![[0.0f64; 3]; names.len()];
        for row in rows {
            let m = probe.paths().names().iter().position(|n| *n == row["muscle"]).unwrap();
            let j = names.iter().position(|n| *n == row["coordinate"]).unwrap();
            let sinew_arm = probe.path(m).moment_arms[j];
            let mut arm: f64 = row["moment_arm_fd_m"].parse().unwrap();
            if (arm - sinew_arm).abs() > 1e-4 && straddles_a_discontinuity(q, m, j) {
                kinks.push(format!("{} d/d{} at {at} ({arm:.4} vs {sinew_arm:.4} m)", row["muscle"], row["coordinate"]));
                arm = sinew_arm;
            }
            worst_arm = worst_arm.max((arm - sinew_arm).abs());
            let (active, passive) = probe.isometric_forces(m);
            // The direction is sinew's sign: an arm that changes sign between the two
            // computations is under 1e-6 m, and its torque under 1e-6 m · F either way.
            let side = if sinew_arm > 0.0 { 0 } else { 1 };
            rebuilt[j][side] += arm * active;
            rebuilt[j][2] += arm * passive;
        }
        for (j, s) in strength.iter().enumerate() {
            assert!(s.positive >= 0.0 && s.negative <= 0.0, "{at} {}: {s:?}", names[j]);
            for (k, value) in [s.positive, s.negative, s.passive].into_iter().enumerate() {
                if (value - rebuilt[j][k]).abs() > worst {
                    worst = (value - rebuilt[j][k]).abs();
                    worst_at = format!("{} {} at {at}: {value:.3} vs {:.3} N m", names[j], ["positive", "negative", "passive"][k], rebuilt[j][k]);
                }
            }
        }
    }
    println!("worst torque difference {worst:.3e} N m ({worst_at}); worst moment arm difference {worst_arm:.3e} m");
    println!("{} rows excepted (OpenSim's difference straddles a discontinuity): {}", kinks.len(), kinks.join("; "));
    assert!(worst < 0.5, "{worst_at}");
}

/// Whether muscle `m`'s length jumps within ±1e-5 rad of `q` along coordinate `j`: one-sided
/// differences of sinew's length disagree by more than 1 mm.
fn straddles_a_discontinuity(q: &[f64], m: usize, j: usize) -> bool {
    let mut probe = probe();
    let h = 1e-5;
    let mut length_at = |offset: f64| {
        let mut q = q.to_vec();
        q[j] += offset;
        probe.at(&q).unwrap();
        probe.path(m).length
    };
    let (minus, centre, plus) = (length_at(-h), length_at(0.0), length_at(h));
    ((centre - minus) / h - (plus - centre) / h).abs() > 1e-3
}

#[test]
fn a_simulation_applies_its_own_moment_arms() {
    // A simulation applies a tension as OpenSim's `GeometryPath::addInEquivalentForces` does:
    // point forces along the path's segments between two bodies, a segment with both ends on
    // one body skipped even where a MovingPathPoint slides along it. So its moment arms are
    // −dL/dq (the probe's) less the same-body segments' part: `r_applied,j = r_j + L̇_same(e_j)`,
    // `L̇_same` the lengthening speed of those segments alone
    // (`PathGeometry::same_body_lengthening_speed`, here at a unit speed of coordinate j;
    // BIClong about pro_sup at the forward test's start: −0.013521 m less −0.001489 m;
    // 16 muscles have such a part, PECM3 about shoulder_elv the largest, 2.1 cm). Where an
    // ellipsoid or torus wrap is not stationary in its tangent points the point forces differ
    // from −dL/dq too, and so does the strength a simulation exerts. Near a wrap's branch
    // switch −dL/dq is steep while the point forces are not (TMIN about shoulder_elv at 41.5°:
    // −0.142 m in sinew's −dL/dq and OpenSim's differences alike, −0.001 m applied; SUP about
    // pro_sup at 20.8-76.2°, 0.001-0.004 m against −0.011 to −0.009 m): those 4 poses, where one
    // muscle's applied arm and its rule-corrected −dL/dq differ by over 1 cm, are listed apart.
    // Elsewhere the applied arms and the rule's differ by 9.3 mm at most (printed: EDCM about
    // flexion at pro_sup −90°, its torus wrap). Each strength may differ from the probe's by at most Σ_i |r_i − r'_i|·F_i
    // (the sum over muscles of the moment-arm gap times the force: max(0, r)·F moves by at most
    // |Δr|·F), checked at every pose and direction; the gap itself is printed (20 N m at worst,
    // shoulder_elv at 83.1°: the probe's −dL/dq carries the same-body parts, the simulation
    // does not).
    let mut probe = probe();
    let mut sim = common::simulation(SimulationOptions { path_model: PathModel::Exact, path_refresh: PathRefresh::EXACT, ..SimulationOptions::default() });
    let names = free_names(&probe);
    let muscles = probe.paths().names().len();
    let mut geometry = PathGeometry::default();
    let (mut worst, mut worst_at, mut apart, mut same_body) = (0.0f64, String::new(), Vec::new(), BTreeMap::new());
    let (mut largest_same, mut closest) = ((0.0f64, String::new()), (0.0f64, String::new()));
    for (at, q, _) in matrix_poses(&names) {
        sim.set_state(&q, &vec![0.0; q.len()]).unwrap();
        let strength = probe.at(&q).unwrap();
        // −dL/dq with the same-body segments' part taken out: the arms OpenSim's rule applies.
        let state = sim.kinematic_state();
        let rule_arms: Vec<Vec<f64>> = (0..muscles)
            .map(|m| {
                probe.paths().evaluate_geometry(state, m, &mut geometry);
                (0..names.len())
                    .map(|j| {
                        let unit: Vec<f64> = (0..names.len()).map(|k| if k == j { 1.0 } else { 0.0 }).collect();
                        let part = geometry.same_body_lengthening_speed(state, &unit);
                        if part.abs() > largest_same.0 {
                            largest_same = (part.abs(), format!("{} d/d{} at {at}: {part:+.5} m", probe.paths().names()[m], names[j]));
                        }
                        if part.abs() > 1e-9 {
                            *same_body.entry(probe.paths().names()[m].clone()).or_insert(0usize) += 1;
                        }
                        probe.path(m).moment_arms[j] + part
                    })
                    .collect()
            })
            .collect();
        let steep = (0..muscles).find(|&m| rule_arms[m].iter().zip(sim.moment_arms(m)).any(|(a, b)| (a - b).abs() > 0.01));
        if let Some(m) = steep {
            apart.push(format!("{at} ({})", probe.paths().names()[m]));
            continue;
        }
        for (m, arms) in rule_arms.iter().enumerate() {
            for (j, (a, b)) in arms.iter().zip(sim.moment_arms(m)).enumerate() {
                if (a - b).abs() > closest.0 {
                    closest = ((a - b).abs(), format!("{} d/d{} at {at}: {a:+.5} vs {b:+.5} m", probe.paths().names()[m], names[j]));
                }
            }
        }
        for (j, (a, b)) in strength.iter().zip(sim.isometric_strength()).enumerate() {
            let (active_bound, passive_bound) = (0..muscles).fold((0.0, 0.0), |(act, pas), m| {
                let gap = (probe.path(m).moment_arms[j] - sim.moment_arms(m)[j]).abs();
                let (active, passive) = sim.isometric_forces(m);
                (act + gap * active, pas + gap * passive)
            });
            for (x, y, bound) in [(a.positive, b.positive, active_bound), (a.negative, b.negative, active_bound), (a.passive, b.passive, passive_bound)] {
                assert!((x - y).abs() <= bound + 1e-9, "{} at {at}: {x:.4} vs {y:.4} N m, beyond Σ|Δr|F = {bound:.4}", names[j]);
                if (x - y).abs() > worst {
                    (worst, worst_at) = ((x - y).abs(), format!("{} at {at}: {x:.3} vs {y:.3} N m (bound {bound:.3})", names[j]));
                }
            }
        }
    }
    println!("same-body parts of -dL/dq (muscle: pose-coordinates over 1e-9 m): {same_body:?}; largest {}", largest_same.1);
    println!("largest gap between the rule's and the applied arms away from the {} poses apart: {}", apart.len(), closest.1);
    println!("worst gap between the -dL/dq and the applied strengths: {worst:.3} N m ({worst_at}); apart: {}", apart.join(", "));
    assert!(apart.len() <= 4, "{apart:?}");
}

#[test]
fn table_muscles_against_opensims_rigid_tendon() {
    // OpenSim's isometric forces at full activation (`mobl_arms_isometric_forces.csv`, 12
    // muscles × 6 poses, Millard's muscle). sinew's muscle has a rigid tendon (the tendon at
    // its slack length: the musculotendon length alone sets the fibre's), so its like is
    // OpenSim's rigid-tendon rows. The musculotendon lengths agree as the paths do (bound 1e-9
    // m). The forces differ by the muscle models, not by the torque sums: MuJoCo's force-length
    // curve (four quadratic pieces, zero outside [0.5, 1.6]) over a length range calibrated by
    // motion, against Millard's curves over OpenSim's fibre length, and no pennation. Measured
    // per muscle from −43 % (ECRL) to +89 % (TRIlong, which OpenSim puts far past its optimum,
    // 1.45 optimal lengths at 130° of elbow flexion, where its active force falls); summed into
    // the 12 muscles' torque per coordinate and direction, the torques over 5 N m agree within
    // 64 % at worst (TRIlong's share of shoulder depression at elbow 130°; bound 70 %) and
    // within 15 % for the elbow's flexion at 45-130° (84.6 against 99.0 N m at 90°; bound 20 %).
    let mut probe = probe();
    let names = free_names(&probe);
    let rows: Vec<_> = csv_rows(&reference("mobl_arms_isometric_forces.csv")).into_iter().filter(|r| r["tendon_model"] == "rigid").collect();
    assert_eq!(rows.len(), 72);
    let mut worst_length = 0.0f64;
    // Per pose, per coordinate, per direction: the 12 muscles' torque, sinew's and OpenSim's.
    let mut sums: BTreeMap<String, Vec<[[f64; 2]; 2]>> = BTreeMap::new();
    for row in &rows {
        let value = |c: &str| row[c].parse::<f64>().unwrap();
        let q = pose(&names, &[("shoulder_elv", value("shoulder_elv_deg")), ("elbow_flexion", value("elbow_flexion_deg")), ("pro_sup", value("pro_sup_deg"))]);
        probe.at(&q).unwrap();
        let m = probe.paths().names().iter().position(|n| *n == row["muscle"]).unwrap();
        worst_length = worst_length.max((probe.path(m).length - value("mtu_length_m")).abs());
        let (active, passive) = probe.isometric_forces(m);
        let opensim = value("tendon_force_N");
        println!(
            "{:>24} {:>8}: sinew {active:7.1} + {passive:6.1} N, OpenSim {opensim:7.1} N ({:+.0} %)",
            row["pose"],
            row["muscle"],
            100.0 * ((active + passive) / opensim - 1.0)
        );
        let entry = sums.entry(row["pose"].clone()).or_insert_with(|| vec![[[0.0; 2]; 2]; names.len()]);
        for (j, &arm) in probe.path(m).moment_arms.iter().enumerate() {
            let side = if arm > 0.0 { 0 } else { 1 };
            entry[j][side][0] += arm * (active + passive);
            entry[j][side][1] += arm * opensim;
        }
    }
    println!("worst length difference {worst_length:.3e} m");
    assert!(worst_length < 1e-9, "{worst_length} m");
    let mut worst = (0.0f64, String::new());
    for (pose, torques) in &sums {
        for (j, name) in names.iter().enumerate() {
            for (side, [sinew, opensim]) in torques[j].iter().enumerate() {
                if opensim.abs() > 5.0 {
                    let relative = (sinew / opensim - 1.0).abs();
                    let at = format!("{pose} {name} {}: sinew {sinew:.2}, OpenSim {opensim:.2} N m", ["positive", "negative"][side]);
                    println!("{at}");
                    if relative > worst.0 {
                        worst = (relative, at);
                    }
                }
            }
        }
    }
    println!("worst relative difference of the 12 muscles' torques: {:.3} ({})", worst.0, worst.1);
    assert!(worst.0 < 0.70, "{}", worst.1);
    for pose in ["elbow45", "elbow90", "elbow130", "elbow90_pronated60", "shoulder_elv90_elbow90"] {
        let [sinew, opensim] = sums[pose][3][0];
        assert!((sinew / opensim - 1.0).abs() < 0.20, "{pose}: elbow flexion {sinew:.2} vs {opensim:.2} N m");
    }
}

#[test]
fn strengths_bracket_the_gravity_hold() {
    // At the 28 poses of `mobl_arms_dynamics.json`, OpenSim's gravity torque `+dV/dq` is the
    // torque the muscles must hold about each free coordinate for the arm to stay still. An
    // arm that can hold itself has it between the weakest and the strongest it can do, passive
    // torque included: negative + passive ≤ G ≤ positive + passive, for every coordinate. The
    // margins are tens of N m at the shoulder and elbow (|G| ≤ 12.2 N m), 1.4 N m about pro_sup;
    // about elv_angle at shoulder_elv = 0 all three are exactly 0 (the gimbal lock: elv_angle
    // turns nothing there), so the bounds are inclusive.
    let mut probe = probe();
    let names = free_names(&probe);
    let dynamics: serde_json::Value = serde_json::from_str(&reference("mobl_arms_dynamics.json")).unwrap();
    let poses = dynamics["poses"].as_array().unwrap();
    assert_eq!(poses.len(), 28);
    let mut least = vec![f64::MAX; names.len()];
    for entry in poses {
        let q: Vec<f64> = names.iter().map(|n| entry["coordinates_rad"][n].as_f64().unwrap()).collect();
        let gravity: Vec<f64> = entry["gravity_torque"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        for (j, s) in probe.at(&q).unwrap().iter().enumerate() {
            let (low, high) = (s.negative + s.passive, s.positive + s.passive);
            let at = format!("{} {}: {} at {}", entry["sweep"], entry["angle_deg"], names[j], gravity[j]);
            assert!(low <= gravity[j] && gravity[j] <= high, "{at} N m is outside [{low:.2}, {high:.2}] N m");
            least[j] = least[j].min((gravity[j] - low).min(high - gravity[j]));
        }
    }
    for (name, margin) in names.iter().zip(&least) {
        println!("{name:>14}: least margin {margin:.2} N m");
    }
}
