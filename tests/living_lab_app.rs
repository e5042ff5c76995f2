//! The app of `examples/living_lab_app.rs`, run as its README shows: the person takes the
//! door's handle at 4 s and leads it along its rail; in 10 s the door opens at least 0.3 m with
//! the hand pulling on the handle harder than the door's 15 N of friction.

#[allow(dead_code)] // the example's `main`
#[path = "../examples/living_lab_app.rs"]
mod example;

use sinew::lab_ecs::DoorState;

#[test]
fn the_example_app_opens_the_door() {
    let (mut app, door, person) = example::build_app().unwrap();
    let status = example::run(&mut app, person, 10.0);
    assert_eq!(status.error, None);
    assert_eq!(status.ticks, 10_000);
    let opening = app.world().get::<DoorState>(door).unwrap().opening;
    let peak = app.world().resource::<example::PeakHandleForce>().0;
    println!("door opened {opening:.3} m, peak handle force {peak:.1} N; warnings {:?}", status.warnings);
    assert!(opening >= 0.3, "the door opened {opening} m");
    assert!(peak > 15.0, "peak handle force {peak} N");
}
