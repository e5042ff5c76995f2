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
