//! The fitted paths the engine runs on (`sinew_path::fit`, the embedded MoBL-ARMS fit) against
//! OpenSim 4.6's sweeps, against their own derivatives, and for continuity.
//!
//! **Against OpenSim** (`fitted_paths_match_opensim_except_at_listed_jumps`): every row of
//! `tests/data/reference/mobl_arms_moment_arms.csv` (50 muscles × 7 angles × 4 sweeps), length
//! against `length_m` and moment arm against OpenSim's central difference `moment_arm_fd_m`, is
//! held to fixed tolerances by class. OpenSim's wrapping is not smooth, and a polynomial cannot
//! follow what is not smooth; the bounds say by how much it may miss, from the size of what it
//! smooths over, not from any fit's own record:
//!
//! - **the 18 muscles crossing the shoulder** (their fit spans elv_angle, shoulder_elv or
//!   shoulder_rot): 2.5 mm and 16 mm. OpenSim wraps them over several surfaces in passes, and
//!   their lengths step where a wrap engages or a pass state changes (`docs/wrap_jumps.md`; the
//!   listed steps under 5 mm are 0.5 to 4.2 mm). The fit keeps every sample within its branch
//!   threshold (5 mm, `BRANCH_JUMP_M`) of the branch it follows, so it bridges every step under
//!   that: a least-squares polynomial splits a step, off by up to half of it on either side
//!   (2.5 mm), and spreads it over its resolution, about 2h/d for degree d over a half-range h,
//!   so its slope is off by up to 5 mm × d/(2h) = 5 mm × 10/π rad = 16 mm (degree ≤ 10,
//!   shoulder elevation's 180°, the narrowest of the shoulder's ranges). TRIlong across its
//!   3.0 mm step at elevation 56.4° shows it: 1.9 mm over before, 1.0 mm under after, its slope
//!   3-4 mm off for 40°.
//! - **five forearm muscles whose OpenSim paths are not smooth** (`ROUGH_FOREARM`): 1 mm and
//!   5 mm. FDSR, FDSL and FCU's moment arms turn corners near elbow flexion's range end (steps
//!   of 4.2, 1.7 and 2.7 mm within 0.1°, at 1.3°, 3.1° and 6.0°; FDSL's falls from 5.4 to 1.2 mm
//!   over the 3° before its corner), SUP's at pro_sup −8° (5.1 mm), and ECRL's box holds a
//!   far-torus switch of 591 mm (flexion −22.2°, 22% of its samples left out), which leaves it
//!   a degree-4 fit. A polynomial rounds a corner: its moment arm is off by up to half the
//!   step, and by up to the whole step where the corner is a few degrees from the range's end
//!   and the polynomial has no room to bend (5 mm); its length by a fraction of a millimetre
//!   (0.28·(Δr/2)·h/d, Bernstein's constant for |x|: under 0.1 mm for these corners and
//!   degrees), and ECRL's low-degree fit is 0.49 mm off at elbow 0° (1 mm).
//! - **the other 27** (elbow, forearm, wrist and hand: OpenSim's moment arms along the sweeps
//!   turn no corner over 1 mm, which a polynomial rounds within 0.5 mm): 0.1 mm and 1 mm, the
//!   issue's tolerances.
//!
//! **Excepted by name**: the rows one of OpenSim's listed jumps puts where the fit does not
//! follow, and nothing else. `JUMPS` lists each jump of `docs/wrap_jumps.md` the rows meet, with
//! what it does to them; the test finds the jumps again along each sweep's own pose with the
//! exact evaluator (OpenSim to 1e-11 m) and fails on one there that is not listed, or a listed
//! one not found or of another size. A step under 5 mm is bridged (its rows held to their
//! class); a step over 5 mm is not, and rows beyond it from the default pose are on another
//! branch than the fit follows (SUP, EDCM); TMIN's arc engaging at 41.5° is a square-root
//! singularity of the moment arm for 2° after the step. Every excepted value must really be
//! off (a row's length further than the fit's branch threshold, a moment arm beyond its class's
//! bound), so no exception covers a row that could be held. The excepted rows are printed by
//! jump; the table printed is the README's.

