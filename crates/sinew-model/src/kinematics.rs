//! Forward kinematics: body poses in ground from coordinate values, with coupled coordinates
//! following their constraints.

use crate::{AxisMotion, Coupling, Function, Model, ModelError, GROUND};
use nalgebra::{DMatrix, Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

mod lanes;
use lanes::LanePlan;
pub use lanes::{BodyMotionLanes, KinematicLanes, TwistLanes};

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
    /// The structure of the lane pass ([`Skeleton::update_with_motion_lanes`]), from the above.
    lane_plan: LanePlan,
}

/// How a body's pose changes with one free coordinate: the body's angular rate `angular` and
/// the velocity `linear` of its frame origin, both in ground, per unit rate of the coordinate.
/// A point `x` fixed on the body moves at `angular × (x − origin) + linear`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    /// Angular rate (rad per unit of the coordinate), in ground.
    pub angular: Vector3<f64>,
    /// Velocity of the body frame's origin (m per unit of the coordinate), in ground.
    pub linear: Vector3<f64>,
}

impl Twist {
    /// The rate of a point `x` (ground) fixed on the body whose origin is at `origin`.
    pub fn point_rate(&self, x: &Vector3<f64>, origin: &Vector3<f64>) -> Vector3<f64> {
        self.angular.cross(&(x - origin)) + self.linear
    }
}

/// Everything forward kinematics gives at one configuration: all coordinate values, the body
/// poses, and the body Jacobians with respect to the free coordinates.
#[derive(Clone, Debug)]
pub struct KinematicState {
    /// All coordinates (model order), coupled ones following the free ones.
    pub q: Vec<f64>,
    /// Each body's pose in ground (model order).
    pub poses: Vec<Isometry3<f64>>,
    /// `jacobians[body * free + j]`: the body's [`Twist`] per unit of free coordinate `j`.
    pub jacobians: Vec<Twist>,
    /// For each coordinate, the free coordinate it follows and `dq/dq_free` (`None` for a
    /// coordinate that follows no free one).
    pub dependence: Vec<Option<(usize, f64)>>,
    /// For each coordinate, its rate and its acceleration at `q̈_free = 0` (the last
    /// [`Skeleton::update_with_motion`]'s speeds).
    coordinate_rates: Vec<[f64; 2]>,
    free_count: usize,
}

/// A body frame's first- and second-order motion in ground at free speeds `q̇` with
/// `q̈ = 0`: the velocity-product ("bias") accelerations of the equations of motion.
/// A point at `r` from the origin moves at `velocity + angular_velocity × r` and accelerates
/// at `acceleration + angular_acceleration × r + angular_velocity × (angular_velocity × r)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyMotion {
    /// Angular velocity `ω` (rad/s), in ground.
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration `α` at `q̈ = 0` (rad/s²), in ground.
    pub angular_acceleration: Vector3<f64>,
    /// Velocity of the frame's origin (m/s), in ground.
    pub velocity: Vector3<f64>,
    /// Acceleration of the frame's origin at `q̈ = 0` (m/s²), in ground.
    pub acceleration: Vector3<f64>,
}

impl BodyMotion {
    /// The motion of the point at `r` (ground axes) from this frame's origin, fixed on the body.
    #[inline]
    pub fn shifted(&self, r: &Vector3<f64>) -> BodyMotion {
        if *r == Vector3::zeros() {
            return *self;
        }
        let omega = self.angular_velocity;
        BodyMotion {
            velocity: self.velocity + omega.cross(r),
            acceleration: self.acceleration + self.angular_acceleration.cross(r) + omega.cross(&omega.cross(r)),
            ..*self
        }
    }
}

impl KinematicState {
    /// The Jacobian of `body` with respect to free coordinate `j`.
    pub fn twist(&self, body: usize, j: usize) -> &Twist {
        &self.jacobians[body * self.free_count + j]
    }

    /// The Jacobians of `body`, one [`Twist`] per free coordinate.
    pub fn twists(&self, body: usize) -> &[Twist] {
        &self.jacobians[body * self.free_count..(body + 1) * self.free_count]
    }

    /// The number of free coordinates.
    pub fn free_count(&self) -> usize {
        self.free_count
    }

