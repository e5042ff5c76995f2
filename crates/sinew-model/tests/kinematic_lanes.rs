//! `Skeleton::update_with_motion_lanes` (8 people at once) against `Skeleton::update_with_motion`
//! run person by person: every coordinate, dependence slope, coordinate rate, body pose, body
//! twist (all bodies × all free coordinates, the structurally zero ones included) and body
//! motion of every lane.
//!
//! The lane pass does the single pass's operations in the same order on each lane, so the
//! numbers are asserted *equal* (`==` on `f64`, which takes `+0` and `−0` as equal: where the
//! single pass skips an exact zero, e.g. a twist it tests to be zero, or composes with an
//! identity, the lane pass may add or leave a zero of the other sign). No tolerance.
//!
//! Models: the embedded MoBL-ARMS (spline couplings, spline wrist axes) and Arm26, and Arm26
//! given what neither has (a child frame offset, a translation axis on a polynomial in a moving
//! frame, a constant rotation axis), so that every branch of the pass is exercised. Poses are seeded uniform draws
//! over each free coordinate's range widened by 10% at each end (so the coupling splines' end
//! knots are crossed), speeds uniform in ±6 rad/s.

mod common;

use common::{lane, models, random_people, LANES};
use sinew_model::kinematics::BodyMotion;
use sinew_model::Skeleton;

#[test]
fn every_lane_equals_the_single_person_pass() {
    for (name, model) in models() {
        let skeleton = Skeleton::new(&model).unwrap();
        let (n, bodies, coordinates) = (skeleton.free_coordinates().len(), skeleton.body_names().len(), skeleton.coordinate_names().len());
        let mut lanes = skeleton.new_lane_state::<LANES>();
        let mut single = skeleton.new_state();
        let mut motions = vec![BodyMotion::default(); bodies];
        let mut seed = 17u64;
        let mut compared = 0usize;
        for _ in 0..60 {
            let (free, speeds) = random_people(&model, &skeleton, &mut seed);
            skeleton.update_with_motion_lanes(&free, &speeds, &mut lanes);
            for l in 0..LANES {
                skeleton.update_with_motion(&lane(&free, l), &lane(&speeds, l), &mut single, &mut motions);
                for c in 0..coordinates {
                    assert_eq!(lanes.coordinate(c).0[l], single.q[c], "{name}: coordinate {c}, lane {l}");
                    assert_eq!(lanes.dependence(c).map(|(j, slope)| (j, slope.0[l])), single.dependence[c], "{name}: dependence of {c}, lane {l}");
                    let rate = lanes.coordinate_rate(c);
                    assert_eq!([rate[0].0[l], rate[1].0[l]], single.coordinate_rate(c), "{name}: rate of {c}, lane {l}");
                }
                for b in 0..bodies {
                    assert_eq!(lanes.pose_of(b, l), single.poses[b], "{name}: pose of body {b}, lane {l}");
                    for j in 0..n {
                        assert_eq!(lanes.twist_of(b, j, l), *single.twist(b, j), "{name}: twist of body {b} for {j}, lane {l}");
                    }
                    assert_eq!(lanes.motion_of(b, l), motions[b], "{name}: motion of body {b}, lane {l}");
                }
                compared += 1;
            }
        }
        let structural = (0..bodies).map(|b| lanes.moving_columns(b).len()).sum::<usize>();
        println!("{name}: {compared} people equal to the single pass; {structural} of {} twists can be non-zero", bodies * n);
    }
}

/// Every number of the state, as bits (so that a zero's sign counts here).
fn bits(state: &sinew_model::KinematicLanes<LANES>, l: usize, skeleton: &Skeleton) -> Vec<u64> {
    let mut out = Vec::new();
    for c in 0..skeleton.coordinate_names().len() {
        out.push(state.coordinate(c).0[l].to_bits());
        out.extend(state.coordinate_rate(c).iter().map(|r| r.0[l].to_bits()));
    }
    for b in 0..skeleton.body_names().len() {
        let pose = state.pose_of(b, l);
        out.extend(pose.translation.vector.iter().chain(pose.rotation.coords.iter()).map(|v| v.to_bits()));
        for j in 0..skeleton.free_coordinates().len() {
            let twist = state.twist_of(b, j, l);
            out.extend(twist.angular.iter().chain(twist.linear.iter()).map(|v| v.to_bits()));
        }
        let m = state.motion_of(b, l);
        out.extend([m.angular_velocity, m.angular_acceleration, m.velocity, m.acceleration].iter().flat_map(|v| v.iter().map(|x| x.to_bits())));
    }
    out
}

#[test]
fn a_lane_depends_only_on_its_own_person() {
    for (name, model) in models() {
        let skeleton = Skeleton::new(&model).unwrap();
        let mut seed = 5u64;
        let (free, speeds) = random_people(&model, &skeleton, &mut seed);
        let mut first = skeleton.new_lane_state::<LANES>();
        skeleton.update_with_motion_lanes(&free, &speeds, &mut first);
        for kept in [0, 3, LANES - 1] {
            // Every other person replaced by a new draw (and the state reused from another batch).
            let (mut other_free, mut other_speeds) = random_people(&model, &skeleton, &mut seed);
            for j in 0..free.len() {
                other_free[j].0[kept] = free[j].0[kept];
                other_speeds[j].0[kept] = speeds[j].0[kept];
            }
            let mut second = skeleton.new_lane_state::<LANES>();
            skeleton.update_with_motion_lanes(&speeds, &free, &mut second);
            skeleton.update_with_motion_lanes(&other_free, &other_speeds, &mut second);
            assert_eq!(bits(&second, kept, &skeleton), bits(&first, kept, &skeleton), "{name}: lane {kept}");
        }
    }
}
