//! `Lab`, the room stepped tick by tick with excitations from outside (what the Python door
//! environment drives): the door task's grasp forms at the start, pectoralis major alone slides
//! the door open, a reset starts over to the bit, and bad excitations are refused, not a panic.

use sinew_engine::{Simulation, SimulationOptions};
use sinew_lab::{load, Lab, LabError};
use sinew_model::embedded;
use std::path::Path;

fn door_task() -> (Lab, Vec<f64>, Vec<f64>) {
    let loaded = load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios/door_task.ron")).expect("door_task.ron loads");
    let model = embedded::default_model();
    let sim = Simulation::new(&model, SimulationOptions { dt: loaded.scenario.dt, ..SimulationOptions::default() }).expect("simulation");
    let mut pose = sim.coordinates().to_vec();
    // The scenario's first keyframe (deg): elv_angle 80, shoulder_elv 70, elbow_flexion 40.
    for (name, degrees) in [("elv_angle", 80.0f64), ("shoulder_elv", 70.0), ("shoulder_rot", 0.0), ("elbow_flexion", 40.0), ("pro_sup", 0.0)] {
        pose[sim.coordinate_index(name).unwrap()] = degrees.to_radians();
    }
    let mut excitations = vec![0.05; sim.muscle_names().len()];
    for name in ["PECM1", "PECM2", "PECM3"] {
        excitations[sim.muscle_index(name).unwrap()] = 0.6;
    }
    let lab = Lab::new(&loaded, &model, sim, &pose).expect("the room builds");
    (lab, pose, excitations)
}

#[test]
fn pectoralis_major_slides_the_door_open_and_a_reset_starts_over() {
    let (mut lab, pose, excitations) = door_task();
    let run = |lab: &mut Lab| {
        for _ in 0..500 {
            lab.step(&excitations).expect("steps");
        }
        (lab.door_opening("door").unwrap(), lab.simulation().coordinates().to_vec(), lab.force_on("door"))
    };
    // From a reset, as the Python environment starts every episode (a new Lab differs from a
    // reset one by about 1e-4 m here: see `Lab::reset`).
    lab.reset(&pose).unwrap();
    let first = run(&mut lab);
    assert!(lab.holds("door"), "the grasp formed at t = 0 and held: {:?}", lab.warnings());
    println!("door opened {:.3} m in 0.5 s, hand on handle {:.1?} N", first.0, first.2.as_slice());
    // Past the 5 mm latch and well on: 0.29 m after 1 s in the Python environment's test.
    assert!(first.0 > 0.05, "opened only {} m", first.0);
    lab.reset(&pose).unwrap();
    assert_eq!(lab.simulation().time(), 0.0);
    assert!(!lab.holds("door") && lab.door_opening("door") == Some(0.0));
    let second = run(&mut lab);
    assert_eq!(first, second, "a reset is a true start-over, whatever ran before");
}

#[test]
fn bad_excitations_are_refused_and_the_lab_goes_on() {
    let (mut lab, _, excitations) = door_task();
    let error = lab.step(&[0.1; 3]).unwrap_err();
    assert!(matches!(error, LabError::Simulation(_)) && error.to_string().contains("50 expected"), "{error}");
    let mut bad = excitations.clone();
    bad[2] = f64::NAN;
    assert!(lab.step(&bad).is_err());
    lab.step(&excitations).expect("still steps");
    assert!(lab.simulation().time() > 0.0);
    assert_eq!(lab.door_opening("gate"), None);
}
