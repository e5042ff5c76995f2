//! Consistency checks of a [`Model`]: every name resolves, every number is finite and in range,
//! the joints form a tree and the couplings have no cycle.

use crate::{GeometryPath, Model, ModelError, PathPointKind, GROUND};
use std::collections::{HashMap, HashSet};

type Check = Result<(), ModelError>;

fn finite(what: &str, field: &str, values: &[f64]) -> Check {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(ModelError::invalid(what, format!("{field} is {v}, not a finite number"))),
        None => Ok(()),
    }
}

fn positive(what: &str, field: &str, value: f64) -> Check {
    finite(what, field, &[value])?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::invalid(what, format!("{field} must be positive, is {value}")))
    }
}

fn non_negative(what: &str, field: &str, value: f64) -> Check {
    finite(what, field, &[value])?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::invalid(what, format!("{field} must not be negative, is {value}")))
    }
}

fn unique<'a>(kind: &str, names: impl Iterator<Item = &'a str>) -> Check {
    let mut seen = HashSet::new();
    for name in names {
        if name.is_empty() {
            return Err(ModelError::invalid(kind, "a name is empty"));
        }
        if !seen.insert(name) {
            return Err(ModelError::invalid(format!("{kind} {name}"), "the name is used twice"));
        }
    }
    Ok(())
}

impl Model {
    /// Checks the model's consistency; the first problem found is returned.
    pub fn validate(&self) -> Result<(), ModelError> {
        unique("body", self.bodies.iter().map(|b| b.name.as_str()))?;
        unique("joint", self.joints.iter().map(|j| j.name.as_str()))?;
        unique("coordinate", self.coordinates.iter().map(|c| c.name.as_str()))?;
        unique("wrap surface", self.wrap_surfaces.iter().map(|w| w.name.as_str()))?;
        unique("muscle", self.muscles.iter().map(|m| m.name.as_str()))?;
        unique("marker", self.markers.iter().map(|m| m.name.as_str()))?;
        finite("model", "gravity", &self.gravity)?;
        let body_known = |name: &str| name == GROUND || self.body_index(name).is_some();
        let coordinate_known = |name: &str| self.coordinate_index(name).is_some();
        for body in &self.bodies {
            let what = format!("body {}", body.name);
            if body.name == GROUND {
                return Err(ModelError::invalid(what, "\"ground\" is reserved for the ground frame"));
            }
            non_negative(&what, "mass", body.mass)?;
            finite(&what, "mass_center", &body.mass_center)?;
            finite(&what, "inertia", &body.inertia)?;
            if body.inertia[..3].iter().any(|i| *i < 0.0) {
                return Err(ModelError::invalid(what, "a principal moment of inertia is negative"));
            }
        }
        self.validate_joints(&body_known, &coordinate_known)?;
        self.validate_couplings(&coordinate_known)?;
        for coordinate in &self.coordinates {
            let what = format!("coordinate {}", coordinate.name);
            finite(&what, "range", &coordinate.range)?;
            finite(&what, "default_value", &[coordinate.default_value, coordinate.default_speed])?;
            if coordinate.range[0] > coordinate.range[1] {
                return Err(ModelError::invalid(what, "range minimum exceeds its maximum"));
            }
            if !self.joints.iter().any(|j| j.name == coordinate.joint) {
                return Err(ModelError::invalid(what, format!("joint {} does not exist", coordinate.joint)));
            }
        }
        for surface in &self.wrap_surfaces {
            let what = format!("wrap surface {}", surface.name);
            if !body_known(&surface.body) {
                return Err(ModelError::invalid(what, format!("body {} does not exist", surface.body)));
            }
            finite(&what, "translation", &surface.placement.translation)?;
            finite(&what, "rotation", &surface.placement.rotation_xyz)?;
            for d in surface.shape.dimensions() {
                positive(&what, "a dimension", d)?;
            }
        }
        let surfaces: HashSet<&str> = self.wrap_surfaces.iter().map(|w| w.name.as_str()).collect();
        for muscle in &self.muscles {
            let what = format!("muscle {}", muscle.name);
            positive(&what, "max_isometric_force", muscle.max_isometric_force)?;
            positive(&what, "optimal_fiber_length", muscle.optimal_fiber_length)?;
            non_negative(&what, "tendon_slack_length", muscle.tendon_slack_length)?;
            positive(&what, "max_contraction_velocity", muscle.max_contraction_velocity)?;
            positive(&what, "activation_time_constant", muscle.activation_time_constant)?;
            positive(&what, "deactivation_time_constant", muscle.deactivation_time_constant)?;
            finite(&what, "activation bounds", &[muscle.minimum_activation, muscle.default_activation])?;
            let pennation = muscle.pennation_angle_at_optimal;
            if !(0.0..std::f64::consts::FRAC_PI_2).contains(&pennation) {
                return Err(ModelError::invalid(what, format!("pennation_angle_at_optimal must be in [0, pi/2), is {pennation}")));
            }
            validate_path(&what, &muscle.path, &body_known, &coordinate_known, &surfaces)?;
        }
        for ligament in &self.ligaments {
            let what = format!("ligament {}", ligament.name);
            positive(&what, "resting_length", ligament.resting_length)?;
            non_negative(&what, "pcsa_force", ligament.pcsa_force)?;
            ligament.force_length_curve.check().map_err(|e| ModelError::invalid(&what, e))?;
            validate_path(&what, &ligament.path, &body_known, &coordinate_known, &surfaces)?;
        }
        for force in &self.coordinate_limit_forces {
            let what = format!("coordinate limit force {}", force.name);
            if !coordinate_known(&force.coordinate) {
                return Err(ModelError::invalid(what, format!("coordinate {} does not exist", force.coordinate)));
            }
            finite(&what, "limits", &[force.upper_limit, force.lower_limit])?;
            non_negative(&what, "upper_stiffness", force.upper_stiffness)?;
            non_negative(&what, "lower_stiffness", force.lower_stiffness)?;
            non_negative(&what, "damping", force.damping)?;
            positive(&what, "transition", force.transition)?;
        }
        for marker in &self.markers {
            let what = format!("marker {}", marker.name);
            if !body_known(&marker.body) {
                return Err(ModelError::invalid(what, format!("body {} does not exist", marker.body)));
            }
            finite(&what, "location", &marker.location)?;
        }
        Ok(())
    }

