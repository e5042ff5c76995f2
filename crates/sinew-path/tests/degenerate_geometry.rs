//! Degenerate geometry never yields NaN: a path point exactly on a wrap surface, a segment
//! through a sphere's centre, zero-length segments. Each case runs over every shape, every
//! ellipsoid method, with and without a quadrant, in f64 and in dual numbers (the moment-arm
//! path); the outcome must be "no wrap" or a wrap whose tangent points, arc length and
//! derivatives are all finite.

use nalgebra::{Isometry3, Vector3};
use sinew_model::{Quadrant, WrapMethod, WrapShape};
use sinew_path::wrap::apply::{PointInput, WrapInput, WrapWork};
use sinew_path::wrap::real::{Dual, Real, V3};
use sinew_path::wrap::{Outcome, Surface};

fn surfaces() -> Vec<Surface> {
    let shapes = [
        WrapShape::Sphere { radius: 0.05 },
        WrapShape::Cylinder { radius: 0.05, length: 0.2 },
        WrapShape::Ellipsoid { radii: [0.05, 0.03, 0.04] },
        WrapShape::Ellipsoid { radii: [0.05, 0.05, 0.05] },
        WrapShape::Torus { inner_radius: 0.01, outer_radius: 0.05 },
    ];
    let mut all = Vec::new();
    for shape in shapes {
        for quadrant in [Quadrant::All, Quadrant::PosX, Quadrant::NegY, Quadrant::PosZ] {
            all.push(Surface { body: None, placement: Isometry3::identity(), shape: shape.clone(), quadrant, active: true });
        }
    }
    all
}

fn finite_outcome<T: Real>(outcome: &Outcome<T>) -> bool {
    let finite = |x: T| x.v().is_finite();
    match outcome.tangents() {
        Some(t) => [t.r1.x, t.r1.y, t.r1.z, t.r2.x, t.r2.y, t.r2.z, t.arc].into_iter().all(finite),
        None => true,
    }
}

fn dual(p: Vector3<f64>, offset: usize) -> V3<Dual<6>> {
    V3::new(Dual::input(p.x, offset), Dual::input(p.y, offset + 1), Dual::input(p.z, offset + 2))
}

fn dual_finite(outcome: &Outcome<Dual<6>>) -> bool {
    match outcome.tangents() {
        Some(t) => [t.r1.x, t.r1.y, t.r1.z, t.r2.x, t.r2.y, t.r2.z, t.arc].iter().all(|d| d.d.iter().all(|x| x.is_finite())),
        None => true,
    }
}

/// Wraps `p1`–`p2` over every surface; returns how many wrapped.
fn check(case: &str, p1: Vector3<f64>, p2: Vector3<f64>) -> usize {
    let mut wrapped = 0;
    for surface in surfaces() {
        for method in [WrapMethod::Hybrid, WrapMethod::Midpoint, WrapMethod::Axial] {
            for single in [true, false] {
                let plain = surface.wrap_local(V3::<f64>::from_value(&p1), V3::from_value(&p2), method, single);
                assert!(finite_outcome(&plain), "{case}: {:?} {:?} {method:?}: {plain:?}", surface.shape, surface.quadrant);
                let derivative = surface.wrap_local(dual(p1, 0), dual(p2, 3), method, single);
                assert!(finite_outcome(&derivative) && dual_finite(&derivative), "{case}: {:?} {:?} {method:?}: derivatives", surface.shape, surface.quadrant);
                wrapped += plain.tangents().is_some() as usize;
            }
        }
    }
    wrapped
}

#[test]
fn a_path_point_exactly_on_the_surface() {
    // On the sphere, the cylinder, the ellipsoid's x axis end, the torus tube's inner edge.
    for p1 in [Vector3::new(0.05, 0.0, 0.0), Vector3::new(0.0, 0.05, 0.01), Vector3::new(0.04, 0.0, 0.0)] {
        check("point on surface", p1, Vector3::new(-0.12, 0.01, 0.02));
        check("point on surface", Vector3::new(-0.12, 0.01, 0.02), p1);
    }
}

#[test]
fn a_segment_through_the_centre() {
    check("through centre", Vector3::new(-0.1, 0.0, 0.0), Vector3::new(0.1, 0.0, 0.0));
    // Through the centre of a sphere OpenSim gives up (the wrap plane is undefined): no wrap.
    let sphere = Surface { body: None, placement: Isometry3::identity(), shape: WrapShape::Sphere { radius: 0.05 }, quadrant: Quadrant::All, active: true };
    let outcome = sphere.wrap_local(V3::<f64>::c(-0.1, 0.0, 0.0), V3::c(0.1, 0.0, 0.0), WrapMethod::Hybrid, true);
    assert!(outcome.tangents().is_none(), "{outcome:?}");
    check("through centre, off axis", Vector3::new(-0.1, 0.0, 0.0), Vector3::new(0.1, 1e-12, 0.0));
}

#[test]
fn zero_length_segments() {
    // A zero-length segment crosses no surface, so an unconstrained surface never wraps it. A
    // cylinder with a quadrant forces any segment whose ends are both on the wrong side round
    // the allowed side (OpenSim's rule, kept), zero-length ones included: finite, but a wrap.
    for p in [Vector3::new(0.1, 0.02, 0.0), Vector3::new(0.05, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.0)] {
        check("zero length", p, p);
        for surface in surfaces().iter().filter(|s| s.quadrant == Quadrant::All) {
            let outcome = surface.wrap_local(V3::<f64>::from_value(&p), V3::from_value(&p), WrapMethod::Hybrid, true);
            assert!(outcome.tangents().is_none(), "{:?}: {outcome:?}", surface.shape);
        }
    }
}

#[test]
fn whole_paths_with_coincident_points_and_points_on_surfaces_stay_finite() {
    let shapes = surfaces();
    let points = [
        Some(Vector3::new(-0.1, 0.0, 0.0)),
        Some(Vector3::new(-0.1, 0.0, 0.0)),
        Some(Vector3::new(0.05, 0.0, 0.0)),
        Some(Vector3::new(0.1, 0.0, 0.0)),
        Some(Vector3::new(0.1, 0.0, 0.0)),
    ];
    let free = 2;
    let jacobians = vec![Vector3::new(0.0, 0.01, 0.0); points.len() * free];
    for pair in shapes.chunks(2) {
        let inputs: Vec<WrapInput> = pair
            .iter()
            .map(|surface| WrapInput { surface, body_pose: Isometry3::identity(), twists: &[], first: 0, last: points.len() - 1, method: WrapMethod::Hybrid })
            .collect();
        let mut arms = vec![0.0; free];
        let length = WrapWork::default().apply(&PointInput { positions: &points, jacobians: &jacobians, free }, &inputs, &mut arms);
        assert!(length.is_finite() && arms.iter().all(|a| a.is_finite()), "{:?}: {length} {arms:?}", pair[0].shape);
    }
}
