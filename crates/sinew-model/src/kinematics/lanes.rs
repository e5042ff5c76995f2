//! Forward kinematics for `L` people of one skeleton at once: [`Skeleton::update_with_motion`]
//! on lanes (lane `l` is person `l`), in structure-of-arrays layout.
//!
//! What depends only on the model is decided once, in [`LanePlan`] (built with the
//! [`Skeleton`]): which free coordinate each coordinate and joint axis follows, which body
//! twists can be non-zero (a body moves with the free coordinates of its own joint and of its
//! ancestors'), where they are stored, which frame offsets are zero. An evaluation then runs
//! the same operations for every lane, in the order of the single-person pass, so every lane's
//! numbers are those of [`Skeleton::update_with_motion`] at that lane's coordinates and speeds
//! (equal as `f64`s; only the sign of a zero may differ, where the single pass skips or adds
//! an exact zero). Only the spline couplings' segment searches and the sines and cosines run
//! lane by lane (`f64::sin_cos`, as nalgebra's `from_axis_angle`), unless the state is set to
//! [`Sines::Polynomial`] (all lanes at once; the results then agree to rounding instead).

use super::{BodyMotion, KinematicState, Skeleton, Twist};
use crate::lanes::{IsometryLanes, Lanes, QuaternionLanes, Sines, Vector3Lanes};
use crate::AxisMotion;
use nalgebra::{Isometry3, Vector3};

/// A body's [`Twist`] per unit of one free coordinate, on lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TwistLanes<const L: usize> {
    /// Angular rate per unit of the coordinate, in ground.
    pub angular: Vector3Lanes<L>,
    /// Velocity of the body frame's origin per unit of the coordinate, in ground.
    pub linear: Vector3Lanes<L>,
}

impl<const L: usize> TwistLanes<L> {
    /// Lane `l` as a [`Twist`].
    pub fn lane(&self, l: usize) -> Twist {
        Twist { angular: self.angular.lane(l), linear: self.linear.lane(l) }
    }

    /// The rate of a point `x` fixed on the body whose origin is at `origin`, as
    /// [`Twist::point_rate`]: `angular × (x − origin) + linear`.
    #[inline(always)]
    pub fn point_rate(&self, x: &Vector3Lanes<L>, origin: &Vector3Lanes<L>) -> Vector3Lanes<L> {
        self.angular.cross(&(*x - *origin)) + self.linear
    }
}

/// A body frame's [`BodyMotion`] on lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyMotionLanes<const L: usize> {
    /// Angular velocity `ω` (rad/s), in ground.
    pub angular_velocity: Vector3Lanes<L>,
    /// Angular acceleration `α` at `q̈ = 0` (rad/s²), in ground.
    pub angular_acceleration: Vector3Lanes<L>,
    /// Velocity of the frame's origin (m/s), in ground.
    pub velocity: Vector3Lanes<L>,
    /// Acceleration of the frame's origin at `q̈ = 0` (m/s²), in ground.
    pub acceleration: Vector3Lanes<L>,
}

impl<const L: usize> BodyMotionLanes<L> {
    /// Lane `l` as a [`BodyMotion`].
    pub fn lane(&self, l: usize) -> BodyMotion {
        BodyMotion {
            angular_velocity: self.angular_velocity.lane(l),
            angular_acceleration: self.angular_acceleration.lane(l),
            velocity: self.velocity.lane(l),
            acceleration: self.acceleration.lane(l),
        }
    }

    /// The motion of the point at `r` from this frame's origin, as [`BodyMotion::shifted`]
    /// (for an `r` that is not zero by construction; a zero one gives the same numbers).
    #[inline(always)]
    pub fn shifted(&self, r: &Vector3Lanes<L>) -> BodyMotionLanes<L> {
        let omega = self.angular_velocity;
        BodyMotionLanes {
            velocity: self.velocity + omega.cross(r),
            acceleration: self.acceleration + self.angular_acceleration.cross(r) + omega.cross(&omega.cross(r)),
            ..*self
        }
    }
}

