//! A coordinate pressed onto its limit rests there at zero speed.
//!
//! The limit springs were once left wholly to the integrator's implicit kick: the RK4 stages
//! then accelerated a coordinate held on its limit at the `a` of the forces the spring holds
//! back, and the kick took that speed back together with `h²·a` of position where the stages
//! had moved `h²·a/2`. The coordinate sat still at a speed of `h·a/2`, which a controller reads
//! as motion (the real lab trial under `sinew track`: the elbow on its limit, pro_sup held at
//! −0.7 rad/s and 10° off its target, 7.0° RMS). Held at the tick's start in the smooth forces,
//! the spring balances the others in the stages too.

mod common;

use sinew_engine::SimulationOptions;

#[test]
fn the_elbow_pressed_onto_its_limit_rests_at_zero_speed() {
    // Muscles off, 2 N m s/rad of extra damping to settle the forearm within 3 s.
    let mut sim = common::simulation(SimulationOptions { muscles: false, damping: 2.0, ..SimulationOptions::default() });
    let names = sim.coordinate_names().to_vec();
    let elbow = sim.coordinate_index("elbow_flexion").unwrap();
    // The upper arm raised forward to the horizontal, the forearm let go at 20°: gravity
    // presses it onto its lower limit (it rests 4° in, on the spring's transition).
    let mut start = vec![0.0; names.len()];
    start[sim.coordinate_index("elv_angle").unwrap()] = 90f64.to_radians();
    start[sim.coordinate_index("shoulder_elv").unwrap()] = 90f64.to_radians();
    start[elbow] = 20f64.to_radians();
    sim.set_state(&start, &vec![0.0; start.len()]).unwrap();
    for (i, name) in names.iter().enumerate() {
        if name != "elbow_flexion" {
            sim.lock(i, Some(start[i])).unwrap();
        }
    }
    let dt = sim.options().dt;
    sim.run(3000).unwrap();
    let before = sim.coordinates()[elbow];
    sim.step().unwrap();
    let (after, speed) = (sim.coordinates()[elbow], sim.speeds()[elbow]);
    let moving = (after - before) / dt;
    println!("elbow {:.4}°, speed {speed:.3e} rad/s, moving at {moving:.3e} rad/s", after.to_degrees());
    // At rest both are round-off (3e-15 rad/s); the spring left to the kick gave a speed of
    // −1.9e-2 rad/s with the coordinate still (0.0), 0.065° off the balance.
    assert!(moving.abs() < 1e-9, "the elbow still moves at {moving:.3e} rad/s");
    assert!(speed.abs() < 1e-9, "the elbow rests on its limit at a speed of {speed:.3e} rad/s");
}
