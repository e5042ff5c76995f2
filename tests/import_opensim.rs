//! The OpenSim importer against what OpenSim 4.6 itself reports of MoBL-ARMS
//! (`tests/data/reference/mobl_arms_summary.json`), field by field, and the committed default
//! models against a fresh import.
//!
//! The comparisons run on the embedded model (`assets/models/mobl_arms.json`, the importer's
//! committed output) always, and on a fresh import of the `.osim` where `../shared/models` is
//! beside the repository; `committed_default_models_are_current` checks that the two are equal.
//!
//! Numbers are compared exactly: OpenSim and sinew parse the same decimal text of the `.osim`
//! into the same f64, and the reference was written with round-trip precision.

mod common;

use serde_json::Value;
use sinew::model::{embedded, Function, Model, MuscleModel, PathPointKind, Quadrant, WrapMethod, WrapShape};
use sinew::osim::import_file;

/// The MoBL-ARMS models `test` compares: the embedded one, and a fresh import of the `.osim`
/// when `../shared/models` is there (else `SKIPPED` is printed for that half).
fn mobl_models(test: &str) -> Vec<(&'static str, Model)> {
    let mut models = vec![("the embedded model", embedded::default_model())];
    if let Some(dir) = common::shared_models(&format!("{test} on a fresh import of the .osim (the embedded model is compared)")) {
        models.push(("a fresh import of the .osim", import_file(common::mobl_osim(&dir)).expect("MoBL-ARMS imports").model));
    }
    models
}

fn assert_knots(function: &Function, reference: &Value, what: &str) {
    let (x, y) = match function {
        Function::SimmSpline(s) => (&s.knots().x, &s.knots().y),
        Function::PiecewiseLinear(k) => (&k.x, &k.y),
        other => panic!("{what}: expected a spline, got {other:?}"),
    };
    let kind = if matches!(function, Function::SimmSpline(_)) { "SimmSpline" } else { "PiecewiseLinearFunction" };
    assert_eq!(reference["type"], kind, "{what}");
    assert_eq!(x, &common::floats(&reference["x"]), "{what}: knots x");
    assert_eq!(y, &common::floats(&reference["y"]), "{what}: knots y");
}

#[test]
fn mobl_arms_counts_match_opensim() {
    let reference = common::reference_json("mobl_arms_summary.json");
    for (which, model) in mobl_models("mobl_arms_counts_match_opensim") {
        eprintln!("mobl_arms_counts_match_opensim: {which}");
        counts_match(&reference, &model);
    }
}

fn counts_match(reference: &Value, model: &Model) {
    let counts = &reference["counts"];
    let summary = model.summary();
    assert_eq!(summary.bodies as u64, counts["bodies"].as_u64().unwrap());
    assert_eq!(summary.joints as u64, counts["joints"].as_u64().unwrap());
    assert_eq!(summary.coordinates as u64, counts["coordinates"].as_u64().unwrap());
    assert_eq!(summary.free_coordinates as u64, counts["free_coordinates"].as_u64().unwrap());
    assert_eq!(summary.couplings as u64, counts["constraints"].as_u64().unwrap());
    assert_eq!(summary.muscles as u64, counts["muscles"].as_u64().unwrap());
    assert_eq!(summary.wrap_assignments as u64, counts["path_wrap_uses"].as_u64().unwrap());
    assert_eq!(summary.muscles_with_wrapping as u64, counts["muscles_with_wrapping"].as_u64().unwrap());
    let points = &counts["path_points_by_type"];
    assert_eq!(summary.path_points["fixed"] as u64, points["PathPoint"].as_u64().unwrap());
    assert_eq!(summary.path_points["moving"] as u64, points["MovingPathPoint"].as_u64().unwrap());
    assert_eq!(summary.path_points["conditional"] as u64, points["ConditionalPathPoint"].as_u64().unwrap());
    let wraps = &counts["wrap_objects_by_type"];
    for (kind, tag) in [("sphere", "WrapSphere"), ("cylinder", "WrapCylinder"), ("ellipsoid", "WrapEllipsoid"), ("torus", "WrapTorus")] {
        assert_eq!(summary.wrap_surfaces[kind] as u64, wraps[tag].as_u64().unwrap(), "{kind}");
    }
    let others = &counts["other_forces"];
    assert_eq!(summary.coordinate_limit_forces as u64, others["CoordinateLimitForce"].as_u64().unwrap());
    assert_eq!(summary.ligaments as u64, others["Ligament"].as_u64().unwrap());
    // The numbers the issue states, in case the reference file changes.
    assert_eq!((summary.bodies, summary.coordinates, summary.free_coordinates, summary.couplings), (11, 20, 7, 13));
    assert_eq!(summary.path_points.values().sum::<usize>(), 314);
}