    fn validate_joints(&self, body_known: &dyn Fn(&str) -> bool, coordinate_known: &dyn Fn(&str) -> bool) -> Check {
        let mut parent_of: HashMap<&str, &str> = HashMap::new();
        for joint in &self.joints {
            let what = format!("joint {}", joint.name);
            for (role, body) in [("parent", &joint.parent), ("child", &joint.child)] {
                if !body_known(body) {
                    return Err(ModelError::invalid(what, format!("{role} body {body} does not exist")));
                }
            }
            if joint.child == GROUND {
                return Err(ModelError::invalid(what, "ground cannot be a joint's child"));
            }
            if parent_of.insert(&joint.child, &joint.parent).is_some() {
                return Err(ModelError::invalid(what, format!("body {} is the child of two joints", joint.child)));
            }
            for placement in [&joint.parent_frame, &joint.child_frame] {
                finite(&what, "offset frame", &placement.translation)?;
                finite(&what, "offset frame", &placement.rotation_xyz)?;
            }
            for (i, axis) in joint.axes.iter().enumerate() {
                let what = format!("{what}, axis {}", i + 1);
                finite(&what, "axis", &axis.axis)?;
                let norm = axis.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
                if (norm - 1.0).abs() > 1e-9 {
                    return Err(ModelError::invalid(what, format!("axis is not a unit vector (norm {norm})")));
                }
                axis.function.check().map_err(|e| ModelError::invalid(&what, e))?;
                match &axis.coordinate {
                    Some(c) if !coordinate_known(c) => return Err(ModelError::invalid(what, format!("coordinate {c} does not exist"))),
                    None if !axis.function.is_constant() => return Err(ModelError::invalid(what, "a non-constant function needs a coordinate")),
                    _ => {}
                }
            }
        }
        for body in &self.bodies {
            // Walk to ground; a cycle or a missing joint shows up here.
            let mut current = body.name.as_str();
            for _ in 0..=self.bodies.len() {
                match parent_of.get(current) {
                    Some(&parent) if parent == GROUND => break,
                    Some(&parent) => current = parent,
                    None => return Err(ModelError::invalid(format!("body {}", body.name), format!("no joint connects body {current} to its parent"))),
                }
                if current == body.name {
                    return Err(ModelError::invalid(format!("body {}", body.name), "the joints form a loop"));
                }
            }
        }
        Ok(())
    }

