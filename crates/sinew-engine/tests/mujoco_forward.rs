//! Forward simulation of imported MJCF models against MuJoCo 4.0 (issue 19): the same file, the
//! same start, the same excitations for 1 s, MuJoCo's own time step and Euler integrator;
//! sinew's joint angles within 1 degree RMS of MuJoCo's.
//!
//! The references are `tests/data/mujoco_forward/<model>_trajectory.csv` (every joint's qpos
//! every 10 ms) and `<model>_controls.csv` (each muscle's sinusoidal excitation), written by
//! `tools/reference/mujoco_forward.py` (see its documentation for the starts and what is
//! active: arm26 and the elbow run without limits or contacts, `arm26_limits` through the
//! elbow's lower limit, the uitb MoBL-ARMS conversion (from `../shared`) into limits; MyoArm reaches its joint limits in 381 of its 500 steps and runs with
//! MuJoCo's contacts disabled). The RMS is over every joint (MuJoCo's, coupled ones included)
//! and every sample after the start.
//!
//! Figures (2026-12-24): arm26 6.6e-8°, `arm26_limits` 1.1e-7°, the elbow 6.3e-8°, the uitb
//! MoBL-ARMS conversion 0.0040° (limits in 71 of 500 steps, its 11 couplings soft), MyoArm
//! 0.049° RMS (0.018° over its free joints, worst the coupled `acromioclavicular_r3_r` at
//! 0.14°). MyoArm's difference is MuJoCo's soft couplings (solref 0.02) against sinew's exact
//! ones: with MuJoCo's equalities five times stiffer (solref 0.004, the least its `refsafe`
//! allows at 2 ms; `myoarm_stiff_couplings`) the same comparison gives 0.0039° RMS.

use sinew_engine::mjcf::{MjcfArm, MjcfSimulation};
use std::sync::Arc;

/// The issue's bound: 1 degree RMS.
const RMS_BOUND: f64 = 1.0;

struct Control {
    mean: f64,
    amplitude: f64,
    frequency: f64,
    phase: f64,
}

