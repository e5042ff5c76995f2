//! Muscles, ligaments and coordinate-limit forces, and the geometry paths they run along.

use crate::bodies::socket_body;
use crate::xml::{child, last_component, Reader, Result};
use roxmltree::Node;
use sinew_model::{
    millard_defaults, ActiveForceLengthCurve, AxisMotion, CoordinateFunction, CoordinateKind, CoordinateLimitForce, FiberForceLengthCurve, ForceVelocityCurve,
    Function, GeometryPath, Ligament, Model, Muscle, MuscleModel, PathPoint, PathPointKind, PathWrap, TendonForceLengthCurve, Thelen2003Parameters, WrapMethod,
};

pub(crate) fn read_forces(r: &mut Reader, model_node: Node, model: &mut Model) -> Result<()> {
    for node in crate::xml::set_objects(model_node, "ForceSet") {
        match node.tag_name().name() {
            "Millard2012EquilibriumMuscle" | "Thelen2003Muscle" => {
                let muscle = read_muscle(r, node, model)?;
                model.muscles.push(muscle);
            }
            "Ligament" => {
                let ligament = Ligament {
                    name: r.name(node)?,
                    path: read_path(r, r.child(node, "GeometryPath")?, model)?,
                    resting_length: r.positive(node, "resting_length", false)?,
                    pcsa_force: r.positive(node, "pcsa_force", true)?,
                    force_length_curve: r.function_property(node, "force_length_curve")?,
                };
                model.ligaments.push(ligament);
            }
            "CoordinateLimitForce" => {
                let force = read_limit_force(r, node, model)?;
                model.coordinate_limit_forces.push(force);
            }
            other => r.warn(node, format!("force type {other} is not supported; skipped")),
        }
    }
    Ok(())
}

fn read_muscle(r: &mut Reader, node: Node, model: &Model) -> Result<Muscle> {
    let millard = node.tag_name().name() == "Millard2012EquilibriumMuscle";
    if !r.boolean_or(node, "appliesForce", true)? {
        r.warn(node, "appliesForce is false in the source; imported as an active muscle");
    }
    let mut curve_warnings = Vec::new();
    let number = |tag: &str, default: f64| r.number_or(node, tag, default);
    let curve = |tag: &str| child(node, tag);
    let model_kind = if millard {
        // Defaults are OpenSim 4's, used where the file leaves a property out.
        let afl = curve("ActiveForceLengthCurve");
        let fv = curve("ForceVelocityCurve");
        let ffl = curve("FiberForceLengthCurve");
        let tfl = curve("TendonForceLengthCurve");
        let get = |n: Option<Node>, tag: &str, default: f64| match n {
            Some(n) => r.number_or(n, tag, default),
            None => Ok(default),
        };
        // FiberForceLengthCurve and TendonForceLengthCurve fill their three optional
        // properties from a reference curve only when all three are absent; OpenSim refuses a
        // file that gives some of them (`ensureCurveUpToDate`).
        for (curve, tags) in [
            (ffl, ["stiffness_at_low_force", "stiffness_at_one_norm_force", "curviness"]),
            (tfl, ["stiffness_at_one_norm_force", "norm_force_at_toe_end", "curviness"]),
        ] {
            if let Some(curve) = curve {
                let given = tags.iter().filter(|tag| child(curve, tag).is_some()).count();
                if given != 0 && given != tags.len() {
                    let message = format!("{given} of {} are given; OpenSim refuses this curve (all or none)", tags.join(", "));
                    curve_warnings.push((curve, message));
                }
            }
        }
        let tendon_strain = get(tfl, "strain_at_one_norm_force", 0.049)?;
        let fiber_strain_at_zero = get(ffl, "strain_at_zero_force", 0.0)?;
        let fiber_strain = get(ffl, "strain_at_one_norm_force", 0.7)?;
        MuscleModel::Millard2012 {
            active_force_length: ActiveForceLengthCurve {
                min_norm_active_fiber_length: get(afl, "min_norm_active_fiber_length", 0.47 - 0.0259)?,
                transition_norm_fiber_length: get(afl, "transition_norm_fiber_length", 0.73)?,
                max_norm_active_fiber_length: get(afl, "max_norm_active_fiber_length", 1.8123)?,
                shallow_ascending_slope: get(afl, "shallow_ascending_slope", 0.8616)?,
                minimum_value: get(afl, "minimum_value", 0.1)?,
            },
            force_velocity: ForceVelocityCurve {
                concentric_slope_at_vmax: get(fv, "concentric_slope_at_vmax", 0.0)?,
                concentric_slope_near_vmax: get(fv, "concentric_slope_near_vmax", 0.25)?,
                isometric_slope: get(fv, "isometric_slope", 5.0)?,
                eccentric_slope_at_vmax: get(fv, "eccentric_slope_at_vmax", 0.0)?,
                eccentric_slope_near_vmax: get(fv, "eccentric_slope_near_vmax", 0.15)?,
                max_eccentric_velocity_force_multiplier: get(fv, "max_eccentric_velocity_force_multiplier", 1.4)?,
                concentric_curviness: get(fv, "concentric_curviness", millard_defaults::CONCENTRIC_CURVINESS)?,
                eccentric_curviness: get(fv, "eccentric_curviness", millard_defaults::ECCENTRIC_CURVINESS)?,
            },
            fiber_force_length: FiberForceLengthCurve {
                strain_at_zero_force: fiber_strain_at_zero,
                strain_at_one_norm_force: fiber_strain,
                stiffness_at_low_force: get(ffl, "stiffness_at_low_force", 0.2)?,
                stiffness_at_one_norm_force: get(ffl, "stiffness_at_one_norm_force", 2.0 / (fiber_strain - fiber_strain_at_zero))?,
                curviness: get(ffl, "curviness", 0.75)?,
            },
            tendon_force_length: TendonForceLengthCurve {
                strain_at_one_norm_force: tendon_strain,
                stiffness_at_one_norm_force: get(tfl, "stiffness_at_one_norm_force", 1.375 / tendon_strain)?,
                norm_force_at_toe_end: get(tfl, "norm_force_at_toe_end", 2.0 / 3.0)?,
                curviness: get(tfl, "curviness", 0.5)?,
            },
            fiber_damping: number("fiber_damping", millard_defaults::FIBER_DAMPING)?,
            maximum_pennation_angle: number("maximum_pennation_angle", millard_defaults::maximum_pennation_angle())?,
        }
    } else {
        MuscleModel::Thelen2003(Thelen2003Parameters {
            FmaxTendonStrain: number("FmaxTendonStrain", 0.033)?,
            FmaxMuscleStrain: number("FmaxMuscleStrain", 0.6)?,
            KshapeActive: number("KshapeActive", 0.45)?,
            KshapePassive: number("KshapePassive", 5.0)?,
            Af: number("Af", 0.25)?,
            Flen: number("Flen", 1.4)?,
        })
    };
    let (activation, deactivation, minimum) = if millard { (0.01, 0.04, 0.01) } else { (0.015, 0.05, 0.01) };
    let muscle = Muscle {
        name: r.name(node)?,
        max_isometric_force: r.positive(node, "max_isometric_force", false)?,
        optimal_fiber_length: r.positive(node, "optimal_fiber_length", false)?,
        tendon_slack_length: r.positive(node, "tendon_slack_length", true)?,
        pennation_angle_at_optimal: number("pennation_angle_at_optimal", 0.0)?,
        max_contraction_velocity: number("max_contraction_velocity", 10.0)?,
        activation_time_constant: number("activation_time_constant", activation)?,
        deactivation_time_constant: number("deactivation_time_constant", deactivation)?,
        minimum_activation: number("minimum_activation", minimum)?,
        default_activation: number("default_activation", 0.05)?,
        ignore_tendon_compliance: r.boolean_or(node, "ignore_tendon_compliance", false)?,
        model: model_kind,
        path: read_path(r, r.child(node, "GeometryPath")?, model)?,
    };
    for (curve, message) in curve_warnings {
        r.warn(curve, message);
    }
    Ok(muscle)
}