mod common;

use sinew::model::{embedded, Model};
use sinew::path::fit::{embedded_fit, FittedPaths, PathFit, MOBL_ARMS_FIT_JSON};
use sinew::path::sampling::coordinate_sweeps;
use sinew::path::{PathGeometry, PathSet};
use std::collections::{BTreeMap, BTreeSet};

/// Bounds on the fit's length and moment-arm errors (m) for one class of muscles (module doc).
#[derive(Clone, Copy, Debug)]
struct Tolerance {
    length: f64,
    moment_arm: f64,
}

/// Muscles crossing the shoulder: half the largest step a fit bridges, and that step's slope.
const SHOULDER: Tolerance = Tolerance { length: 2.5e-3, moment_arm: 16e-3 };
/// Forearm muscles whose OpenSim paths are not smooth: their corners' steps near a range's end.
const ROUGH: Tolerance = Tolerance { length: 1e-3, moment_arm: 5e-3 };
/// The others: the tolerances.
const SMOOTH: Tolerance = Tolerance { length: 1e-4, moment_arm: 1e-3 };
/// The forearm muscles whose OpenSim paths are not smooth over their fits' boxes (module doc).
const ROUGH_FOREARM: [&str; 5] = ["ECRL", "FCU", "FDSL", "FDSR", "SUP"];
/// A length step over this between 0.1° neighbours is a jump (issue 3's, `tests/path_continuity.rs`).
const JUMP_M: f64 = 5e-4;
/// The fit's branch threshold (`sinew_path::fit`): samples within it of the branch followed
/// from the default pose are fitted, those further are another branch. Steps under it are
/// bridged; a row further than it from the fit is on another branch.
const BRANCH_JUMP_M: f64 = 5e-3;

/// What one listed jump does to the reference rows.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rows {
    /// A step under the fit's branch threshold: the fit bridges it, the rows on either side are
    /// on the branch it follows and are held to their class.
    Bridged,
    /// As bridged, and in the transition after the step, up to `until_deg`, OpenSim's moment arm
    /// is a singularity no smooth path follows: the moment arms of rows there are excepted.
    Transition { until_deg: f64 },
    /// A step over the branch threshold on the sweep's own coordinate: the fit follows the
    /// default pose's side, so rows beyond the step from the default pose are on another
    /// branch, excepted whole.
    Beyond,
    /// One edge of an island of another branch around the rows' pose, the muscle's other jumps
    /// on this coordinate its other edge: rows inside the island on every coordinate it is
    /// listed on are on another branch than the fit follows, excepted whole.
    Island,
}

/// A jump of `docs/wrap_jumps.md` that the reference rows meet.
struct Jump {
    muscle: &'static str,
    coordinate: &'static str,
    /// Where the docs list it: the 0.1° step of the continuity sweep ending here (degrees).
    angle_deg: f64,
    /// Its size there, to 0.1 mm as listed.
    size_mm: f64,
    rows: Rows,
    /// The docs' mechanism.
    why: &'static str,
}

