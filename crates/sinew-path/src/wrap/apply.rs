//! Applying a path's wrap assignments to its active points: OpenSim 4.x's
//! `GeometryPath::applyWrapObjects` and `calcLengthAfterPathComputation`, step for step, with
//! the derivatives of everything with respect to the free coordinates carried along.
//!
//! For each assignment in order, every segment between the first and last active point of its
//! range is tried; the first mandatory wrap wins, else the wrap adding the least length. With
//! two or more assignments the whole pass repeats (at most 8 times) until the length changes by
//! less than 0.5 mm, and after the first pass the first two swap when the first did not wrap
//! and the second had a point inside its surface. OpenSim caches each tangent point's ground
//! position the first time it is asked for and does not refresh it when a later pass moves the
//! point; lengths depend on that, so it is kept (`frozen`).
//!
//! Derivatives: the chosen wrap of each assignment is evaluated once more in dual numbers
//! ([`super::real::Dual`]), seeded with the rates of its two segment endpoints in the surface's
//! frame, which gives the exact rates of its tangent points and arc length, however the shape's
//! algorithm gets there (iterations included).

use super::real::{Dual, V3};
use super::{Outcome, Surface};
use nalgebra::{Isometry3, Point3, Vector3};
use sinew_model::{Twist, WrapMethod, WrapShape};

mod torus_choice;

/// One wrap assignment of a path, at the current state.
pub struct WrapInput<'a> {
    /// The surface.
    pub surface: &'a Surface,
    /// Pose in ground of the body the surface is fixed on.
    pub body_pose: Isometry3<f64>,
    /// That body's twists per free coordinate (empty for ground).
    pub twists: &'a [Twist],
    /// First and last path point (0-based, over all the path's points) the wrap may span.
    pub first: usize,
    /// See `first`.
    pub last: usize,
    /// Ellipsoid method.
    pub method: WrapMethod,
}

impl WrapInput<'_> {
    /// Rate per free coordinate `j` of the surface body's material point at `x` (ground).
    fn body_rate(&self, x: &Vector3<f64>, j: usize) -> Vector3<f64> {
        match self.twists.get(j) {
            Some(twist) => twist.point_rate(x, &self.body_pose.translation.vector),
            None => Vector3::zeros(),
        }
    }
}

/// The path's active points: ground positions (`None`: inactive) and, per point, `free`
/// Jacobian columns.
pub struct PointInput<'a> {
    /// Ground positions.
    pub positions: &'a [Option<Vector3<f64>>],
    /// `jacobians[point * free + j]`.
    pub jacobians: &'a [Vector3<f64>],
    /// Number of free coordinates.
    pub free: usize,
}

/// An element of the evaluated path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    /// Path point `i` (index among all the path's points).
    Point(usize),
    /// A tangent point of assignment `wrap`.
    Tangent {
        /// The assignment.
        wrap: usize,
        /// Whether it is the second tangent point (where the path leaves the surface).
        second: bool,
    },
}

/// A tangent point's ground position and its Jacobian, kept from its first use.
type Frozen = Option<(Vector3<f64>, Vec<Vector3<f64>>)>;

/// Per-assignment tangent points: locations in the surface's body frame, their ground
/// Jacobians, the arc length and its rates, and the ground positions (with Jacobians) frozen
/// at their first use.
#[derive(Clone, Debug, Default)]
pub struct TangentPoints {
    /// Tangent locations in the body frame.
    pub location: [Vector3<f64>; 2],
    /// Arc length over the surface (m).
    pub arc: f64,
    /// `d arc / dq_free`.
    pub arc_rate: Vec<f64>,
    jacobian: [Vec<Vector3<f64>>; 2],
    frozen: [Frozen; 2],
}

/// Scratch and results of one path's wrapping.
#[derive(Clone, Debug, Default)]
pub struct WrapWork {
    /// The evaluated path.
    pub path: Vec<Element>,
    /// One entry per assignment.
    pub tangents: Vec<TangentPoints>,
    /// Wraps already computed in this evaluation, by assignment and endpoints (bit patterns):
    /// OpenSim's later passes mostly repeat earlier ones, and the wrap functions are pure.
    seen: Vec<(usize, [u64; 6], Outcome<f64>)>,
    seen_dual: Vec<(usize, [u64; 6], Outcome<Dual<6>>)>,
    /// Scratch: the order the assignments are processed in, and their last codes.
    order: Vec<usize>,
    codes: Vec<Code>,
    torus_candidates: Vec<torus_choice::Candidate>,
    /// What to keep when OpenSim's passes do not settle.
    pub unsettled: UnsettledPasses,
    /// Tests only: try every torus candidate, as OpenSim's loop does.
    #[cfg(test)]
    exhaustive_torus: bool,
}

