//! Forward kinematics: body poses in ground from coordinate values, with coupled coordinates
//! following their constraints.

use crate::{AxisMotion, Coupling, Function, Model, ModelError, GROUND};
use nalgebra::{DMatrix, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

/// The compiled kinematic tree of a [`Model`]: joints in parent-before-child order with their
/// frames as transforms, couplings in evaluation order. Immutable; many states can share one.
#[derive(Clone, Debug)]
pub struct Skeleton {
    body_names: Vec<String>,
    coordinate_names: Vec<String>,
    default_values: Vec<f64>,
    free: Vec<usize>,
    couplings: Vec<CompiledCoupling>,
    joints: Vec<CompiledJoint>,
}

#[derive(Clone, Debug)]
struct CompiledCoupling {
    dependent: usize,
    independent: usize,
    coupling: Coupling,
}

#[derive(Clone, Debug)]
struct CompiledJoint {
    parent: Option<usize>,
    child: usize,
    parent_frame: Isometry3<f64>,
    child_frame_inverse: Isometry3<f64>,
    axes: Vec<CompiledAxis>,
}

#[derive(Clone, Debug)]
struct CompiledAxis {
    motion: AxisMotion,
    axis: Unit<Vector3<f64>>,
    coordinate: Option<usize>,
    function: Function,
}

impl CompiledAxis {
    fn amount(&self, q: &[f64]) -> f64 {
        self.function.value(self.coordinate.map_or(0.0, |c| q[c]))
    }
}

impl Skeleton {
    /// Compiles the kinematic tree of a model (which is validated first).
    pub fn new(model: &Model) -> Result<Skeleton, ModelError> {
        model.validate()?;
        let body = |name: &str| if name == GROUND { None } else { model.body_index(name) };
        let coordinate = |name: &str| model.coordinate_index(name).expect("validated");
        // Joints ordered so that a parent body is placed before its children.
        let mut placed = vec![false; model.bodies.len()];
        let mut joints = Vec::with_capacity(model.joints.len());
        while joints.len() < model.joints.len() {
            let before = joints.len();
            for joint in &model.joints {
                let child = body(&joint.child).expect("validated");
                let parent = body(&joint.parent);
                if placed[child] || parent.is_some_and(|p| !placed[p]) {
                    continue;
                }
                placed[child] = true;
                joints.push(CompiledJoint {
                    parent,
                    child,
                    parent_frame: joint.parent_frame.isometry(),
                    child_frame_inverse: joint.child_frame.isometry().inverse(),
                    axes: joint
                        .axes
                        .iter()
                        .map(|a| CompiledAxis {
                            motion: a.motion,
                            axis: Unit::new_normalize(Vector3::from(a.axis)),
                            coordinate: a.coordinate.as_deref().map(coordinate),
                            function: a.function.clone(),
                        })
                        .collect(),
                });
            }
            if joints.len() == before {
                return Err(ModelError::invalid("joints", "the joints do not form a tree rooted at ground"));
            }
        }
        // Couplings ordered so that an independent coordinate is final before it is read.
        let mut pending: Vec<&Coupling> = model.couplings.iter().collect();
        let mut couplings = Vec::with_capacity(pending.len());
        while !pending.is_empty() {
            let before = pending.len();
            pending.retain(|c| {
                let blocked = pending_sets(&model.couplings, &couplings, &c.independent);
                if !blocked {
                    couplings.push(CompiledCoupling {
                        dependent: coordinate(&c.dependent),
                        independent: coordinate(&c.independent),
                        coupling: (*c).clone(),
                    });
                }
                blocked
            });
            if pending.len() == before {
                return Err(ModelError::invalid("couplings", "the couplings form a cycle"));
            }
        }
        let dependent: Vec<usize> = couplings.iter().map(|c| c.dependent).collect();
        let free = (0..model.coordinates.len()).filter(|i| !dependent.contains(i)).collect();
        let mut skeleton = Skeleton {
            body_names: model.bodies.iter().map(|b| b.name.clone()).collect(),
            coordinate_names: model.coordinates.iter().map(|c| c.name.clone()).collect(),
            default_values: model.coordinates.iter().map(|c| c.default_value).collect(),
            free,
            couplings,
            joints,
        };
        let mut defaults = skeleton.default_values.clone();
        skeleton.apply_couplings(&mut defaults);
        skeleton.default_values = defaults;
        Ok(skeleton)
    }

    /// Body names, in model order (the order of [`Skeleton::body_poses`]).
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }

    /// Coordinate names, in model order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.coordinate_names
    }

    /// Indices (into the model's coordinates) of the free coordinates.
    pub fn free_coordinates(&self) -> &[usize] {
        &self.free
    }

    /// All coordinates at their defaults, the coupled ones following the free defaults.
    pub fn default_coordinates(&self) -> Vec<f64> {
        self.default_values.clone()
    }

    /// Sets every coupled coordinate of `q` (all coordinates, model order) from the values it
    /// depends on.
    pub fn apply_couplings(&self, q: &mut [f64]) {
        for c in &self.couplings {
            q[c.dependent] = c.coupling.value(q[c.independent]);
        }
    }

    /// All coordinates from the free ones (in the order of [`Skeleton::free_coordinates`]).
    pub fn complete(&self, free_values: &[f64]) -> Vec<f64> {
        let mut q = self.default_values.clone();
        for (&i, &v) in self.free.iter().zip(free_values) {
            q[i] = v;
        }
        self.apply_couplings(&mut q);
        q
    }

    /// `G = dq_all / dq_free` at `q` (all coordinates), a `coordinates × free` matrix.
    pub fn coupling_jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        let mut g = DMatrix::zeros(self.coordinate_names.len(), self.free.len());
        for (column, &i) in self.free.iter().enumerate() {
            g[(i, column)] = 1.0;
        }
        for c in &self.couplings {
            let slope = c.coupling.derivative(q[c.independent]);
            let row = g.row(c.independent).clone_owned() * slope;
            g.row_mut(c.dependent).copy_from(&row);
        }
        g
    }

    /// Each body's pose in ground, `x_ground = X · x_body`, in model order, for values `q` of
    /// all coordinates (coupled ones included: see [`Skeleton::complete`]).
    pub fn body_poses(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![Isometry3::identity(); self.body_names.len()];
        self.body_poses_into(q, &mut poses);
        poses
    }

    /// [`Skeleton::body_poses`] into a buffer of one pose per body.
    pub fn body_poses_into(&self, q: &[f64], poses: &mut [Isometry3<f64>]) {
        for joint in &self.joints {
            let parent = joint.parent.map_or_else(Isometry3::identity, |p| poses[p]);
            poses[joint.child] = parent * joint.parent_frame * joint_motion(&joint.axes, q) * joint.child_frame_inverse;
        }
    }
}

/// `X_FM(q)`: rotations composed body-fixed, translations along the axes of F.
fn joint_motion(axes: &[CompiledAxis], q: &[f64]) -> Isometry3<f64> {
    let mut rotation = UnitQuaternion::identity();
    let mut translation = Vector3::zeros();
    for axis in axes {
        let amount = axis.amount(q);
        match axis.motion {
            AxisMotion::Rotation => rotation *= UnitQuaternion::from_axis_angle(&axis.axis, amount),
            AxisMotion::Translation => translation += axis.axis.into_inner() * amount,
        }
    }
    Isometry3::from_parts(Translation3::from(translation), rotation)
}

/// True when a coupling not yet compiled sets `name`.
fn pending_sets(all: &[Coupling], compiled: &[CompiledCoupling], name: &str) -> bool {
    all.iter().any(|c| c.dependent == name && !compiled.iter().any(|d| d.coupling.name == c.name))
}