/// The structure of a skeleton's kinematics, decided once from the model for the lane pass.
#[derive(Clone, Debug, Default)]
pub(super) struct LanePlan {
    /// Per coordinate, the free coordinate it follows (`None`: it follows none).
    coordinate_columns: Vec<Option<usize>>,
    /// Per joint of [`Skeleton::joints`], in the same order.
    joints: Vec<JointPlan>,
    /// Per body, the range of `columns` (and of the lane state's twists) it owns.
    body_ranges: Vec<std::ops::Range<usize>>,
    /// Body by body, ascending, the free coordinates whose twist can be non-zero.
    columns: Vec<usize>,
    /// `twist_slots[body * free + j]`: where body `body`'s twist for `j` is stored, if anywhere.
    twist_slots: Vec<Option<usize>>,
}

#[derive(Clone, Debug)]
struct JointPlan {
    /// The parent's twist slots carried to the child's, `(parent slot, child slot)`.
    carried: Vec<(usize, usize)>,
    /// The child's slots that no parent twist carries (start from zero).
    fresh: Vec<usize>,
    /// Per axis (in the joint's order), the child's twist slot it adds to: `Some` for the first
    /// six axes that follow a free coordinate, as in the single pass.
    axis_slots: Vec<Option<usize>>,
    /// Whether the parent frame's origin is off the parent body's origin.
    parent_frame_offset: bool,
    /// Whether the joint has a translation axis (then the pivot is off the joint frame F).
    has_translation: bool,
}

impl LanePlan {
    /// The plan of `skeleton` (its joints and couplings already compiled).
    pub(super) fn new(skeleton: &Skeleton) -> LanePlan {
        let n = skeleton.free.len();
        let bodies = skeleton.body_names.len();
        let mut coordinate_columns = vec![None; skeleton.coordinate_names.len()];
        for (j, &i) in skeleton.free.iter().enumerate() {
            coordinate_columns[i] = Some(j);
        }
        for c in &skeleton.couplings {
            coordinate_columns[c.dependent] = coordinate_columns[c.independent];
        }
        // Which free coordinates move each body: its parent's and its own joint's.
        let mut moving = vec![vec![false; n]; bodies];
        let mut axis_columns = Vec::with_capacity(skeleton.joints.len());
        for joint in &skeleton.joints {
            let mut set = joint.parent.map_or_else(|| vec![false; n], |p| moving[p].clone());
            let mut columns = Vec::with_capacity(joint.axes.len());
            let mut count = 0;
            for axis in &joint.axes {
                let column = axis.coordinate.and_then(|c| coordinate_columns[c]).filter(|_| count < 6);
                if let Some(j) = column {
                    set[j] = true;
                    count += 1;
                }
                columns.push(column);
            }
            moving[joint.child] = set;
            axis_columns.push(columns);
        }
        let mut body_ranges = Vec::with_capacity(bodies);
        let mut columns = Vec::new();
        let mut twist_slots = vec![None; bodies * n];
        for (b, set) in moving.iter().enumerate() {
            let start = columns.len();
            for j in (0..n).filter(|&j| set[j]) {
                twist_slots[b * n + j] = Some(columns.len());
                columns.push(j);
            }
            body_ranges.push(start..columns.len());
        }
        let slot = |b: usize, j: usize| twist_slots[b * n + j].expect("every column of a body has a slot");
        let joints = skeleton
            .joints
            .iter()
            .zip(axis_columns)
            .map(|(joint, axes)| {
                let child_columns = &columns[body_ranges[joint.child].clone()];
                let parent_moves = |j: usize| joint.parent.is_some_and(|p| moving[p][j]);
                JointPlan {
                    carried: child_columns.iter().filter(|&&j| parent_moves(j)).map(|&j| (slot(joint.parent.unwrap_or(0), j), slot(joint.child, j))).collect(),
                    fresh: child_columns.iter().filter(|&&j| !parent_moves(j)).map(|&j| slot(joint.child, j)).collect(),
                    axis_slots: axes.iter().map(|column| column.map(|j| slot(joint.child, j))).collect(),
                    parent_frame_offset: joint.parent_frame.translation.vector != Vector3::zeros(),
                    has_translation: joint.axes.iter().any(|a| a.motion == AxisMotion::Translation),
                }
            })
            .collect();
        LanePlan { coordinate_columns, joints, body_ranges, columns, twist_slots }
    }
}

