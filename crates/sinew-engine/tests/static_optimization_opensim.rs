//! sinew's static optimisation against OpenSim 4.6's `StaticOptimization` at the same poses of
//! three motions: on MoBL-ARMS, the validation scenario's keyframes without the barbell and
//! Arm26's reach renamed onto MoBL-ARMS; on Arm26 itself, that reach
//! (`tests/data/reference/static_optimization.json`, written by
//! `tools/reference/opensim_static_optimization.py`; `docs/static_optimization_vs_opensim.md`
//! discusses the figures).
//!
//! Both sides solve the same criterion, `min Σ aᵢ² + Σ (r_j/ρ)²` with ρ = 0.1 N m, activations in
//! [0.01, 1], at OpenSim's own kinematics (q, q̇ as given to it, q̈ from its GCV splines). They
//! differ in the muscle law, and this test takes the difference apart:
//!
//! - `opensim_forces`: OpenSim's force per unit activation (`active_force`, recorded) on sinew's
//!   moment arms, OpenSim's generalized forces, sinew's optimiser: what is left is the moment
//!   arms (sinew's exact wrapping against OpenSim's) and the two optimisers' tolerances;
//! - `fibre_lengths`: sinew's muscle law (MuJoCo's curves) at OpenSim's rigid-tendon fibre
//!   length (`LengthCalibration::FibreLength`);
//! - `fibre_vmax`: the same with OpenSim's maximum contraction velocity (10 optimal lengths per
//!   second) instead of MuJoCo's 1.5;
//! - `sinew`: sinew as it runs (MuJoCo's length calibration), passive forces left out as OpenSim
//!   leaves them out;
//! - `sinew_passive`: the same with the passive forces counted (what computed muscle control
//!   solves);
//! - `sinew_own_id`: as `sinew`, with sinew's own inverse dynamics instead of OpenSim's.

use nalgebra::DMatrix;
use serde_json::Value;
use sinew_control::{SoProblem, SoSolution, StaticOptimization};
use sinew_engine::{LengthCalibration, MuscleCalibration, PathModel, PathRefresh, Simulation, SimulationOptions, StaticOptimizationSettings};
use sinew_model::embedded;
use sinew_path::PathSet;

/// The reserve scale and activation bounds of the OpenSim run (its `settings`).
const RHO: f64 = 0.1;
const BOUNDS: [f64; 2] = [0.01, 1.0];

/// One recorded frame of OpenSim's run.
struct Frame {
    time: f64,
    q: Vec<f64>,
    qdot: Vec<f64>,
    qddot: Vec<f64>,
    tau: Vec<f64>,
    reserves: Vec<f64>,
    activations: Vec<f64>,
    active_force: Vec<f64>,
    passive_force: Vec<f64>,
    fiber_length: Vec<f64>,
}

/// One motion of the reference: its name, the embedded model it is on, that model's free
/// coordinates and muscles (model order), and the frames.
struct Motion {
    name: String,
    model: String,
    coordinates: Vec<String>,
    muscles: Vec<String>,
    frames: Vec<Frame>,
}

fn numbers(value: &Value, key: &str) -> Vec<f64> {
    value[key].as_array().unwrap_or_else(|| panic!("`{key}` is an array")).iter().map(|x| x.as_f64().expect("a number")).collect()
}

fn reference() -> Vec<Motion> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/reference/static_optimization.json");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("the reference table")).expect("parses");
    assert_eq!(doc["settings"]["reserve_optimal_force_N_m"].as_f64(), Some(RHO));
    assert_eq!(numbers(&doc["settings"], "muscle_control_bounds"), BOUNDS);
    let names = |value: &Value| value.as_array().unwrap().iter().map(|c| c.as_str().unwrap().to_string()).collect();
    doc["motions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| Motion {
            name: m["name"].as_str().unwrap().to_string(),
            model: m["model"].as_str().unwrap().to_string(),
            coordinates: names(&m["free_coordinates"]),
            muscles: names(&m["muscles"]),
            frames: m["frames"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| Frame {
                    time: f["time"].as_f64().unwrap(),
                    q: numbers(f, "q"),
                    qdot: numbers(f, "qdot"),
                    qddot: numbers(f, "qddot"),
                    tau: numbers(f, "tau"),
                    reserves: numbers(f, "reserves"),
                    activations: numbers(f, "activations"),
                    active_force: numbers(f, "active_force"),
                    passive_force: numbers(f, "passive_force"),
                    fiber_length: numbers(f, "fiber_length"),
                })
                .collect(),
        })
        .collect()
}