fn read_path(r: &mut Reader, node: Node, model: &Model) -> Result<GeometryPath> {
    let mut path = GeometryPath::default();
    let points = child(node, "PathPointSet").and_then(|s| child(s, "objects"));
    for point in points.into_iter().flat_map(|p| p.children().filter(|c| c.is_element())) {
        path.points.push(read_path_point(r, point, model)?);
    }
    if path.points.len() < 2 {
        return Err(r.error(node, format!("the path has {} points; at least 2 are needed", path.points.len())));
    }
    let wraps = child(node, "PathWrapSet").and_then(|s| child(s, "objects"));
    for wrap in wraps.into_iter().flat_map(|p| p.children().filter(|c| c.is_element())) {
        let surface = r.text(wrap, "wrap_object")?.to_string();
        if !model.wrap_surfaces.iter().any(|s| s.name == surface) {
            return Err(r.error(wrap, format!("wrap object {surface} does not exist")));
        }
        let method = match child(wrap, "method").and_then(|m| m.text()).unwrap_or("hybrid").trim() {
            "hybrid" => WrapMethod::Hybrid,
            "midpoint" => WrapMethod::Midpoint,
            "axial" => WrapMethod::Axial,
            other => return Err(r.error(wrap, format!("wrap method \"{other}\" is not hybrid, midpoint or axial"))),
        };
        let range = match child(wrap, "range") {
            Some(_) => r.array::<2>(wrap, "range")?,
            None => [-1.0, -1.0],
        };
        let index = |v: f64| -> Result<i32> {
            if v == -1.0 || (v >= 1.0 && v.fract() == 0.0 && v <= path.points.len() as f64) {
                Ok(v as i32)
            } else {
                Err(r.error(wrap, format!("range entry {v} is neither -1 nor a path point number 1..{}", path.points.len())))
            }
        };
        path.wraps.push(PathWrap { surface, method, range: [index(range[0])?, index(range[1])?] });
    }
    Ok(path)
}