fn data(path: &str) -> String {
    format!("{}/tests/data/mujoco_forward/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn model(path: &str) -> MjcfSimulation {
    let file = if path.starts_with('/') { path.to_string() } else { format!("{}/../sinew-mjcf/tests/data/{path}", env!("CARGO_MANIFEST_DIR")) };
    let model = sinew_mjcf::import_file(&file).expect("the model imports");
    MjcfSimulation::new(Arc::new(MjcfArm::new(&model).expect("the model compiles")))
}

fn controls(name: &str) -> Vec<(String, Control)> {
    let mut reader = csv::Reader::from_path(data(&format!("{name}_controls.csv"))).expect("the controls");
    reader
        .records()
        .map(|r| {
            let r = r.expect("a row");
            let x = |i: usize| r[i].parse::<f64>().expect("a number");
            (r[0].to_string(), Control { mean: x(1), amplitude: x(2), frequency: x(3), phase: x(4) })
        })
        .collect()
}

/// The joints' names and the rows (time, qpos...).
fn trajectory(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_path(data(&format!("{name}_trajectory.csv"))).expect("the trajectory");
    let joints = reader.headers().expect("a header").iter().skip(1).map(str::to_string).collect();
    let rows = reader.records().map(|r| r.expect("a row").iter().map(|x| x.parse().expect("a number")).collect()).collect();
    (joints, rows)
}

/// Runs `name` on `path` against its reference; returns (RMS over all, worst joint's RMS and
/// its name, largest error), in degrees.
fn compare(name: &str, path: &str) -> (f64, f64, String, f64) {
    let mut sim = model(path);
    let controls = controls(name);
    let (joints, rows) = trajectory(name);
    let arm = sim.arm().clone();
    assert_eq!(arm.coordinate_names(), &joints[..], "MuJoCo's joints in order");
    assert_eq!(controls.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(), arm.muscle_names(), "MuJoCo's actuators in order");
    let start: Vec<f64> = arm.free_names().iter().map(|n| rows[0][1 + joints.iter().position(|j| j == n).expect("a joint")]).collect();
    sim.set_state(&start, &vec![0.0; start.len()]).expect("the start");
    let h = arm.timestep();
    let every = (0.01 / h).round() as usize;
    let mut ctrl = vec![0.0; controls.len()];
    let (mut sum, mut count) = (0.0, 0usize);
    let mut per_joint = vec![0.0; joints.len()];
    let mut largest = 0.0f64;
    for (sample, row) in rows.iter().enumerate().skip(1) {
        for _ in 0..every {
            let t = sim.time();
            for (u, (_, c)) in ctrl.iter_mut().zip(&controls) {
                *u = c.mean + c.amplitude * (2.0 * std::f64::consts::PI * c.frequency * t + c.phase).sin();
            }
            sim.set_controls(&ctrl).expect("controls");
            sim.step().expect("a step");
        }
        assert!((sim.time() - row[0]).abs() < 1e-9, "sample {sample} at t = {}", sim.time());
        for (j, (&mine, &theirs)) in sim.all_coordinates().iter().zip(&row[1..]).enumerate() {
            let error = (mine - theirs).to_degrees();
            sum += error * error;
            per_joint[j] += error * error;
            largest = largest.max(error.abs());
            count += 1;
        }
    }
    let samples = (rows.len() - 1) as f64;
    let (worst, joint) = per_joint.iter().enumerate().map(|(j, s)| ((s / samples).sqrt(), j)).fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
    let rms = (sum / count as f64).sqrt();
    let free_sum: f64 = joints.iter().zip(&per_joint).filter(|(j, _)| arm.free_names().contains(j)).map(|(_, s)| s).sum();
    let free_rms = (free_sum / (samples * arm.free_names().len() as f64)).sqrt();
    println!(
        "{name}: RMS {rms:.3e} deg over {count} joint samples ({free_rms:.3e} deg over the free joints); worst joint {} at {worst:.3e} deg RMS; largest error {largest:.3e} deg",
        joints[joint]
    );
    (rms, worst, joints[joint].clone(), largest)
}

/// Asserts that run `name` of `path` stays within [`RMS_BOUND`] of MuJoCo's, over all joints
/// and at its worst joint.
fn follows_within_bound(name: &str, path: &str) {
    let (rms, worst, joint, _) = compare(name, path);
    assert!(rms < RMS_BOUND, "RMS {rms} deg");
    assert!(worst < RMS_BOUND, "{joint}: {worst} deg RMS");
}

#[test]
fn arm26_follows_mujocos_forward_simulation_for_one_second() {
    follows_within_bound("arm26", "arm26/arm26_cvt3_mujoco4.xml");
}

/// arm26 driven through its elbow's lower limit: MuJoCo's soft limit constraint alone (no
/// couplings), active in 66 of the 200 steps.
#[test]
fn arm26_follows_mujocos_soft_elbow_limit() {
    follows_within_bound("arm26_limits", "arm26/arm26_cvt3_mujoco4.xml");
}

#[test]
fn myoelbow_follows_mujocos_forward_simulation_for_one_second() {
    follows_within_bound("myoelbow", "myoelbow/myoelbow_1dof6muscles.xml");
}

#[test]
fn myoarm_follows_mujocos_forward_simulation_for_one_second() {
    follows_within_bound("myoarm", "myoarm_r/myoarm_r.xml");
}

/// What sinew's MJCF simulation does not model is refused by name, not run wrongly: an
/// integrator other than MuJoCo's default Euler, and dry joint friction (a constraint in
/// MuJoCo).
#[test]
fn other_integrators_and_joint_friction_are_refused_by_name() {
    let model = |option: &str, joint: &str| {
        let text = format!(
            r#"<mujoco>{option}<worldbody><body name="b"><joint name="j" {joint}/><inertial mass="1" diaginertia="1 1 1"/></body></worldbody></mujoco>"#
        );
        sinew_mjcf::import_str(&text, "<test>", std::path::Path::new("."), "test.xml").expect("imports")
    };
    let error = MjcfArm::new(&model(r#"<option integrator="RK4"/>"#, "")).unwrap_err().to_string();
    assert!(error.contains("integrator") && error.contains("Rk4"), "{error}");
    let error = MjcfArm::new(&model("", r#"frictionloss="0.1""#)).unwrap_err().to_string();
    assert!(error.contains("joint `j`") && error.contains("frictionloss"), "{error}");
    let arm = MjcfArm::new(&model("", "")).expect("a plain hinge compiles");
    assert!(arm.with_timestep(0.0).is_err());
    for (attribute, what) in [(r#"limited="true" range="0.1 0.5""#, "length limit"), (r#"stiffness="5""#, "stiffness"), (r#"frictionloss="1""#, "frictionloss")]
    {
        let error = MjcfArm::new(&muscle_model(attribute, "")).unwrap_err().to_string();
        assert!(error.contains("tendon `t`") && error.contains(what), "{error}");
    }
}

/// A hinge with one muscle on a straight tendon from a ground site; `tendon` and `actuator` are
/// extra attributes of the tendon and the muscle.
fn muscle_model(tendon: &str, actuator: &str) -> sinew_mjcf::MjcfModel {
    let text = format!(
        r#"<mujoco>
  <worldbody>
    <site name="a" pos="0.1 0 0.2"/>
    <body name="b">
      <joint name="j" axis="0 1 0"/>
      <inertial mass="1" pos="0 0 -0.2" diaginertia="0.01 0.01 0.01"/>
      <site name="c" pos="0.05 0 -0.2"/>
    </body>
  </worldbody>
  <tendon><spatial name="t" {tendon}><site site="a"/><site site="c"/></spatial></tendon>
  <actuator>
    <general name="m" tendon="t" dyntype="muscle" gaintype="muscle" biastype="muscle" lengthrange="0.3 0.5"
             gainprm="0.75 1.05 1000 200 0.5 1.6 1.5 1.3 1.2" biasprm="0.75 1.05 1000 200 0.5 1.6 1.5 1.3 1.2" dynprm="0.01 0.04" {actuator}/>
  </actuator>
</mujoco>"#
    );
    sinew_mjcf::import_str(&text, "<test>", std::path::Path::new("."), "test.xml").expect("imports")
}

/// A force-limited muscle's force is clamped to its `forcerange` (MuJoCo's `actuator_force`):
/// at full activation on the plateau the 1000 N muscle would pull with about 1000 N; limited to
/// [−10, 0] N it pulls with 10 N.
#[test]
fn a_force_limited_muscle_pulls_no_harder_than_its_forcerange() {
    let step = |actuator: &str| {
        let mut sim = MjcfSimulation::new(Arc::new(MjcfArm::new(&muscle_model("", actuator)).expect("compiles")));
        sim.set_activations(&[1.0]).unwrap();
        sim.step().expect("a step");
        sim.muscle_forces()[0]
    };
    let free = step("");
    assert!(free < -100.0, "unlimited: {free} N");
    assert_eq!(step(r#"forcerange="-10 0""#), -10.0);
    assert_eq!(step(r#"forcerange="-10 0" forcelimited="false""#), free);
}

/// The diagnosis of MyoArm's remaining difference: MuJoCo's couplings are soft constraints
/// (solref 0.02 s), sinew's exact; with MuJoCo's five times stiffer (solref 0.004 s) the
/// difference falls from 0.049° to 0.0039° RMS, over ten times smaller.
#[test]
fn myoarms_difference_shrinks_as_mujocos_couplings_stiffen() {
    let (soft, ..) = compare("myoarm", "myoarm_r/myoarm_r.xml");
    let (stiff, ..) = compare("myoarm_stiff_couplings", "myoarm_r/myoarm_r.xml");
    assert!(stiff < 0.1 * soft, "stiffer couplings {stiff} deg against {soft} deg RMS");
}

/// The uitb MoBL-ARMS conversion (26 muscles, 17 joints, 11 couplings and a locked joint: 6 free
/// coordinates), read from `../shared/models` (GPL: not copied into the repository); skipped
/// with a message when that folder is missing, a failure in CI (`CI` set).
#[test]
fn uitb_mobl_arms_follows_mujocos_forward_simulation_for_one_second() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/models/mujoco/uitb_mobl_arms/bm_model_mujoco4.xml");
    if !file.is_file() {
        assert!(std::env::var_os("CI").is_none(), "{} is missing in CI", file.display());
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), "SKIPPED: uitb_mobl_arms_follows_mujocos_forward_simulation_for_one_second: {} not found", file.display());
        return;
    }
    follows_within_bound("uitb_mobl_arms", &file.canonicalize().expect("the model's path").display().to_string());
}
