//! The equations of motion in the free coordinates, `M q̈ + C(q, q̇) + ∂V/∂q = τ`, checked
//! against closed forms of mechanics rather than a reference file:
//! - the second-order kinematics (`frame_jets`) against the body Jacobians and against central
//!   differences of body velocities along the motion;
//! - `C` against Lagrange's form `Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q`, evaluated by central differences of
//!   the mass matrix;
//! - energy: the arm swinging under gravity alone, no damping, no limits, integrated finely for
//!   10 s, keeps its total energy (the engine's 1 ms integrator is tested with the engine).

use nalgebra::{DVector, Vector3};
use sinew::dynamics::RigidBodies;
use sinew::model::{embedded, Skeleton};

const FREE: [f64; 7] = [1.2, 0.7, 0.3, 1.0, 0.2, 0.15, -0.4];
const SPEEDS: [f64; 7] = [0.8, -0.5, 1.1, -1.5, 2.0, 0.7, -1.2];

#[test]
fn frame_jets_agree_with_jacobians_and_differences() {
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let mut state = skeleton.new_state();
    skeleton.update(&FREE, &mut state);
    let jets = skeleton.frame_jets(&FREE, &SPEEDS);
    // First order: the jets' velocities are J q̇ (1e-12: the same products, summed differently).
    for (b, jet) in jets.iter().enumerate() {
        let (mut omega, mut v) = (Vector3::zeros(), Vector3::zeros());
        for (j, t) in state.twists(b).iter().enumerate() {
            omega += t.angular * SPEEDS[j];
            v += t.linear * SPEEDS[j];
        }
        assert!((jet.angular_velocity() - omega).norm() < 1e-12 && (jet.p[1] - v).norm() < 1e-12, "body {b}");
        assert!((jet.p[0] - state.poses[b].translation.vector).norm() < 1e-14);
    }
    // Second order: accelerations at q̈ = 0 against central differences of the velocities
    // along q(t) = q + t q̇ (h = 1e-5 s: truncation ~h²·|v'''| ≈ 1e-9).
    let h = 1e-5;
    let at = |t: f64| -> Vec<f64> { FREE.iter().zip(SPEEDS).map(|(q, s)| q + s * t).collect() };
    let (plus, minus) = (skeleton.frame_jets(&at(h), &SPEEDS), skeleton.frame_jets(&at(-h), &SPEEDS));
    for b in 0..jets.len() {
        let a_fd = (plus[b].p[1] - minus[b].p[1]) / (2.0 * h);
        let alpha_fd = (plus[b].angular_velocity() - minus[b].angular_velocity()) / (2.0 * h);
        let (a, alpha) = (jets[b].p[2] * 2.0, jets[b].angular_bias_acceleration());
        assert!((a - a_fd).norm() < 1e-6 * (1.0 + a.norm()), "body {b}: a {a:?} vs {a_fd:?}");
        assert!((alpha - alpha_fd).norm() < 1e-6 * (1.0 + alpha.norm()), "body {b}: alpha {alpha:?} vs {alpha_fd:?}");
    }
}

#[test]
fn bias_forces_equal_lagranges_form() {
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let mass_at = |q: &[f64]| {
        let mut s = skeleton.new_state();
        skeleton.update(q, &mut s);
        bodies.mass_matrix(&s)
    };
    skeleton.update(&FREE, &mut state);
    let c = bodies.bias_forces(&state, &skeleton.frame_jets(&FREE, &SPEEDS));
    let qdot = DVector::from_column_slice(&SPEEDS);
    let h = 1e-6;
    // Ṁ q̇ = Σ_k ∂M/∂q_k q̇_k q̇, and ∂(q̇ᵀ M q̇)/∂q_j, by central differences of M.
    let mut lagrange = DVector::zeros(7);
    let mut m_dot = nalgebra::DMatrix::zeros(7, 7);
    for k in 0..7 {
        let (mut p, mut m) = (FREE.to_vec(), FREE.to_vec());
        p[k] += h;
        m[k] -= h;
        let dm = (mass_at(&p) - mass_at(&m)) / (2.0 * h);
        m_dot += &dm * SPEEDS[k];
        lagrange[k] -= 0.5 * qdot.dot(&(&dm * &qdot));
    }
    lagrange += m_dot * &qdot;
    let scale = c.amax().max(1.0);
    for j in 0..7 {
        assert!((c[j] - lagrange[j]).abs() < 1e-6 * scale, "C[{j}] {} vs Lagrange {}", c[j], lagrange[j]);
    }
}