/// A simulation of the embedded model `name` with exact paths at every evaluation (OpenSim's
/// wrapping, not the fit) and the given length calibration; with `opensim_vmax`, each muscle's
/// maximum shortening velocity is OpenSim's `max_contraction_velocity` instead of MuJoCo's 1.5.
fn simulation(name: &str, lengths: LengthCalibration, opensim_vmax: bool) -> Simulation {
    let model = embedded::model(name).expect("an embedded model");
    let paths = PathSet::new(&model).expect("paths compile");
    let mut calibration = MuscleCalibration::derive(&model, &paths, lengths).expect("calibrates");
    if opensim_vmax {
        for (p, muscle) in calibration.parameters.iter_mut().zip(&model.muscles) {
            p.vmax = muscle.max_contraction_velocity;
        }
    }
    let options = SimulationOptions { path_model: PathModel::Exact, path_refresh: PathRefresh::EXACT, ..SimulationOptions::default() };
    Simulation::with_calibration(&model, paths, calibration, options).expect("builds")
}

/// sinew's optimiser on OpenSim's forces per unit activation at the simulation's moment arms.
fn with_opensim_forces(sim: &Simulation, frame: &Frame) -> SoSolution {
    let (n, m) = (frame.q.len(), frame.active_force.len());
    let arms = DMatrix::from_fn(n, m, |j, i| sim.moment_arms(i)[j] * frame.active_force[i]);
    let (lower, upper, weights, scale) = (vec![BOUNDS[0]; m], vec![BOUNDS[1]; m], vec![1.0; m], vec![RHO; n]);
    let problem = SoProblem { arms: &arms, target: &frame.tau, lower: &lower, upper: &upper, weights: &weights, residual_scale: &scale };
    let mut solution = SoSolution::default();
    StaticOptimization::new(m, n).solve(&problem, &mut solution).expect("solves");
    solution
}

/// The variants compared with OpenSim's activations, in the order of the table's columns.
const VARIANTS: [&str; 6] = ["opensim_forces", "fibre_lengths", "fibre_vmax", "sinew", "sinew_passive", "sinew_own_id"];

/// The simulations behind the variants: sinew at OpenSim's fibre lengths, the same with
/// OpenSim's vmax, and sinew as it runs.
struct Sims {
    fibre: Simulation,
    fibre_vmax: Simulation,
    sinew: Simulation,
}

/// Per motion, per variant, per frame: activations and reserves. Also per frame: the
/// differences of sinew's inverse dynamics from OpenSim's, each muscle's force per unit
/// activation over its peak isometric force in the three simulations (`fibre`, `fibre_vmax`,
/// `sinew`) and its normalised length in sinew as it runs.
struct Results {
    solutions: Vec<Vec<SoSolution>>,
    id_difference: Vec<Vec<f64>>,
    relative_force: Vec<[Vec<f64>; 3]>,
    sinew_length: Vec<Vec<f64>>,
    /// Per frame and free coordinate: the generalized force of OpenSim's rigid-tendon passive
    /// fibre forces on sinew's moment arms (which OpenSim's SO leaves out), and of sinew's own.
    passive_torques: Vec<[Vec<f64>; 2]>,
}