/// Every listed jump between a sweep's first and last rows on that sweep's own pose (the test
/// finds exactly these there), and the edges of EDCM's island around the rows' wrist pose
/// (deviation = flexion = 0, every sweep's), found on the docs' sweeps at the defaults.
const JUMPS: &[Jump] = &[
    Jump {
        muscle: "TMIN",
        coordinate: "shoulder_elv",
        angle_deg: 41.5,
        size_mm: -1.2,
        rows: Rows::Transition { until_deg: 43.5 },
        why: "TMINhum's quadrant cylinder engages with a 0.8 mm arc that grows as a square root until 43.45°: moment arm −335 mm at 41.50°, −17 mm at 43.44°, then −1.1 mm",
    },
    Jump { muscle: "TRIlong", coordinate: "shoulder_elv", angle_deg: 56.4, size_mm: 3.0, rows: Rows::Bridged, why: "TRIlongglen's quadrant cylinder wraps at once, 3.6 mm of arc" },
    Jump { muscle: "LAT3", coordinate: "shoulder_rot", angle_deg: 10.0, size_mm: 0.7, rows: Rows::Bridged, why: "conditional point (shoulder_rot ≥ 10°)" },
    Jump { muscle: "TMAJ", coordinate: "shoulder_rot", angle_deg: 15.0, size_mm: 0.7, rows: Rows::Bridged, why: "conditional point (≥ 15°)" },
    Jump { muscle: "LAT2", coordinate: "shoulder_rot", angle_deg: 20.0, size_mm: 1.1, rows: Rows::Bridged, why: "conditional point (≥ 20°)" },
    Jump { muscle: "LAT1", coordinate: "shoulder_rot", angle_deg: 30.0, size_mm: 0.8, rows: Rows::Bridged, why: "conditional point (≥ 30°)" },
    Jump {
        muscle: "SUP",
        coordinate: "pro_sup",
        angle_deg: 3.9,
        size_mm: 40.8,
        rows: Rows::Beyond,
        why: "SUP's helix angle flips from +π to −π and the wrap goes round 1.5 times (also at elbow 85°, the sweep's pose)",
    },
    Jump { muscle: "EDCM", coordinate: "deviation", angle_deg: -9.4, size_mm: 87.5, rows: Rows::Island, why: "far torus: onto the branch 85 mm longer" },
    Jump { muscle: "EDCM", coordinate: "deviation", angle_deg: 1.0, size_mm: -85.1, rows: Rows::Island, why: "far torus: back off it" },
    Jump { muscle: "EDCM", coordinate: "flexion", angle_deg: -10.7, size_mm: -345.0, rows: Rows::Island, why: "far torus: onto it from a branch 430 mm longer" },
    Jump { muscle: "EDCM", coordinate: "flexion", angle_deg: 0.4, size_mm: -85.4, rows: Rows::Island, why: "far torus: back off it" },
];

/// Whether angle `a` (degrees) is past a jump listed at `at` (the 0.1° step ending at `at`).
fn past(a: f64, at: f64) -> bool {
    a > at - 0.05
}

fn free_values(model: &Model, paths: &PathSet, sweeps: &serde_json::Value, sweep: &str, angle_deg: f64) -> Vec<f64> {
    let spec = sweeps.as_array().unwrap().iter().find(|s| s["sweep"] == sweep).unwrap();
    let overrides = spec["other_overrides_deg"].as_object().unwrap();
    paths
        .skeleton()
        .free_coordinates()
        .iter()
        .map(|&i| {
            let name = &model.coordinates[i].name;
            if name == spec["coordinate"].as_str().unwrap() {
                angle_deg.to_radians()
            } else if let Some(v) = overrides.get(name) {
                v.as_f64().unwrap().to_radians()
            } else {
                model.coordinates[i].default_value
            }
        })
        .collect()
}

#[test]
fn the_embedded_fit_belongs_to_the_embedded_model_only() {
    let model = embedded::default_model();
    assert!(embedded_fit(&model).is_some(), "the embedded fit's fingerprint must match the embedded model: refit with `sinew fit-paths`");
    let fit = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap();
    assert!(fit.check_model(&model).is_ok());
    let mut changed = model.clone();
    changed.muscles[0].max_isometric_force += 1.0;
    assert!(embedded_fit(&changed).is_none(), "a changed model must not use the fit");
    assert!(fit.check_model(&changed).is_err());
    // Round trip, and a corrupted file named in the error.
    assert_eq!(PathFit::from_json(&fit.to_json(), "again").unwrap(), fit);
    let broken = MOBL_ARMS_FIT_JSON.replacen("\"degree\"", "\"degre\"", 1);
    let error = PathFit::from_json(&broken, "broken.json").unwrap_err().to_string();
    assert!(error.contains("broken.json"), "{error}");
}

