//! sinew's Millard 2012 muscle against OpenSim 4.6's `Millard2012EquilibriumMuscle` on
//! MoBL-ARMS's muscles (the embedded model's parameters, imported from the `.osim`):
//!
//! - `isometric_table_matches_opensim`: issue 18's test. Every row of
//!   `tests/data/reference/mobl_arms_isometric_forces.csv` (12 muscles × 6 poses, full
//!   activation, OpenSim's `equilibrateMuscles` with the model's tendons and with every tendon
//!   rigid), from the row's musculotendon length: fibre length, tendon length, pennation, the
//!   active force-length multiplier and the active, passive, fibre-along-tendon and tendon forces.
//! - `curves_match_opensim`: every muscle's five curves (`millard_curves.csv`).
//! - `equilibria_match_opensim`: all 50 muscles at 4 poses × 3 activations (0, 0.25, 1), static
//!   and moving with the fibre 2% off equilibrium (`millard_equilibria.csv`).
//!
//! Tolerance: 1e-6 of the reference value (issue 18), plus an absolute floor that only matters
//! where OpenSim's value is zero or at its own solver's noise: for forces of an elastic-tendon
//! muscle 1e-8·F0, the force imbalance OpenSim's equilibrium accepts (`computeFiberEquilibrium`:
//! `tol = 1e-8·F0`; the residual reappears as a damping force of that order in the passive
//! force); for rigid-tendon forces 1e-12·F0 (round-off); for the multipliers 1e-12 (OpenSim's
//! active force-length multiplier at the curve's lower end is −3e-31, round-off of zero);
//! lengths and angles none.

use sinew_model::{embedded, Model, Muscle};
use sinew_muscle::millard::curve_table::{SLOPE_TOLERANCE, VALUE_TOLERANCE};
use sinew_muscle::millard::{Millard2012, Tendon};
use std::collections::BTreeMap;

const RELATIVE: f64 = 1e-6;

fn reference(name: &str) -> csv::Reader<std::fs::File> {
    let path = format!("{}/../../tests/data/reference/{name}", env!("CARGO_MANIFEST_DIR"));
    csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn muscle<'m>(model: &'m Model, name: &str) -> &'m Muscle {
    model.muscles.iter().find(|m| m.name == name).unwrap_or_else(|| panic!("no muscle {name}"))
}

/// The worst error per quantity, as a multiple of its allowance `RELATIVE·|reference| + floor`.
#[derive(Default)]
struct Worst {
    by_quantity: BTreeMap<&'static str, (f64, f64, String)>,
    failures: Vec<String>,
}

impl Worst {
    fn check(&mut self, quantity: &'static str, actual: f64, expected: f64, floor: f64, row: &str) {
        let allowance = RELATIVE * expected.abs() + floor;
        let error = (actual - expected).abs();
        let ratio = if error == 0.0 { 0.0 } else { error / allowance };
        let relative = if expected != 0.0 { (actual - expected).abs() / expected.abs() } else { (actual - expected).abs() };
        let entry = self.by_quantity.entry(quantity).or_insert((0.0, 0.0, String::new()));
        if ratio > entry.0 || ratio.is_nan() {
            *entry = (ratio, relative, row.to_string());
        }
        if ratio.is_nan() || ratio > 1.0 {
            self.failures.push(format!("{row}: {quantity} is {actual:.12e}, OpenSim {expected:.12e}"));
        }
    }

    fn report(self, what: &str) {
        println!("{what}: worst error per quantity (as a fraction of the allowance; relative error; where)");
        for (quantity, (ratio, relative, row)) in &self.by_quantity {
            println!("  {quantity:28} {ratio:9.2e} {relative:9.2e}  {row}");
        }
        assert!(self.failures.is_empty(), "{} values off:\n{}", self.failures.len(), self.failures.join("\n"));
    }
}

fn number(record: &csv::StringRecord, headers: &csv::StringRecord, column: &str) -> f64 {
    let index = headers.iter().position(|h| h == column).unwrap_or_else(|| panic!("no column {column}"));
    record[index].trim().parse().unwrap_or_else(|e| panic!("{column} = {:?}: {e}", &record[index]))
}

