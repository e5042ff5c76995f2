//! Forces from the room reach the hand and the room feels the hand: a replayed sensor force
//! becomes the joint torques `Jᵀf`, and a URDF robot driven into the hand is pushed back.

use nalgebra::{Point3, Vector3};
use sinew_engine::ExternalLoad;
use sinew_lab::replay::ForceReplay;
use sinew_lab::{parse, run, RunOptions};
use sinew_model::{embedded, Skeleton};
use std::path::{Path, PathBuf};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-forces-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_replayed_force_gives_the_joint_torques_j_transpose_f() {
    let dir = temp("replay");
    let csv = dir.join("handle.csv");
    std::fs::write(&csv, "time,fx,fy,fz\n0.0,10.0,-20.0,5.0\n0.1,30.0,-20.0,5.0\n").unwrap();
    let replay = ForceReplay::read(&csv).expect("reads");
    let f = replay.at(0.05);
    assert_eq!([f[0], f[1], f[2]], [20.0, -20.0, 5.0], "linear between rows");
    let force = Vector3::new(f[0], f[1], f[2]);
    // J by central differences of the hand's centre of mass, independent of the engine's twists.
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let hand = model.body_index("hand").unwrap();
    let local = Vector3::from(model.bodies[hand].mass_center);
    let q = [1.2, 0.8, 0.3, 1.1, 0.4, 0.1, -0.2];
    let point = |q: &[f64]| (skeleton.body_poses(&skeleton.complete(q))[hand] * Point3::from(local)).coords;
    let mut state = skeleton.new_state();
    skeleton.update(&q, &mut state);
    let mut tau = vec![0.0; 7];
    ExternalLoad::force_at(hand, local, force).add_generalized_forces(&state, &mut tau);
    for j in 0..7 {
        let h = 1e-6;
        let (mut up, mut down) = (q, q);
        up[j] += h;
        down[j] -= h;
        let column = (point(&up) - point(&down)) / (2.0 * h);
        let expected = column.dot(&force);
        // Central differences of a smooth map at h = 1e-6 rad: error ~ h² · |p'''| ≪ 1e-6 N m.
        assert!((tau[j] - expected).abs() < 1e-6, "coordinate {j}: {} vs Jᵀf {expected}", tau[j]);
    }

    // And a scenario replaying the file applies exactly it to the hand.
    let scenario = format!(
        r#"(name: "replay", duration: 0.2, motion: Scripted(keyframes: [(time: 0.0, degrees: {{"shoulder_elv": 20.0}})]), replay: Some("{}"))"#,
        csv.display()
    );
    let loaded = parse(&scenario, "replay.ron", dir.clone()).expect("parses");
    run(&loaded, &model, &dir, RunOptions::default()).expect("runs");
    let mut reader = csv::Reader::from_path(dir.join("hand_load.csv")).unwrap();
    for record in reader.records().map(|r| r.unwrap()) {
        let t: f64 = record[0].parse().unwrap();
        let expected = replay.at(t);
        for k in 0..3 {
            let got: f64 = record[1 + k].parse().unwrap();
            assert!((got - expected[k]).abs() < 1e-6 * (1.0 + expected[k].abs()), "t {t}: {got} vs {}", expected[k]);
        }
    }
}

#[test]
fn a_walker_driven_into_the_hand_pushes_it_and_is_pushed_back() {
    let dir = temp("walker");
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/robots/rt1_walker.urdf");
    // The arm reaches forward at handle height, no grasp; the walker rolls back into the hand.
    let scenario = format!(
        r#"(
            name: "walker-contact", duration: 1.5,
            controller: LengthPid(kp: 50.0, ki: 0.01, kd: 5.0),
            person: (thorax: [(time: 0.0, position: (0.05, 1.35, 0.0))]),
            motion: Scripted(keyframes: [(time: 0.0, degrees: {{"elv_angle": 80.0, "shoulder_elv": 30.0, "elbow_flexion": 40.0}})]),
            objects: [Robot((name: "rt1", urdf: "{}", position: (0.9, 0.0, 0.0), handle_link: Some("handle")))],
            robot_targets: [(robot: "rt1", joint: "drive", time: 0.2, target: Velocity(-0.3))],
        )"#,
        urdf.display()
    );
    let loaded = parse(&scenario, "walker.ron", dir.clone()).expect("parses");
    let model = embedded::default_model();
    let outcome = run(&loaded, &model, &dir, RunOptions::default()).expect("runs");
    assert!(outcome.complete, "{:?}", outcome.stopped_because);
    let mut reader = csv::Reader::from_path(dir.join("sensors.csv")).unwrap();
    let headers = reader.headers().unwrap().clone();
    let column = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (fx, fy, fz, contact) = (column("rt1.F_x"), column("rt1.F_y"), column("rt1.F_z"), column("hand.contact"));
    let (mut on_handle, mut on_hand) = ([0.0f64; 3], 0.0f64);
    for record in reader.records().map(|r| r.unwrap()) {
        let force = [fx, fy, fz].map(|c| record[c].parse::<f64>().unwrap());
        let felt: f64 = record[contact].parse().unwrap();
        if felt > on_hand {
            (on_hand, on_handle) = (felt, force);
        }
    }
    let magnitude = on_handle.iter().map(|f| f * f).sum::<f64>().sqrt();
    println!("peak contact on the hand {on_hand:.1} N; the walker's handle felt {on_handle:.1?} N ({magnitude:.1} N) then");
    // Both sides feel it: the hand is pushed (contact force > 1 N), and the handle's sensor,
    // sampled at the same instant, reads the same contact from the other side: the same
    // magnitude (1%, the two are one rapier contact read twice) pushing it back towards +x.
    // (Its direction is the contact normal's: at the peak the hand bears mostly down on it.)
    assert!(on_hand > 1.0, "the hand felt {on_hand} N");
    assert!((magnitude - on_hand).abs() <= 0.01 * on_hand, "the handle felt {magnitude} N against {on_hand} N on the hand");
    assert!(on_handle[0] > 0.0, "the handle is pushed towards {:?}", on_handle);
}