/// The jumps (muscle, angle to 0.1°, size in m) of `muscles` along coordinate `j` between
/// `span_deg`, the other coordinates at `base`, on `coordinate_sweeps`' 0.1° grid over the
/// coordinate's range (the grid `docs/wrap_jumps.md` lists its angles on).
fn jumps_along(model: &Model, paths: &PathSet, base: &[f64], j: usize, span_deg: [f64; 2], muscles: &[usize]) -> Vec<(usize, f64, f64)> {
    let skeleton = paths.skeleton();
    let [low, high] = model.coordinates[skeleton.free_coordinates()[j]].range;
    let steps = ((high - low).to_degrees() / 0.1).round() as usize;
    let mut kinematics = skeleton.new_state();
    let mut geometry = vec![PathGeometry::default(); paths.names().len()];
    let (mut jumps, mut previous) = (Vec::new(), vec![f64::NAN; paths.names().len()]);
    let mut q = base.to_vec();
    for k in 0..=steps {
        q[j] = low + (high - low) * k as f64 / steps as f64;
        let angle = q[j].to_degrees();
        if angle < span_deg[0] - 0.15 || angle > span_deg[1] + 0.15 {
            continue;
        }
        skeleton.update(&q, &mut kinematics);
        paths.evaluate_geometry_where(&kinematics, &mut geometry, 2, |m| muscles.contains(&m));
        for &m in muscles {
            if (geometry[m].length - previous[m]).abs() > JUMP_M {
                jumps.push((m, (angle * 10.0).round() / 10.0, geometry[m].length - previous[m]));
            }
            previous[m] = geometry[m].length;
        }
    }
    jumps
}