/// How one joint axis that follows a free coordinate moves, on lanes.
#[derive(Clone, Copy, Debug, Default)]
struct AxisRateLanes<const L: usize> {
    /// Its direction in ground.
    direction: Vector3Lanes<L>,
    is_rotation: bool,
    /// The child twist slot it adds to, and `dθ/dq_free`.
    slot: usize,
    slope: Lanes<L>,
    /// `[θ̇, θ̈]` at `q̈_free = 0`.
    jet: [Lanes<L>; 2],
}

/// Everything [`Skeleton::update_with_motion_lanes`] gives for `L` people at once: all
/// coordinates, body poses, the body twists that can be non-zero, and body motions, lane `l`
/// being person `l`. Made by [`Skeleton::new_lane_state`] (all buffers once; an update never
/// allocates).
#[derive(Clone, Debug)]
pub struct KinematicLanes<const L: usize> {
    q: Vec<Lanes<L>>,
    /// Per coordinate, `dq/dq_free` of the free coordinate it follows.
    slopes: Vec<Lanes<L>>,
    /// Per coordinate, `[q̇, q̈ at q̈_free = 0]`.
    rates: Vec<[Lanes<L>; 2]>,
    poses: Vec<IsometryLanes<L>>,
    /// Body by body, the twists of [`KinematicLanes::moving_columns`].
    twists: Vec<TwistLanes<L>>,
    motions: Vec<BodyMotionLanes<L>>,
    /// One joint's axis rates (scratch, room for six).
    axis_rates: Vec<AxisRateLanes<L>>,
    /// What [`KinematicLanes::twist`] gives for a coordinate that cannot move a body.
    zero_twist: TwistLanes<L>,
    plan: LanePlan,
    free_count: usize,
    sines: Sines,
}

impl<const L: usize> KinematicLanes<L> {
    /// How the updates take sines and cosines ([`Sines::Libm`] unless set).
    pub fn sines(&self) -> Sines {
        self.sines
    }

    /// Sets how the next updates take sines and cosines: [`Sines::Libm`] gives the
    /// single-person pass's bits, [`Sines::Polynomial`] is faster and agrees to rounding.
    pub fn set_sines(&mut self, sines: Sines) {
        self.sines = sines;
    }

    /// The number of free coordinates.
    pub fn free_count(&self) -> usize {
        self.free_count
    }

    /// The number of bodies.
    pub fn body_count(&self) -> usize {
        self.poses.len()
    }

    /// Coordinate `c`'s values (model order; coupled ones following the free ones).
    pub fn coordinate(&self, c: usize) -> &Lanes<L> {
        &self.q[c]
    }

    /// The free coordinate coordinate `c` follows and `dq_c/dq_free` (as
    /// [`KinematicState::dependence`](super::KinematicState::dependence)), `None` when it
    /// follows none.
    pub fn dependence(&self, c: usize) -> Option<(usize, &Lanes<L>)> {
        self.plan.coordinate_columns[c].map(|j| (j, &self.slopes[c]))
    }

    /// Coordinate `c`'s rate and its acceleration at `q̈_free = 0`, as
    /// [`KinematicState::coordinate_rate`](super::KinematicState::coordinate_rate).
    pub fn coordinate_rate(&self, c: usize) -> &[Lanes<L>; 2] {
        &self.rates[c]
    }

    /// Body `b`'s pose in ground.
    pub fn pose(&self, b: usize) -> &IsometryLanes<L> {
        &self.poses[b]
    }

    /// The free coordinates that can move body `b` (ascending): the model's structure, the same
    /// for every lane. Its twists for the others are zero.
    pub fn moving_columns(&self, b: usize) -> &[usize] {
        &self.plan.columns[self.plan.body_ranges[b].clone()]
    }

