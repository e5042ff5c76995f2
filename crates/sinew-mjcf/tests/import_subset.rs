//! The importer on small inline MJCF models whose results have closed forms: default classes
//! and `childclass`, degrees, Euler angles, inertia from geoms, joint equalities, fixed and
//! spatial tendons (straight and wrapped over a sphere, with finite differences for the
//! Jacobian).

use sinew_mjcf::{import_str, MjcfModel, TendonPath, TendonPaths};
use sinew_model::Skeleton;
use std::f64::consts::PI;
use std::path::Path;

fn import(text: &str) -> MjcfModel {
    import_str(text, "<test>", Path::new("."), "test.xml").unwrap_or_else(|e| panic!("{e}"))
}

const ARM: &str = r#"
<mujoco model="arm">
  <compiler angle="degree"/>
  <default>
    <joint armature="0.1" damping="2"/>
    <default class="arm">
      <joint armature="0.3" range="-90 90"/>
    </default>
  </default>
  <worldbody>
    <site name="anchor" pos="0.2 0 1"/>
    <body name="base" pos="0 0 1">
      <body name="upper" childclass="arm" pos="0 0 -0.1" euler="0 0 90">
        <joint name="shoulder" axis="0 2 0"/>
        <inertial mass="2" pos="0 0 -0.2" diaginertia="0.01 0.02 0.03"/>
        <site name="biceps_origin" pos="0.03 0 -0.05"/>
        <body name="lower" pos="0 0 -0.4">
          <joint name="elbow" class="main" axis="0 1 0" range="0 150"/>
          <joint name="twist" class="main" axis="0 0 1"/>
          <geom type="sphere" size="0.05" pos="0 0 -0.3"/>
          <geom type="cylinder" size="0.02 0.1" pos="0 0 -0.1" mass="0.5"/>
          <site name="biceps_insertion" pos="0 0 -0.05"/>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="twist_follows_elbow" joint1="twist" joint2="elbow" polycoef="0.1 0.5 -0.2 0 0"/>
  </equality>
  <tendon>
    <spatial name="biceps">
      <site site="biceps_origin"/>
      <site site="biceps_insertion"/>
    </spatial>
    <fixed name="sum">
      <joint joint="shoulder" coef="1"/>
      <joint joint="twist" coef="-2"/>
    </fixed>
  </tendon>
</mujoco>
"#;

#[test]
fn defaults_childclass_and_degrees_reach_the_joints_and_bodies() {
    let arm = import(ARM);
    let m = &arm.model;
    let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["upper", "lower"], "base is welded to the world: part of ground");
    let upper = &m.joints[0];
    assert_eq!(upper.parent, "ground");
    assert_eq!(upper.parent_frame.translation, [0.0, 0.0, 0.9]);
    let rotation = upper.parent_frame.isometry().rotation;
    assert!(rotation.angle_to(&nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), PI / 2.0)) < 1e-15);
    assert_eq!(upper.axes[0].axis, [0.0, 1.0, 0.0], "axes are normalised");
    let shoulder = &m.coordinates[0];
    assert_eq!(shoulder.range, [-PI / 2.0, PI / 2.0]);
    assert_eq!((arm.joints[0].armature, arm.joints[0].damping), (0.3, 2.0), "the class's armature, main's damping");
    assert_eq!(m.coordinates[1].range, [0.0, 150f64.to_radians()]);
    assert_eq!(arm.joints[1].armature, 0.1, "class=\"main\" overrides the childclass");
    assert!(!arm.joints[2].limited, "no range: not limited");
    assert_eq!(m.bodies[0].mass, 2.0);
    assert_eq!(m.bodies[0].mass_center, [0.0, 0.0, -0.2]);
    assert_eq!(m.bodies[0].inertia, [0.01, 0.02, 0.03, 0.0, 0.0, 0.0]);
}

#[test]
fn a_body_without_inertial_gets_its_geoms_mass_and_inertia() {
    let lower = &import(ARM).model.bodies[1];
    let sphere = 1000.0 * 4.0 / 3.0 * PI * 0.05f64.powi(3);
    let cylinder = 0.5;
    let mass = sphere + cylinder;
    assert!((lower.mass - mass).abs() < 1e-15);
    let z = (sphere * -0.3 + cylinder * -0.1) / mass;
    assert!((lower.mass_center[2] - z).abs() < 1e-15);
    let (ds, dc) = (-0.3 - z, -0.1 - z);
    let ixx = 0.4 * sphere * 0.05 * 0.05 + sphere * ds * ds + cylinder * (3.0 * 0.02 * 0.02 + 0.2 * 0.2) / 12.0 + cylinder * dc * dc;
    let izz = 0.4 * sphere * 0.05 * 0.05 + cylinder * 0.02 * 0.02 / 2.0;
    let i = lower.inertia;
    assert!((i[0] - ixx).abs() < 1e-15 && (i[1] - ixx).abs() < 1e-15 && (i[2] - izz).abs() < 1e-15, "{i:?}");
    assert!(i[3..].iter().all(|p| p.abs() < 1e-18));
}

