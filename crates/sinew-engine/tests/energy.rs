//! Energy behaviour of the engine's default integrator (and RK4's) at the article's 1 kHz.

mod common;

use sinew_engine::{Integrator, SimulationOptions};

/// The free swing's start: the arm raised and bent, released at rest.
const START: [f64; 7] = [1.2, 0.7, 0.3, 1.0, 0.2, 0.15, -0.4];

/// Ten seconds of the MoBL-ARMS arm released at rest from `start`, no muscles, no damping, no
/// limits, at dt = 1 ms under `integrator`: the start's total energy, the most gained and lost
/// (J), the kinetic energy's peak (J) and the mean substeps per tick.
fn free_swing(integrator: Integrator, start: &[f64]) -> (f64, f64, f64, f64, f64) {
    let options = SimulationOptions { muscles: false, limits: false, damping: 0.0, integrator, ..SimulationOptions::default() };
    let mut sim = common::simulation(options);
    sim.set_state(start, &[0.0; 7]).unwrap();
    let energy = sim.mechanical_energy();
    let (mut highest, mut lowest, mut kinetic_peak, mut substeps) = (energy, energy, 0.0f64, 0usize);
    for _ in 0..10_000 {
        sim.step().expect("a passive arm does not diverge");
        let e = sim.mechanical_energy();
        highest = highest.max(e);
        lowest = lowest.min(e);
        kinetic_peak = kinetic_peak.max(e - sim.bodies().potential_energy(sim.kinematic_state()));
        substeps += sim.last_substeps();
    }
    (energy, highest - energy, energy - lowest, kinetic_peak, substeps as f64 / 10_000.0)
}

/// Issue 8's bars on a free swing: any gain below 1% of the start's total energy, and what is
/// lost (integration error) below 1% of the motion's kinetic peak.
fn check(name: &str, (start, gained, lost, kinetic_peak, substeps): (f64, f64, f64, f64, f64)) {
    println!("{name}: 10 s at 1 ms: start {start:.5} J, gained at most {gained:.3e} J, lost at most {lost:.3e} J, kinetic peak {kinetic_peak:.3} J, {substeps:.2} substeps per tick");
    assert!(kinetic_peak > 0.5, "the arm should swing");
    assert!(gained < 0.01 * start.abs(), "{name} gained {gained} J of {start} J");
    assert!(lost < 0.01 * kinetic_peak, "{name} lost {lost} J");
}

/// The free swing of [`free_swing`] must not gain energy beyond 1% of the start's total (issue
/// 8), under the default integrator (the generalized-α method), RK4, Verlet and the kick and
/// [`Integrator::IMPLICIT_FAST`]. Without limits the wrist leaves its range and whips round
/// (hundreds of rad/s on 1e-5 kg m²), which is where a fixed 1 ms step gains energy; all four
/// substep there (every one but RK4 hands such ticks to RK4's substeps of 0.01 rad).
#[test]
fn a_free_arm_swinging_for_ten_seconds_does_not_gain_energy() {
    for (name, integrator) in [
        ("generalized-α (the default)", Integrator::default()),
        ("RK4", Integrator::RUNGE_KUTTA_4),
        ("Verlet, kick", Integrator::VERLET_KICK),
        ("implicit fast", Integrator::IMPLICIT_FAST),
    ] {
        check(name, free_swing(integrator, &START));
    }
}

/// The whip is chaotic, so one start says little: the default holds both bars from five more
/// starts, shoulder_elv, elbow and flexion moved by 0.01-0.05 rad. How its hand-over was chosen
/// (measured 2026-12-24 on these six and eight more, each other coordinate moved by ±0.02-0.03
/// rad): one or two generalized-α steps a tick up to 0.01 rad each, RK4's substeps beyond,
/// held all 14 (at most 0.75% gained, 0.33% lost); handing every tick over 0.01 rad to RK4
/// failed 2 of the 8; up to three steps held all 14, up to four failed 1 of 6, up to eight 1,
/// steps alone (no RK4) 4; one step trusted up to 0.015 rad failed 1 of 6, up to 0.02 rad 3.
/// RK4, the default before, gains 1.17% from the fourth start.
#[test]
fn the_default_holds_the_energy_bars_from_six_starts() {
    for (k, (coordinate, moved)) in [(1, 0.01), (3, 0.02), (6, 0.03), (1, 0.04), (3, 0.05)].into_iter().enumerate() {
        let mut start = START;
        start[coordinate] += moved;
        check(&format!("start {}: coordinate {coordinate} + {moved} rad", k + 2), free_swing(Integrator::default(), &start));
    }
}

/// With every muscle at a constant excitation, damping and the limit springs, the motion stays
/// bounded: no runaway speeds.
#[test]
fn constant_excitation_with_damping_stays_bounded() {
    let options = SimulationOptions { damping: 0.2, ..SimulationOptions::default() };
    let mut sim = common::simulation(options);
    sim.set_excitations(&[0.3; 50]).unwrap();
    let mut fastest = 0.0f64;
    for _ in 0..2000 {
        sim.step().expect("stays finite");
        fastest = fastest.max(sim.speeds().iter().fold(0.0f64, |m, v| m.max(v.abs())));
    }
    let final_speed = sim.speeds().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!("2 s at u = 0.3: fastest coordinate {fastest:.2} rad/s, at the end {final_speed:.3} rad/s; q {:.3?}", sim.coordinates());
    // A human arm's joints move below ~30 rad/s; a runaway would grow without bound.
    assert!(fastest < 30.0, "fastest {fastest} rad/s");
}