/// The bit patterns of two points: a cache key that only identical inputs share.
fn key(a: &Vector3<f64>, b: &Vector3<f64>) -> [u64; 6] {
    [a.x.to_bits(), a.y.to_bits(), a.z.to_bits(), b.x.to_bits(), b.y.to_bits(), b.z.to_bits()]
}

impl WrapWork {
    /// Ground position of an element as OpenSim's length uses it (frozen for tangent points).
    pub fn ground(&mut self, element: Element, points: &PointInput, wraps: &[WrapInput]) -> Vector3<f64> {
        match element {
            Element::Point(i) => points.positions[i].expect("active point"),
            Element::Tangent { wrap, second } => {
                let t = &mut self.tangents[wrap];
                let k = second as usize;
                let (location, jacobian) = (t.location[k], &t.jacobian[k]);
                t.frozen[k].get_or_insert_with(|| ((wraps[wrap].body_pose * Point3::from(location)).coords, jacobian.clone())).0
            }
        }
    }

    /// The Jacobian (per free coordinate) of an element at its [`WrapWork::ground`] position.
    pub fn ground_jacobian<'s>(&'s self, element: Element, points: &'s PointInput) -> &'s [Vector3<f64>] {
        match element {
            Element::Point(i) => &points.jacobians[i * points.free..(i + 1) * points.free],
            Element::Tangent { wrap, second } => match &self.tangents[wrap].frozen[second as usize] {
                Some((_, jacobian)) => jacobian,
                None => &self.tangents[wrap].jacobian[second as usize],
            },
        }
    }