    /// Body `b`'s twists for [`KinematicLanes::moving_columns`], in that order.
    pub fn moving_twists(&self, b: usize) -> &[TwistLanes<L>] {
        &self.twists[self.plan.body_ranges[b].clone()]
    }

    /// Body `b`'s twist per unit of free coordinate `j` (zero when `j` cannot move it).
    pub fn twist(&self, b: usize, j: usize) -> &TwistLanes<L> {
        self.plan.twist_slots[b * self.free_count + j].map_or(&self.zero_twist, |slot| &self.twists[slot])
    }

    /// Body `b`'s frame motion at the last update's speeds.
    pub fn motion(&self, b: usize) -> &BodyMotionLanes<L> {
        &self.motions[b]
    }
}

impl Skeleton {
    /// A state for [`Skeleton::update_with_motion_lanes`] of `L` people, every lane at the
    /// default configuration and at rest.
    pub fn new_lane_state<const L: usize>(&self) -> KinematicLanes<L> {
        let n = self.free.len();
        let plan = self.lane_plan.clone();
        let mut state = KinematicLanes {
            q: vec![Lanes::ZERO; self.coordinate_names.len()],
            slopes: vec![Lanes::ZERO; self.coordinate_names.len()],
            rates: vec![[Lanes::ZERO; 2]; self.coordinate_names.len()],
            poses: vec![IsometryLanes::default(); self.body_names.len()],
            twists: vec![TwistLanes::default(); plan.columns.len()],
            motions: vec![BodyMotionLanes::default(); self.body_names.len()],
            axis_rates: vec![AxisRateLanes::default(); 6],
            zero_twist: TwistLanes::default(),
            plan,
            free_count: n,
            sines: Sines::Libm,
        };
        let defaults: Vec<Lanes<L>> = self.free.iter().map(|&i| Lanes::splat(self.default_values[i])).collect();
        self.update_with_motion_lanes(&defaults, &vec![Lanes::ZERO; n], &mut state);
        state
    }

    /// [`Skeleton::update_with_motion`] for `L` people at once: `free[j]` holds free coordinate
    /// `j` of every person (in the order of [`Skeleton::free_coordinates`]), `speeds[j]` its
    /// rate. Lane `l` of every result is what [`Skeleton::update_with_motion`] gives for lane
    /// `l`'s coordinates and speeds: the same operations in the same order on every lane, so
    /// the same numbers (up to the sign of a zero) with [`Sines::Libm`] (the default), and the
    /// same to rounding with [`Sines::Polynomial`]. What depends only on the model (which
    /// coordinate each axis follows, which twists can be non-zero, which offsets are zero) was
    /// decided once, with the skeleton. Does not allocate.
    pub fn update_with_motion_lanes<const L: usize>(&self, free: &[Lanes<L>], speeds: &[Lanes<L>], state: &mut KinematicLanes<L>) {
        assert_eq!(free.len(), self.free.len(), "one value per free coordinate");
        assert_eq!(speeds.len(), self.free.len(), "one speed per free coordinate");
        assert!(state.poses.len() == self.body_names.len() && state.twists.len() == self.lane_plan.columns.len(), "a lane state of this skeleton");
        crate::lanes::in_registers(
            #[inline(always)]
            || self.lane_pass(free, speeds, state),
        );
    }