#[test]
fn fitted_paths_match_opensim_except_at_listed_jumps() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let fit = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap();
    let fast = FittedPaths::new(&fit).unwrap();
    let mut state = fast.new_state();
    let sweeps = common::reference_json("mobl_arms_summary.json")["sweeps"].clone();
    let free_names: Vec<String> = paths.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let n = free_names.len();
    let muscle = |name: &str| paths.names().iter().position(|x| x == name).unwrap();
    let coordinate = |name: &str| free_names.iter().position(|x| x == name).unwrap();
    let defaults: Vec<f64> = paths.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
    let mut reader = csv::Reader::from_path(common::reference_file("mobl_arms_moment_arms.csv")).unwrap();
    let records: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(records.len(), 1400);

    // The listed jumps, found again along each sweep's own pose between its first and last rows
    // (all muscles) and, for EDCM's island, on the docs' sweeps at the defaults (its own jumps
    // between the island's edges).
    let all: Vec<usize> = (0..paths.names().len()).collect();
    let mut found: Vec<(usize, &str, f64, f64)> = Vec::new();
    for spec in sweeps.as_array().unwrap() {
        let (sweep, name) = (spec["sweep"].as_str().unwrap(), spec["coordinate"].as_str().unwrap());
        let angles: Vec<f64> = records.iter().filter(|r| &r[0] == sweep).map(|r| r[2].parse::<f64>().unwrap()).collect();
        let span = [angles.iter().copied().fold(f64::INFINITY, f64::min), angles.iter().copied().fold(f64::NEG_INFINITY, f64::max)];
        let base = free_values(&model, &paths, &sweeps, sweep, 0.0);
        let jumps = jumps_along(&model, &paths, &base, coordinate(name), span, &all);
        let listed = JUMPS.iter().filter(|jump| jump.coordinate == name && jump.angle_deg >= span[0] && jump.angle_deg <= span[1]);
        let expected: BTreeSet<(&str, String)> = listed.map(|jump| (jump.muscle, format!("{:.1}", jump.angle_deg))).collect();
        let seen: BTreeSet<(&str, String)> = jumps.iter().map(|&(m, a, _)| (paths.names()[m].as_str(), format!("{a:.1}"))).collect();
        assert_eq!(seen, expected, "jumps along {sweep} ({:.1}..{:.1} deg) against those listed for it", span[0], span[1]);
        found.extend(jumps.iter().map(|&(m, a, size)| (m, name, a, size)));
    }
    for island in ["deviation", "flexion"] {
        let edges: Vec<&Jump> = JUMPS.iter().filter(|jump| jump.rows == Rows::Island && jump.coordinate == island).collect();
        let m = muscle(edges[0].muscle);
        let span = [edges.iter().map(|e| e.angle_deg).fold(f64::INFINITY, f64::min), edges.iter().map(|e| e.angle_deg).fold(f64::NEG_INFINITY, f64::max)];
        let jumps = jumps_along(&model, &paths, &defaults, coordinate(island), span, &[m]);
        let seen: Vec<String> = jumps.iter().map(|&(_, a, _)| format!("{a:.1}")).collect();
        let expected: Vec<String> = edges.iter().map(|e| format!("{:.1}", e.angle_deg)).collect();
        assert_eq!(seen, expected, "{}'s jumps along {island} at the defaults between its island's edges", edges[0].muscle);
        found.extend(jumps.iter().map(|&(m, a, size)| (m, island, a, size)));
    }
    for jump in JUMPS {
        let &(.., size) = found.iter().find(|f| f.0 == muscle(jump.muscle) && f.1 == jump.coordinate && (f.2 - jump.angle_deg).abs() < 0.05).unwrap();
        assert!(
            (size * 1e3 - jump.size_mm).abs() <= 0.05 + 1e-9,
            "{} at {} {:.1} deg: {:+.3} mm, listed {:+.1}",
            jump.muscle,
            jump.coordinate,
            jump.angle_deg,
            size * 1e3,
            jump.size_mm
        );
        assert_eq!(
            jump.rows == Rows::Bridged || matches!(jump.rows, Rows::Transition { .. }),
            size.abs() < BRANCH_JUMP_M,
            "{} at {} {:.1} deg: bridged means under the branch threshold",
            jump.muscle,
            jump.coordinate,
            jump.angle_deg
        );
    }

    // Classes.
    let shoulder_coordinates = [coordinate("elv_angle"), coordinate("shoulder_elv"), coordinate("shoulder_rot")];
    let shoulder = |m: usize| fit.muscles[m].coordinates.iter().any(|c| shoulder_coordinates.contains(c));
    assert!(ROUGH_FOREARM.iter().all(|&name| !shoulder(muscle(name))), "ROUGH_FOREARM: forearm muscles only");
    let class = |m: usize| -> (&str, Tolerance) {
        if shoulder(m) {
            ("the 18 muscles crossing the shoulder (2.5 mm, 16 mm)", SHOULDER)
        } else if ROUGH_FOREARM.contains(&paths.names()[m].as_str()) {
            ("the 5 forearm muscles not smooth (1 mm, 5 mm)", ROUGH)
        } else {
            ("the other 27 (0.1 mm, 1 mm)", SMOOTH)
        }
    };

    // The rows.
    let (mut failures, mut excepted, mut needless) = (Vec::new(), BTreeMap::<String, Vec<String>>::new(), Vec::new());
    let mut by_sweep: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut by_class: BTreeMap<&str, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for record in &records {
        let (sweep, swept, angle, name) = (&record[0], &record[1], record[2].parse::<f64>().unwrap(), &record[3]);
        let (length_ref, arm_ref) = (record[4].parse::<f64>().unwrap(), record[6].parse::<f64>().unwrap());
        let (m, j) = (muscle(name), coordinate(swept));
        let q = free_values(&model, &paths, &sweeps, sweep, angle);
        fast.evaluate(&q, &mut state);
        let (length_error, arm_error) = ((state.lengths[m] - length_ref).abs(), (state.moment_arms[m * n + j] - arm_ref).abs());
        let (class_name, tolerance) = class(m);
        let at = format!("{name} at {sweep} {angle:.1} deg");
        let deg = |c: &str| q[coordinate(c)].to_degrees();
        let jumps = JUMPS.iter().filter(|jump| jump.muscle == name);
        let beyond = jumps.clone().find(|jump| {
            jump.rows == Rows::Beyond && jump.coordinate == swept && past(angle, jump.angle_deg) != past(defaults[j].to_degrees(), jump.angle_deg)
        });
        let island: Vec<&Jump> = jumps.clone().filter(|jump| jump.rows == Rows::Island).collect();
        let on_island = !island.is_empty()
            && island.iter().all(|edge| {
                let edges: Vec<f64> = island.iter().filter(|e| e.coordinate == edge.coordinate).map(|e| e.angle_deg).collect();
                let v = deg(edge.coordinate);
                past(v, edges.iter().copied().fold(f64::INFINITY, f64::min)) && !past(v, edges.iter().copied().fold(f64::NEG_INFINITY, f64::max))
            });
        let transition = jumps.clone().find(|jump| match jump.rows {
            Rows::Transition { until_deg } => jump.coordinate == swept && past(angle, jump.angle_deg) && angle < until_deg,
            _ => false,
        });
        let detail = format!("length {:+.3} mm, moment arm {:+.3} mm", (state.lengths[m] - length_ref) * 1e3, (state.moment_arms[m * n + j] - arm_ref) * 1e3);
        if beyond.is_some() || on_island {
            let why = match beyond {
                Some(jump) => format!("{} {} {:.1} deg ({:+.1} mm): beyond it, {}", jump.muscle, jump.coordinate, jump.angle_deg, jump.size_mm, jump.why),
                None => {
                    let edges: Vec<String> = island.iter().map(|e| format!("{} {:.1}", e.coordinate, e.angle_deg)).collect();
                    format!(
                        "{name}'s island between its jumps at {} deg: far torus, 85 mm longer; the fit follows the branch that covers the rest of its box",
                        edges.join(", ")
                    )
                }
            };
            excepted.entry(why).or_default().push(format!("{at} (whole row: {detail})"));
            if length_error <= BRANCH_JUMP_M {
                needless.push(format!("{at}: on the fit's branch ({detail})"));
            }
            continue;
        }
        if length_error > tolerance.length {
            failures.push(format!("{at}: length error {:.4} mm > {:.4} mm", length_error * 1e3, tolerance.length * 1e3));
        }
        let entry = [by_sweep.entry(sweep.to_string()).or_default(), by_class.entry(class_name).or_default()];
        if let Some(jump) = transition {
            let why = format!("{} {} {:.1} deg ({:+.1} mm): in its transition, {}", jump.muscle, jump.coordinate, jump.angle_deg, jump.size_mm, jump.why);
            excepted.entry(why).or_default().push(format!("{at} (moment arm: {detail})"));
            if arm_error <= tolerance.moment_arm {
                needless.push(format!("{at}: moment arm within its class ({detail})"));
            }
            for e in entry {
                e.0.push(length_error);
            }
            continue;
        }
        if arm_error > tolerance.moment_arm {
            failures.push(format!("{at}: moment-arm error {:.4} mm > {:.4} mm", arm_error * 1e3, tolerance.moment_arm * 1e3));
        }
        for e in entry {
            e.0.push(length_error);
            e.1.push(arm_error);
        }
    }
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt() * 1e3;
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(*x)) * 1e3;
    println!("| fitted paths against OpenSim | rows | length RMS (mm) | length max (mm) | moment arm RMS (mm) | moment arm max (mm) |");
    println!("|---|---|---|---|---|---|");
    for (name, (lengths, arms)) in by_sweep.iter().map(|(k, v)| (k.as_str(), v)).chain(by_class.iter().map(|(k, v)| (*k, v))) {
        println!("| {name} | {} | {:.3} | {:.3} | {:.3} | {:.3} |", lengths.len(), rms(lengths), max(lengths), rms(arms), max(arms));
    }
    let shoulder_names: Vec<&str> = (0..paths.names().len()).filter(|&m| shoulder(m)).map(|m| paths.names()[m].as_str()).collect();
    println!("{} crossing the shoulder: {}", shoulder_names.len(), shoulder_names.join(", "));
    println!("{} forearm muscles not smooth: {}", ROUGH_FOREARM.len(), ROUGH_FOREARM.join(", "));
    println!("jumps met, found again on the sweeps' poses:");
    for &(m, c, a, size) in &found {
        println!("  {} at {c} {a:.1} deg: {:+.3} mm", paths.names()[m], size * 1e3);
    }
    let total: usize = excepted.values().map(Vec::len).sum();
    println!("{total} rows excepted, by jump:");
    for (why, rows) in &excepted {
        println!("  {why}: {} rows\n    {}", rows.len(), rows.join("\n    "));
    }
    assert_eq!(by_sweep.values().map(|v| v.0.len()).sum::<usize>() + excepted.values().flatten().filter(|r| r.contains("whole row")).count(), 1400);
    assert!(shoulder_names.len() == 18 && paths.names().len() == 50, "the classes' names in the table");
    assert!(needless.is_empty(), "excepted but not off (remove the exception): {}", needless.join("; "));
    assert!(failures.is_empty(), "{} values out of tolerance:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn fitted_moment_arms_are_the_fitted_lengths_derivatives() {
    // r = −∂L/∂q of the polynomial itself: central differences (h = 1e-6 rad, error ~h² L''' ≈
    // 1e-12 m, rounding ~1e-16/1e-6 = 1e-10 m) agree to 1e-8 m, inside the box and beyond it.
    let fast = FittedPaths::new(&PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap()).unwrap();
    let (mut state, mut up, mut down) = (fast.new_state(), fast.new_state(), fast.new_state());
    let n = 7;
    for q in [[1.2, 0.9, 0.4, 1.2, 0.5, 0.1, -0.3], [0.3, 1.4, -0.6, 2.0, -1.0, -0.1, 0.6], [-1.7, -0.05, 2.2, 2.4, 1.6, 0.5, -1.3]] {
        fast.evaluate(&q, &mut state);
        for j in 0..n {
            let h = 1e-6;
            let (mut a, mut b) = (q, q);
            a[j] += h;
            b[j] -= h;
            fast.evaluate(&a, &mut up);
            fast.evaluate(&b, &mut down);
            for m in 0..fast.muscle_count() {
                let numeric = -(up.lengths[m] - down.lengths[m]) / (2.0 * h);
                let analytic = state.moment_arms[m * n + j];
                assert!((numeric - analytic).abs() < 1e-8, "muscle {m} coordinate {j} at {q:?}: {analytic} vs {numeric}");
            }
        }
    }
}