    /// Current (not frozen) ground position and Jacobian of an element.
    fn current<'s>(&'s self, element: Element, points: &'s PointInput, wraps: &[WrapInput]) -> (Vector3<f64>, &'s [Vector3<f64>]) {
        match element {
            Element::Point(i) => (points.positions[i].expect("active point"), &points.jacobians[i * points.free..(i + 1) * points.free]),
            Element::Tangent { wrap, second } => {
                let t = &self.tangents[wrap];
                ((wraps[wrap].body_pose * Point3::from(t.location[second as usize])).coords, &t.jacobian[second as usize])
            }
        }
    }

    /// The path's length (straight segments between elements, arcs between an assignment's
    /// two tangent points) and, with `moment_arms`, `−dL/dq_free` into it.
    pub fn length(&mut self, points: &PointInput, wraps: &[WrapInput], mut moment_arms: Option<&mut [f64]>) -> f64 {
        if let Some(arms) = moment_arms.as_deref_mut() {
            arms.fill(0.0);
        }
        let mut length = 0.0;
        let mut previous = match self.path.first() {
            Some(&element) => self.ground(element, points, wraps),
            None => return 0.0,
        };
        for k in 1..self.path.len() {
            let position = self.ground(self.path[k], points, wraps);
            let start = std::mem::replace(&mut previous, position);
            if let (Element::Tangent { wrap: a, .. }, Element::Tangent { wrap: b, second }) = (self.path[k - 1], self.path[k]) {
                if same_surface(wraps, a, b) {
                    if second {
                        length += self.tangents[b].arc;
                        if let Some(arms) = moment_arms.as_deref_mut() {
                            for (arm, rate) in arms.iter_mut().zip(&self.tangents[b].arc_rate) {
                                *arm -= rate;
                            }
                        }
                    }
                    continue;
                }
            }
            let segment = position - start;
            let distance = segment.norm();
            length += distance;
            if let Some(arms) = moment_arms.as_deref_mut() {
                if distance > 1e-12 {
                    let direction = segment / distance;
                    let (ja, jb) = (self.ground_jacobian(self.path[k - 1], points), self.ground_jacobian(self.path[k], points));
                    for (j, arm) in arms.iter_mut().enumerate() {
                        *arm -= direction.dot(&(jb[j] - ja[j]));
                    }
                }
            }
        }
        length
    }

    /// Builds the path from the active points and wraps it; returns its length, and its moment
    /// arms into `moment_arms` (one per free coordinate).
    pub fn apply(&mut self, points: &PointInput, wraps: &[WrapInput], moment_arms: &mut [f64]) -> f64 {
        self.wrap_path(points, wraps, true);
        self.length(points, wraps, Some(moment_arms))
    }

    /// Builds and wraps the path as [`WrapWork::apply`] does, in `f64` only: the same choices,
    /// tangent points and length, without their rates (tangent Jacobians and arc rates are left
    /// empty, and `points.jacobians` is not read).
    pub fn apply_geometry(&mut self, points: &PointInput, wraps: &[WrapInput]) -> f64 {
        self.wrap_path(points, wraps, false);
        self.length(points, wraps, None)
    }

    /// OpenSim's passes over the assignments; `derivatives`: record each chosen wrap's rates.
    /// With [`UnsettledPasses::Shortest`], passes that do not settle are repeated up to the
    /// shortest state they visited (they are deterministic).
    fn wrap_path(&mut self, points: &PointInput, wraps: &[WrapInput], derivatives: bool) {
        self.seen.clear();
        self.seen_dual.clear();
        let passes = match wraps.len() {
            0 => 0,
            1 => 1,
            _ => MAX_PASSES,
        };
        let mut lengths = [f64::INFINITY; MAX_PASSES];
        let unsettled = self.passes(points, wraps, derivatives, passes, &mut lengths);
        if let (Unsettled::Yes, UnsettledPasses::Shortest) = (unsettled, self.unsettled) {
            let shortest = (0..passes).min_by(|&a, &b| lengths[a].total_cmp(&lengths[b])).unwrap_or(0);
            if shortest + 1 < passes {
                self.passes(points, wraps, derivatives, shortest + 1, &mut lengths);
            }
        }
    }

    /// Up to `passes` of OpenSim's passes from the straight path; the length after each into
    /// `lengths`. `Unsettled::Yes` when the last pass still changed the length by 0.5 mm or more.
    fn passes(&mut self, points: &PointInput, wraps: &[WrapInput], derivatives: bool, passes: usize, lengths: &mut [f64; MAX_PASSES]) -> Unsettled {
        self.path.clear();
        self.path.extend((0..points.positions.len()).filter(|&i| points.positions[i].is_some()).map(Element::Point));
        self.tangents.clear();
        self.tangents.resize(wraps.len(), TangentPoints::default());
        let count = wraps.len();
        let single_wrap = count == 1;
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        order.extend(0..count);
        let mut codes = std::mem::take(&mut self.codes);
        codes.clear();
        codes.resize(count, Code::NoWrap);
        let mut last_length = f64::INFINITY;
        let mut unsettled = Unsettled::No;
        'passes: for (pass, slot) in lengths.iter_mut().enumerate().take(passes) {
            for i in 0..count {
                let k = order[i];
                codes[i] = Code::NoWrap;
                self.remove(k);
                if !wraps[k].surface.active {
                    continue;
                }
                match self.process(k, points, wraps, single_wrap, derivatives) {
                    Some(code) => codes[i] = code,
                    None => break 'passes, // no active point in range: OpenSim stops wrapping here
                }
            }
            let length = self.length(points, wraps, None);
            *slot = length;
            if (length - last_length).abs() < 0.0005 {
                break;
            }
            if pass + 1 == MAX_PASSES {
                unsettled = Unsettled::Yes;
            }
            last_length = length;
            if pass == 0 && count > 1 && codes[0] == Code::NoWrap && codes[1] == Code::Inside {
                order.swap(0, 1);
                self.remove(0);
            }
        }
        self.order = order;
        self.codes = codes;
        unsettled
    }

    fn remove(&mut self, wrap: usize) {
        if let Some(k) = self.path.iter().position(|e| *e == Element::Tangent { wrap, second: false }) {
            let end = (k + 2).min(self.path.len());
            self.path.drain(k..end);
        }
    }

    /// Wraps assignment `k` over the current path; `None` when its range has no active point.
    fn process(&mut self, k: usize, points: &PointInput, wraps: &[WrapInput], single_wrap: bool, derivatives: bool) -> Option<Code> {
        let input = &wraps[k];
        let positions = points.positions;
        let last = input.last.min(positions.len() - 1);
        let start_point = (input.first..=last).find(|&j| positions[j].is_some())?;
        let end_point = (input.first..=last).rev().find(|&j| positions[j].is_some())?;
        let start = self.path.iter().position(|e| *e == Element::Point(start_point))?;
        let end = self.path.iter().position(|e| *e == Element::Point(end_point))?;
        let surface_pose = input.body_pose * input.surface.placement;
        #[cfg(test)]
        let pruned = !self.exhaustive_torus;
        #[cfg(not(test))]
        let pruned = true;
        let (code, best) = if pruned && matches!(input.surface.shape, WrapShape::Torus { .. }) {
            self.choose_torus_segment(k, start..end, points, wraps, single_wrap, &surface_pose)
        } else {
            self.choose_segment(k, start..end, points, wraps, single_wrap, &surface_pose)
        };
        if let Some((p, outcome)) = best {
            if derivatives {
                self.record(k, p, points, wraps, single_wrap, &surface_pose);
            } else if let Some(t) = outcome.tangents() {
                self.record_value(k, t, input.surface);
            }
            self.path.insert(p + 1, Element::Tangent { wrap: k, second: false });
            self.path.insert(p + 2, Element::Tangent { wrap: k, second: true });
        }
        Some(code)
    }

    /// OpenSim's choice of the segment (index into the path, from `segments`) assignment `k`
    /// wraps: the first mandatory wrap, else the usable one adding the least length; with the
    /// return code of the last segment tried.
    fn choose_segment(
        &mut self,
        k: usize,
        segments: std::ops::Range<usize>,
        points: &PointInput,
        wraps: &[WrapInput],
        single_wrap: bool,
        surface_pose: &Isometry3<f64>,
    ) -> (Code, Option<(usize, Outcome<f64>)>) {
        let input = &wraps[k];
        let to_local = |x: &Vector3<f64>| V3::<f64>::from_value(&surface_pose.inverse_transform_point(&Point3::from(*x)).coords);
        let mut code = Code::NoWrap;
        let mut best: Option<(usize, Outcome<f64>)> = None;
        let mut least_change = f64::INFINITY;
        for p in segments {
            let (a, b) = (self.path[p], self.path[p + 1]);
            if self.is_arc(p, wraps) {
                continue; // another assignment's arc
            }
            let (pa, pb) = (self.current(a, points, wraps).0, self.current(b, points, wraps).0);
            let id = key(&pa, &pb);
            let outcome = match self.seen.iter().find(|(w, kk, _)| *w == k && *kk == id) {
                Some((_, _, outcome)) => *outcome,
                None => {
                    let outcome = input.surface.wrap_local(to_local(&pa), to_local(&pb), input.method, single_wrap);
                    self.seen.push((k, id, outcome));
                    outcome
                }
            };
            code = outcome.code();
            match outcome {
                Outcome::Mandatory(_) => {
                    best = Some((p, outcome));
                    break;
                }
                Outcome::Wrapped(Some(t)) => {
                    let change = self.length_change((a, b), &t, surface_pose, points, wraps);
                    if change < least_change {
                        least_change = change;
                        best = Some((p, outcome));
                    }
                }
                _ => {}
            }
        }
        (code, best)
    }

    /// Whether path segment `p` is the arc between an assignment's two tangent points.
    fn is_arc(&self, p: usize, wraps: &[WrapInput]) -> bool {
        match (self.path[p], self.path[p + 1]) {
            (Element::Tangent { wrap: wa, .. }, Element::Tangent { wrap: wb, .. }) => same_surface(wraps, wa, wb),
            _ => false,
        }
    }

    /// The change in length when segment `a`–`b` wraps with tangent points `t` (surface frame),
    /// measured from the elements' [`WrapWork::ground`] positions, as OpenSim compares wraps.
    fn length_change(
        &mut self,
        (a, b): (Element, Element),
        t: &super::Tangents<f64>,
        surface_pose: &Isometry3<f64>,
        points: &PointInput,
        wraps: &[WrapInput],
    ) -> f64 {
        let r1 = surface_pose * Point3::from(t.r1.value());
        let r2 = surface_pose * Point3::from(t.r2.value());
        let (ga, gb) = (self.ground(a, points, wraps), self.ground(b, points, wraps));
        (ga - r1.coords).norm() + t.arc + (gb - r2.coords).norm() - (ga - gb).norm()
    }

    /// An element's [`WrapWork::ground`] position without freezing it (`None`: a tangent
    /// point not frozen yet, which `ground` would freeze).
    fn frozen_ground(&self, element: Element, points: &PointInput) -> Option<Vector3<f64>> {
        match element {
            Element::Point(i) => points.positions[i],
            Element::Tangent { wrap, second } => self.tangents[wrap].frozen[second as usize].as_ref().map(|(x, _)| *x),
        }
    }

    /// Stores assignment `k`'s tangent points and arc from its `f64` wrap, without rates.
    fn record_value(&mut self, k: usize, t: &super::Tangents<f64>, surface: &Surface) {
        let tangents = &mut self.tangents[k];
        tangents.arc = t.arc;
        tangents.arc_rate.clear();
        for (side, r) in [t.r1, t.r2].into_iter().enumerate() {
            tangents.location[side] = (surface.placement * Point3::from(r.value())).coords;
            tangents.jacobian[side].clear();
        }
    }

    /// Evaluates assignment `k`'s wrap of segment `p` in dual numbers and stores its tangent
    /// points, arc, and their rates.
    fn record(&mut self, k: usize, p: usize, points: &PointInput, wraps: &[WrapInput], single_wrap: bool, surface_pose: &Isometry3<f64>) {
        let input = &wraps[k];
        let n = points.free;
        let rotation = surface_pose.rotation;
        // Endpoints in the surface frame and their rates there: R_GWᵀ (ṗ − body rate at p).
        let mut seeds = [V3::<Dual<6>>::zeros(); 2];
        let mut ends = [Vector3::zeros(); 2];
        let mut input_rates = vec![[0.0; 6]; n];
        for (side, element) in [self.path[p], self.path[p + 1]].into_iter().enumerate() {
            let (position, jacobian) = self.current(element, points, wraps);
            ends[side] = position;
            let local = surface_pose.inverse_transform_point(&Point3::from(position)).coords;
            seeds[side] = V3::new(Dual::input(local.x, 3 * side), Dual::input(local.y, 3 * side + 1), Dual::input(local.z, 3 * side + 2));
            for j in 0..n {
                let rate = rotation.inverse() * (jacobian[j] - input.body_rate(&position, j));
                input_rates[j][3 * side..3 * side + 3].copy_from_slice(rate.as_slice());
            }
        }
        let id = key(&ends[0], &ends[1]);
        let outcome = match self.seen_dual.iter().find(|(w, kk, _)| *w == k && *kk == id) {
            Some((_, _, outcome)) => *outcome,
            None => {
                let outcome = input.surface.wrap_local(seeds[0], seeds[1], input.method, single_wrap);
                self.seen_dual.push((k, id, outcome));
                outcome
            }
        };
        let Some(t) = outcome.tangents() else {
            return; // cannot happen: the same steps in f64 gave a wrap
        };
        let chain = |d: &[f64; 6], j: usize| d.iter().zip(&input_rates[j]).map(|(a, b)| a * b).sum::<f64>();
        let tangents = &mut self.tangents[k];
        tangents.arc = t.arc.v;
        tangents.arc_rate = (0..n).map(|j| chain(&t.arc.d, j)).collect();
        for (side, r) in [t.r1, t.r2].into_iter().enumerate() {
            let local = r.value();
            tangents.location[side] = (input.surface.placement * Point3::from(local)).coords;
            let ground = (surface_pose * Point3::from(local)).coords;
            tangents.jacobian[side] = (0..n)
                .map(|j| {
                    let local_rate = Vector3::new(chain(&r.x.d, j), chain(&r.y.d, j), chain(&r.z.d, j));
                    input.body_rate(&ground, j) + rotation * local_rate
                })
                .collect();
        }
    }
}