    /// The body of [`Skeleton::update_with_motion_lanes`] (inlined into each instruction-set
    /// version).
    #[inline(always)]
    fn lane_pass<const L: usize>(&self, free: &[Lanes<L>], speeds: &[Lanes<L>], state: &mut KinematicLanes<L>) {
        self.coordinates_lanes(free, speeds, state);
        let KinematicLanes { q, slopes, rates, poses, twists, motions, axis_rates, sines, .. } = state;
        for (joint, joint_plan) in self.joints.iter().zip(&self.lane_plan.joints) {
            let parent_frame = IsometryLanes::splat(&joint.parent_frame);
            let frame_f = match joint.parent {
                Some(p) => poses[p].then(&parent_frame),
                None => parent_frame,
            };
            let mut rotation: Option<QuaternionLanes<L>> = None;
            let mut translation: Option<Vector3Lanes<L>> = None;
            let mut count = 0;
            for (axis, slot) in joint.axes.iter().zip(&joint_plan.axis_slots) {
                let is_rotation = axis.motion == AxisMotion::Rotation;
                let [amount, d1, d2] = match axis.coordinate {
                    Some(c) => axis.function.jets_lanes(&q[c]),
                    None => [Lanes::splat(axis.function.value(0.0)), Lanes::ZERO, Lanes::ZERO],
                };
                if let (Some(slot), Some(c)) = (*slot, axis.coordinate) {
                    let axis_vector = Vector3Lanes::splat(&axis.axis.into_inner());
                    let direction = match (is_rotation, &rotation) {
                        (true, Some(r)) => r.rotate(&axis_vector),
                        _ => axis_vector,
                    };
                    let [rate, acceleration] = rates[c];
                    axis_rates[count] = AxisRateLanes {
                        direction: frame_f.rotation.rotate(&direction),
                        is_rotation,
                        slot,
                        slope: slopes[c] * d1,
                        jet: [d1 * rate, d1 * acceleration + d2 * rate * rate],
                    };
                    count += 1;
                }
                match axis.motion {
                    AxisMotion::Rotation => {
                        let step = QuaternionLanes::from_axis_angle(&axis.axis.into_inner(), amount, *sines);
                        rotation = Some(match &rotation {
                            Some(r) => r.then(&step),
                            None => step,
                        });
                    }
                    AxisMotion::Translation => {
                        let step = Vector3Lanes::constant_scaled(&axis.axis.into_inner(), amount);
                        translation = Some(match translation {
                            Some(t) => t + step,
                            None => step,
                        });
                    }
                }
            }
            let mut child_pose = frame_f;
            if let Some(t) = &translation {
                child_pose.translation = frame_f.translation + frame_f.rotation.rotate(t);
            }
            if let Some(r) = &rotation {
                child_pose.rotation = frame_f.rotation.then(r);
            }
            let child_frame_inverse = (!joint.child_frame_identity).then_some(&joint.child_frame_inverse);
            if let Some(inverse) = child_frame_inverse {
                child_pose = child_pose.then(&IsometryLanes::splat(inverse));
            }
            poses[joint.child] = child_pose;
            let child_origin = child_pose.translation;
            let pivot = match &translation {
                Some(t) => frame_f.transform_point(t),
                None => frame_f.translation,
            };
            // Zero by construction without a child frame offset (the child's origin is the pivot).
            let arm = if child_frame_inverse.is_some() { Some(child_origin - pivot) } else { None };
            if let Some(p) = joint.parent {
                let lever = child_origin - poses[p].translation;
                for &(from, to) in &joint_plan.carried {
                    let parent = twists[from];
                    twists[to] = TwistLanes { angular: parent.angular, linear: parent.linear + parent.angular.cross(&lever) };
                }
            }
            for &slot in &joint_plan.fresh {
                twists[slot] = TwistLanes::default();
            }
            for rate in &axis_rates[..count] {
                let direction = rate.direction.scale(rate.slope);
                let twist = &mut twists[rate.slot];
                if rate.is_rotation {
                    twist.angular += direction;
                    if let Some(arm) = &arm {
                        twist.linear += direction.cross(arm);
                    }
                } else {
                    twist.linear += direction;
                }
            }
            let frame = match joint.parent {
                Some(p) if joint_plan.parent_frame_offset => motions[p].shifted(&(frame_f.translation - poses[p].translation)),
                Some(p) => motions[p],
                None => BodyMotionLanes::default(),
            };
            let mut m = if joint_plan.has_translation { frame.shifted(&(pivot - frame_f.translation)) } else { frame };
            for rate in &axis_rates[..count] {
                let (d, [speed, acceleration]) = (rate.direction, rate.jet);
                if rate.is_rotation {
                    m.angular_acceleration += d.scale(acceleration) + m.angular_velocity.cross(&d).scale(speed);
                    m.angular_velocity += d.scale(speed);
                } else {
                    m.velocity += d.scale(speed);
                    m.acceleration += d.scale(acceleration) + frame.angular_velocity.cross(&d).scale(2.0 * speed);
                }
            }
            motions[joint.child] = match &arm {
                Some(arm) => m.shifted(arm),
                None => m,
            };
        }
    }