    fn validate_couplings(&self, coordinate_known: &dyn Fn(&str) -> bool) -> Check {
        let mut independent_of: HashMap<&str, &str> = HashMap::new();
        for coupling in &self.couplings {
            let what = format!("coupling {}", coupling.name);
            for c in [&coupling.dependent, &coupling.independent] {
                if !coordinate_known(c) {
                    return Err(ModelError::invalid(what, format!("coordinate {c} does not exist")));
                }
            }
            finite(&what, "scale", &[coupling.scale])?;
            coupling.function.check().map_err(|e| ModelError::invalid(&what, e))?;
            if independent_of.insert(&coupling.dependent, &coupling.independent).is_some() {
                return Err(ModelError::invalid(what, format!("coordinate {} is set by two couplings", coupling.dependent)));
            }
        }
        for coupling in &self.couplings {
            let mut current = coupling.dependent.as_str();
            let mut steps = 0;
            while let Some(&next) = independent_of.get(current) {
                current = next;
                steps += 1;
                if steps > self.couplings.len() {
                    return Err(ModelError::invalid(format!("coupling {}", coupling.name), "the couplings form a cycle"));
                }
            }
        }
        Ok(())
    }
}

fn validate_path(
    owner: &str,
    path: &GeometryPath,
    body_known: &dyn Fn(&str) -> bool,
    coordinate_known: &dyn Fn(&str) -> bool,
    surfaces: &HashSet<&str>,
) -> Check {
    if path.points.len() < 2 {
        return Err(ModelError::invalid(owner, format!("the path has {} points; at least 2 are needed", path.points.len())));
    }
    for point in &path.points {
        let what = format!("{owner}, path point {}", point.name);
        if !body_known(&point.body) {
            return Err(ModelError::invalid(what, format!("body {} does not exist", point.body)));
        }
        match &point.kind {
            PathPointKind::Fixed { location } => finite(&what, "location", location)?,
            PathPointKind::Conditional { location, coordinate, range } => {
                finite(&what, "location", location)?;
                finite(&what, "range", range)?;
                if !coordinate_known(coordinate) {
                    return Err(ModelError::invalid(what, format!("coordinate {coordinate} does not exist")));
                }
            }
            PathPointKind::Moving { location } => {
                for component in location.iter() {
                    component.function.check().map_err(|e| ModelError::invalid(&what, e))?;
                    match &component.coordinate {
                        Some(c) if !coordinate_known(c) => return Err(ModelError::invalid(what, format!("coordinate {c} does not exist"))),
                        None if !component.function.is_constant() => return Err(ModelError::invalid(what, "a non-constant function needs a coordinate")),
                        _ => {}
                    }
                }
            }
        }
    }
    for wrap in &path.wraps {
        if !surfaces.contains(wrap.surface.as_str()) {
            return Err(ModelError::invalid(owner, format!("wrap surface {} does not exist", wrap.surface)));
        }
    }
    Ok(())
}
