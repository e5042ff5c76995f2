//! The coordinate-limit springs equal OpenSim 4.6's `CoordinateLimitForce::calcLimitForce` for
//! all 14 of MoBL-ARMS's, on both sides of each range, inside it and in the transition, at rest
//! and moving (152 values in `tests/data/opensim_limit_forces.json`).

use sinew_engine::LimitForces;
use sinew_model::embedded;

#[test]
fn limit_forces_equal_opensims() {
    let model = embedded::default_model();
    let limits = LimitForces::new(&model).expect("compiles");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/opensim_limit_forces.json")).expect("fixture");
    let rows: Vec<(String, f64, f64, f64)> = serde_json::from_str(&text).expect("fixture parses");
    assert_eq!(rows.len(), 152);
    let mut worst = (0.0f64, String::new());
    for (name, q, qdot, expected) in &rows {
        let index = model.coordinate_limit_forces.iter().position(|f| &f.name == name).expect("named in the model");
        let got = limits.force(index, *q, *qdot);
        // The importer converts OpenSim's per-degree stiffness and damping to per-radian with
        // π/180 in f64; the formula itself is the same, so only rounding separates the two.
        let error = (got - expected).abs() / (1.0 + expected.abs());
        if error > worst.0 {
            worst = (error, format!("{name} at q {q}, qdot {qdot}: {got} vs {expected}"));
        }
    }
    println!("worst relative difference {:.2e}: {}", worst.0, worst.1);
    assert!(worst.0 < 1e-9, "{}", worst.1);
}
