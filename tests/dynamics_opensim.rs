//! Rigid-body dynamics against OpenSim 4.6 (`tests/data/reference/mobl_arms_dynamics.json`): the
//! mass matrix in the 7 free coordinates (couplings included) and the gravity holding torques
//! `+dV/dq`, at all 28 poses, through the code path of `sinew dynamics`
//! (`RigidBodies::at_pose`).
//!
//! Tolerances are the issue's: every mass-matrix entry within 1e-3 of the matrix's largest
//! entry, every gravity torque within 1e-3 N m. sinew sums the same body energies in closed
//! form, so the differences seen are at rounding level.

mod common;

use sinew::dynamics::RigidBodies;
use sinew::model::{embedded, Skeleton};

#[test]
fn mass_matrix_and_gravity_torques_match_opensim() {
    let reference = common::reference_json("mobl_arms_dynamics.json");
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let free_names: Vec<&str> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.as_str()).collect();
    let reference_names: Vec<&str> = reference["free_coordinates"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(free_names, reference_names);
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let (mut worst_m, mut worst_g) = (0.0f64, 0.0f64);
    let poses = reference["poses"].as_array().unwrap();
    for pose in poses {
        let free: Vec<f64> = free_names.iter().map(|n| pose["coordinates_rad"][*n].as_f64().unwrap()).collect();
        skeleton.update(&free, &mut state);
        let ours = bodies.at_pose("reference", &state);
        let m_ref: Vec<Vec<f64>> = pose["mass_matrix"].as_array().unwrap().iter().map(common::floats).collect();
        let largest = m_ref.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(m_ref.len() == 7 && m_ref.iter().all(|row| row.len() == 7), "a 7x7 mass matrix");
        for (i, row) in m_ref.iter().enumerate() {
            for (j, &expected) in row.iter().enumerate() {
                let error = (ours.mass_matrix[i][j] - expected).abs() / largest;
                worst_m = worst_m.max(error);
                assert!(error < 1e-3, "{} {}: M[{i}][{j}] {} vs {expected}", pose["sweep"], pose["index"], ours.mass_matrix[i][j]);
            }
        }
        let g_ref = common::floats(&pose["gravity_torque"]);
        assert_eq!(g_ref.len(), 7, "7 gravity torques");
        for (j, &expected) in g_ref.iter().enumerate() {
            let error = (ours.gravity_torque[j] - expected).abs();
            worst_g = worst_g.max(error);
            assert!(error < 1e-3, "{} {}: gravity[{j}] {} vs {expected} N m", pose["sweep"], pose["index"], ours.gravity_torque[j]);
        }
    }
    assert_eq!(poses.len(), 28);
    println!("worst mass-matrix error {worst_m:.2e} of the largest entry; worst gravity torque error {worst_g:.2e} N m");
}

#[test]
fn phantom_bodies_carry_the_shoulder_inertia() {
    // Without the phantoms OpenSim's matrix loses 1-3 kg m² on elv_angle and shoulder_elv
    // (`mass_matrix_without_phantoms`); sinew dropping them must reproduce that too.
    let reference = common::reference_json("mobl_arms_dynamics.json");
    let mut model = embedded::default_model();
    let phantoms: Vec<&str> = reference["phantom_bodies"].as_array().unwrap().iter().map(|b| b["name"].as_str().unwrap()).collect();
    assert_eq!(phantoms.len(), 5);
    for body in model.bodies.iter_mut().filter(|b| phantoms.contains(&b.name.as_str())) {
        body.mass = 0.0;
        body.inertia = [0.0; 6];
    }
    let skeleton = Skeleton::new(&model).unwrap();
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let pose = &reference["poses"][5];
    let free: Vec<f64> = skeleton.free_coordinates().iter().map(|&i| pose["coordinates_rad"][&model.coordinates[i].name].as_f64().unwrap()).collect();
    skeleton.update(&free, &mut state);
    let m = bodies.mass_matrix(&state);
    let m_ref: Vec<Vec<f64>> = pose["mass_matrix_without_phantoms"].as_array().unwrap().iter().map(common::floats).collect();
    for i in 0..7 {
        for j in 0..7 {
            assert!((m[(i, j)] - m_ref[i][j]).abs() < 1e-9, "M[{i}][{j}] {} vs {}", m[(i, j)], m_ref[i][j]);
        }
    }
}