fn read_path_point(r: &mut Reader, node: Node, model: &Model) -> Result<PathPoint> {
    let name = r.name(node)?;
    let body = socket_body(r, node, "socket_parent_frame", model)?;
    let coordinate_of = |tag: &str| -> Result<String> {
        let element = r.child(node, tag)?;
        let path = element.text().unwrap_or("").trim();
        let coordinate = last_component(path);
        if model.coordinate_index(coordinate).is_some() {
            Ok(coordinate.to_string())
        } else {
            Err(r.error(element, format!("\"{path}\" names a coordinate that does not exist")))
        }
    };
    let kind = match node.tag_name().name() {
        "PathPoint" => PathPointKind::Fixed { location: r.array::<3>(node, "location")? },
        "ConditionalPathPoint" => PathPointKind::Conditional {
            location: r.array::<3>(node, "location")?,
            coordinate: coordinate_of("socket_coordinate")?,
            range: r.array::<2>(node, "range")?,
        },
        "MovingPathPoint" => {
            let component = |axis: &str| -> Result<CoordinateFunction> {
                let function = r.function_property(node, &format!("{axis}_location"))?;
                let coordinate = if function.is_constant() { None } else { Some(coordinate_of(&format!("socket_{axis}_coordinate"))?) };
                Ok(CoordinateFunction { coordinate, function })
            };
            PathPointKind::Moving { location: Box::new([component("x")?, component("y")?, component("z")?]) }
        }
        other => return Err(r.error(node, format!("path point type {other} is not supported"))),
    };
    Ok(PathPoint { name, body, kind })
}

/// Whether OpenSim gives `coordinate` the motion type `Rotational`: every transform axis it
/// drives is a rotation by the identity function `f(q) = q`. A coordinate that drives an axis
/// through any other function (MoBL-ARMS's wrist `deviation` and `flexion`, through splines) is
/// `Coupled` in OpenSim (checked with OpenSim 4.6's `Coordinate::getMotionType`).
fn opensim_rotational(model: &Model, index: usize) -> bool {
    let name = &model.coordinates[index].name;
    let mut axes = model.joints.iter().flat_map(|j| &j.axes).filter(|a| a.coordinate.as_ref() == Some(name)).peekable();
    model.coordinates[index].kind == CoordinateKind::Rotational
        && axes.peek().is_some()
        && axes.all(|a| a.motion == AxisMotion::Rotation && a.function == Function::Linear { slope: 1.0, intercept: 0.0 })
}

/// OpenSim's `CoordinateLimitForce` works in degrees for coordinates of motion type
/// `Rotational`: limits and transition in deg, stiffness in N m/deg, damping in N m s/deg,
/// converted here to radians. For any other motion type (translational, or `Coupled`: a
/// coordinate that drives its joint through a non-identity function) OpenSim uses the numbers
/// as they are, and so does sinew (OpenSim 4.6's `calcLimitForce` agrees to 1e-9 for all of
/// MoBL-ARMS's limit forces, wrist ones included: `sinew-engine`'s `limit_forces_opensim` test).
fn read_limit_force(r: &mut Reader, node: Node, model: &Model) -> Result<CoordinateLimitForce> {
    let coordinate = r.text(node, "coordinate")?.to_string();
    let Some(index) = model.coordinate_index(&coordinate) else {
        return Err(r.error(node, format!("coordinate {coordinate} does not exist")));
    };
    let rotational = opensim_rotational(model, index);
    let (angle, per_angle) = if rotational { (1f64.to_radians(), 1f64.to_degrees()) } else { (1.0, 1.0) };
    let force = CoordinateLimitForce {
        name: r.name(node)?,
        coordinate: coordinate.clone(),
        upper_stiffness: r.number(node, "upper_stiffness")? * per_angle,
        upper_limit: r.number(node, "upper_limit")? * angle,
        lower_stiffness: r.number(node, "lower_stiffness")? * per_angle,
        lower_limit: r.number(node, "lower_limit")? * angle,
        damping: r.number_or(node, "damping", 0.001)? * per_angle,
        transition: r.number_or(node, "transition", 0.1)? * angle,
    };
    let range = model.coordinates[index].range;
    let limit_span = force.upper_limit - force.lower_limit;
    if rotational && limit_span > 0.0 && limit_span < 0.1 * (range[1] - range[0]) {
        r.warn(
            node,
            format!(
                "limits [{:.4}, {:.4}] are read as degrees, as OpenSim reads them, and span {:.2} deg of \
                 {coordinate}'s {:.1} deg range: they may have been written in radians",
                force.lower_limit.to_degrees(),
                force.upper_limit.to_degrees(),
                limit_span.to_degrees(),
                (range[1] - range[0]).to_degrees()
            ),
        );
    }
    Ok(force)
}
