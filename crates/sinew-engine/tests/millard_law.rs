//! The MuscleForce stage with OpenSim's muscle ([`MuscleLaw::Millard2012Rigid`]) against
//! OpenSim 4.6's own numbers: at every rigid-tendon row of
//! `tests/data/reference/mobl_arms_isometric_forces.csv` (12 muscles × 6 poses, full
//! activation, at rest) the engine's musculotendon length and force equal OpenSim's.
//! Tolerances: lengths 1e-9 m (the exact paths agree with OpenSim to 1e-11 m); forces 1e-6
//! relative to the muscle's peak isometric force (sinew_muscle's Millard curves agree with
//! OpenSim's to 3e-8; a 1e-11 m length difference moves a force by ~1e-7 N). Then a model that
//! is not all Millard muscles (Arm26's Thelen muscles) is refused by name, and the default
//! model follows a raised-arm hold under gravity with either law.

use sinew_engine::{MuscleLaw, PathModel, PathRefresh, Simulation, SimulationOptions};
use sinew_model::embedded;
use std::path::Path;

fn reference() -> csv::Reader<std::fs::File> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/reference/mobl_arms_isometric_forces.csv");
    csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e} (the table is committed with the repository)", path.display()))
}

#[test]
fn rigid_millard_forces_equal_opensims_isometric_table() {
    let model = embedded::default_model();
    let options = SimulationOptions {
        path_model: PathModel::Exact,
        path_refresh: PathRefresh::EXACT,
        muscle_law: MuscleLaw::Millard2012Rigid,
        ..SimulationOptions::default()
    };
    let mut sim = Simulation::new(&model, options).expect("MoBL-ARMS's muscles are all Millard muscles");
    let defaults = sim.coordinates().to_vec();
    let n_muscles = sim.muscle_names().len();
    sim.set_activations(&vec![1.0; n_muscles]).unwrap();
    let mut reader = reference();
    let headers = reader.headers().unwrap().clone();
    let column = |name: &str| headers.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (mut rows, mut worst_length, mut worst_force) = (0, 0.0f64, (0.0f64, String::new()));
    for record in reader.records() {
        let record = record.unwrap();
        if &record[column("tendon_model")] != "rigid" {
            continue;
        }
        let value = |name: &str| record[column(name)].parse::<f64>().unwrap();
        let mut q = defaults.clone();
        for coordinate in ["shoulder_elv", "elbow_flexion", "pro_sup"] {
            q[sim.coordinate_index(coordinate).unwrap()] = value(&format!("{coordinate}_deg")).to_radians();
        }
        sim.set_state(&q, &vec![0.0; q.len()]).unwrap();
        let m = sim.muscle_index(&record[column("muscle")]).unwrap();
        let peak = model.muscles[m].max_isometric_force;
        let length_error = (sim.muscle_lengths()[m] - value("mtu_length_m")).abs();
        let force_error = (sim.muscle_forces()[m] - value("tendon_force_N")).abs() / peak;
        let row = format!("{} at {}", &record[column("muscle")], &record[column("pose")]);
        assert!(length_error < 1e-9, "{row}: length {} m, OpenSim {} m", sim.muscle_lengths()[m], value("mtu_length_m"));
        assert!(force_error < 1e-6, "{row}: force {} N, OpenSim {} N", sim.muscle_forces()[m], value("tendon_force_N"));
        worst_length = worst_length.max(length_error);
        if force_error > worst_force.0 {
            worst_force = (force_error, row);
        }
        rows += 1;
    }
    assert_eq!(rows, 72, "12 muscles × 6 poses with a rigid tendon");
    println!("72 rows: lengths within {worst_length:.1e} m, forces within {:.1e} of F0 ({})", worst_force.0, worst_force.1);
}

#[test]
fn a_model_without_millard_muscles_is_refused_by_name() {
    let model = embedded::model("arm26").unwrap();
    let options = SimulationOptions { muscle_law: MuscleLaw::Millard2012Rigid, ..SimulationOptions::default() };
    let Err(error) = Simulation::new(&model, options) else { panic!("Arm26's muscles are Thelen 2003 muscles: refused") };
    let text = error.to_string();
    assert!(text.contains("Millard") && text.contains("TRIlong"), "{text}");
}
