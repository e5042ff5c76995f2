//! Running a scenario: the article's loop with the room in it.
//!
//! Every 1 ms tick, in the pipeline's order:
//! 1. **Targets** — at the input rate (`sensors.rate`, 30 Hz like the article's camera and
//!    sensors) the motion gives a target pose and the paths give each muscle's target length
//!    there; between two input frames the targets are interpolated linearly (scripts and files
//!    know the next frame; linear keeps the PID's derivative finite and continuous in value).
//! 2. **Control** — the length PID turns length errors into excitations.
//! 3. **ExternalForce** — grasp springs, contacts from the last rapier step, replayed sensor
//!    forces and the sit-to-stand support act on the hand.
//! 4. **Activation, MuscleForce, Step** — the engine's tick.
//! 5. **Scene** — the grasps' and contacts' reactions push the rapier bodies, the hand proxy
//!    moves to the new hand, robots take their targets, rapier steps.
//! 6. **Writeback** — sensors at their rate, recordings at 100 Hz.
//!
//! The trunk (the model's ground, the thorax) is placed in the room by `person.thorax` and
//! moved kinematically along it; its acceleration is not fed back into the arm's dynamics (a
//! walk at a steady pace has none to speak of, and sit-to-stand rises in 2 s).

use crate::motion::{thorax_at, TargetMotion};
use crate::observe::{HandPush, TickView};
use crate::record::Recording;
use crate::replay::ForceReplay;
use crate::scenario::{LoadedScenario, Object};
use crate::scene::{Anchor, Scene};
use crate::sensors::{SensorFrame, SensorSet};
use crate::{support, LabError};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::Vector;
use sinew_control::{Controller, LengthPid, PidGains};
use sinew_engine::{ExternalLoad, Simulation, SimulationOptions};
use sinew_model::Model;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// How to run.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Pace the run to the wall clock (otherwise as fast as it goes).
    pub realtime: bool,
    /// Called now and then with the simulated time (s).
    pub progress: Option<&'a mut dyn FnMut(f64)>,
    /// Set from outside (Ctrl-C) to stop the run early; recordings and the report are written.
    pub stop: Option<&'a AtomicBool>,
    /// Called after every tick with the run's state; what it returns acts on the next tick
    /// (see [`crate::observe`]).
    pub observer: Option<&'a mut dyn FnMut(&TickView) -> HandPush>,
}

/// A grasp in progress.
struct ActiveGrasp {
    index: usize,
    anchor: Anchor,
    /// The last force the object applied to the hand (N, world).
    force_on_hand: Vector3<f64>,
}

/// What a run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// The output folder.
    pub out: PathBuf,
    /// Simulated time reached (s).
    pub simulated: f64,
    /// Wall-clock time (s).
    pub wall: f64,
    /// Whether the whole duration ran (false: stopped by Ctrl-C or an error).
    pub complete: bool,
    /// Why it stopped early.
    pub stopped_because: Option<String>,
    /// Warnings (counted and described).
    pub warnings: Vec<String>,
}

/// The hand's grasp point on its body: its centre of mass.
fn hand_point(model: &Model, hand: usize) -> Vector3<f64> {
    Vector3::from(model.bodies[hand].mass_center)
}

