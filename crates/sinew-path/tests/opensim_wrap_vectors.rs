//! Wrapping against OpenSim 4.6 itself, case by case.
//!
//! `data/opensim_sphere_cylinder_paths.json`: whole paths (2 to 4 points, conditional points,
//! ranges, one to three wrap objects, quadrants, inactive objects, OpenSim's pass/swap logic)
//! over spheres and cylinders; `data/opensim_torus_segments.json`: one segment over a torus.
//! Both were computed by OpenSim 4.6 (see `data/README.md`). sinew follows OpenSim's algorithms
//! step by step, so only rounding separates the two: the tolerance, 1e-9 m, is a thousand times
//! the worst difference seen (3.3e-12 m) and ten thousand times below the 0.1 mm.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
use sinew_model::{Placement, Quadrant, WrapMethod, WrapShape};
use sinew_path::wrap::apply::{PointInput, WrapInput, WrapWork};
use sinew_path::wrap::real::{Real, V3};
use sinew_path::wrap::{torus, Surface};

const TOLERANCE_M: f64 = 1e-9;

fn data(name: &str) -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn v3(v: &Value) -> Vector3<f64> {
    Vector3::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap(), v[2].as_f64().unwrap())
}

fn quadrant(q: &str) -> Quadrant {
    match q {
        "+x" | "x" => Quadrant::PosX,
        "-x" => Quadrant::NegX,
        "+y" | "y" => Quadrant::PosY,
        "-y" => Quadrant::NegY,
        "+z" | "z" => Quadrant::PosZ,
        "-z" => Quadrant::NegZ,
        _ => Quadrant::All,
    }
}

#[test]
fn sphere_and_cylinder_paths_match_opensim() {
    let all = data("opensim_sphere_cylinder_paths.json");
    let cases = all["cases"].as_array().unwrap();
    let (mut worst, mut failures, mut wrapped) = (0.0f64, Vec::new(), 0);
    for (n, case) in cases.iter().enumerate() {
        let points: Vec<Option<Vector3<f64>>> =
            case["points"].as_array().unwrap().iter().map(|p| p["active"].as_bool().unwrap().then(|| v3(&p["ground"]))).collect();
        let specs = case["wraps"].as_array().unwrap();
        let surfaces: Vec<Surface> = specs
            .iter()
            .map(|w| Surface {
                body: None,
                placement: Placement { translation: v3(&w["translation"]).into(), rotation_xyz: v3(&w["xyz_body_rotation"]).into() }.isometry(),
                shape: match w["kind"].as_str().unwrap() {
                    "sphere" => WrapShape::Sphere { radius: w["radius"].as_f64().unwrap() },
                    _ => WrapShape::Cylinder { radius: w["radius"].as_f64().unwrap(), length: w["length"].as_f64().unwrap() },
                },
                quadrant: quadrant(w["quadrant"].as_str().unwrap()),
                active: w["active"].as_bool().unwrap(),
            })
            .collect();
        let inputs: Vec<WrapInput> = specs
            .iter()
            .zip(&surfaces)
            .map(|(w, surface)| {
                let rows: Vec<Vector3<f64>> = w["frame_R_ground"].as_array().unwrap().iter().map(v3).collect();
                let m = Matrix3::from_rows(&[rows[0].transpose(), rows[1].transpose(), rows[2].transpose()]);
                let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
                let range = w["range"].as_array().unwrap();
                let (r0, r1) = (range[0].as_i64().unwrap(), range[1].as_i64().unwrap());
                WrapInput {
                    surface,
                    body_pose: Isometry3::from_parts(Translation3::from(v3(&w["frame_p_ground"])), rotation),
                    twists: &[],
                    first: if r0 < 1 { 0 } else { r0 as usize - 1 },
                    last: if r1 < 1 { points.len() - 1 } else { r1 as usize - 1 },
                    method: WrapMethod::Hybrid,
                }
            })
            .collect();
        let mut work = WrapWork::default();
        let length = work.apply(&PointInput { positions: &points, jacobians: &[], free: 0 }, &inputs, &mut []);
        let expected = case["expected_length"].as_f64().unwrap();
        let error = (length - expected).abs();
        if error.is_nan() || error > TOLERANCE_M {
            failures.push(format!("case {n} ({}): {length} vs {expected}", case["scenario"]));
        }
        // The path's elements, in order, must be OpenSim's too.
        let expected_elements = case["expected_path"].as_array().unwrap().len();
        if work.path.len() != expected_elements {
            failures.push(format!("case {n} ({}): {} path elements vs {expected_elements}", case["scenario"], work.path.len()));
        }
        wrapped += (expected_elements > points.iter().flatten().count()) as usize;
        worst = worst.max(error);
    }
    println!("{} cases ({wrapped} wrapped): worst length difference {worst:.2e} m", cases.len());
    assert!(wrapped > 300, "the fixture should exercise wrapping");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn torus_segments_match_opensim() {
    let all = data("opensim_torus_segments.json");
    let cases = all["cases"].as_array().unwrap();
    let (mut worst, mut failures, mut wrapped) = (0.0f64, Vec::new(), 0);
    for (n, c) in cases.iter().enumerate() {
        let (p1, p2) = (v3(&c["p1"]), v3(&c["p2"]));
        let outcome = torus::wrap::<f64>(
            c["inner_radius"].as_f64().unwrap(),
            c["outer_radius"].as_f64().unwrap(),
            quadrant(c["quadrant"].as_str().unwrap()),
            &V3::from_value(&p1),
            &V3::from_value(&p2),
            c["single_wrap"].as_bool().unwrap(),
        );
        let length = match outcome {
            torus::TorusOutcome::Wrapped(w) => {
                wrapped += 1;
                (p1 - w.r1.value()).norm() + w.arc.v() + (w.r2.value() - p2).norm()
            }
            _ => (p1 - p2).norm(),
        };
        let expected = c["length"].as_f64().unwrap();
        let error = (length - expected).abs();
        if error.is_nan() || error > TOLERANCE_M {
            failures.push(format!("case {n}: {length} vs {expected}"));
        }
        if c["wrapped"].as_bool().unwrap() != matches!(outcome, torus::TorusOutcome::Wrapped(_)) {
            failures.push(format!("case {n}: wraps {:?}, OpenSim {}", outcome, c["wrapped"]));
        }
        worst = worst.max(error);
    }
    println!("{} torus cases ({wrapped} wrapped): worst length difference {worst:.2e} m", cases.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
