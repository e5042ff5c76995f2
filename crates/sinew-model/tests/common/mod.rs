//! What the lane tests share (sinew-model's `tests/kinematic_lanes.rs`, and sinew-dynamics's
//! lane tests, which include this file by its path): the models, a seeded generator and random
//! people.

use sinew_model::lanes::Lanes;
use sinew_model::{embedded, AxisMotion, Function, Model, Placement, Skeleton, TransformAxis};

/// People per batch.
pub const LANES: usize = 8;

/// A small deterministic generator (no dependency): uniform in [0, 1).
pub fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// Arm26 with a constant rotation on the shoulder, and on the elbow a rotated, offset child
/// frame and a translation following the shoulder on a quadratic (in a moving frame, so that
/// its Coriolis term counts): what neither embedded model has.
pub fn arm26_with_offsets() -> Model {
    let mut model = embedded::model("arm26").unwrap();
    let shoulder = model.joints.iter_mut().find(|j| j.name == "r_shoulder").unwrap();
    shoulder
        .axes
        .insert(0, TransformAxis { motion: AxisMotion::Rotation, axis: [1.0, 0.0, 0.0], coordinate: None, function: Function::Constant { value: 0.2 } });
    let elbow = model.joints.iter_mut().find(|j| j.name == "r_elbow").unwrap();
    elbow.child_frame = Placement { translation: [0.01, -0.02, 0.005], rotation_xyz: [0.1, -0.2, 0.3] };
    elbow.axes.push(TransformAxis {
        motion: AxisMotion::Translation,
        axis: [0.6, 0.8, 0.0],
        coordinate: Some("r_shoulder_elev".into()),
        function: Function::Polynomial { coefficients: vec![0.003, 0.01, 0.002] },
    });
    model.validate().unwrap();
    model
}

/// MoBL-ARMS, Arm26 and Arm26 with offsets.
pub fn models() -> Vec<(&'static str, Model)> {
    vec![("mobl_arms", embedded::default_model()), ("arm26", embedded::model("arm26").unwrap()), ("arm26 with offsets", arm26_with_offsets())]
}

/// Free coordinates and speeds of `LANES` people, `[j]` holding coordinate `j` of each: each
/// coordinate uniform over its range widened by 10% at each end, speeds uniform in ±6 rad/s.
pub fn random_people(model: &Model, skeleton: &Skeleton, seed: &mut u64) -> (Vec<Lanes<LANES>>, Vec<Lanes<LANES>>) {
    let free = skeleton
        .free_coordinates()
        .iter()
        .map(|&i| {
            let [low, high] = model.coordinates[i].range;
            let margin = 0.1 * (high - low);
            Lanes::from_fn(|_| low - margin + (high - low + 2.0 * margin) * uniform(seed))
        })
        .collect();
    let speeds = skeleton.free_coordinates().iter().map(|_| Lanes::from_fn(|_| 12.0 * uniform(seed) - 6.0)).collect();
    (free, speeds)
}

/// Lane `l` of per-coordinate lanes.
pub fn lane(values: &[Lanes<LANES>], l: usize) -> Vec<f64> {
    values.iter().map(|v| v.0[l]).collect()
}
