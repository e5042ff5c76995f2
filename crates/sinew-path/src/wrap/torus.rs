//! Wrapping a straight segment over a torus, reproducing OpenSim 4.x's `WrapTorus`.
//!
//! OpenSim does no torus geometry: it picks a point `C` on the torus's centre circle near the
//! path's line, puts a straight cylinder of the tube's radius through `C` along the circle's
//! tangent, and wraps over that cylinder on the side facing the torus's hole. Two of its
//! quirks change lengths and are kept: the line search's residual is that of a circle of twice
//! the centre radius, and the search is MINPACK's `lmdif` as OpenSim modified it (fixed
//! 1e-5 difference step), which can stop where the residual is not zero.

use super::cylinder::{self, CylinderWrap};
use super::geometry::{sign, unit};
use super::real::{Real, V3};
use sinew_model::Quadrant;

/// Half-length of the cylinder OpenSim places through the centre-circle point.
const LOCAL_HALF_LENGTH: f64 = 5000.0;

/// Outcome of wrapping a segment over a torus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TorusOutcome<T> {
    /// No point of the line qualifies under the quadrant.
    NoWrap,
    /// The local cylinder does not wrap (OpenSim still reports a wrap, which it never uses).
    Rejected,
    /// Tangent points (torus frame) and arc.
    Wrapped(CylinderWrap<T>),
}

/// Wraps `p1`–`p2` (torus frame) over the torus of tube radius `inner_radius` and centre-circle
/// radius `outer_radius` (OpenSim's names). `single_wrap`: the path has one wrap assignment.
pub fn wrap<T: Real>(inner_radius: f64, outer_radius: f64, quadrant: Quadrant, p1: &V3<T>, p2: &V3<T>, single_wrap: bool) -> TorusOutcome<T> {
    match LocalCylinder::new(outer_radius, quadrant, p1, p2) {
        Some(local) => local.wrap(inner_radius, p1, p2, single_wrap),
        None => TorusOutcome::NoWrap,
    }
}

/// The straight cylinder OpenSim wraps a segment over instead of the torus (torus frame): its
/// axis runs through a point of the centre circle along the circle's tangent there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalCylinder<T> {
    /// The centre-circle point the axis passes through.
    pub centre: V3<T>,
    /// The cylinder frame's axes: `x` towards the torus axis, `y` = −z of the torus, and the
    /// cylinder's axis `z = x × y` (unit).
    pub axes: [V3<T>; 3],
}

impl<T: Real> LocalCylinder<T> {
    /// The local cylinder for `p1`–`p2`, or `None` when no point of their line qualifies under
    /// the quadrant (no wrap).
    pub fn new(outer_radius: f64, quadrant: Quadrant, p1: &V3<T>, p2: &V3<T>) -> Option<Self> {
        let c = centre_circle_point(outer_radius, quadrant, p1, p2)?;
        let x = unit(-c);
        let y = V3::c(0.0, 0.0, -1.0);
        Some(LocalCylinder { centre: c, axes: [x, y, x.cross(&y)] })
    }

    /// Wraps `p1`–`p2` (torus frame) over this cylinder of radius `inner_radius`, on the side
    /// facing the torus's hole.
    pub fn wrap(&self, inner_radius: f64, p1: &V3<T>, p2: &V3<T>, single_wrap: bool) -> TorusOutcome<T> {
        let (c, [x, y, z]) = (self.centre, self.axes);
        let to_local = |p: &V3<T>| {
            let d = *p - c;
            V3::new(x.dot(&d), y.dot(&d), z.dot(&d))
        };
        let (q1, q2) = (to_local(p1), to_local(p2));
        let Ok(local) = cylinder::wrap(inner_radius, LOCAL_HALF_LENGTH, (0, 1.0), &q1, &q2, single_wrap) else {
            return TorusOutcome::Rejected;
        };
        let back = |r: V3<T>| x * r.x + y * r.y + z * r.z + c;
        TorusOutcome::Wrapped(CylinderWrap { r1: back(local.r1), r2: back(local.r2), ..local })
    }
}

