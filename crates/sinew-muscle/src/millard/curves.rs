//! Millard 2012's four muscle curves and the inverse force-velocity curve, built from their
//! `.osim` parameters as OpenSim 4.6's `SmoothSegmentedFunctionFactory` builds them.
//!
//! Every curve is a chain of quintic Bézier corners ([`corner`]) between points fixed by the
//! parameters; `curviness` ∈ [0, 1] maps to the corners' `c = 0.1 + 0.8·curviness`.

use super::bezier::{corner, ControlPoints, SegmentedCurve};
use super::MillardError;
use sinew_model::{ActiveForceLengthCurve, FiberForceLengthCurve, ForceVelocityCurve, TendonForceLengthCurve};

/// OpenSim's `scaleCurviness`: a curve parameter in [0, 1] as a corner's control-point fraction.
fn corner_fraction(curviness: f64) -> f64 {
    0.1 + 0.8 * curviness
}

fn check(condition: bool, what: impl FnOnce() -> String) -> Result<(), MillardError> {
    if condition {
        Ok(())
    } else {
        Err(MillardError::curve(what()))
    }
}

/// The active force-length multiplier of normalised fibre length (`createFiberActiveForceLengthCurve`
/// with `x2 = 1` and curviness 1, as `ActiveForceLengthCurve` calls it): five corners through
/// the steep ascending limb (from `min_norm_active_fiber_length`), the shallow one (slope
/// `shallow_ascending_slope` up to `transition_norm_fiber_length`), a plateau of width 0.1 at
/// 1, and the descending limb to `max_norm_active_fiber_length`; `minimum_value` at both ends.
pub fn active_force_length(p: &ActiveForceLengthCurve) -> Result<SegmentedCurve, MillardError> {
    let (x0, x1, x2, x3) = (p.min_norm_active_fiber_length, p.transition_norm_fiber_length, 1.0, p.max_norm_active_fiber_length);
    let (ylow, dydx) = (p.minimum_value, p.shallow_ascending_slope);
    let root_eps = f64::EPSILON.sqrt();
    check(x0 >= 0.0 && x1 > x0 + root_eps && x2 > x1 + root_eps && x3 > x2 + root_eps, || {
        format!("active force-length lengths must satisfy 0 ≤ {x0} < {x1} < 1 < {x3}")
    })?;
    check(ylow >= 0.0, || format!("active force-length minimum_value {ylow} is negative"))?;
    check(dydx >= 0.0 && dydx < (1.0 - ylow) / (x2 - x1), || format!("shallow_ascending_slope {dydx} is out of range"))?;
    let c = corner_fraction(1.0);
    let x_delta = 0.05 * x2;
    let xs = x2 - x_delta;
    let y0 = 0.0;
    let y1 = 1.0 - dydx * (xs - x1);
    let dydx01 = 1.25 * (y1 - y0) / (x1 - x0);
    let x01 = x0 + 0.5 * (x1 - x0);
    let y01 = y0 + 0.5 * (y1 - y0);
    let x1s = x1 + 0.5 * (xs - x1);
    let y1s = y1 + 0.5 * (1.0 - y1);
    let (y2, y3) = (1.0, 0.0);
    let x23 = (x2 + x_delta) + 0.5 * (x3 - (x2 + x_delta));
    let y23 = y2 + 0.5 * (y3 - y2);
    let dydx23 = (y3 - y2) / ((x3 - x_delta) - (x2 + x_delta));
    let corners = [
        corner([x0, ylow, 0.0], [x01, y01, dydx01], c)?,
        corner([x01, y01, dydx01], [x1s, y1s, dydx], c)?,
        corner([x1s, y1s, dydx], [x2, y2, 0.0], c)?,
        corner([x2, y2, 0.0], [x23, y23, dydx23], c)?,
        corner([x23, y23, dydx23], [x3, ylow, 0.0], c)?,
    ];
    SegmentedCurve::new(&corners, [x0, ylow], [x3, ylow], [0.0, 0.0])
}