#[test]
fn mobl_arms_muscle_parameters_match_opensim_field_by_field() {
    let reference = common::reference_json("mobl_arms_summary.json");
    for (which, model) in mobl_models("mobl_arms_muscle_parameters_match_opensim_field_by_field") {
        eprintln!("mobl_arms_muscle_parameters_match_opensim_field_by_field: {which}");
        muscle_parameters_match(&reference, &model);
    }
}

fn muscle_parameters_match(reference: &Value, model: &Model) {
    let muscles = reference["muscles"].as_array().unwrap();
    assert_eq!(model.muscles.len(), muscles.len());
    let mut fields = 0;
    for (muscle, expected) in model.muscles.iter().zip(muscles) {
        let name = expected["name"].as_str().unwrap();
        assert_eq!(muscle.name, name);
        let scalars = &expected["all_scalar_properties"];
        let mut check = |value: f64, reference: &Value, field: &str| {
            assert_eq!(value, reference.as_f64().unwrap(), "{name}: {field}");
            fields += 1;
        };
        check(muscle.max_isometric_force, &expected["max_isometric_force"], "max_isometric_force");
        check(muscle.optimal_fiber_length, &expected["optimal_fiber_length"], "optimal_fiber_length");
        check(muscle.tendon_slack_length, &expected["tendon_slack_length"], "tendon_slack_length");
        check(muscle.pennation_angle_at_optimal, &expected["pennation_angle_at_optimal"], "pennation");
        check(muscle.max_contraction_velocity, &expected["max_contraction_velocity"], "vmax");
        check(muscle.default_activation, &scalars["default_activation"], "default_activation");
        check(muscle.minimum_activation, &scalars["minimum_activation"], "minimum_activation");
        assert_eq!(muscle.ignore_tendon_compliance, scalars["ignore_tendon_compliance"].as_bool().unwrap());
        let curves = &expected["curves"];
        let MuscleModel::Millard2012 { active_force_length: a, force_velocity: v, fiber_force_length: p, tendon_force_length: t, .. } = &muscle.model else {
            panic!("{name} is not a Millard muscle");
        };
        let afl = &curves["ActiveForceLengthCurve"];
        check(a.min_norm_active_fiber_length, &afl["min_norm_active_fiber_length"], "afl min");
        check(a.transition_norm_fiber_length, &afl["transition_norm_fiber_length"], "afl transition");
        check(a.max_norm_active_fiber_length, &afl["max_norm_active_fiber_length"], "afl max");
        check(a.shallow_ascending_slope, &afl["shallow_ascending_slope"], "afl slope");
        check(a.minimum_value, &afl["minimum_value"], "afl minimum");
        let fv = &curves["ForceVelocityCurve"];
        check(v.concentric_slope_at_vmax, &fv["concentric_slope_at_vmax"], "fv");
        check(v.concentric_slope_near_vmax, &fv["concentric_slope_near_vmax"], "fv");
        check(v.isometric_slope, &fv["isometric_slope"], "fv");
        check(v.eccentric_slope_at_vmax, &fv["eccentric_slope_at_vmax"], "fv");
        check(v.eccentric_slope_near_vmax, &fv["eccentric_slope_near_vmax"], "fv");
        check(v.max_eccentric_velocity_force_multiplier, &fv["max_eccentric_velocity_force_multiplier"], "fv");
        let ffl = &curves["FiberForceLengthCurve"];
        check(p.strain_at_zero_force, &ffl["strain_at_zero_force"], "ffl");
        check(p.strain_at_one_norm_force, &ffl["strain_at_one_norm_force"], "ffl");
        check(p.stiffness_at_low_force, &ffl["stiffness_at_low_force"], "ffl");
        check(p.stiffness_at_one_norm_force, &ffl["stiffness_at_one_norm_force"], "ffl");
        check(p.curviness, &ffl["curviness"], "ffl");
        let tfl = &curves["TendonForceLengthCurve"];
        check(t.strain_at_one_norm_force, &tfl["strain_at_one_norm_force"], "tfl");
        check(t.stiffness_at_one_norm_force, &tfl["stiffness_at_one_norm_force"], "tfl");
        check(t.norm_force_at_toe_end, &tfl["norm_force_at_toe_end"], "tfl");
        check(t.curviness, &tfl["curviness"], "tfl");

        let points = expected["path_points"].as_array().unwrap();
        assert_eq!(muscle.path.points.len(), points.len(), "{name}: path points");
        for (point, reference) in muscle.path.points.iter().zip(points) {
            let what = format!("{name}: point {}", point.name);
            assert_eq!(point.name, reference["name"].as_str().unwrap(), "{what}");
            assert_eq!(point.body, reference["body"].as_str().unwrap(), "{what}");
            match &point.kind {
                PathPointKind::Fixed { location } => {
                    assert_eq!(reference["type"], "PathPoint", "{what}");
                    assert_eq!(location.to_vec(), common::floats(&reference["location"]), "{what}");
                }
                PathPointKind::Conditional { location, coordinate, range } => {
                    assert_eq!(reference["type"], "ConditionalPathPoint", "{what}");
                    assert_eq!(location.to_vec(), common::floats(&reference["location"]), "{what}");
                    assert_eq!(coordinate, reference["coordinate"].as_str().unwrap(), "{what}");
                    assert_eq!(range.to_vec(), common::floats(&reference["active_range"]), "{what}");
                }
                PathPointKind::Moving { location } => {
                    assert_eq!(reference["type"], "MovingPathPoint", "{what}");
                    for (component, axis) in location.iter().zip(["x", "y", "z"]) {
                        assert_eq!(component.coordinate.as_deref(), reference[format!("{axis}_coordinate")].as_str(), "{what} {axis}");
                        assert_knots(&component.function, &reference[format!("{axis}_location")], &what);
                    }
                }
            }
        }
        let wraps = expected["path_wraps"].as_array().unwrap();
        assert_eq!(muscle.path.wraps.len(), wraps.len(), "{name}: wraps");
        for (wrap, reference) in muscle.path.wraps.iter().zip(wraps) {
            assert_eq!(wrap.surface, reference["wrap_object"].as_str().unwrap());
            let method = match wrap.method {
                WrapMethod::Hybrid => "hybrid",
                WrapMethod::Midpoint => "midpoint",
                WrapMethod::Axial => "axial",
            };
            assert_eq!(method, reference["method"].as_str().unwrap());
            let range: Vec<f64> = wrap.range.iter().map(|&i| i as f64).collect();
            assert_eq!(range, common::floats(&reference["range"]), "{name}: wrap {}", wrap.surface);
        }
    }
    assert_eq!(fields, 50 * 27, "27 numeric fields per muscle");
}