/// The point of the centre circle (radius `radius`, z = 0) that OpenSim wraps about: from each
/// end of the line, a search for the line point stationary in its distance to a circle (of
/// twice the radius, as OpenSim's residual has it), then the nearer of the two (or the one on
/// the quadrant's side), projected radially onto the circle.
fn centre_circle_point<T: Real>(radius: f64, quadrant: Quadrant, p1: &V3<T>, p2: &V3<T>) -> Option<V3<T>> {
    let search = |a: &V3<T>, b: &V3<T>| {
        let n = (*b - *a) / (*b - *a).norm();
        let k2 = a.dot(&n) * 2.0;
        let k3 = a.x * n.x + a.y * n.y;
        let k4 = n.x * n.x + n.y * n.y;
        let k5 = a.x * a.x + a.y * a.y;
        let residual = |u: T| (k2 + u * 2.0) - (k4 * u * 2.0 + k3 * 2.0) * (2.0 * radius) / (u * u * k4 + k3 * u * 2.0 + k5).sqrt();
        let u = lmdif_1d(residual);
        let point = *a + n * u;
        let planar = (point.x * point.x + point.y * point.y).sqrt();
        let distance = (point.norm_squared() + radius * radius - planar * (2.0 * radius)).sqrt();
        (point, distance.v())
    };
    let (a1, d1) = search(p1, p2);
    let (a2, d2) = search(p2, p1);
    let (axis, side) = super::quadrant_constraint(quadrant);
    let chosen = if side == 0.0 {
        if d1 < d2 {
            a1
        } else {
            a2
        }
    } else {
        match (sign(a1[axis]) == side, sign(a2[axis]) == side) {
            (true, true) => {
                if d1 < d2 {
                    a1
                } else {
                    a2
                }
            }
            (true, false) => a1,
            (false, true) => a2,
            (false, false) => return None,
        }
    };
    let planar = (chosen.x * chosen.x + chosen.y * chosen.y).sqrt();
    Some(V3::new(chosen.x * radius / planar, chosen.y * radius / planar, T::c(0.0)))
}