/// The points of the force-velocity curve of normalised fibre velocity (−1 at the maximum
/// shortening velocity): four corners through (−1, 0), (−0.9, ·), (0, 1), (0.9, ·), (1, fmax).
/// `slopes_at_vmax` replaces the parameters' end slopes (the inverse curve needs them finite).
fn force_velocity_corners(p: &ForceVelocityCurve, slopes_at_vmax: [f64; 2]) -> Result<[ControlPoints; 4], MillardError> {
    let [dydx_c, dydx_e] = slopes_at_vmax;
    let (fmax, near_c, iso, near_e) = (p.max_eccentric_velocity_force_multiplier, p.concentric_slope_near_vmax, p.isometric_slope, p.eccentric_slope_near_vmax);
    check(fmax > 1.0, || format!("max_eccentric_velocity_force_multiplier {fmax} must exceed 1"))?;
    check((0.0..1.0).contains(&dydx_c) && near_c > dydx_c && near_c <= 1.0, || format!("concentric slopes {dydx_c}, {near_c} are out of range"))?;
    check(iso > 1.0, || format!("isometric_slope {iso} must exceed 1"))?;
    check((0.0..fmax - 1.0).contains(&dydx_e) && near_e >= dydx_e && near_e < fmax - 1.0, || format!("eccentric slopes {dydx_e}, {near_e} are out of range"))?;
    for curviness in [p.concentric_curviness, p.eccentric_curviness] {
        check((0.0..=1.0).contains(&curviness), || format!("force-velocity curviness {curviness} is not in [0, 1]"))?;
    }
    let (cc, ce) = (corner_fraction(p.concentric_curviness), corner_fraction(p.eccentric_curviness));
    let (xc, yc) = (-1.0, 0.0);
    let x_near_c = -0.9;
    let y_near_c = yc + 0.5 * near_c * (x_near_c - xc) + 0.5 * dydx_c * (x_near_c - xc);
    let (xe, ye) = (1.0, fmax);
    let x_near_e = 0.9;
    let y_near_e = ye + 0.5 * near_e * (x_near_e - xe) + 0.5 * dydx_e * (x_near_e - xe);
    Ok([
        corner([xc, yc, dydx_c], [x_near_c, y_near_c, near_c], cc)?,
        corner([x_near_c, y_near_c, near_c], [0.0, 1.0, iso], cc)?,
        corner([0.0, 1.0, iso], [x_near_e, y_near_e, near_e], ce)?,
        corner([x_near_e, y_near_e, near_e], [xe, ye, dydx_e], ce)?,
    ])
}

/// The force-velocity multiplier of normalised fibre velocity (`createFiberForceVelocityCurve`),
/// with end slopes `slopes_at_vmax` (concentric, eccentric); see [`super::Millard2012::new`]
/// for the slopes OpenSim substitutes per muscle formulation.
pub fn force_velocity(p: &ForceVelocityCurve, slopes_at_vmax: [f64; 2]) -> Result<SegmentedCurve, MillardError> {
    let corners = force_velocity_corners(p, slopes_at_vmax)?;
    SegmentedCurve::new(&corners, [-1.0, 0.0], [1.0, p.max_eccentric_velocity_force_multiplier], slopes_at_vmax)
}

/// The normalised fibre velocity of a force-velocity multiplier (`createFiberForceVelocityInverseCurve`):
/// the force-velocity curve's corners with `x` and `y` swapped. OpenSim's muscle builds it with
/// end slopes half the near-vmax slopes, so it stays finite and invertible.
pub fn force_velocity_inverse(p: &ForceVelocityCurve) -> Result<SegmentedCurve, MillardError> {
    let slopes = [0.5 * p.concentric_slope_near_vmax, 0.5 * p.eccentric_slope_near_vmax];
    check(slopes[0] > f64::EPSILON.powf(0.875) && slopes[1] > f64::EPSILON.powf(0.875), || {
        "the inverse force-velocity curve needs positive near-vmax slopes".into()
    })?;
    let swapped = force_velocity_corners(p, slopes)?.map(|c| ControlPoints { x: c.y, y: c.x });
    SegmentedCurve::new(&swapped, [0.0, -1.0], [p.max_eccentric_velocity_force_multiplier, 1.0], [1.0 / slopes[0], 1.0 / slopes[1]])
}

