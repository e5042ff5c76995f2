//! MyoArm (MyoSuite, `tests/data/myoarm_r/`), MyoSuite's elbow (`tests/data/myoelbow/`) and
//! MyoConverter's arm26 (`tests/data/arm26/`) imported by sinew against MuJoCo 4.0 at the 200
//! seeded poses of `tools/reference/mujoco_myoarm.py` (`tests/data/mujoco_<model>.json`):
//! every tendon length and every entry of `ten_J` within 1e-9 m (m per rad), and the
//! joint-space mass matrix (`mj_fullM`) within 1e-9 of its largest entry.
//!
//! MuJoCo keeps its equality-coupled joints as degrees of freedom (the constraint holds them),
//! so `ten_J` and `qM` are in all 38 joints: the skeleton is evaluated here with its couplings
//! removed (every coordinate free), at the poses where the couplings hold. MuJoCo's `qM`
//! includes each joint's armature on its diagonal; sinew's rigid-body mass matrix does not,
//! so the test adds it. Entries the reference leaves out (below 1e-12 at every pose) are zero
//! there and are checked against zero.

use serde::Deserialize;
use sinew_dynamics::RigidBodies;
use sinew_mjcf::{MjcfModel, TendonPaths};
use sinew_model::Skeleton;
use std::sync::OnceLock;

#[derive(Deserialize)]
struct Reference {
    mujoco_version: String,
    joints: Vec<String>,
    tendons: Vec<String>,
    moment_pattern: Vec<[usize; 2]>,
    mass_pattern: Vec<[usize; 2]>,
    poses: Vec<Pose>,
}

#[derive(Deserialize)]
struct Pose {
    qpos: Vec<f64>,
    ten_length: Vec<f64>,
    ten_moment: Vec<f64>,
    mass_matrix: Vec<f64>,
}

/// The tolerance of the issue: 1e-9 m for lengths and moments, 1e-9 of the largest entry for
/// the mass matrix. The reference is printed to 12 decimals (rounding 5e-13).
const TOLERANCE: f64 = 1e-9;

fn load(reference: &str, model: &str) -> (Reference, MjcfModel) {
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/");
    let text = std::fs::read_to_string(format!("{data}{reference}")).expect("the committed reference");
    let reference = serde_json::from_str(&text).expect("the reference parses");
    (reference, sinew_mjcf::import_file(format!("{data}{model}")).expect("the model imports"))
}

fn myoarm() -> &'static (Reference, MjcfModel) {
    static MYOARM: OnceLock<(Reference, MjcfModel)> = OnceLock::new();
    MYOARM.get_or_init(|| load("mujoco_myoarm.json", "myoarm_r/myoarm_r.xml"))
}

fn myoelbow() -> &'static (Reference, MjcfModel) {
    static MYOELBOW: OnceLock<(Reference, MjcfModel)> = OnceLock::new();
    MYOELBOW.get_or_init(|| load("mujoco_myoelbow.json", "myoelbow/myoelbow_1dof6muscles.xml"))
}

fn arm26() -> &'static (Reference, MjcfModel) {
    static ARM26: OnceLock<(Reference, MjcfModel)> = OnceLock::new();
    ARM26.get_or_init(|| load("mujoco_arm26.json", "arm26/arm26_cvt3_mujoco4.xml"))
}

/// The skeleton with every coordinate free (MuJoCo's degrees of freedom).
fn all_joints_free(model: &MjcfModel) -> sinew_model::Model {
    let mut free = model.model.clone();
    free.couplings.clear();
    free
}

/// A dense matrix from the reference's pattern (lower triangle mirrored when `symmetric`).
fn dense(pattern: &[[usize; 2]], values: &[f64], rows: usize, columns: usize, symmetric: bool) -> nalgebra::DMatrix<f64> {
    let mut m = nalgebra::DMatrix::zeros(rows, columns);
    for (&[i, j], &v) in pattern.iter().zip(values) {
        m[(i, j)] = v;
        if symmetric {
            m[(j, i)] = v;
        }
    }
    m
}

#[test]
fn myoarm_imports_with_mujocos_joints_tendons_and_couplings() {
    let (reference, model) = myoarm();
    assert_eq!(reference.mujoco_version, "4.0.0");
    let coordinates: Vec<&str> = model.model.coordinates.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(coordinates, reference.joints);
    let tendons: Vec<&str> = model.tendons.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(tendons, reference.tendons);
    assert_eq!(model.muscles.len(), 63);
    // The file's <equality> section: 11 joints set by polynomials of shoulder_elv_r and others.
    assert_eq!(model.model.couplings.len(), 11);
    // Bodies welded to the world are ground: the arm's 36 bodies from clavicle_r to the fingertips.
    assert_eq!(model.model.bodies.len(), 36);
}