#[test]
fn the_equations_of_motion_conserve_energy() {
    // The arm released at rest swings under gravity alone (no muscles, damping or limits) for
    // 10 s. Integrated finely (classical RK4, dt = 0.25 ms), the total energy must stay put:
    // this checks M, C and ∂V/∂q together. The engine's own 1 ms integrator is issue 8's:
    // without limits the wrist leaves its range, the deviation coordinate then moves little but
    // proximal_row (1e-5 kg m²), speeds reach 400 rad/s, and explicit schemes at 1 ms gain
    // energy (RK4: +1.1 J) or diverge (semi-implicit Euler).
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let mut q = FREE.to_vec();
    let mut v = vec![0.0; 7];
    let energy = |q: &[f64], v: &[f64], state: &mut sinew::model::KinematicState| {
        skeleton.update(q, state);
        bodies.kinetic_energy(state, v) + bodies.potential_energy(state)
    };
    let acceleration = |q: &[f64], v: &[f64], state: &mut sinew::model::KinematicState| {
        skeleton.update(q, state);
        bodies.accelerations(state, &skeleton.frame_jets(q, v), &DVector::zeros(7)).expect("M is positive definite")
    };
    let start = energy(&q, &v, &mut state);
    let dt = 2.5e-4;
    let (mut highest, mut lowest, mut kinetic_peak, mut swing) = (start, start, 0.0f64, 0.0f64);
    for _ in 0..40_000 {
        let k1v = acceleration(&q, &v, &mut state);
        let q2: Vec<f64> = (0..7).map(|i| q[i] + 0.5 * dt * v[i]).collect();
        let v2: Vec<f64> = (0..7).map(|i| v[i] + 0.5 * dt * k1v[i]).collect();
        let k2v = acceleration(&q2, &v2, &mut state);
        let q3: Vec<f64> = (0..7).map(|i| q[i] + 0.5 * dt * v2[i]).collect();
        let v3: Vec<f64> = (0..7).map(|i| v[i] + 0.5 * dt * k2v[i]).collect();
        let k3v = acceleration(&q3, &v3, &mut state);
        let q4: Vec<f64> = (0..7).map(|i| q[i] + dt * v3[i]).collect();
        let v4: Vec<f64> = (0..7).map(|i| v[i] + dt * k3v[i]).collect();
        let k4v = acceleration(&q4, &v4, &mut state);
        for i in 0..7 {
            q[i] += dt / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        let e = energy(&q, &v, &mut state);
        highest = highest.max(e);
        lowest = lowest.min(e);
        kinetic_peak = kinetic_peak.max(bodies.kinetic_energy(&state, &v));
        swing = swing.max((q[3] - FREE[3]).abs());
    }
    println!(
        "10 s at 0.25 ms: energy {start:.6} J, range [{:+.2e}, {:+.2e}] J about it; kinetic energy peaked at {kinetic_peak:.3} J; elbow swung {swing:.2} rad",
        lowest - start,
        highest - start
    );
    assert!(swing > 0.3 && kinetic_peak > 0.5, "the arm should swing");
    // 1e-3 of the kinetic energy reached. What is seen is RK4's own error (it shrinks with the
    // step: +0.3 J at 0.5 ms, +3e-5 J gained and 2.4e-3 J lost here), far below what a wrong
    // C or M would cause.
    assert!((highest - start).max(start - lowest) < 1e-3 * kinetic_peak, "energy moved by [{}, {}] J", lowest - start, highest - start);
}
