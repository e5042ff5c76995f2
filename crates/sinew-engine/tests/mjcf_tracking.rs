//! Computed muscle control on MyoArm (`sinew_engine::mjcf::MjcfComputedMuscleControl`): its 63
//! MuJoCo muscles hold a fist and follow a motion of the elbow, the forearm and the digits.
//!
//! Figures (2026-12-24, the file's 2 ms step): the elbow 0.021°, pro_sup 0.19°, the wrist
//! 0.39°/0.63° RMS; the digits 0.1-6.5° RMS but the distal interphalangeal joints of the
//! middle, ring and little fingers 9.6-12.9°, the same whether the fist closes in 1, 2 or 4 s.
//! Why: MyoArm's finger joints are damping-dominated (0.05 N m s/rad on 1e-4 kg m² of
//! armature), so their speeds follow their torques, and a distal joint closing at two thirds of
//! its proximal joint's speed needs a distal:proximal torque ratio of 2/3 that the muscles
//! cannot make: FDP, the one distal flexor, gives 0.35 (its moment arms 2.7 and 7.6 mm, MuJoCo's
//! `actuator_moment` at rest), FDS flexes the proximal joint only, EDC extends both, and the
//! intrinsics (LU_RB, UI_UB) extend the proximal joint by 1.3 mm of moment arm against 3-4.6 mm
//! of knuckle flexion (MuJoCo 4.0 agrees: FDP3 alone at 0.3 or 1.0 closes the distal joint at
//! 0.29 of the proximal joint's speed until that reaches its limit). The optimiser's residuals
//! show it; static fists are held exactly. The
//! thumb, held, drifts 2.5-3.9° as the wrist turns under its tendons.

use sinew_engine::mjcf::{MjcfArm, MjcfComputedMuscleControl, MjcfSimulation};
use sinew_engine::{CmcGains, TargetFrame};
use std::sync::Arc;

fn myoarm() -> MjcfSimulation {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");
    let model = sinew_mjcf::import_file(file).expect("MyoArm imports");
    MjcfSimulation::new(Arc::new(MjcfArm::new(&model).expect("MyoArm compiles")))
}

/// The finger's coordinates' residual scale: a hand's torques are hundredths of a N m.
fn gains() -> CmcGains {
    CmcGains { residual_scale: 1e-3, ..CmcGains::default() }
}

/// The target at `t`: the start pose plus, per moving coordinate, `amplitude·(1 − cos ωt)/2`.
fn target_at(start: &[f64], amplitudes: &[f64], omega: f64, t: f64, frame: &mut TargetFrame) {
    for j in 0..start.len() {
        let a = amplitudes[j] * 0.5;
        frame.pose[j] = start[j] + a * (1.0 - (omega * t).cos());
        frame.velocity[j] = a * omega * (omega * t).sin();
        frame.acceleration[j] = a * omega * omega * (omega * t).cos();
    }
}

/// Pearson's correlation of two series.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let (va, vb): (f64, f64) = (a.iter().map(|x| (x - ma).powi(2)).sum(), b.iter().map(|y| (y - mb).powi(2)).sum());
    cov / (va * vb).sqrt()
}

