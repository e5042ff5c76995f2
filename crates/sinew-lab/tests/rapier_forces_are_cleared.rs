//! Forces pushed onto rapier bodies are cleared every step, torques included. rapier's
//! `add_force_at_point` adds to a body's user force and user torque, and `reset_forces` clears
//! only the force: clearing that alone lets a force couple's torque pile up step after step (the
//! energy pumping DESIGN.md describes). A constant couple on a free body must give the closed form
//! `ω(t) = I⁻¹ τ t`, not a quadratic growth.

use rapier3d_f64::prelude::Vector;
use sinew_lab::parse;
use sinew_lab::scene::Scene;

#[test]
fn a_constant_couple_spins_a_free_bar_as_the_closed_form_says() {
    let scenario = r#"(name: "couple", duration: 1.0, motion: Scripted(keyframes: [(time: 0.0, degrees: {})]), objects: [Barbell((name: "bar", mass: 5.0))])"#;
    let loaded = parse(scenario, "couple.ron", std::env::temp_dir()).unwrap();
    let dt = 1e-3;
    let mut scene = Scene::new(&loaded, Vector::new(0.0, 1.0, 0.0), dt).unwrap();
    scene.world.gravity = Vector::ZERO;
    let bar = scene.barbells[0].body;
    // A couple about the bar's long axis' normal: ±10 N along x at ±0.3 m along z.
    let (f, arm) = (10.0, 0.3);
    // The bar is a solid cylinder, 1.2 m long along z, radius 14 mm, 5 kg: about y,
    // I = m (3r² + L²) / 12.
    let inertia = 5.0 * (3.0 * 0.014f64.powi(2) + 1.2f64.powi(2)) / 12.0;
    for _ in 0..1000 {
        scene.clear_forces();
        let centre = scene.world.bodies[bar].center_of_mass();
        scene.push(bar, Vector::new(f, 0.0, 0.0), centre + Vector::new(0.0, 0.0, arm));
        scene.push(bar, Vector::new(-f, 0.0, 0.0), centre + Vector::new(0.0, 0.0, -arm));
        scene.world.step();
    }
    let omega = scene.world.bodies[bar].angvel();
    let torque = 2.0 * f * arm; // about +y: (0,0,0.3) × (10,0,0) = (0, 3, 0), twice
    let expected = torque / inertia * 1.0;
    println!("after 1 s: ω_y {:.4} rad/s, closed form {expected:.4} rad/s (I_yy {inertia:.4} kg m²)", omega.y);
    assert!((omega.y - expected).abs() < 0.01 * expected, "ω_y {} vs {expected}", omega.y);
    assert!(omega.x.abs() < 1e-9 && omega.z.abs() < 1e-9);
    assert!(scene.world.bodies[bar].linvel().length() < 1e-9, "a couple has no net force");
}