/// The muscle as the row's tendon model builds it: "compliant" is the model as it is (PECM1
/// has `ignore_tendon_compliance`), "rigid" every tendon rigid.
fn built(model: &Model, name: &str, tendon_model: &str) -> Millard2012 {
    let muscle = muscle(model, name);
    let tendon = match tendon_model {
        "compliant" => Tendon::of(muscle),
        "rigid" => Tendon::Rigid,
        other => panic!("tendon model {other}"),
    };
    Millard2012::new(muscle, tendon).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn isometric_table_matches_opensim() {
    let model = embedded::default_model();
    let mut reader = reference("mobl_arms_isometric_forces.csv");
    let headers = reader.headers().unwrap().clone();
    let mut worst = Worst::default();
    let mut rows = 0;
    for record in reader.records() {
        let record = record.unwrap();
        let get = |column: &str| number(&record, &headers, column);
        let row = format!("{} {} {}", &record[0], &record[1], &record[5]);
        let muscle = built(&model, &record[5], &record[0]);
        let equilibrium = muscle.equilibrium(get("mtu_length_m"), 0.0, get("activation")).unwrap_or_else(|e| panic!("{row}: {e}"));
        let s = equilibrium.state;
        let force_floor = if muscle.tendon == Tendon::Elastic { 1e-8 } else { 1e-12 } * muscle.max_isometric_force;
        worst.check("fiber_length", s.fiber_length, get("fiber_length_m"), 0.0, &row);
        worst.check("norm_fiber_length", s.norm_fiber_length, get("norm_fiber_length"), 0.0, &row);
        worst.check("tendon_length", s.tendon_length, get("tendon_length_m"), 0.0, &row);
        worst.check("pennation_angle", s.pennation_angle, get("pennation_angle_rad"), 0.0, &row);
        worst.check("active_force_length_mult", s.active_force_length_multiplier, get("active_force_length_mult"), 1e-12, &row);
        worst.check("active_fiber_force", s.active_fiber_force, get("active_fiber_force_N"), force_floor, &row);
        worst.check("passive_fiber_force", s.passive_fiber_force, get("passive_fiber_force_N"), force_floor, &row);
        worst.check("fiber_force_along_tendon", s.fiber_force_along_tendon, get("fiber_force_along_tendon_N"), force_floor, &row);
        worst.check("tendon_force", s.tendon_force, get("tendon_force_N"), force_floor, &row);
        worst.check("fiber_velocity", s.fiber_velocity, get("fiber_velocity_mps"), 1e-8 * muscle.velocity_unit(), &row);
        rows += 1;
    }
    assert_eq!(rows, 144, "the table has 12 muscles × 6 poses × 2 tendon models");
    worst.report("mobl_arms_isometric_forces.csv");
}

#[test]
fn curves_match_opensim() {
    let model = embedded::default_model();
    let mut reader = reference("millard_curves.csv");
    let headers = reader.headers().unwrap().clone();
    let mut muscles: BTreeMap<String, Millard2012> = BTreeMap::new();
    let mut worst = Worst::default();
    for record in reader.records() {
        let record = record.unwrap();
        let get = |column: &str| number(&record, &headers, column);
        let muscle = muscles.entry(record[0].to_string()).or_insert_with(|| built(&model, &record[0], "compliant"));
        let curve = match &record[1] {
            "active_force_length" => &muscle.active_force_length,
            "fiber_force_length" => &muscle.fiber_force_length,
            "force_velocity" => &muscle.force_velocity,
            "force_velocity_inverse" => &muscle.force_velocity_inverse,
            "tendon_force_length" => &muscle.tendon_force_length,
            other => panic!("curve {other}"),
        };
        let x = get("x");
        let row = format!("{} {} x={x}", &record[0], &record[1]);
        let quantity = |name: &str| -> &'static str { Box::leak(format!("{name} {}", &record[1]).into_boxed_str()) };
        // OpenSim's evaluation (x(u) inverted): to OpenSim's digits.
        let (value, slope) = curve.exact_value_and_slope(x);
        worst.check(quantity("value"), value, get("value"), 1e-12, &row);
        worst.check(quantity("slope"), slope, get("derivative"), 1e-12, &row);
        // The tables the muscles evaluate: within their own stated accuracy besides, 1e-13 of
        // a section's scale in value and 1e-9 in slope (the largest slope of these curves'
        // sections is the tendon's 37.4: 40 bounds every section's scale).
        let (value, slope) = curve.value_and_slope(x);
        worst.check(quantity("table value"), value, get("value"), 1e-12 + VALUE_TOLERANCE * 40.0, &row);
        worst.check(quantity("table slope"), slope, get("derivative"), 1e-12 + SLOPE_TOLERANCE * 40.0, &row);
    }
    assert_eq!(muscles.len(), 50);
    worst.report("millard_curves.csv");
}

#[test]
fn equilibria_match_opensim() {
    let model = embedded::default_model();
    let mut reader = reference("millard_equilibria.csv");
    let headers = reader.headers().unwrap().clone();
    let mut worst = Worst::default();
    let mut static_rows = 0;
    for record in reader.records() {
        let record = record.unwrap();
        let get = |column: &str| number(&record, &headers, column);
        let (tendon_model, case, name) = (&record[0], &record[2], &record[3]);
        let row = format!("{tendon_model} {} {case} {name} a={}", &record[1], &record[4]);
        let muscle = built(&model, name, tendon_model);
        let (length, speed, activation) = (get("mtu_length_m"), get("mtu_speed_mps"), get("activation"));
        let s = match (case, muscle.tendon) {
            ("static", _) => muscle.equilibrium(length, speed, activation).unwrap_or_else(|e| panic!("{row}: {e}")).state,
            ("moving", Tendon::Rigid) => muscle.rigid(length, speed, activation),
            ("moving", Tendon::Elastic) => {
                // OpenSim's fibre length (the equilibrium's, 2% longer) is the state here.
                muscle.elastic(get("fiber_length_m"), length, speed, activation).unwrap_or_else(|e| panic!("{row}: {e}"))
            }
            other => panic!("case {other:?}"),
        };
        static_rows += usize::from(case == "static");
        let force_floor = if muscle.tendon == Tendon::Elastic { 1e-8 } else { 1e-12 } * muscle.max_isometric_force;
        worst.check("fiber_length", s.fiber_length, get("fiber_length_m"), 0.0, &row);
        worst.check("tendon_length", s.tendon_length, get("tendon_length_m"), 0.0, &row);
        worst.check("pennation_angle", s.pennation_angle, get("pennation_angle_rad"), 0.0, &row);
        worst.check("active_force_length_mult", s.active_force_length_multiplier, get("active_force_length_mult"), 1e-12, &row);
        worst.check("passive_force_mult", s.passive_force_length_multiplier, get("passive_force_mult"), 1e-12, &row);
        worst.check("force_velocity_mult", s.force_velocity_multiplier, get("force_velocity_mult"), 1e-12, &row);
        worst.check("fiber_velocity", s.fiber_velocity, get("fiber_velocity_mps"), 1e-8 * muscle.velocity_unit(), &row);
        worst.check("active_fiber_force", s.active_fiber_force, get("active_fiber_force_N"), force_floor, &row);
        worst.check("passive_elastic_fiber_force", s.passive_elastic_fiber_force, get("passive_elastic_fiber_force_N"), force_floor, &row);
        worst.check("passive_damping_fiber_force", s.passive_damping_fiber_force, get("passive_damping_fiber_force_N"), force_floor, &row);
        worst.check("passive_fiber_force", s.passive_fiber_force, get("passive_fiber_force_N"), force_floor, &row);
        worst.check("fiber_force_along_tendon", s.fiber_force_along_tendon, get("fiber_force_along_tendon_N"), force_floor, &row);
        worst.check("tendon_force", s.tendon_force, get("tendon_force_N"), force_floor, &row);
    }
    assert_eq!(static_rows, 2 * 4 * 3 * 50);
    worst.report("millard_equilibria.csv");
}