fn solve(motion: &Motion, sims: &mut Sims) -> Results {
    let without = StaticOptimizationSettings { activation_bounds: BOUNDS, residual_scale: RHO, passive: false };
    let with = StaticOptimizationSettings { passive: true, ..without };
    let mut results = Results {
        solutions: vec![Vec::new(); VARIANTS.len()],
        id_difference: Vec::new(),
        relative_force: Vec::new(),
        sinew_length: Vec::new(),
        passive_torques: Vec::new(),
    };
    for frame in &motion.frames {
        let Sims { fibre, fibre_vmax, sinew } = sims;
        for sim in [&mut *fibre, &mut *fibre_vmax, &mut *sinew] {
            sim.set_state(&frame.q, &frame.qdot).unwrap();
        }
        let mut own = sinew.inverse_dynamics(&frame.qddot);
        let mut limits = vec![0.0; own.len()];
        sinew.add_limit_torques(&mut limits);
        for (t, l) in own.iter_mut().zip(&limits) {
            *t -= l;
        }
        results.id_difference.push(own.iter().zip(&frame.tau).map(|(a, b)| a - b).collect());
        results.solutions[0].push(with_opensim_forces(sinew, frame));
        results.solutions[1].push(fibre.static_optimization(&frame.tau, &without).unwrap());
        results.solutions[2].push(fibre_vmax.static_optimization(&frame.tau, &without).unwrap());
        results.solutions[3].push(sinew.static_optimization(&frame.tau, &without).unwrap());
        results.solutions[4].push(sinew.static_optimization(&frame.tau, &with).unwrap());
        results.solutions[5].push(sinew.static_optimization(&own, &without).unwrap());
        let m = frame.activations.len();
        let relative = |sim: &Simulation| (0..m).map(|i| sim.force_components(i).0 / sim.calibration().parameters[i].peak_force()).collect();
        results.relative_force.push([relative(fibre), relative(fibre_vmax), relative(sinew)]);
        let p = &sinew.calibration().parameters;
        results.sinew_length.push((0..m).map(|i| p[i].normalised_length(sinew.muscle_lengths()[i])).collect());
        let opensim_passive = (0..frame.q.len()).map(|j| (0..m).map(|i| sinew.moment_arms(i)[j] * frame.passive_force[i]).sum()).collect();
        results.passive_torques.push([opensim_passive, sinew.muscle_torque_map().passive]);
    }
    results
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), x| (s + x * x, c + 1));
    (sum / count.max(1) as f64).sqrt()
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
    sum / count.max(1) as f64
}

/// Per muscle, the RMS over frames of variant `v`'s activation minus OpenSim's.
fn muscle_rms(motion: &Motion, results: &Results, v: usize, i: usize) -> f64 {
    rms(motion.frames.iter().zip(&results.solutions[v]).map(|(f, s)| s.activations[i] - f.activations[i]))
}

fn print_table(motion: &Motion, results: &Results, peak: &[f64]) {
    println!(
        "\n{} ({} frames): per muscle, OpenSim's mean activation, each variant's mean and RMS difference from OpenSim's;",
        motion.name,
        motion.frames.len()
    );
    println!("force per unit activation, sinew over OpenSim (mean ratio), and normalised lengths (OpenSim fibre, sinew MuJoCo)");
    print!("{:>9} {:>6}", "muscle", "osim");
    for v in VARIANTS {
        print!(" {:>15}", v);
    }
    println!(" {:>6} {:>6} {:>6}", "F_s/F_o", "l_osim", "L_sin");
    for (i, name) in motion.muscles.iter().enumerate() {
        let opensim = mean(motion.frames.iter().map(|f| f.activations[i]));
        print!("{name:>9} {opensim:6.3}");
        for v in 0..VARIANTS.len() {
            let value = mean(results.solutions[v].iter().map(|s| s.activations[i]));
            print!(" {value:6.3} ({:6.3})", muscle_rms(motion, results, v, i));
        }
        // The ratio is meaningless where OpenSim's muscle makes (almost) no active force.
        let ratio = mean(motion.frames.iter().zip(&results.relative_force).map(|(f, s)| s[2][i] * peak[i] / f.active_force[i].max(1e-9)));
        let ratio = if motion.frames.iter().any(|f| f.active_force[i] < 1.0) { "    --".to_string() } else { format!("{ratio:6.2}") };
        let l_osim = mean(motion.frames.iter().map(|f| f.fiber_length[i]));
        let l_sinew = mean(results.sinew_length.iter().map(|s| s[i]));
        println!(" {ratio} {l_osim:6.3} {l_sinew:6.3}");
    }
    print!("{:>9} {:6.3}", "sum", mean(motion.frames.iter().map(|f| f.activations.iter().sum::<f64>())));
    for v in 0..VARIANTS.len() {
        print!(" {:6.3}         ", mean(results.solutions[v].iter().map(|s| s.activations.iter().sum::<f64>())));
    }
    println!();
    let worst_reserve = |v: usize| results.solutions[v].iter().flat_map(|s| s.residuals.iter()).fold(0.0f64, |m, r| m.max(r.abs()));
    let opensim_reserve = motion.frames.iter().flat_map(|f| f.reserves.iter()).fold(0.0f64, |m, r| m.max(r.abs()));
    print!("{:>9} {opensim_reserve:6.4}", "|r|max");
    for v in 0..VARIANTS.len() {
        print!(" {:6.4}         ", worst_reserve(v));
    }
    println!(" (N m)");
}