/// MINPACK's `lmdif` for one residual in one unknown, started at 0, as OpenSim calls it
/// (ftol = xtol = 1e-4, gtol = 0, at most 500 evaluations, scaling on, step bound factor 0.2)
/// with OpenSim's changes: a forward-difference Jacobian with an absolute step of 1e-5 not
/// counted as evaluations, and a first step bound of 0.2. For one unknown the QR factorisation
/// and the Levenberg-Marquardt parameter search reduce to the scalar steps below. Branches
/// follow the values; with dual numbers the derivatives follow the iterates.
fn lmdif_1d<T: Real>(g: impl Fn(T) -> T) -> T {
    const H: f64 = 1e-5;
    const FACTOR: f64 = 0.2;
    const TOLERANCE: f64 = 1e-4;
    const MAX_EVALUATIONS: usize = 500;
    const EPSILON: f64 = 1.2e-16;
    const TINY: f64 = 1e-38;
    let mut x = T::c(0.0);
    let mut f = g(x);
    let mut evaluations = 1;
    let mut f_norm = f.abs();
    let mut lambda = T::c(0.0);
    let mut first = true;
    let mut x_norm = T::c(0.0);
    let mut scale = T::c(1.0);
    let mut delta = T::c(FACTOR);
    loop {
        let jacobian = (g(x + H) - f) / H;
        if first {
            scale = if jacobian.v() == 0.0 { T::c(1.0) } else { jacobian.abs() };
            x_norm = (scale * x).abs();
            delta = x_norm * FACTOR;
            if delta.v().abs() <= 1e-4 {
                delta = T::c(FACTOR);
            }
        }
        if f.v() == 0.0 || jacobian.v() == 0.0 {
            return x;
        }
        if jacobian.abs().v() > scale.v() {
            scale = jacobian.abs();
        }
        let r = -jacobian;
        let b = -f;
        loop {
            // The step for the current trust region (lmpar).
            let mut s = b / r;
            let mut phi = (scale * s).abs() - delta;
            if phi.v() <= 0.1 * delta.v() {
                lambda = T::c(0.0);
            } else {
                let w = scale / r.abs();
                let mut low = ((phi / delta) / w) / w;
                let gradient = (r * b).abs() / scale;
                let mut high = gradient / delta;
                if high.v() == 0.0 {
                    high = T::c(TINY / delta.v().min(0.1));
                }
                if low.v() > lambda.v() {
                    lambda = low;
                }
                if high.v() < lambda.v() {
                    lambda = high;
                }
                if lambda.v() == 0.0 {
                    lambda = gradient / (scale * s).abs();
                }
                let mut iterations = 0;
                loop {
                    iterations += 1;
                    if lambda.v() == 0.0 {
                        lambda = if TINY > 0.001 * high.v() { T::c(TINY) } else { high * 0.001 };
                    }
                    let sigma = lambda.sqrt() * scale;
                    let (cs, sn) = if r.v().abs() < sigma.v().abs() {
                        let ct = r / sigma;
                        let sn = T::c(0.5) / (ct * ct * 0.25 + 0.25).sqrt();
                        (sn * ct, sn)
                    } else {
                        let tn = sigma / r;
                        let cs = T::c(0.5) / (tn * tn * 0.25 + 0.25).sqrt();
                        (cs, cs * tn)
                    };
                    let r2 = cs * r + sn * sigma;
                    let b2 = cs * b;
                    s = if r2.v() == 0.0 { T::c(0.0) } else { b2 / r2 };
                    let phi_old = phi;
                    phi = (scale * s).abs() - delta;
                    if phi.v().abs() <= 0.1 * delta.v() || (low.v() == 0.0 && phi.v() <= phi_old.v() && phi_old.v() < 0.0) || iterations == 10 {
                        break;
                    }
                    let ds = scale * s;
                    let v = (scale * (ds / ds.abs())) / r2;
                    let correction = ((phi / delta) / v.abs()) / v.abs();
                    if phi.v() > 0.0 && lambda.v() > low.v() {
                        low = lambda;
                    }
                    if phi.v() < 0.0 && lambda.v() < high.v() {
                        high = lambda;
                    }
                    let next = lambda + correction;
                    lambda = if low.v() > next.v() { low } else { next };
                }
            }
            // Try the step.
            let p = -s;
            let x_trial = x + p;
            let p_norm = (scale * p).abs();
            if first && p_norm.v() < delta.v() {
                delta = p_norm;
            }
            let f_trial = g(x_trial);
            evaluations += 1;
            let f_trial_norm = f_trial.abs();
            let actual = if 0.1 * f_trial_norm.v() < f_norm.v() { T::c(1.0) - (f_trial_norm / f_norm).powi(2) } else { T::c(-1.0) };
            let t1 = (r * p).abs() / f_norm;
            let t2 = (lambda.sqrt() * p_norm) / f_norm;
            let predicted = t1 * t1 + t2 * t2 / 0.5;
            let directional = -(t1 * t1 + t2 * t2);
            let ratio = if predicted.v() != 0.0 { actual / predicted } else { T::c(0.0) };
            if ratio.v() <= 0.25 {
                let mut mu = if actual.v() >= 0.0 { T::c(0.5) } else { directional * 0.5 / (directional + actual * 0.5) };
                if 0.1 * f_trial_norm.v() >= f_norm.v() || mu.v() < 0.1 {
                    mu = T::c(0.1);
                }
                let bound = p_norm / 0.1;
                delta = mu * if delta.v() < bound.v() { delta } else { bound };
                lambda /= mu;
            } else if lambda.v() == 0.0 || ratio.v() >= 0.75 {
                delta = p_norm / 0.5;
                lambda *= 0.5;
            }
            if ratio.v() >= 1e-4 {
                x = x_trial;
                f = f_trial;
                f_norm = f_trial_norm;
                x_norm = (scale * x).abs();
                first = false;
            }
            let (a, pr, ra) = (actual.v(), predicted.v(), ratio.v());
            if (a.abs() <= TOLERANCE && pr <= TOLERANCE && 0.5 * ra <= 1.0) || delta.v() <= TOLERANCE * x_norm.v() {
                return x;
            }
            if evaluations >= MAX_EVALUATIONS {
                return x;
            }
            if a.abs() <= EPSILON && pr <= EPSILON && 0.5 * ra <= 1.0 {
                return x;
            }
            if delta.v() <= EPSILON * x_norm.v() {
                return x;
            }
            if ra >= 1e-4 {
                break; // new Jacobian at the new x
            }
        }
    }
}