    /// Coordinate `c`'s rate `q̇_c` and its acceleration at `q̈_free = 0` (`f″·q̇_in²` for a
    /// coupled one), at the speeds of the last [`Skeleton::update_with_motion`] (zero after
    /// [`Skeleton::update`] alone has run on a new state).
    pub fn coordinate_rate(&self, c: usize) -> [f64; 2] {
        self.coordinate_rates[c]
    }
}

/// How one joint axis that follows a free coordinate moves at the current configuration.
#[derive(Clone, Copy, Debug, Default)]
struct AxisRate {
    /// Its direction in ground (rotation axis, or translation direction).
    direction: Vector3<f64>,
    is_rotation: bool,
    /// The free coordinate it follows, and `dθ/dq_free`.
    column: usize,
    slope: f64,
    /// `[θ̇, θ̈]` at the speeds of [`Skeleton::update_with_motion`] (zero without them).
    jet: [f64; 2],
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
    /// Whether `child_frame_inverse` is the identity (then composing with it is skipped).
    child_frame_identity: bool,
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
                    child_frame_identity: joint.child_frame.is_identity(),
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
                    couplings.push(CompiledCoupling { dependent: coordinate(&c.dependent), independent: coordinate(&c.independent), coupling: (*c).clone() });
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
            lane_plan: LanePlan::default(),
        };
        skeleton.lane_plan = LanePlan::new(&skeleton);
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
        self.complete_into(free_values, &mut q);
        q
    }

    /// [`Skeleton::complete`] into a buffer of every coordinate (no allocation).
    pub fn complete_into(&self, free_values: &[f64], q: &mut [f64]) {
        q.copy_from_slice(&self.default_values);
        for (&i, &v) in self.free.iter().zip(free_values) {
            q[i] = v;
        }
        self.apply_couplings(q);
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

    /// A state buffer for [`Skeleton::update`], at the default configuration.
    pub fn new_state(&self) -> KinematicState {
        let free_count = self.free.len();
        let mut state = KinematicState {
            q: self.default_values.clone(),
            poses: vec![Isometry3::identity(); self.body_names.len()],
            jacobians: vec![Twist::default(); self.body_names.len() * free_count],
            dependence: vec![None; self.coordinate_names.len()],
            coordinate_rates: vec![[0.0; 2]; self.coordinate_names.len()],
            free_count,
        };
        let defaults: Vec<f64> = self.free.iter().map(|&i| self.default_values[i]).collect();
        self.update(&defaults, &mut state);
        state
    }

    /// Forward kinematics with derivatives: sets `state` for the free coordinate values `free`
    /// (in the order of [`Skeleton::free_coordinates`]).
    ///
    /// With `F = X_parent · parent_frame` and `X_FM = (R_M, p_M)`, a rotation by `θ_k` about
    /// axis `a_k` turns the child at `R_F · (R_1 ⋯ R_{k−1}) a_k` per unit of `θ_k`, about the
    /// point `o_F + R_F p_M`; a translation moves it along `R_F t_k`. The parent's own twist is
    /// carried to the child origin, and chain and couplings give `dθ_k/dq_free`.
    pub fn update(&self, free: &[f64], state: &mut KinematicState) {
        self.update_impl(free, state, None);
    }

    /// [`Skeleton::update`], and in the same pass every body frame's [`BodyMotion`] at free
    /// speeds `speeds` (into `motions`, one per body, model order).
    ///
    /// Down the tree: a frame fixed on the parent moves with the parent; each rotation
    /// `θ_k` about ground direction `d_k` adds `d_k θ̇_k` to `ω` and `d_k θ̈_k + (ω × d_k) θ̇_k` to
    /// `α` (`d_k` turns with the frames before it); each translation adds its rate and, seen
    /// from the turning frame F, the Coriolis term `2 ω_F × R_F ṫ`. Rates and accelerations
    /// of coupled coordinates follow the chain rule, `ẍ = f′ ẍ_in + f″ ẋ_in²`. The same
    /// motion as [`Skeleton::frame_jets`], without the 3×3 products.
    pub fn update_with_motion(&self, free: &[f64], speeds: &[f64], state: &mut KinematicState, motions: &mut [BodyMotion]) {
        assert_eq!(speeds.len(), self.free.len(), "one speed per free coordinate");
        assert_eq!(motions.len(), self.body_names.len(), "one motion per body");
        self.update_impl(free, state, Some((speeds, motions)));
    }

    fn update_impl(&self, free: &[f64], state: &mut KinematicState, mut motion_out: Option<(&[f64], &mut [BodyMotion])>) {
        assert_eq!(free.len(), self.free.len(), "one value per free coordinate");
        state.q.copy_from_slice(&self.default_values);
        for (j, (&i, &v)) in self.free.iter().zip(free).enumerate() {
            state.q[i] = v;
            state.dependence[i] = Some((j, 1.0));
        }
        self.apply_couplings(&mut state.q);
        if let Some((speeds, _)) = &motion_out {
            state.coordinate_rates.fill([0.0; 2]);
            for (&i, &s) in self.free.iter().zip(speeds.iter()) {
                state.coordinate_rates[i] = [s, 0.0];
            }
        }
        let with_motion = motion_out.is_some();
        for c in &self.couplings {
            let (function, x) = (&c.coupling.function, state.q[c.independent]);
            let d1 = function.derivative(x);
            state.dependence[c.dependent] = state.dependence[c.independent].map(|(j, slope)| (j, slope * (c.coupling.scale * d1)));
            if with_motion {
                state.coordinate_rates[c.dependent] = chain(function, c.coupling.scale, x, d1, state.coordinate_rates[c.independent]);
            }
        }
        let n = self.free.len();
        let q = &state.q;
        for joint in &self.joints {
            let (parent_pose, parent_base) = match joint.parent {
                Some(p) => (state.poses[p], Some(p * n)),
                None => (Isometry3::identity(), None),
            };
            let frame_f = parent_pose * joint.parent_frame;
            let rotation_f = frame_f.rotation;
            let mut rotation = UnitQuaternion::identity();
            let mut translation = Vector3::zeros();
            let mut rates = [AxisRate::default(); 6];
            let mut count = 0;
            for axis in &joint.axes {
                let amount = axis.amount(q);
                let is_rotation = axis.motion == AxisMotion::Rotation;
                if let Some((c, Some((j, slope)))) = axis.coordinate.map(|c| (c, state.dependence[c])) {
                    let d1 = axis.function.derivative(q[c]);
                    let direction = if is_rotation { rotation * axis.axis.into_inner() } else { axis.axis.into_inner() };
                    let jet = if with_motion { chain(&axis.function, 1.0, q[c], d1, state.coordinate_rates[c]) } else { [0.0; 2] };
                    if count < rates.len() {
                        rates[count] = AxisRate { direction: rotation_f * direction, is_rotation, column: j, slope: slope * d1, jet };
                        count += 1;
                    }
                }
                match axis.motion {
                    AxisMotion::Rotation => rotation *= UnitQuaternion::from_axis_angle(&axis.axis, amount),
                    AxisMotion::Translation => translation += axis.axis.into_inner() * amount,
                }
            }
            let motion = Isometry3::from_parts(Translation3::from(translation), rotation);
            let mut child_pose = frame_f * motion;
            if !joint.child_frame_identity {
                child_pose *= joint.child_frame_inverse;
            }
            state.poses[joint.child] = child_pose;
            let child_origin = child_pose.translation.vector;
            let pivot = if translation == Vector3::zeros() { frame_f.translation.vector.into() } else { frame_f * nalgebra::Point3::from(translation) };
            let base = joint.child * n;
            let lever = child_origin - parent_pose.translation.vector;
            for j in 0..n {
                state.jacobians[base + j] = match parent_base {
                    Some(pb) if state.jacobians[pb + j] != Twist::default() => {
                        let parent = state.jacobians[pb + j];
                        Twist { angular: parent.angular, linear: parent.linear + parent.angular.cross(&lever) }
                    }
                    _ => Twist::default(),
                };
            }
            for &AxisRate { direction, is_rotation, column, slope, .. } in &rates[..count] {
                let direction = direction * slope;
                let twist = &mut state.jacobians[base + column];
                if is_rotation {
                    twist.angular += direction;
                    twist.linear += direction.cross(&(child_origin - pivot.coords));
                } else {
                    twist.linear += direction;
                }
            }
            if let Some((_, motions)) = &mut motion_out {
                let parent = joint.parent.map_or_else(BodyMotion::default, |p| motions[p]);
                let frame = parent.shifted(&(frame_f.translation.vector - parent_pose.translation.vector));
                let mut m = frame.shifted(&(pivot.coords - frame_f.translation.vector));
                for &AxisRate { direction: d, is_rotation, jet: [rate, acceleration], .. } in &rates[..count] {
                    if is_rotation {
                        m.angular_acceleration += d * acceleration + m.angular_velocity.cross(&d) * rate;
                        m.angular_velocity += d * rate;
                    } else {
                        m.velocity += d * rate;
                        m.acceleration += d * acceleration + frame.angular_velocity.cross(&d) * (2.0 * rate);
                    }
                }
                motions[joint.child] = m.shifted(&(child_origin - pivot.coords));
            }
        }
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
        self.body_poses_while(q, poses, |_, _| true);
    }

    /// [`Skeleton::body_poses_into`] body by body, parents before their children: after each
    /// body's pose `visit(body, poses)` is called, and a `false` from it stops the walk (the
    /// later bodies' poses are left as they were). A search that sums a cost along the chain
    /// can so stop a candidate as soon as it is out of the running.
    pub fn body_poses_while(&self, q: &[f64], poses: &mut [Isometry3<f64>], visit: impl FnMut(usize, &[Isometry3<f64>]) -> bool) {
        self.body_poses_from_while(0, q, poses, visit);
    }

    /// The bodies in the order [`Skeleton::body_poses_while`] visits them (each joint's child,
    /// parents before children): entry `k` is the body of the `k`-th joint.
    pub fn body_order(&self) -> impl Iterator<Item = usize> + '_ {
        self.joints.iter().map(|j| j.child)
    }

    /// [`Skeleton::body_poses_while`] from the `first`-th joint of [`Skeleton::body_order`] on:
    /// the bodies before it keep the poses already in `poses`, which must be those of `q`. A
    /// search that varies only coordinates moving later bodies so reuses the earlier poses.
    pub fn body_poses_from_while(&self, first: usize, q: &[f64], poses: &mut [Isometry3<f64>], mut visit: impl FnMut(usize, &[Isometry3<f64>]) -> bool) {
        for joint in self.joints.iter().skip(first) {
            let parent = joint.parent.map_or_else(Isometry3::identity, |p| poses[p]);
            poses[joint.child] = parent * joint.parent_frame * joint_motion(&joint.axes, q) * joint.child_frame_inverse;
            if !visit(joint.child, poses) {
                return;
            }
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

/// A body frame's motion along `q(t) = q + t·q̇` to second order: `R(t) = r[0] + r[1]·t +
/// r[2]·t²`, `p(t) = p[0] + p[1]·t + p[2]·t²`. So `Ṙ = r[1]`, `p' = p[1]` (velocities), and
/// `R̈ = 2·r[2]`, `p'' = 2·p[2]`: the accelerations with `q̈ = 0` (the velocity-product terms
/// of the equations of motion, couplings' and joint functions' curvature included).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameJet {
    /// Rotation coefficients.
    pub r: [nalgebra::Matrix3<f64>; 3],
    /// Origin coefficients.
    pub p: [Vector3<f64>; 3],
}

impl FrameJet {
    fn constant(x: &Isometry3<f64>) -> FrameJet {
        let zero = nalgebra::Matrix3::zeros();
        FrameJet { r: [*x.rotation.to_rotation_matrix().matrix(), zero, zero], p: [x.translation.vector, Vector3::zeros(), Vector3::zeros()] }
    }

    /// `self ∘ other` (apply `other`, then `self`), truncated at t².
    fn then(&self, other: &FrameJet) -> FrameJet {
        let (a, b) = (self, other);
        FrameJet {
            r: [a.r[0] * b.r[0], a.r[0] * b.r[1] + a.r[1] * b.r[0], a.r[0] * b.r[2] + a.r[1] * b.r[1] + a.r[2] * b.r[0]],
            p: [a.p[0] + a.r[0] * b.p[0], a.p[1] + a.r[0] * b.p[1] + a.r[1] * b.p[0], a.p[2] + a.r[0] * b.p[2] + a.r[1] * b.p[1] + a.r[2] * b.p[0]],
        }
    }

    /// Angular velocity in ground: `(Ṙ Rᵀ)^∨`.
    pub fn angular_velocity(&self) -> Vector3<f64> {
        vee(&(self.r[1] * self.r[0].transpose()))
    }

    /// Angular acceleration in ground at `q̈ = 0`: `(R̈ Rᵀ + Ṙ Ṙᵀ)^∨`.
    pub fn angular_bias_acceleration(&self) -> Vector3<f64> {
        vee(&(self.r[2] * self.r[0].transpose() * 2.0 + self.r[1] * self.r[1].transpose()))
    }
}

/// The axial vector of the skew part of `m`.
fn vee(m: &nalgebra::Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]) * 0.5
}