#[test]
fn myoarms_muscles_follow_the_elbow_forearm_wrist_and_fingers() {
    let mut sim = myoarm();
    let arm = sim.arm().clone();
    let names = arm.free_names().to_vec();
    let n = names.len();
    let start: Vec<f64> = sim.coordinates().to_vec();
    // Twice in 4 s: the elbow flexes by 57°, the forearm turns 34°, the wrist stays; every
    // finger closes (MCP 57°, PIP 52°, DIP 34°: the distal joint two thirds of the proximal,
    // as a hand's oblique retinacular ligament couples them) and opens.
    let amplitude = |name: &str| match name {
        "elbow_flexion_r" => 1.0,
        "pro_sup_r" => 0.6,
        n if n.starts_with("mcp") && n.contains("flexion") => 1.0,
        n if n.starts_with("pm") => 0.9,
        n if n.starts_with("md") => 0.6,
        _ => 0.0,
    };
    let amplitudes: Vec<f64> = names.iter().map(|n| amplitude(n)).collect();
    let mut cmc = MjcfComputedMuscleControl::new(&sim, gains());
    let mut frame = TargetFrame { pose: vec![0.0; n], velocity: vec![0.0; n], acceleration: vec![0.0; n], lengths: Vec::new() };
    let mut controls = vec![0.0; arm.muscle_names().len()];
    let omega = std::f64::consts::TAU / 2.0;
    let steps = (4.0 / arm.timestep()).round() as usize;
    let (mut simulated, mut targets) = (vec![Vec::new(); n], vec![Vec::new(); n]);
    for _ in 0..steps {
        target_at(&start, &amplitudes, omega, sim.time(), &mut frame);
        cmc.controls(&sim, &frame, &mut controls);
        sim.set_controls(&controls).unwrap();
        sim.step().unwrap();
        target_at(&start, &amplitudes, omega, sim.time(), &mut frame);
        for j in 0..n {
            simulated[j].push(sim.coordinates()[j]);
            targets[j].push(frame.pose[j]);
        }
    }
    assert_eq!(cmc.residual_summary().failures, 0);
    let rms = |j: usize| (simulated[j].iter().zip(&targets[j]).map(|(s, t)| (s - t).powi(2)).sum::<f64>() / steps as f64).sqrt().to_degrees();
    for j in 0..n {
        println!("{:22} {:7.3}° RMS  largest residual {:.4} N m", names[j], rms(j), cmc.residual_summary().largest[j].0);
    }
    // The arm's coordinates within 1° RMS (issue 19's forward bar), those held among them too.
    for name in ["elv_angle_r", "shoulder_elv_r", "shoulder_rot_r", "elbow_flexion_r", "pro_sup_r", "deviation_r", "flexion_r"] {
        let j = names.iter().position(|n| n == name).unwrap();
        assert!(rms(j) < 1.0, "{name}: {:.3}° RMS", rms(j));
    }
    // Every finger's moving joints close and open with the target: their correlation with it
    // is 0.888-1.000 here (the distal joints of the middle and ring fingers lowest: they close
    // about half as far as asked), guarded at 0.8.
    for j in (0..n).filter(|&j| amplitudes[j] != 0.0 && !names[j].contains("elbow") && !names[j].contains("pro_sup")) {
        let r = correlation(&simulated[j], &targets[j]);
        println!("{:22} r = {r:.3}", names[j]);
        assert!(r > 0.8, "{}: correlation {r:.3} with its target", names[j]);
    }
}

#[test]
fn a_static_fist_is_held_with_no_residual() {
    let mut sim = myoarm();
    let arm = sim.arm().clone();
    let names = arm.free_names().to_vec();
    let n = names.len();
    for (mcp, pip, dip) in [(1.0, 0.9, 0.6), (1.0, 0.9, 0.9), (0.3, 0.3, 0.3)] {
        let mut q = vec![0.0; n];
        for (j, name) in names.iter().enumerate() {
            q[j] = match name {
                n if n.starts_with("mcp") && n.contains("flexion") => mcp,
                n if n.starts_with("pm") => pip,
                n if n.starts_with("md") => dip,
                _ => 0.0,
            };
        }
        sim.set_state(&q, &vec![0.0; n]).unwrap();
        sim.set_activations(&vec![0.0; arm.muscle_names().len()]).unwrap();
        let mut cmc = MjcfComputedMuscleControl::new(&sim, gains());
        let frame = TargetFrame { pose: q.clone(), velocity: vec![0.0; n], acceleration: vec![0.0; n], lengths: Vec::new() };
        let mut controls = vec![0.0; arm.muscle_names().len()];
        for _ in 0..500 {
            cmc.controls(&sim, &frame, &mut controls);
            sim.set_controls(&controls).unwrap();
            sim.step().unwrap();
        }
        // The fingers (index..pinky) held against gravity and the passive forces: each within
        // 0.01° after 1 s, their muscles making the whole demand (residuals below 1e-6 N m).
        // The thumb is not: at MyoArm's reference pose its coordinates need 2-4 mN m the
        // muscles cannot make (the residuals), and as it drifts its tendons move the wrist by
        // hundredths of a degree (printed).
        let first_finger = names.iter().position(|n| n == "mcp2_flexion_r").unwrap();
        let worst_rest = (0..first_finger).map(|j| (sim.coordinates()[j] - q[j]).abs().to_degrees()).fold(0.0, f64::max);
        println!("fist {mcp}/{pip}/{dip}: the arm, wrist and thumb within {worst_rest:.3}°");
        for j in first_finger..n {
            let error = (sim.coordinates()[j] - q[j]).abs().to_degrees();
            assert!(error < 0.01, "fist {mcp}/{pip}/{dip}: {} off by {error:.4}°", names[j]);
            assert!(cmc.residuals()[j].abs() < 1e-6, "fist {mcp}/{pip}/{dip}: {} residual {:.2e} N m", names[j], cmc.residuals()[j]);
        }
    }
}
