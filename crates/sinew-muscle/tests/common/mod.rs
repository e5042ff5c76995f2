//! What the curve tests share.

use sinew_muscle::MuscleParameters;

/// A deltoid-like muscle on MuJoCo's default curves: 1,142 N, length range 0.10-0.16 m.
pub fn deltoid_like() -> MuscleParameters {
    MuscleParameters {
        range: [0.75, 1.05],
        force: 1142.6,
        scale: 200.0,
        lmin: 0.5,
        lmax: 1.6,
        vmax: 1.5,
        fpmax: 1.3,
        fvmax: 1.2,
        length_range: [0.10, 0.16],
        acc0: 1.0,
    }
}

/// The grid the tests sweep: normalised lengths past every knot of `p`'s curves (knots
/// included) and normalised speeds past every knot of its force-velocity curve.
pub fn length_and_speed_grid(p: &MuscleParameters) -> (Vec<f64>, Vec<f64>) {
    let mut knots: Vec<f64> = vec![p.lmin, 0.5 * (p.lmin + 1.0), 1.0, 0.5 * (1.0 + p.lmax), p.lmax];
    knots.extend((0..=80).map(|i| 0.2 + 2.0 * i as f64 / 80.0));
    let speeds: Vec<f64> = [-1.0, 0.0, p.fvmax - 1.0].into_iter().chain((0..=40).map(|j| -1.5 + 2.2 * j as f64 / 40.0)).collect();
    (knots, speeds)
}

/// The deltoid-like muscle, and the same with its force derived from `scale / acc0` (`force`
/// −1).
pub fn deltoid_and_derived() -> [MuscleParameters; 2] {
    let mut derived = deltoid_like();
    derived.force = -1.0;
    [deltoid_like(), derived]
}

/// One point of [`grid_points`]: normalised length and speed, activation, and the actuator's
/// length (m) and velocity (m/s) there.
pub struct GridPoint {
    pub l_norm: f64,
    pub v_norm: f64,
    pub activation: f64,
    pub length: f64,
    pub velocity: f64,
}

/// Every point of `p`'s [`length_and_speed_grid`] at activations 0, 0.3 and 1.
pub fn grid_points(p: &MuscleParameters) -> Vec<GridPoint> {
    let optimal = p.optimal_length();
    let (knots, speeds) = length_and_speed_grid(p);
    let mut points = Vec::new();
    for &l_norm in &knots {
        for &v_norm in &speeds {
            for &activation in &[0.0, 0.3, 1.0] {
                let (length, velocity) = (p.length_range[0] + (l_norm - p.range[0]) * optimal, v_norm * optimal * p.vmax);
                points.push(GridPoint { l_norm, v_norm, activation, length, velocity });
            }
        }
    }
    points
}