#[test]
fn joint_equalities_become_polynomial_couplings() {
    let arm = import(ARM);
    let coupling = &arm.model.couplings[0];
    assert_eq!((coupling.dependent.as_str(), coupling.independent.as_str()), ("twist", "elbow"));
    for x in [-0.5, 0.0, 0.7, 1.3] {
        assert!((coupling.value(x) - (0.1 + 0.5 * x - 0.2 * x * x)).abs() < 1e-15);
    }
}

#[test]
fn fixed_and_straight_tendons_follow_their_closed_forms_through_couplings() {
    let arm = import(ARM);
    let skeleton = Skeleton::new(&arm.model).unwrap();
    let paths = TendonPaths::new(&arm);
    let mut state = skeleton.new_state();
    let (shoulder, elbow) = (0.3, 0.8);
    skeleton.update(&[shoulder, elbow], &mut state);
    let tendons = paths.evaluate(&state);
    let twist = 0.1 + 0.5 * elbow - 0.2 * elbow * elbow;
    assert!((tendons.lengths[1] - (shoulder - 2.0 * twist)).abs() < 1e-15);
    assert!((tendons.jacobian()[(1, 0)] - 1.0).abs() < 1e-15);
    assert!((tendons.jacobian()[(1, 1)] - -2.0 * (0.5 - 0.4 * elbow)).abs() < 1e-15);
    // The biceps, in the upper arm's x-z plane: origin at (0.03, -0.05); the insertion 0.05 m
    // down the lower arm's (twist) axis, which starts 0.4 m down and turns by the elbow about y.
    assert!(matches!(arm.tendons[0].path, TendonPath::Spatial(_)));
    let length = |q: [f64; 2]| {
        let mut s = skeleton.new_state();
        skeleton.update(&q, &mut s);
        paths.evaluate(&s).lengths[0]
    };
    let (a, b) = ([0.03, -0.05], [-0.05 * elbow.sin(), -0.4 - 0.05 * elbow.cos()]);
    let expected = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    assert!((length([shoulder, elbow]) - expected).abs() < 1e-15, "{} vs {expected}", length([shoulder, elbow]));
    let h = 1e-6;
    let numeric = (length([shoulder, elbow + h]) - length([shoulder, elbow - h])) / (2.0 * h);
    assert!((tendons.jacobian()[(0, 1)] - numeric).abs() < 1e-9);
    assert!(tendons.jacobian()[(0, 0)].abs() < 1e-15, "both sites turn with the shoulder");
}

const WRAPPED: &str = r#"
<mujoco>
  <compiler angle="radian"/>
  <worldbody>
    <site name="origin" pos="-0.3 0 0.05"/>
    <geom name="ball" type="sphere" size="0.1"/>
    <site name="side" pos="0 0 0.5"/>
    <body name="link">
      <joint name="hinge" axis="0 1 0"/>
      <inertial mass="1" diaginertia="1 1 1"/>
      <site name="insertion" pos="0.3 0 0.05"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="over">
      <site site="origin"/>
      <geom geom="ball" sidesite="side"/>
      <site site="insertion"/>
    </spatial>
  </tendon>
</mujoco>
"#;

#[test]
fn a_tendon_over_a_sphere_has_the_tangent_line_length_and_its_exact_derivative() {
    let model = import(WRAPPED);
    let skeleton = Skeleton::new(&model.model).unwrap();
    let paths = TendonPaths::new(&model);
    let evaluate = |q: f64| {
        let mut s = skeleton.new_state();
        skeleton.update(&[q], &mut s);
        paths.evaluate(&s)
    };
    for q in [-0.1, 0.0, 0.3] {
        let t = evaluate(q);
        // Both ends in the plane y = 0; the insertion turns about y (x' = x cos q + z sin q).
        let r = 0.1;
        let a = nalgebra::Vector2::new(-0.3, 0.05);
        let b = nalgebra::Vector2::new(0.3 * q.cos() + 0.05 * q.sin(), -0.3 * q.sin() + 0.05 * q.cos());
        let (da, db) = (a.norm(), b.norm());
        let between = a.angle(&b);
        let expected = (da * da - r * r).sqrt() + (db * db - r * r).sqrt() + r * (between - (r / da).acos() - (r / db).acos());
        assert!((t.lengths[0] - expected).abs() < 1e-14, "q {q}: {} vs {expected}", t.lengths[0]);
        let h = 1e-6;
        let numeric = (evaluate(q + h).lengths[0] - evaluate(q - h).lengths[0]) / (2.0 * h);
        assert!((t.jacobian()[(0, 0)] - numeric).abs() < 1e-9, "q {q}: {} vs {numeric}", t.jacobian()[(0, 0)]);
    }
}