/// The force per unit activation over the peak isometric force, weighted by OpenSim's muscle
/// forces (the muscles that carry the load count): OpenSim's (FL·FV·cos α at its fibre
/// length), and sinew's at OpenSim's fibre lengths, the same with OpenSim's vmax, and as it
/// runs (MuJoCo's FL·FV at MuJoCo's normalised length).
fn force_factors(motion: &Motion, results: &Results, peak: &[f64]) -> [f64; 4] {
    let mut sums = [0.0; 5];
    for (frame, relative) in motion.frames.iter().zip(&results.relative_force) {
        for i in 0..peak.len() {
            let weight = frame.activations[i] * frame.active_force[i];
            sums[0] += weight * frame.active_force[i] / peak[i];
            for k in 0..3 {
                sums[k + 1] += weight * relative[k][i];
            }
            sums[4] += weight;
        }
    }
    [sums[0] / sums[4], sums[1] / sums[4], sums[2] / sums[4], sums[3] / sums[4]]
}

fn print_force_factors(factors: [f64; 4]) {
    println!(
        "force per unit activation over F0, weighted by OpenSim's muscle forces: OpenSim {:.3}, sinew at OpenSim's fibre lengths {:.3}, with OpenSim's vmax {:.3}, sinew as it runs {:.3}",
        factors[0], factors[1], factors[2], factors[3]
    );
}

/// Every motion's reference frames with every variant solved, each muscle's peak isometric
/// force in sinew, and the tables printed (each test computes its own: a few seconds).
fn compare() -> Vec<(Motion, Vec<f64>, Results)> {
    reference()
        .into_iter()
        .map(|motion| {
            let name = motion.model.as_str();
            let mut sims = Sims {
                fibre: simulation(name, LengthCalibration::FibreLength, false),
                fibre_vmax: simulation(name, LengthCalibration::FibreLength, true),
                sinew: simulation(name, LengthCalibration::default(), false),
            };
            assert_eq!(sims.sinew.coordinate_names(), &motion.coordinates[..]);
            assert_eq!(sims.sinew.muscle_names(), &motion.muscles[..]);
            let peak: Vec<f64> = sims.sinew.calibration().parameters.iter().map(|p| p.peak_force()).collect();
            print_length_spread(name, &sims.sinew);
            let results = solve(&motion, &mut sims);
            print_table(&motion, &results, &peak);
            print_force_factors(force_factors(&motion, &results, &peak));
            (motion, peak, results)
        })
        .collect()
}