#[test]
fn fitted_paths_are_continuous_where_opensim_jumps() {
    // The continuity sweep: every free coordinate across its range in 0.1° steps, the
    // others at their defaults. OpenSim's wrapping (the exact evaluator) jumps by more than
    // 0.5 mm at 55 steps, each listed and checked in `tests/path_continuity.rs`; the fitted
    // paths may not jump anywhere (their largest step is the slope times 0.1°: under 0.5 mm for
    // moment arms under 0.29 m).
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let fast = FittedPaths::new(&PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap()).unwrap();
    let free = paths.skeleton().free_coordinates().to_vec();
    let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
    let defaults: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let (mut state, mut previous) = (fast.new_state(), fast.new_state());
    let mut fitted_jumps = Vec::new();
    coordinate_sweeps(&ranges, &defaults, 0.1, |j, k, q| {
        fast.evaluate(q, &mut state);
        for m in 0..paths.names().len() {
            if k > 0 && (state.lengths[m] - previous.lengths[m]).abs() > 5e-4 {
                fitted_jumps.push(format!("{} at {} {:.1} deg", paths.names()[m], model.coordinates[free[j]].name, q[j].to_degrees()));
            }
        }
        std::mem::swap(&mut state, &mut previous);
    });
    assert!(fitted_jumps.is_empty(), "fitted paths jump by over 0.5 mm at: {}", fitted_jumps.join("; "));
}