#[test]
fn a_joint_equality_without_joint2_locks_its_joint_and_sizes_and_inactive_welds_are_skipped() {
    let model = import(
        r#"<mujoco>
  <size nuser_jnt="1"/>
  <worldbody>
    <body name="b">
      <joint name="held" user="7"/>
      <joint name="moving" axis="1 0 0"/>
      <inertial mass="1" diaginertia="1 1 1"/>
    </body>
  </worldbody>
  <equality>
    <joint joint1="held" polycoef="0.25 0 0 0 0"/>
    <weld body1="b" active="false"/>
  </equality>
</mujoco>"#,
    );
    let held = &model.model.coordinates[0];
    assert!(held.locked && held.default_value == 0.25);
    assert!(!model.model.coordinates[1].locked);
    assert!(model.model.couplings.is_empty());
}

#[test]
fn boundmass_and_boundinertia_raise_light_bodies_along_their_principal_axes() {
    let model = import(
        r#"<mujoco>
  <compiler boundmass="0.5" boundinertia="0.02"/>
  <worldbody>
    <body name="light">
      <joint name="a"/>
      <inertial mass="0.1" diaginertia="0.01 0.03 0.04"/>
    </body>
    <body name="tilted">
      <joint name="b"/>
      <inertial mass="2" fullinertia="0.05 0.05 0.1 0.04 0 0"/>
    </body>
  </worldbody>
</mujoco>"#,
    );
    let [light, tilted] = [&model.model.bodies[0], &model.model.bodies[1]];
    assert_eq!(light.mass, 0.5);
    assert_eq!(light.inertia, [0.02, 0.03, 0.04, 0.0, 0.0, 0.0]);
    assert_eq!(tilted.mass, 2.0);
    // Principal moments 0.01 (along x − y), 0.09 (along x + y) and 0.1 (z): 0.01 is raised to
    // 0.02, giving Ixx = Iyy = (0.09 + 0.02)/2 and Ixy = (0.09 − 0.02)/2.
    let i = tilted.inertia;
    let expected = [0.055, 0.055, 0.1, 0.035, 0.0, 0.0];
    assert!(i.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-15), "{i:?}");
}

/// MyoSuite's elbow gives 8 of a muscle's `gainprm` on the actuator and leaves the 9th (`fvmax`)
/// to its class: MuJoCo keeps the class's 1.4 there (the importer read 0 before, and the elbow's
/// forward simulation left MuJoCo's by 33 degrees RMS).
#[test]
fn a_partial_parameter_list_keeps_the_rest_of_its_class_chain() {
    let model = import(
        r#"<mujoco>
  <default>
    <general dyntype="muscle" gaintype="muscle" biastype="muscle" gainprm="0.75 1.05 -1 200 0.5 1.6 1.5 1.3 1.2" dynprm="0.01 0.04"/>
    <default class="fast">
      <general gainprm="0.7 1.1 -1 200 0.5 1.6 15 1.3 1.4" biasprm="0.7 1.1 500"/>
    </default>
  </default>
  <worldbody>
    <site name="a"/>
    <body name="b">
      <joint name="j"/>
      <inertial mass="1" diaginertia="1 1 1"/>
      <site name="c" pos="0 0 -0.3"/>
    </body>
  </worldbody>
  <tendon><spatial name="t"><site site="a"/><site site="c"/></spatial></tendon>
  <actuator>
    <general name="m" class="fast" tendon="t" lengthrange="0.2 0.4" gainprm="0.8 1.5 700 1 0.4 1.9 15 1.4"/>
  </actuator>
</mujoco>"#,
    );
    let m = &model.muscles[0];
    assert_eq!((m.gain.range, m.gain.force, m.gain.fpmax, m.gain.fvmax), ([0.8, 1.5], 700.0, 1.4, 1.4), "the actuator's 8, the class's 9th");
    assert_eq!((m.bias.range, m.bias.force, m.bias.scale), ([0.7, 1.1], 500.0, 0.0), "biasprm's 3 over the hard default of zeros");
}