/// MuJoCo's calibration spreads each muscle's length range over 0.3 of normalised length, so
/// its L0 is not OpenSim's optimal fibre length (this scales the speeds the force-velocity
/// curve sees, and a corrupted range flattens the muscle's force-length dependence).
fn print_length_spread(name: &str, sim: &Simulation) {
    let model = embedded::model(name).expect("an embedded model");
    let mut spread: Vec<(f64, &str)> =
        sim.calibration().parameters.iter().zip(&model.muscles).map(|(p, m)| (p.optimal_length() / m.optimal_fiber_length, m.name.as_str())).collect();
    spread.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (least, median, most) = (spread[0], spread[spread.len() / 2], &spread[spread.len().saturating_sub(3)..]);
    println!("{name}: sinew's L0 over OpenSim's optimal fibre length: least {:.2} ({}), median {:.2}, most {most:.2?}", least.0, least.1, median.0);
}

/// The largest magnitude over frames of variant `v`'s reserves (N m) and the time it happens.
fn worst_reserve(motion: &Motion, results: &Results, v: usize) -> (f64, f64) {
    let mut worst = (0.0, 0.0);
    for (frame, solution) in motion.frames.iter().zip(&results.solutions[v]) {
        for r in &solution.residuals {
            if r.abs() > worst.0 {
                worst = (r.abs(), frame.time);
            }
        }
    }
    worst
}

/// Sum over muscles of the activation above OpenSim's floor of 0.01, averaged over frames.
fn effort_above_floor(activations: impl Iterator<Item = f64>, frames: usize) -> f64 {
    activations.map(|a| a - BOUNDS[0]).sum::<f64>() / frames as f64
}

#[test]
fn inverse_dynamics_equals_opensims_at_the_motions_poses() {
    for (motion, _, results) in &compare() {
        for (j, name) in motion.coordinates.iter().enumerate() {
            let differences = results.id_difference.iter().map(|d| d[j]);
            let (largest, at) =
                results.id_difference.iter().zip(&motion.frames).map(|(d, f)| (d[j].abs(), f.time)).fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
            println!("{}: inverse dynamics, {name}: sinew − OpenSim RMS {:.2e} N m, largest {largest:.2e} at {at} s", motion.name, rms(differences));
            // The rigid-body dynamics agree to 1e-12 (dynamics_opensim.rs) and the limit forces
            // to 1e-9 (limit_forces_opensim.rs); what is left is the table's 7 significant
            // digits: q̈ rounded by 5e-8 relative on up to 3 kg m² of (phantom) inertia at a few
            // rad/s², τ by 5e-8 of 10 N m, q and q̇ likewise — about 1e-6 N m. 1e-5 N m is ten
            // times that.
            assert!(largest < 1e-5, "{}: {name} differs by {largest:.2e} N m at {at} s", motion.name);
        }
    }
}

#[test]
fn with_opensims_muscle_forces_sinews_optimiser_finds_opensims_activations() {
    for (motion, _, results) in &compare() {
        // Only the moment arms differ: sinew's exact wrapping is within 1 mm of OpenSim's −dL/dq
        // (moment_arms.rs) on arms of 1-5 cm, so up to ~10% of a muscle's own torque per unit
        // activation, and a muscle's activation is proportional to it (aᵢ = Fᵢ rᵢ·y at the
        // optimum): 10% of MoBL-ARMS's largest mean activations here (0.13) is 0.013 over a
        // motion. Arm26's paths (a few points, four wrap objects) come out the same to the
        // printed digits, so its harder-working muscles need no more. IPOPT's tolerance (1e-8,
        // constraints met within 2.5e-4 rad/s²) adds nothing visible.
        for (i, name) in motion.muscles.iter().enumerate() {
            let difference = muscle_rms(motion, results, 0, i);
            assert!(difference < 0.013, "{}: {name} differs from OpenSim's by {difference:.4} RMS", motion.name);
        }
        // The same criterion, the same torques: the effort is OpenSim's within the moment arms'
        // 10% (the floor of 0.01 left out).
        let n = motion.frames.len();
        let opensim = effort_above_floor(motion.frames.iter().flat_map(|f| f.activations.iter().copied()), n);
        let sinew = effort_above_floor(results.solutions[0].iter().flat_map(|s| s.activations.iter().copied()), n);
        println!("{}: effort above the floor, OpenSim {opensim:.4}, sinew on OpenSim's forces {sinew:.4}", motion.name);
        assert!((sinew / opensim - 1.0).abs() < 0.1, "{}: effort {sinew:.4} against OpenSim's {opensim:.4}", motion.name);
        // The reserves are OpenSim's: within 0.01 N m plus the moment arms' 10% (OpenSim's own
        // are below 0.005 N m on MoBL-ARMS; 1.08 N m on Arm26's shoulder at 4.5 s, where
        // BIClong, its only shoulder flexor, is at full activation).
        for (frame, solution) in motion.frames.iter().zip(&results.solutions[0]) {
            for (r, o) in solution.residuals.iter().zip(&frame.reserves) {
                assert!((r - o).abs() < 0.01 + 0.1 * o.abs(), "{} at {} s: reserve {r:.4} N m, OpenSim's {o:.4}", motion.name, frame.time);
            }
        }
    }
}