/// The passive fibre force-length multiplier of normalised fibre length (`createFiberForceLengthCurve`):
/// zero up to `1 + strain_at_zero_force`, a toe of slope `stiffness_at_low_force`, then
/// `stiffness_at_one_norm_force` at `(1 + strain_at_one_norm_force, 1)`, linear beyond.
pub fn fiber_force_length(p: &FiberForceLengthCurve) -> Result<SegmentedCurve, MillardError> {
    let (e_zero, e_iso, k_low, k_iso) = (p.strain_at_zero_force, p.strain_at_one_norm_force, p.stiffness_at_low_force, p.stiffness_at_one_norm_force);
    check(e_iso > e_zero, || format!("fibre strain_at_one_norm_force {e_iso} must exceed strain_at_zero_force {e_zero}"))?;
    check(k_iso > 1.0 / (e_iso - e_zero), || format!("fibre stiffness_at_one_norm_force {k_iso} must exceed {}", 1.0 / (e_iso - e_zero)))?;
    check(k_low > 0.0 && k_low < 1.0 / (e_iso - e_zero), || format!("fibre stiffness_at_low_force {k_low} is out of range"))?;
    check((0.0..=1.0).contains(&p.curviness), || format!("fibre curviness {} is not in [0, 1]", p.curviness))?;
    let c = corner_fraction(p.curviness);
    let (x_zero, x_iso) = (1.0 + e_zero, 1.0 + e_iso);
    let delta_x = (0.1 / k_iso).min(0.1 * (x_iso - x_zero));
    let x_low = x_zero + delta_x;
    let x_foot = x_zero + 0.5 * (x_low - x_zero);
    let y_low = k_low * (x_low - x_foot);
    let corners = [corner([x_zero, 0.0, 0.0], [x_low, y_low, k_low], c)?, corner([x_low, y_low, k_low], [x_iso, 1.0, k_iso], c)?];
    SegmentedCurve::new(&corners, [x_zero, 0.0], [x_iso, 1.0], [0.0, k_iso])
}

/// The tendon force-length multiplier of normalised tendon length (`createTendonForceLengthCurve`):
/// zero when slack, a toe up to `norm_force_at_toe_end`, then the line of slope
/// `stiffness_at_one_norm_force` through `(1 + strain_at_one_norm_force, 1)`.
pub fn tendon_force_length(p: &TendonForceLengthCurve) -> Result<SegmentedCurve, MillardError> {
    let (e_iso, k_iso, f_toe) = (p.strain_at_one_norm_force, p.stiffness_at_one_norm_force, p.norm_force_at_toe_end);
    check(e_iso > 0.0, || format!("tendon strain_at_one_norm_force {e_iso} must be positive"))?;
    check(f_toe > 0.0 && f_toe < 1.0, || format!("tendon norm_force_at_toe_end {f_toe} is not in (0, 1)"))?;
    check(k_iso > 1.0 / e_iso, || format!("tendon stiffness_at_one_norm_force {k_iso} must exceed {}", 1.0 / e_iso))?;
    check((0.0..=1.0).contains(&p.curviness), || format!("tendon curviness {} is not in [0, 1]", p.curviness))?;
    let c = corner_fraction(p.curviness);
    let x_iso = 1.0 + e_iso;
    let x_toe = (f_toe - 1.0) / k_iso + x_iso;
    let x_foot = 1.0 + (x_toe - 1.0) / 10.0;
    let y_toe_mid = 0.5 * f_toe;
    let x_toe_mid = (y_toe_mid - 1.0) / k_iso + x_iso;
    let dydx_toe_mid = y_toe_mid / (x_toe_mid - x_foot);
    let x_toe_ctrl = x_foot + 0.5 * (x_toe_mid - x_foot);
    let y_toe_ctrl = dydx_toe_mid * (x_toe_ctrl - x_foot);
    let corners =
        [corner([1.0, 0.0, 0.0], [x_toe_ctrl, y_toe_ctrl, dydx_toe_mid], c)?, corner([x_toe_ctrl, y_toe_ctrl, dydx_toe_mid], [x_toe, f_toe, k_iso], c)?];
    SegmentedCurve::new(&corners, [1.0, 0.0], [x_toe, f_toe], [0.0, k_iso])
}