/// Every tendon length and `ten_J` entry against the reference.
fn check_tendons(reference: &Reference, model: &MjcfModel) {
    let free = all_joints_free(model);
    let skeleton = Skeleton::new(&free).expect("the skeleton compiles");
    let paths = TendonPaths::new(model);
    let mut state = skeleton.new_state();
    let (nt, nv) = (reference.tendons.len(), reference.joints.len());
    let (mut worst_length, mut worst_moment) = ((0.0f64, 0, 0), (0.0f64, 0, 0, 0));
    for (p, pose) in reference.poses.iter().enumerate() {
        skeleton.update(&pose.qpos, &mut state);
        let tendons = paths.evaluate(&state);
        for t in 0..nt {
            let error = (tendons.lengths[t] - pose.ten_length[t]).abs();
            if error > worst_length.0 {
                worst_length = (error, p, t);
            }
        }
        let expected = dense(&reference.moment_pattern, &pose.ten_moment, nt, nv, false);
        for t in 0..nt {
            for j in 0..nv {
                let error = (tendons.row(t)[j] - expected[(t, j)]).abs();
                if error > worst_moment.0 {
                    worst_moment = (error, p, t, j);
                }
            }
        }
    }
    println!("worst tendon length error {:.3e} m (pose {}, {})", worst_length.0, worst_length.1, reference.tendons[worst_length.2]);
    println!(
        "worst tendon moment error {:.3e} m (pose {}, {} on {})",
        worst_moment.0, worst_moment.1, reference.tendons[worst_moment.2], reference.joints[worst_moment.3]
    );
    assert!(worst_length.0 < TOLERANCE, "length: {worst_length:?}");
    assert!(worst_moment.0 < TOLERANCE, "moment: {worst_moment:?}");
}

#[test]
fn myoarm_tendon_lengths_and_moments_equal_mujocos_at_200_poses() {
    let (reference, model) = myoarm();
    check_tendons(reference, model);
}

#[test]
fn arm26_tendon_lengths_and_moments_equal_mujocos_at_200_poses() {
    let (reference, model) = arm26();
    check_tendons(reference, model);
}

/// The mass matrix (armature added) against the reference.
fn check_mass_matrix(reference: &Reference, model: &MjcfModel) {
    let free = all_joints_free(model);
    let skeleton = Skeleton::new(&free).expect("the skeleton compiles");
    let bodies = RigidBodies::new(&free);
    let mut state = skeleton.new_state();
    let nv = reference.joints.len();
    let mut worst = (0.0f64, 0, 0, 0);
    for (p, pose) in reference.poses.iter().enumerate() {
        skeleton.update(&pose.qpos, &mut state);
        let mut mass = bodies.mass_matrix(&state);
        for (j, joint) in model.joints.iter().enumerate() {
            mass[(j, j)] += joint.armature;
        }
        let expected = dense(&reference.mass_pattern, &pose.mass_matrix, nv, nv, true);
        let scale = expected.abs().max();
        for i in 0..nv {
            for j in 0..nv {
                let error = (mass[(i, j)] - expected[(i, j)]).abs() / scale;
                if error > worst.0 {
                    worst = (error, p, i, j);
                }
            }
        }
    }
    println!("worst mass matrix error {:.3e} of the largest entry (pose {}, [{}, {}])", worst.0, worst.1, reference.joints[worst.2], reference.joints[worst.3]);
    assert!(worst.0 < TOLERANCE, "{worst:?}");
}

#[test]
fn myoarm_mass_matrix_equals_mujocos_at_200_poses() {
    let (reference, model) = myoarm();
    check_mass_matrix(reference, model);
}

#[test]
fn myoelbow_tendons_and_mass_matrix_equal_mujocos_at_200_poses() {
    let (reference, model) = myoelbow();
    check_tendons(reference, model);
    check_mass_matrix(reference, model);
}

#[test]
fn arm26_mass_matrix_equals_mujocos_at_200_poses() {
    let (reference, model) = arm26();
    check_mass_matrix(reference, model);
}

#[test]
fn myoarm_couplings_set_mujocos_coupled_joints_and_chain_its_moments() {
    // The script sets each coupled joint from MuJoCo's compiled `eq_data` polynomial; the
    // importer's couplings must give the same values from the 27 free joints alone. In the free
    // coordinates the engine works in, each tendon's Jacobian is MuJoCo's `ten_J` chained
    // through the couplings: dL/dq_f = Σ_j ten_J[j] · dq_j/dq_f.
    let (reference, model) = myoarm();
    let skeleton = Skeleton::new(&model.model).expect("the skeleton compiles");
    let paths = TendonPaths::new(model);
    let mut state = skeleton.new_state();
    let (nt, nv) = (reference.tendons.len(), reference.joints.len());
    let free = skeleton.free_coordinates().to_vec();
    assert_eq!(free.len(), 27);
    let (mut worst_q, mut worst_moment) = (0.0f64, 0.0f64);
    for pose in &reference.poses {
        let values: Vec<f64> = free.iter().map(|&i| pose.qpos[i]).collect();
        skeleton.update(&values, &mut state);
        for j in 0..nv {
            worst_q = worst_q.max((state.q[j] - pose.qpos[j]).abs());
        }
        let tendons = paths.evaluate(&state);
        let full = dense(&reference.moment_pattern, &pose.ten_moment, nt, nv, false);
        let mut chained = nalgebra::DMatrix::zeros(nt, free.len());
        for j in 0..nv {
            let (f, slope) = state.dependence[j].expect("every joint follows a free one");
            for t in 0..nt {
                chained[(t, f)] += full[(t, j)] * slope;
            }
        }
        worst_moment = worst_moment.max((tendons.jacobian() - chained).abs().max());
    }
    println!("coupled joints within {worst_q:.3e} rad of MuJoCo's; chained moments within {worst_moment:.3e} m");
    // 1e-12 rad: the polynomials evaluated in a different order, and the reference's 12 decimals.
    assert!(worst_q < 1e-12, "{worst_q:e}");
    assert!(worst_moment < TOLERANCE, "{worst_moment:e}");
}