#[test]
fn mobl_arms_bodies_joints_couplings_and_wraps_match_opensim() {
    let reference = common::reference_json("mobl_arms_summary.json");
    for (which, model) in mobl_models("mobl_arms_bodies_joints_couplings_and_wraps_match_opensim") {
        eprintln!("mobl_arms_bodies_joints_couplings_and_wraps_match_opensim: {which}");
        bodies_joints_couplings_and_wraps_match(&reference, &model);
    }
}

fn bodies_joints_couplings_and_wraps_match(reference: &Value, model: &Model) {
    for (body, expected) in model.bodies.iter().zip(reference["bodies"].as_array().unwrap()) {
        assert_eq!(body.name, expected["name"].as_str().unwrap());
        assert_eq!(body.mass, expected["mass"].as_f64().unwrap(), "{}", body.name);
        assert_eq!(body.mass_center.to_vec(), common::floats(&expected["mass_center"]), "{}", body.name);
        assert_eq!(body.inertia.to_vec(), common::floats(&expected["inertia_xx_yy_zz_xy_xz_yz"]), "{}", body.name);
    }
    for (coordinate, expected) in model.coordinates.iter().zip(reference["coordinates"].as_array().unwrap()) {
        assert_eq!(coordinate.name, expected["name"].as_str().unwrap());
        assert_eq!(coordinate.range.to_vec(), common::floats(&expected["range"]), "{}", coordinate.name);
        assert_eq!(coordinate.joint, expected["joint"].as_str().unwrap());
        // OpenSim reports the default after applying the constraints; the free ones are as written.
        if !expected["dependent"].as_bool().unwrap() {
            assert_eq!(coordinate.default_value, expected["default"].as_f64().unwrap(), "{}", coordinate.name);
        }
    }
    assert_eq!(model.free_coordinates(), common_free(reference));
    for (coupling, expected) in model.couplings.iter().zip(reference["constraints"].as_array().unwrap()) {
        assert_eq!(coupling.name, expected["name"].as_str().unwrap());
        assert_eq!(coupling.dependent, expected["dependent_coordinate"].as_str().unwrap());
        assert_eq!(coupling.independent, expected["independent_coordinates"][0].as_str().unwrap());
        assert_eq!(coupling.scale, expected["scale_factor"].as_f64().unwrap());
        assert_knots(&coupling.function, &expected["function"], &coupling.name);
    }
    for (joint, expected) in model.joints.iter().zip(reference["joints"].as_array().unwrap()) {
        assert_eq!(joint.name, expected["name"].as_str().unwrap());
        assert_eq!(joint.parent, expected["parent_body"].as_str().unwrap());
        assert_eq!(joint.child, expected["child_body"].as_str().unwrap());
        assert_eq!(joint.parent_frame.translation.to_vec(), common::floats(&expected["parent_offset"]["translation"]));
        assert_eq!(joint.child_frame.translation.to_vec(), common::floats(&expected["child_offset"]["translation"]));
    }
    let wraps = reference["wrap_objects"].as_array().unwrap();
    assert_eq!(model.wrap_surfaces.len(), wraps.len());
    for (surface, expected) in model.wrap_surfaces.iter().zip(wraps) {
        let name = &surface.name;
        assert_eq!(name, expected["name"].as_str().unwrap());
        assert_eq!(surface.body, expected["frame"].as_str().unwrap(), "{name}");
        assert_eq!(surface.active, expected["active"].as_bool().unwrap(), "{name}");
        assert_eq!(surface.placement.translation.to_vec(), common::floats(&expected["translation"]), "{name}");
        assert_eq!(surface.placement.rotation_xyz.to_vec(), common::floats(&expected["xyz_body_rotation"]), "{name}");
        let quadrant = match expected["quadrant"].as_str().unwrap() {
            "all" => Quadrant::All,
            "x" | "+x" => Quadrant::PosX,
            "-x" => Quadrant::NegX,
            "y" | "+y" => Quadrant::PosY,
            "-y" => Quadrant::NegY,
            "z" | "+z" => Quadrant::PosZ,
            "-z" => Quadrant::NegZ,
            other => panic!("{name}: quadrant {other}"),
        };
        assert_eq!(surface.quadrant, quadrant, "{name}");
        let f = |key: &str| expected[key].as_f64().unwrap();
        let expected_shape = match expected["type"].as_str().unwrap() {
            "WrapSphere" => WrapShape::Sphere { radius: f("radius") },
            "WrapCylinder" => WrapShape::Cylinder { radius: f("radius"), length: f("length") },
            "WrapEllipsoid" => {
                let d = common::floats(&expected["dimensions"]);
                WrapShape::Ellipsoid { radii: [d[0], d[1], d[2]] }
            }
            "WrapTorus" => WrapShape::Torus { inner_radius: f("inner_radius"), outer_radius: f("outer_radius") },
            other => panic!("{name}: type {other}"),
        };
        assert_eq!(surface.shape, expected_shape, "{name}");
    }
}