#[test]
fn sinews_muscle_law_changes_the_activations_as_its_forces_explain() {
    for (motion, peak, results) in &compare() {
        let n = motion.frames.len();
        // Where OpenSim's muscles make the whole motion (its reserves below 0.01 N m at every
        // frame: both MoBL-ARMS motions), sinew's do too. Where OpenSim's saturate (Arm26's
        // BIClong, its only shoulder flexor, at a = 1 around 4.5 s), sinew's reserves may exceed
        // OpenSim's by what a weaker muscle at full activation leaves: BIClong's force per unit
        // activation is 0.90 of OpenSim's on average, and less while it shortens or lengthens
        // fast (MuJoCo's force-velocity curve: (1 + v)² shortening, at most 1.2 lengthening;
        // Thelen's is flatter and rises to 1.8) — within 20% of τ.
        let saturated = motion.frames.iter().any(|f| f.reserves.iter().any(|r| r.abs() >= 0.01));
        for (frame, solution) in motion.frames.iter().zip(&results.solutions[3]) {
            if solution.residuals.iter().chain(&frame.reserves).any(|r| r.abs() > 0.01) {
                println!("{} at {} s: reserves OpenSim {:.3?}, sinew {:.3?}, τ {:.3?}", motion.name, frame.time, frame.reserves, solution.residuals, frame.tau);
            }
            for ((r, o), tau) in solution.residuals.iter().zip(&frame.reserves).zip(&frame.tau) {
                let bound = if saturated { 0.01 + o.abs() + 0.2 * tau.abs() } else { 0.01 };
                assert!(r.abs() < bound, "{} at {} s: reserve {r:.4} N m (OpenSim's {o:.4}, τ {tau:.3})", motion.name, frame.time);
            }
        }
        // If every loaded muscle's force per unit activation changed by one factor k, the
        // optimum's activations would scale by exactly 1/k (the torque is linear in F·a, the
        // cost quadratic; the reserves are negligible, except at Arm26's few saturated
        // frames). sinew's muscles, weighted by the force OpenSim's carry, have k =
        // F_sinew/F_opensim of 0.92 in both MoBL-ARMS motions and 0.89 in Arm26's: MuJoCo's
        // calibration keeps every muscle between 0.75 and 1.05 normalised lengths, on the
        // ascending limb of its curve (0.5 to 1 of F0), where OpenSim's fibres spread around
        // their optimum (neither side has the pennation cosine: OpenSim's SO uses the fibre's
        // force, opensim-core issue 4390). So the effort above the floor should be 1/k times
        // OpenSim's; the per-muscle ratios spread over 0.5-2.6, which moves load between
        // muscles, so within 10% of that.
        let factors = force_factors(motion, results, peak);
        let k = factors[3] / factors[0];
        let opensim = effort_above_floor(motion.frames.iter().flat_map(|f| f.activations.iter().copied()), n);
        let sinew = effort_above_floor(results.solutions[3].iter().flat_map(|s| s.activations.iter().copied()), n);
        println!("{}: effort above the floor, sinew {sinew:.4} over OpenSim's {opensim:.4} = {:.3}; 1/k = {:.3}", motion.name, sinew / opensim, 1.0 / k);
        assert!((sinew / opensim * k - 1.0).abs() < 0.1, "{}: effort ratio {:.3}, 1/k {:.3}", motion.name, sinew / opensim, 1.0 / k);
        // Per muscle: a muscle's activation is proportional to its own force per unit
        // activation at the same multipliers (aᵢ = Fᵢ rᵢ·y), and the two laws' forces differ by
        // factors of 0.5-2.6 among MoBL-ARMS's muscles that carry load, whose mean activations
        // are up to 0.13: a factor of 1.5 on a 0.1 activation is 0.05. Arm26's few muscles work
        // harder (0.35-0.54 on average) and are 10-16% weaker in sinew, which alone raises their
        // activations by about 1/k − 1 ≈ 12%, and the load moves between them as their ratios
        // differ: 25% of the muscle's RMS activation where that is the larger bound.
        //
        // Excepted by name: LAT2, whose force per unit activation is 1.69 times OpenSim's (OpenSim's
        // fibre works far from its optimum, where MuJoCo's calibration keeps sinew's near it), more than the
        // 1.5 that bound assumes, and on a muscle OpenSim activates up to 0.39. Its moment arms
        // are OpenSim's since the exact paths apply OpenSim's same-body rule (with OpenSim's
        // forces on them it comes out at OpenSim's activation to 0.000, the test above), so its
        // 0.052 is the muscle law's: held instead to what its own factor predicts,
        // RMS((f − 1)·a) (0.034), plus the load the other muscles' factors move onto it, the
        // common 0.05.
        for (i, name) in motion.muscles.iter().enumerate() {
            let difference = muscle_rms(motion, results, 3, i);
            let opensim = rms(motion.frames.iter().map(|f| f.activations[i]));
            let bound = if name == "LAT2" {
                let own = rms(motion.frames.iter().zip(&results.relative_force).map(|(f, relative)| {
                    let factor = relative[2][i] / (f.active_force[i] / peak[i]).max(1e-9);
                    (factor - 1.0) * f.activations[i]
                }));
                println!("{}: LAT2 differs by {difference:.4} RMS; its own force factor predicts {own:.4}", motion.name);
                own + 0.05
            } else {
                0.05f64.max(0.25 * opensim)
            };
            assert!(difference < bound, "{}: {name} differs from OpenSim's by {difference:.4} RMS (bound {bound:.3})", motion.name);
        }
        // What OpenSim's SO leaves out: its rigid-tendon passive fibre forces (EDCM's fibre at
        // 2.2 optimal lengths pulls hundreds of newtons); sinew's passive forces are small at
        // MuJoCo's lengths, so counting them (computed muscle control does) changes little.
        for (j, [opensim_passive, sinew_passive]) in
            (0..motion.frames[0].q.len()).map(|j| (j, [0, 1].map(|k| results.passive_torques.iter().fold(0.0f64, |m, p| m.max(p[k][j].abs())))))
        {
            println!(
                "{}: coordinate {j}: largest passive generalized force, OpenSim's (left out) {opensim_passive:.3} N m, sinew's {sinew_passive:.3} N m",
                motion.name
            );
        }
        let passive_effect = (0..motion.muscles.len())
            .map(|i| rms(results.solutions[3].iter().zip(&results.solutions[4]).map(|(a, b)| a.activations[i] - b.activations[i])))
            .fold(0.0f64, f64::max);
        println!("{}: counting sinew's passive forces moves a muscle's activation by {passive_effect:.4} RMS at most", motion.name);
        let (fibre_reserve, fibre_at) = worst_reserve(motion, results, 1);
        println!("{}: sinew's curves at OpenSim's fibre lengths need reserves up to {fibre_reserve:.3} N m (at {fibre_at} s)", motion.name);
    }
}