/// Rate and acceleration of `scale·f(x)` for `x` moving at `[ẋ, ẍ]`, with `d1 = f′(x)`:
/// `[s f′ ẋ, s (f′ ẍ + f″ ẋ²)]`.
fn chain(function: &Function, scale: f64, x: f64, d1: f64, [rate, acceleration]: [f64; 2]) -> [f64; 2] {
    if rate == 0.0 && acceleration == 0.0 {
        return [0.0; 2];
    }
    [scale * d1 * rate, scale * (d1 * acceleration + function.second_derivative(x) * rate * rate)]
}

/// `f(x(t))` to second order for `x(t) = x0 + x1·t + x2·t²`.
fn compose(function: &Function, x: [f64; 3]) -> [f64; 3] {
    let d1 = function.derivative(x[0]);
    [function.value(x[0]), d1 * x[1], d1 * x[2] + 0.5 * function.second_derivative(x[0]) * x[1] * x[1]]
}

impl Skeleton {
    /// Every body frame's [`FrameJet`] at free coordinates `free` moving at `speeds`.
    pub fn frame_jets(&self, free: &[f64], speeds: &[f64]) -> Vec<FrameJet> {
        let mut q: Vec<[f64; 3]> = self.default_values.iter().map(|&v| [v, 0.0, 0.0]).collect();
        for ((&i, &v), &s) in self.free.iter().zip(free).zip(speeds) {
            q[i] = [v, s, 0.0];
        }
        for c in &self.couplings {
            let [a, b, cc] = compose(&c.coupling.function, q[c.independent]);
            q[c.dependent] = [c.coupling.scale * a, c.coupling.scale * b, c.coupling.scale * cc];
        }
        let identity = FrameJet::constant(&Isometry3::identity());
        let mut jets = vec![identity; self.body_names.len()];
        for joint in &self.joints {
            let parent = joint.parent.map_or(identity, |p| jets[p]);
            let mut rotation = identity;
            let mut translation = [Vector3::zeros(); 3];
            for axis in &joint.axes {
                let amount = match axis.coordinate {
                    Some(c) => compose(&axis.function, q[c]),
                    None => [axis.function.value(0.0), 0.0, 0.0],
                };
                match axis.motion {
                    AxisMotion::Rotation => {
                        let k = axis.axis.into_inner().cross_matrix();
                        let r0 = *UnitQuaternion::from_axis_angle(&axis.axis, amount[0]).to_rotation_matrix().matrix();
                        let step =
                            FrameJet { r: [r0, r0 * k * amount[1], r0 * (k * amount[2] + k * k * (0.5 * amount[1] * amount[1]))], p: [Vector3::zeros(); 3] };
                        rotation = rotation.then(&step);
                    }
                    AxisMotion::Translation => {
                        for (t, a) in translation.iter_mut().zip(amount) {
                            *t += axis.axis.into_inner() * a;
                        }
                    }
                }
            }
            let motion = FrameJet { r: rotation.r, p: translation };
            jets[joint.child] = parent.then(&FrameJet::constant(&joint.parent_frame)).then(&motion).then(&FrameJet::constant(&joint.child_frame_inverse));
        }
        jets
    }
}