fn common_free(reference: &Value) -> Vec<&str> {
    reference["free_coordinates"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect()
}

#[test]
fn arm26_imports_with_its_six_thelen_muscles() {
    let models = require_models!("arm26_imports_with_its_six_thelen_muscles");
    let path = common::arm26_osim(&models);
    let text = std::fs::read_to_string(&path).unwrap();
    let import = import_file(&path).unwrap();
    let summary = import.model.summary();
    // Counted independently, from the source text.
    assert_eq!(summary.muscles, text.matches("<Thelen2003Muscle ").count());
    assert_eq!(summary.path_points["fixed"], text.matches("<PathPoint ").count());
    assert_eq!(summary.bodies, text.matches("<Body ").count());
    assert_eq!(summary.coordinates, text.matches("<Coordinate ").count());
    assert_eq!((summary.muscles, summary.bodies, summary.coordinates), (6, 3, 2));
    let biceps = import.model.muscles.iter().find(|m| m.name == "BIClong").unwrap();
    assert!(matches!(biceps.model, MuscleModel::Thelen2003(_)));
    assert_eq!(biceps.max_isometric_force, 624.3);
}

#[test]
fn committed_default_models_are_current() {
    // assets/models/*.json must be exactly what `sinew import` writes today; regenerate with
    //   cargo run --release -p sinew-cli -- import ../shared/models/mobl_arms/MOBL_ARMS_fixed_41.osim -o assets/models/mobl_arms.json
    //   cargo run --release -p sinew-cli -- import ../shared/models/arm26/opensim/arm26.osim -o assets/models/arm26.json
    let models = require_models!("committed_default_models_are_current");
    for (osim, committed, name) in
        [(common::mobl_osim(&models), embedded::MOBL_ARMS_JSON, "mobl_arms"), (common::arm26_osim(&models), embedded::ARM26_JSON, "arm26")]
    {
        let fresh = import_file(&osim).unwrap().model.to_json();
        assert!(fresh == committed, "assets/models/{name}.json is stale: re-import it (see this test's comment)");
        // And the committed text loads back to the same model.
        assert_eq!(Model::from_json(committed).unwrap(), import_file(&osim).unwrap().model);
    }
}
