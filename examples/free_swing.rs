//! The MoBL-ARMS arm released at rest, swinging under gravity alone (no muscles, damping or
//! limits), integrated with a chosen scheme and step; prints the energy drift. A tool for
//! choosing the engine's integrator (issue 8).
//!
//! `cargo run --release --example free_swing -- <rk4|euler|midpoint> <dt seconds> [seconds]`

use nalgebra::DVector;
use sinew::dynamics::RigidBodies;
use sinew::model::{embedded, KinematicState, Skeleton};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scheme = args.get(1).map_or("rk4", String::as_str).to_string();
    let dt: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1e-3);
    let duration: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).expect("the default model compiles");
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let n = 7;
    let mut q = vec![1.2, 0.7, 0.3, 1.0, 0.2, 0.15, -0.4];
    let mut v = vec![0.0; n];
    let acceleration = |q: &[f64], v: &[f64], state: &mut KinematicState| -> Option<DVector<f64>> {
        skeleton.update(q, state);
        bodies.accelerations(state, &skeleton.frame_jets(q, v), &DVector::zeros(7))
    };
    let energy = |q: &[f64], v: &[f64], state: &mut KinematicState| {
        skeleton.update(q, state);
        bodies.kinetic_energy(state, v) + bodies.potential_energy(state)
    };
    let start = energy(&q, &v, &mut state);
    let (mut highest, mut lowest) = (start, start);
    let steps = (duration / dt).round() as usize;
    let mut iterations = 0usize;
    for step in 0..steps {
        let ok = match scheme.as_str() {
            "euler" => acceleration(&q, &v, &mut state).map(|a| {
                for i in 0..n {
                    v[i] += dt * a[i];
                    q[i] += dt * v[i];
                }
            }),
            "euler-sub" | "rk4-sub" => {
                // Substeps so that no coordinate moves more than 0.02 rad in one.
                let fastest = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let subs = ((fastest * dt / 0.02).ceil() as usize).clamp(1, 64);
                iterations += subs;
                let h = dt / subs as f64;
                let mut result = Some(());
                for _ in 0..subs {
                    if scheme == "euler-sub" {
                        let Some(a) = acceleration(&q, &v, &mut state) else {
                            result = None;
                            break;
                        };
                        for i in 0..n {
                            v[i] += h * a[i];
                            q[i] += h * v[i];
                        }
                    } else {
                        let f = |q: &[f64], v: &[f64], state: &mut KinematicState| acceleration(q, v, state);
                        let r = (|| {
                            let k1 = f(&q, &v, &mut state)?;
                            let q2: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * h * v[i]).collect();
                            let v2: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * h * k1[i]).collect();
                            let k2 = f(&q2, &v2, &mut state)?;
                            let q3: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * h * v2[i]).collect();
                            let v3: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * h * k2[i]).collect();
                            let k3 = f(&q3, &v3, &mut state)?;
                            let q4: Vec<f64> = (0..n).map(|i| q[i] + h * v3[i]).collect();
                            let v4: Vec<f64> = (0..n).map(|i| v[i] + h * k3[i]).collect();
                            let k4 = f(&q4, &v4, &mut state)?;
                            for i in 0..n {
                                q[i] += h / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                                v[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                            }
                            Some(())
                        })();
                        if r.is_none() {
                            result = None;
                            break;
                        }
                    }
                }
                result
            }
            "midpoint" => {
                // Implicit midpoint: x1 = x0 + dt f((x0 + x1)/2), by fixed-point iteration.
                let (q0, v0) = (q.clone(), v.clone());
                let (mut q1, mut v1) = (q.clone(), v.clone());
                let mut result = Some(());
                for _ in 0..100 {
                    iterations += 1;
                    let qm: Vec<f64> = (0..n).map(|i| 0.5 * (q0[i] + q1[i])).collect();
                    let vm: Vec<f64> = (0..n).map(|i| 0.5 * (v0[i] + v1[i])).collect();
                    let Some(a) = acceleration(&qm, &vm, &mut state) else {
                        result = None;
                        break;
                    };
                    let mut change = 0.0f64;
                    for i in 0..n {
                        let (nq, nv) = (q0[i] + dt * vm[i], v0[i] + dt * a[i]);
                        change = change.max((nq - q1[i]).abs()).max((nv - v1[i]).abs() * dt);
                        q1[i] = nq;
                        v1[i] = nv;
                    }
                    if change < 1e-13 {
                        break;
                    }
                }
                q = q1;
                v = v1;
                result
            }
            _ => {
                let f = |q: &[f64], v: &[f64], state: &mut KinematicState| acceleration(q, v, state);
                (|| {
                    let k1 = f(&q, &v, &mut state)?;
                    let q2: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * v[i]).collect();
                    let v2: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * dt * k1[i]).collect();
                    let k2 = f(&q2, &v2, &mut state)?;
                    let q3: Vec<f64> = (0..n).map(|i| q[i] + 0.5 * dt * v2[i]).collect();
                    let v3: Vec<f64> = (0..n).map(|i| v[i] + 0.5 * dt * k2[i]).collect();
                    let k3 = f(&q3, &v3, &mut state)?;
                    let q4: Vec<f64> = (0..n).map(|i| q[i] + dt * v3[i]).collect();
                    let v4: Vec<f64> = (0..n).map(|i| v[i] + dt * k3[i]).collect();
                    let k4 = f(&q4, &v4, &mut state)?;
                    for i in 0..n {
                        q[i] += dt / 6.0 * (v[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
                        v[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                    }
                    Some(())
                })()
            }
        };
        if ok.is_none() || q.iter().chain(&v).any(|x| !x.is_finite()) {
            println!("{scheme} at dt {dt}: diverged at step {step} (t = {:.3} s)", step as f64 * dt);
            return;
        }
        let e = energy(&q, &v, &mut state);
        highest = highest.max(e);
        lowest = lowest.min(e);
    }
    println!(
        "{scheme} at dt {dt} for {duration} s: energy {start:.6} J, range [{:+.3e}, {:+.3e}] J about it{}",
        lowest - start,
        highest - start,
        if scheme == "midpoint" {
            format!(", {:.1} fixed-point iterations per step", iterations as f64 / steps as f64)
        } else if scheme.ends_with("-sub") {
            format!(", {:.2} substeps per step", iterations as f64 / steps as f64)
        } else {
            String::new()
        }
    );
}