fn same_surface(wraps: &[WrapInput], a: usize, b: usize) -> bool {
    std::ptr::eq(wraps[a].surface, wraps[b].surface)
}

/// OpenSim's passes over a path's wrap assignments when it has two or more.
const MAX_PASSES: usize = 8;

/// What a path with two or more wrap assignments keeps when OpenSim's passes do not settle:
/// the length still changes by 0.5 mm or more after the 8th pass, because the passes cycle
/// between states (a wrap engaging in every other pass, its neighbour's arc recomputed for a
/// segment that then disappears). MoBL-ARMS's INFSP does so at shoulder elevation 129.4-130.4°
/// and PECM1 above 179.2°; `docs/wrap_jumps.md` has the cases.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UnsettledPasses {
    /// The state the 8th pass lands in, as OpenSim does: it flips with the pose (INFSP jumps
    /// by 280 mm and back), and can be a mixture no pass measured (a torus arc of 289 mm
    /// between tangent points 7 mm apart).
    #[default]
    LastPass,
    /// The shortest state the passes visited. Wherever the passes settle this is OpenSim's
    /// result; [`crate::PathSet::with_unsettled_passes`] chooses it.
    Shortest,
}

/// Whether OpenSim's passes ended without the length settling.
enum Unsettled {
    Yes,
    No,
}

/// OpenSim's wrap return codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Code {
    /// No wrap.
    NoWrap,
    /// An endpoint inside the surface.
    Inside,
    /// Wrapped (optional).
    Wrapped,
    /// Wrapped (compulsory).
    Mandatory,
}