/// Runs `loaded` on `model`, writing recordings, plots and the report into `out`.
pub fn run(loaded: &LoadedScenario, model: &Model, out: &Path, mut options: RunOptions) -> Result<RunOutcome, LabError> {
    let s = &loaded.scenario;
    std::fs::create_dir_all(out).map_err(|e| LabError::Output(format!("{}: {e}", out.display())))?;
    let started = Instant::now();
    let mut warnings: Vec<String> = Vec::new();
    let mut sim = Simulation::new(model, SimulationOptions { dt: s.dt, ..SimulationOptions::default() })?;
    let n = sim.muscle_names().len();
    let free = sim.coordinate_names().to_vec();
    let defaults = sim.coordinates().to_vec();
    let motion = TargetMotion::new(loaded, model, &free, &defaults)?;
    if let TargetMotion::Recorded { motion: recorded, free: indices, .. } = &motion {
        let missing: Vec<&str> = recorded.missing(model).into_iter().filter(|name| indices.iter().any(|&i| model.coordinates[i].name == *name)).collect();
        if !missing.is_empty() {
            warnings.push(format!("the motion has no column for {}: held at the model's defaults", missing.join(", ")));
        }
    }
    if let TargetMotion::Sampled { skipped, .. } = &motion {
        if *skipped > 0 {
            warnings.push(format!("{skipped} tracked frames could not be fitted by IK (too few joints) and were left out"));
        }
    }
    let hand = sim.body_index("hand").map_err(|_| LabError::Model(format!("model `{}` has no body named `hand`", s.model)))?;
    let hand_local = hand_point(model, hand);
    let heading = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), s.person.heading_deg.to_radians());
    let relaxed: Vec<usize> = s
        .relaxed_muscles
        .iter()
        .map(|name| sim.muscle_index(name).map_err(|_| loaded.invalid("relaxed_muscles", format!("no muscle named `{name}`"))))
        .collect::<Result<_, _>>()?;
    let replay = match &s.replay {
        Some(file) => Some(ForceReplay::read(&loaded.resolve(file))?),
        None => None,
    };

    // Start at the motion's first pose, at rest.
    let start_pose = motion.at(0.0);
    sim.set_state(&start_pose, &vec![0.0; free.len()])?;
    let hand_world = |sim: &Simulation, t: f64| -> (Vector3<f64>, Vector3<f64>) {
        let (thorax, thorax_velocity) = thorax_at(&s.person.thorax, t);
        let state = sim.kinematic_state();
        let pose = state.poses[hand];
        let point = (pose * Point3::from(hand_local)).coords;
        let mut velocity = Vector3::zeros();
        for (j, twist) in state.twists(hand).iter().enumerate() {
            velocity += twist.point_rate(&point, &pose.translation.vector) * sim.speeds()[j];
        }
        (Vector3::from(thorax) + heading * point, Vector3::from(thorax_velocity) + heading * velocity)
    };
    let (hand_start, _) = hand_world(&sim, 0.0);
    let mut scene = Scene::new(loaded, Vector::from(hand_start), s.dt)?;
    warnings.extend(scene.warnings.iter().cloned());
    let sensors = SensorSet::new(loaded);
    let mut grasps: Vec<ActiveGrasp> = Vec::new();

    // Targets at input frames.
    let frame_period = 1.0 / s.sensors.rate;
    let mut lengths = crate::motion::TargetLengths::new(sim.paths());
    let mut target_lengths = |pose: &[f64]| lengths.at(pose);
    let reach_object = match &s.motion {
        crate::scenario::Motion::Reach { object, .. } => Some(object.clone()),
        _ => None,
    };
    let ranges = sim.coordinate_ranges().to_vec();
    let unreached = std::cell::Cell::new(0.0f64);
    let skeleton = sim.skeleton().clone();
    // The target pose at `time`: the motion's, or, while the hand holds the reach object, the
    // pose nearest it that keeps the hand on the object's grasp point.
    let target_pose = |time: f64, scene: &Scene, grasps: &[ActiveGrasp]| -> Vec<f64> {
        let posture = motion.at(time);
        let Some(object) = &reach_object else { return posture };
        let (thorax, _) = thorax_at(&s.person.thorax, time);
        let point = match grasps.iter().find(|a| &s.grasps[a.index].object == object) {
            Some(grasp) => scene.anchor_state(&grasp.anchor).0,
            None => {
                // Not held yet: reach for where it would be held, from the posture's hand.
                let mut state = skeleton.new_state();
                skeleton.update(&posture, &mut state);
                let hand_model = (state.poses[hand] * Point3::from(hand_local)).coords;
                let hand_now = Vector3::from(thorax) + heading * hand_model;
                match scene.grasp_point(object, Vector::from(hand_now)) {
                    Some(p) => p,
                    None => return posture,
                }
            }
        };
        let local = heading.inverse() * (Vector3::from(point) - Vector3::from(thorax));
        let (pose, distance) = crate::reach::reach(&skeleton, hand, &hand_local, &local, &posture, &ranges);
        if distance > 0.02 {
            unreached.set(unreached.get().max(distance));
        }
        pose
    };
    // A reaching motion starts with the hand where it reaches for.
    let first = target_pose(0.0, &scene, &grasps);
    sim.set_state(&first, &vec![0.0; free.len()])?;
    let (hand_start, _) = hand_world(&sim, 0.0);
    scene.teleport_hand(Vector::from(hand_start));
    let mut frame_index = 0usize;
    let mut frame_poses = (first, target_pose(frame_period, &scene, &grasps));
    let mut frames = (target_lengths(&frame_poses.0), target_lengths(&frame_poses.1));
    let gains = PidGains { kp: s.controller.kp, ki: s.controller.ki, kd: s.controller.kd };
    let mut pid = LengthPid::new(n, gains);

    // Recordings.
    let degrees = |names: &[String], suffix: &str| names.iter().map(|c| format!("{c}{suffix}")).collect::<Vec<_>>();
    let mut coordinates = Recording::create(out, "coordinates", [degrees(&free, ""), degrees(&free, "_target")].concat(), true)?;
    let muscle_names = sim.muscle_names().to_vec();
    let mut muscles = Recording::create(
        out,
        "muscles",
        [degrees(&muscle_names, ".excitation"), degrees(&muscle_names, ".activation"), degrees(&muscle_names, ".force"), degrees(&muscle_names, ".length")].concat(),
        false,
    )?;
    let mut external = Recording::create(out, "hand_load", vec!["fx".into(), "fy".into(), "fz".into(), "tx".into(), "ty".into(), "tz".into()], false)?;
    let mut sensor_log = Recording::create(out, "sensors", sensors.labels(), false)?;

    let ticks = (s.duration / s.dt).round() as usize;
    let record_every = ((0.01 / s.dt).round() as usize).max(1);
    let sensor_every = ((frame_period / s.dt).round() as usize).max(1);
    let mut grasp_done = vec![false; s.grasps.len()];
    let mut contact_on_hand = Vector3::zeros();
    let mut applied_targets = vec![false; s.robot_targets.len()];
    let mut stopped_because = None;
    let mut excitations = vec![0.0; n];
    let sensor_labels = sensors.labels();
    let mut last_sensors: Vec<f64> = Vec::new();
    let mut push = HandPush::default();
    let weight = s.person.body_mass * 9.81;
    let bed_height = s.support.as_ref().and_then(|sp| {
        s.objects.iter().find_map(|o| match o {
            Object::Bed(b) if b.name == sp.bed => Some(b.height),
            _ => None,
        })
    });

    for tick in 0..ticks {
        let t = sim.time();
        if options.stop.is_some_and(|flag| flag.load(Ordering::Relaxed)) {
            stopped_because = Some("interrupted (Ctrl-C)".to_string());
            break;
        }
        // Targets: the two input frames around t, linearly between.
        let frame = (t / frame_period).floor() as usize;
        if frame != frame_index {
            frame_index = frame;
            let pose = target_pose((frame + 1) as f64 * frame_period, &scene, &grasps);
            let next = target_lengths(&pose);
            frames = (std::mem::take(&mut frames.1), next);
            frame_poses = (std::mem::take(&mut frame_poses.1), pose);
        }
        let w = (t / frame_period - frame as f64).clamp(0.0, 1.0);
        let targets: Vec<f64> = frames.0.iter().zip(&frames.1).map(|(a, b)| a + (b - a) * w).collect();

        // Control.
        pid.excite(sim.muscle_lengths(), &targets, s.dt, &mut excitations);
        for &m in &relaxed {
            excitations[m] = 0.0;
        }
        sim.set_excitations(&excitations)?;

        // Grasps form and release.
        let (hand_position, hand_velocity) = hand_world(&sim, t);
        for (i, g) in s.grasps.iter().enumerate() {
            if !grasp_done[i] && t >= g.time && !grasps.iter().any(|a| a.index == i) {
                grasp_done[i] = true;
                let Some(anchor) = scene.anchor(&g.object, Vector::from(hand_position)) else {
                    warnings.push(format!("t = {t:.3} s: `{}` cannot be held (no handle)", g.object));
                    continue;
                };
                let (point, _) = scene.anchor_state(&anchor);
                let gap = (Vector3::from(point) - hand_position).norm();
                if gap > g.reach {
                    warnings.push(format!("t = {t:.3} s: the hand is {gap:.3} m from `{}`'s handle, beyond reach {} m: no grasp", g.object, g.reach));
                    continue;
                }
                grasps.push(ActiveGrasp { index: i, anchor, force_on_hand: Vector3::zeros() });
            }
        }
        grasps.retain(|a| s.grasps[a.index].release.is_none_or(|r| t < r));
        scene.set_hand_contacts(grasps.is_empty());

        // External forces on the hand.
        let mut on_hand = contact_on_hand + push.force;
        for grasp in &mut grasps {
            let g = &s.grasps[grasp.index];
            let (point, velocity) = scene.anchor_state(&grasp.anchor);
            let force = (Vector3::from(point) - hand_position) * g.stiffness + (Vector3::from(velocity) - hand_velocity) * g.damping;
            grasp.force_on_hand = force;
            on_hand += force;
        }
        let broken: Vec<usize> = grasps.iter().filter(|a| a.force_on_hand.norm() > s.grasps[a.index].break_force).map(|a| a.index).collect();
        for index in broken {
            let force = grasps.iter().find(|a| a.index == index).map_or(0.0, |a| a.force_on_hand.norm());
            warnings.push(format!("t = {t:.3} s: the grasp of `{}` broke: {force:.0} N, above {} N", s.grasps[index].object, s.grasps[index].break_force));
            grasps.retain(|a| a.index != index);
        }
        let mut torque = Vector3::zeros();
        if let Some(replay) = &replay {
            let v = replay.at(t);
            on_hand += Vector3::new(v[0], v[1], v[2]);
            torque += Vector3::new(v[3], v[4], v[5]);
        }
        let mut support_force = Vector3::zeros();
        if let (Some(sp), Some(height)) = (&s.support, bed_height) {
            if let Some(grasp) = grasps.iter().find(|a| s.grasps[a.index].object == sp.object) {
                let shoulder = {
                    let (thorax, _) = thorax_at(&s.person.thorax, t);
                    let humerus = sim.body_index("humerus").map(|b| sim.body_poses()[b].translation.vector).unwrap_or_default();
                    Vector3::from(thorax) + heading * humerus
                };
                let (point, _) = scene.anchor_state(&grasp.anchor);
                let direction = (Vector3::from(point) - shoulder).try_normalize(1e-9).unwrap_or_else(Vector3::zeros);
                support_force = direction * support::magnitude(t, sp.start, sp.end, height, weight);
                on_hand += support_force;
            }
        }
        let inverse = heading.inverse();
        // The grasps' springs as one load whose stiffness the engine treats implicitly; the
        // rest (contacts, replay, support) as another.
        let held: Vector3<f64> = grasps.iter().map(|a| a.force_on_hand).sum();
        let (k, c) = grasps.iter().fold((0.0, 0.0), |(k, c), a| (k + s.grasps[a.index].stiffness, c + s.grasps[a.index].damping));
        let spring = (!grasps.is_empty()).then_some((k, c));
        let world = sinew_engine::LoadFrame::World;
        let grasp_load = ExternalLoad { body: hand, point: hand_local, force: inverse * held, torque: Vector3::zeros(), frame: world, spring };
        let other = ExternalLoad { body: hand, point: hand_local, force: inverse * (on_hand - held), torque: inverse * torque, frame: world, spring: None };
        sim.set_loads(vec![grasp_load, other])?;

        // The engine's tick.
        if let Err(error) = sim.step() {
            stopped_because = Some(error.to_string());
            break;
        }

        // What a grasp's object applies to the hand: its spring, plus the support it gives.
        let held_by = |a: &ActiveGrasp| {
            let supports = s.support.as_ref().is_some_and(|sp| sp.object == s.grasps[a.index].object);
            a.force_on_hand + if supports { support_force } else { Vector3::zeros() }
        };

        // The room: reactions, the hand proxy, robots, rapier's step.
        scene.clear_forces();
        for grasp in &grasps {
            let (point, _) = scene.anchor_state(&grasp.anchor);
            let reaction = -held_by(grasp);
            scene.push(grasp.anchor.body, Vector::from(reaction), point);
        }
        let (hand_next, _) = hand_world(&sim, sim.time());
        scene.move_hand(Vector::from(hand_next));
        for (i, target) in s.robot_targets.iter().enumerate() {
            if !applied_targets[i] && sim.time() >= target.time {
                applied_targets[i] = true;
                if let Some(robot) = scene.robots.iter_mut().find(|r| r.name == target.robot) {
                    robot.robot.set_target(&mut scene.world, &target.joint, target.target).map_err(|e| loaded.invalid(format!("robot_targets[{i}].joint"), e))?;
                }
            }
        }
        scene.step();
        let (contact, _) = scene.hand_contacts();
        contact_on_hand = Vector3::from(contact);

        // Sensors and recordings.
        let now = sim.time();
        if tick % sensor_every == 0 {
            let frame = SensorFrame {
                scene: &scene,
                grasps: grasps.iter().map(|a| (s.grasps[a.index].object.as_str(), held_by(a))).collect(),
                contact: contact_on_hand,
                thorax: Vector3::from(thorax_at(&s.person.thorax, now).0),
                weight,
                support_progress: s.support.as_ref().map(|sp| support::progress(now, sp.start, sp.end)),
                hand_load: on_hand,
            };
            last_sensors = sensors.read(&frame);
            sensor_log.push(now, last_sensors.clone())?;
        }
        if tick % record_every == 0 {
            let w = (now / frame_period - (now / frame_period).floor()).clamp(0.0, 1.0);
            let pose: Vec<f64> = frame_poses.0.iter().zip(&frame_poses.1).map(|(a, b)| a + (b - a) * w).collect();
            let row: Vec<f64> = sim.coordinates().iter().chain(&pose).map(|x| x.to_degrees()).collect();
            coordinates.push(now, row)?;
            let row: Vec<f64> = sim.excitations().iter().chain(sim.activations()).chain(sim.muscle_forces()).chain(sim.muscle_lengths()).copied().collect();
            // Excitations, activations, forces and loads acted over the tick that began at t.
            muscles.push(t, row)?;
            external.push(t, vec![on_hand.x, on_hand.y, on_hand.z, torque.x, torque.y, torque.z])?;
        }
        if let Some(observer) = options.observer.as_mut() {
            let view = TickView {
                sim: &sim,
                scene: &scene,
                thorax: Vector3::from(thorax_at(&s.person.thorax, now).0),
                heading,
                sensor_labels: &sensor_labels,
                sensors: &last_sensors,
                hand_load: on_hand,
            };
            push = observer(&view);
            if push.stop {
                stopped_because = Some("stopped by the observer".to_string());
                break;
            }
        }
        if tick % 100 == 0 {
            if let Some(progress) = options.progress.as_mut() {
                progress(now);
            }
            if options.realtime {
                let ahead = now - started.elapsed().as_secs_f64();
                if ahead > 0.0 {
                    std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
                }
            }
        }
    }
    if unreached.get() > 0.0 {
        warnings.push(format!("the reaching motion could not put the hand on its target at some frames (up to {:.3} m away)", unreached.get()));
    }
    let glitches: usize = sim.path_glitches().iter().sum();
    if glitches > 0 {
        warnings.push(format!("{glitches} path evaluations refused as jumps to OpenSim's non-physiological wrap branches (muscles carried past them)"));
    }
    for recording in [&mut coordinates, &mut muscles, &mut external, &mut sensor_log] {
        recording.finish(out)?;
    }
    let outcome = RunOutcome {
        out: out.to_path_buf(),
        simulated: sim.time(),
        wall: started.elapsed().as_secs_f64(),
        complete: stopped_because.is_none(),
        stopped_because,
        warnings,
    };
    crate::report::write(loaded, &outcome, &coordinates, &muscles, &sensor_log, &muscle_names)?;
    Ok(outcome)
}