    /// All coordinates, their dependence slopes and their rates: the defaults, the free values
    /// and speeds, then each coupling `x_dep = s·f(x_in)` with `dx_dep/dq = dx_in/dq · s f′`,
    /// `ẋ_dep = s f′ ẋ_in` and `ẍ_dep = s (f′ ẍ_in + f″ ẋ_in²)`.
    #[inline(always)]
    fn coordinates_lanes<const L: usize>(&self, free: &[Lanes<L>], speeds: &[Lanes<L>], state: &mut KinematicLanes<L>) {
        for (c, &default) in self.default_values.iter().enumerate() {
            state.q[c] = Lanes::splat(default);
            state.rates[c] = [Lanes::ZERO; 2];
        }
        for ((&i, value), speed) in self.free.iter().zip(free).zip(speeds) {
            state.q[i] = *value;
            state.slopes[i] = Lanes::splat(1.0);
            state.rates[i] = [*speed, Lanes::ZERO];
        }
        for c in &self.couplings {
            let scale = c.coupling.scale;
            let [value, d1, d2] = c.coupling.function.jets_lanes(&state.q[c.independent]);
            let [rate, acceleration] = state.rates[c.independent];
            state.q[c.dependent] = scale * value;
            state.slopes[c.dependent] = state.slopes[c.independent] * (scale * d1);
            state.rates[c.dependent] = [scale * d1 * rate, scale * (d1 * acceleration + d2 * rate * rate)];
        }
    }
}

/// Lane `l` of a lane state as the single-person types, for comparisons and read-outs: the
/// poses, the Jacobians (`body * free + j`, zero where the coordinate cannot move the body)
/// and the body motions.
impl<const L: usize> KinematicLanes<L> {
    /// Body `b`'s pose in lane `l`.
    pub fn pose_of(&self, b: usize, l: usize) -> Isometry3<f64> {
        self.poses[b].lane(l)
    }

    /// Body `b`'s twist for free coordinate `j` in lane `l`.
    pub fn twist_of(&self, b: usize, j: usize, l: usize) -> Twist {
        self.twist(b, j).lane(l)
    }

    /// Body `b`'s motion in lane `l`.
    pub fn motion_of(&self, b: usize, l: usize) -> BodyMotion {
        self.motions[b].lane(l)
    }
}

impl<const L: usize> KinematicLanes<L> {
    /// Lane `l` written into a single-person state and its body motions (of the same skeleton):
    /// what [`Skeleton::update_with_motion`] would have left there at lane `l`'s coordinates
    /// and speeds, without evaluating it. The twists of coordinates that cannot move a body
    /// are left alone: every update of the skeleton leaves them zero. Does not allocate.
    pub fn copy_person_into(&self, l: usize, state: &mut KinematicState, motions: &mut [BodyMotion]) {
        let n = self.free_count;
        assert!(state.free_count == n && state.poses.len() == self.poses.len() && motions.len() == self.poses.len(), "a state of this skeleton");
        for (c, value) in self.q.iter().enumerate() {
            state.q[c] = value.0[l];
            state.dependence[c] = self.plan.coordinate_columns[c].map(|j| (j, self.slopes[c].0[l]));
            state.coordinate_rates[c] = [self.rates[c][0].0[l], self.rates[c][1].0[l]];
        }
        for b in 0..self.poses.len() {
            state.poses[b] = self.poses[b].lane(l);
            motions[b] = self.motions[b].lane(l);
            // The other twists are zero in every state of this skeleton (its update writes them so).
            for (&j, twist) in self.moving_columns(b).iter().zip(self.moving_twists(b)) {
                state.jacobians[b * n + j] = twist.lane(l);
            }
        }
    }
}
