//! What `sinew track` may do to its inputs before the run, each on request and stated in the
//! report: low-pass the recorded motion, as OpenSim's CMC and RRA filter their kinematics
//! (`lowpass_cutoff_frequency_for_kinematics`, 6 Hz in its examples), hold MoBL-ARMS's
//! elv_angle where it is undefined, and give the model's phantom bodies a small inertia.

use sinew_emg::{Butterworth, FilterKind};
use sinew_input::storage::Storage;
use sinew_model::Model;

/// The order of one pass of [`lowpass`]: 2, run forward and backward, so the field's "4th-order
/// zero-lag Butterworth" (Winter's): zero phase, −6 dB at the cutoff.
pub const LOWPASS_ORDER: usize = 2;

/// Every column of `storage` low-passed at `cutoff` Hz (a Butterworth of [`LOWPASS_ORDER`]
/// forward and backward, the ends padded by odd reflection: `sinew_emg::Butterworth::zero_phase`).
/// The samples must be evenly spaced (within 1e-6 of the mean step) and finite, the cutoff
/// below half their rate.
pub fn lowpass(storage: &Storage, cutoff: f64) -> anyhow::Result<Storage> {
    let n = storage.times.len();
    anyhow::ensure!(n >= 2, "{}: {} rows, too few to filter", storage.file, n);
    let step = (storage.times[n - 1] - storage.times[0]) / (n - 1) as f64;
    if let Some(k) = storage.times.windows(2).position(|w| ((w[1] - w[0]) - step).abs() > 1e-6 * step.max(1e-12) + 1e-9) {
        anyhow::bail!(
            "{}: the rows are not evenly spaced in time (row {} to {}: {} s against a mean step of {step} s), so they cannot be low-passed",
            storage.file,
            k + 1,
            k + 2,
            storage.times[k + 1] - storage.times[k]
        );
    }
    let filter = Butterworth::new(FilterKind::LowPass, LOWPASS_ORDER, cutoff, 1.0 / step).map_err(|e| anyhow::anyhow!("--lowpass-hz: {e}"))?;
    let mut filtered = storage.clone();
    for (c, label) in storage.labels.iter().enumerate() {
        let column: Vec<f64> = storage.values.iter().map(|row| row[c]).collect();
        let smooth = filter.zero_phase(&column).map_err(|e| anyhow::anyhow!("{}: column {label}: {e}", storage.file))?;
        for (row, v) in filtered.values.iter_mut().zip(smooth) {
            row[c] = v;
        }
    }
    filtered.name = format!("{} (low-passed at {cutoff} Hz)", storage.name);
    Ok(filtered)
}

/// The column of `storage` that is coordinate `name`, through the `--rename from=to` pairs.
fn column_of(storage: &Storage, renames: &[(String, String)], name: &str) -> anyhow::Result<usize> {
    let label = renames.iter().find(|(_, to)| to == name).map_or(name, |(from, _)| from.as_str());
    storage.column(label).ok_or_else(|| anyhow::anyhow!("{}: --hold-elv-angle-below needs a column {label} (the coordinate {name})", storage.file))
}

/// Where `storage`'s shoulder_elv is below `below` degrees, its elv_angle replaced by the value
/// linear in time between the nearest rows before and after that are not (the first or last
/// such row held at the ends; all rows below: left as they are). Returns the rows changed.
/// Only the free coordinate changes: `sinew track` reads a `.mot`'s free coordinates and
/// computes the coupled ones.
pub fn hold_elv_angle(storage: &mut Storage, renames: &[(String, String)], below: f64) -> anyhow::Result<usize> {
    anyhow::ensure!(below.is_finite() && below > 0.0, "--hold-elv-angle-below {below}: expected a positive number of degrees");
    let (plane, elevation) = (column_of(storage, renames, "elv_angle")?, column_of(storage, renames, "shoulder_elv")?);
    let threshold = if storage.in_degrees { below } else { below.to_radians() };
    let low: Vec<bool> = storage.values.iter().map(|row| row[elevation] < threshold).collect();
    let kept: Vec<usize> = (0..low.len()).filter(|&k| !low[k]).collect();
    if kept.is_empty() {
        return Ok(0);
    }
    let mut changed = 0;
    for k in (0..low.len()).filter(|&k| low[k]) {
        let after = kept.partition_point(|&j| j < k);
        let value = match (after.checked_sub(1).map(|i| kept[i]), kept.get(after)) {
            (Some(a), Some(&b)) => {
                let w = (storage.times[k] - storage.times[a]) / (storage.times[b] - storage.times[a]);
                storage.values[a][plane] * (1.0 - w) + storage.values[b][plane] * w
            }
            (Some(a), None) => storage.values[a][plane],
            (None, Some(&b)) => storage.values[b][plane],
            (None, None) => unreachable!("kept is not empty"),
        };
        storage.values[k][plane] = value;
        changed += 1;
    }
    Ok(changed)
}

/// Sets the principal inertia of `model`'s phantom bodies ([`sinew_model::Body::is_phantom`]:
/// under 1 g with inertia of 0.01 kg m² or more) to `inertia` kg m² (products 0) and returns
/// their names. MoBL-ARMS's four weigh 0.1 g and carry 1 kg m² about each axis, which puts
/// 1.0-3.3 kg m² on `elv_angle` (the bones add 0-0.45, by pose) and makes a swing of the plane
/// of elevation with the arm low cost hundreds of N m.
pub fn set_phantom_inertia(model: &mut Model, inertia: f64) -> anyhow::Result<Vec<String>> {
    anyhow::ensure!(
        inertia.is_finite() && inertia > 0.0,
        "--phantom-inertia {inertia}: expected a positive number of kg m² (0 would leave elv_angle without inertia at shoulder_elv = 0)"
    );
    let mut changed = Vec::new();
    for body in model.bodies.iter_mut().filter(|b| b.is_phantom()) {
        body.inertia = [inertia, inertia, inertia, 0.0, 0.0, 0.0];
        changed.push(body.name.clone());
    }
    Ok(changed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn storage(times: Vec<f64>, column: Vec<f64>) -> Storage {
        Storage {
            file: "m.mot".into(),
            name: "m".into(),
            labels: vec!["elbow_flexion".into()],
            times,
            values: column.into_iter().map(|v| vec![v]).collect(),
            in_degrees: true,
            warnings: Vec::new(),
        }
    }

    #[test]
    fn a_slow_motion_passes_and_fast_noise_is_removed() {
        // 1 Hz at 100 Hz sampling plus a 40 Hz ripple: at 6 Hz the first passes (|H|² at 1 Hz
        // of a 2nd-order Butterworth: 1/(1 + (1/6)⁴) = 0.9992), the second is cut to
        // 1/(1 + (40/6)⁴) = 5.1e-4 of itself.
        let times: Vec<f64> = (0..500).map(|k| k as f64 / 100.0).collect();
        let slow = |t: f64| 30.0 * (2.0 * std::f64::consts::PI * t).sin();
        let column = times.iter().map(|&t| slow(t) + 2.0 * (2.0 * std::f64::consts::PI * 40.0 * t).sin()).collect();
        let filtered = lowpass(&storage(times.clone(), column), 6.0).unwrap();
        for (k, t) in times.iter().enumerate().skip(50).take(400) {
            // 30 × (1 − 0.9992) = 0.024 from the gain, 2 × 5.1e-4 from the ripple.
            assert!((filtered.values[k][0] - slow(*t)).abs() < 0.03, "t {t}: {}", filtered.values[k][0]);
        }
    }

    #[test]
    fn uneven_rows_and_a_cutoff_above_nyquist_are_refused() {
        let uneven = storage(vec![0.0, 0.01, 0.03, 0.04], vec![0.0; 4]);
        assert!(lowpass(&uneven, 6.0).unwrap_err().to_string().contains("not evenly spaced"));
        let even = storage(vec![0.0, 0.01, 0.02, 0.03], vec![0.0; 4]);
        assert!(lowpass(&even, 60.0).unwrap_err().to_string().contains("--lowpass-hz"));
    }

    #[test]
    fn elv_angle_is_held_linear_across_the_arm_at_the_side() {
        let mut motion = Storage {
            file: "m.mot".into(),
            name: "m".into(),
            labels: vec!["plane".into(), "shoulder_elv".into()],
            times: vec![0.0, 0.1, 0.2, 0.3, 0.4],
            values: vec![vec![10.0, 1.0], vec![20.0, 30.0], vec![-80.0, 2.0], vec![90.0, 3.0], vec![60.0, 40.0]],
            in_degrees: true,
            warnings: Vec::new(),
        };
        let renames = [("plane".to_string(), "elv_angle".to_string())];
        assert_eq!(hold_elv_angle(&mut motion, &renames, 5.0).unwrap(), 3);
        let plane: Vec<f64> = motion.values.iter().map(|r| r[0]).collect();
        // Row 0 held at row 1's value; rows 2 and 3 linear from 20 (t 0.1) to 60 (t 0.4).
        for (got, expected) in plane.iter().zip([20.0, 20.0, 20.0 + 40.0 / 3.0, 20.0 + 80.0 / 3.0, 60.0]) {
            assert!((got - expected).abs() < 1e-12, "{plane:?}");
        }
        assert!(hold_elv_angle(&mut motion, &[], 5.0).unwrap_err().to_string().contains("elv_angle"));
    }

    #[test]
    fn only_mobl_arms_phantoms_change() {
        let mut model = sinew_model::embedded::default_model();
        let humerus = model.bodies.iter().find(|b| b.name == "humerus").unwrap().inertia;
        let changed = set_phantom_inertia(&mut model, 1e-4).unwrap();
        assert_eq!(changed, ["clavphant", "scapphant", "humphant", "humphant1"]);
        assert_eq!(model.bodies.iter().find(|b| b.name == "humerus").unwrap().inertia, humerus);
        assert!(set_phantom_inertia(&mut model, 0.0).is_err());
    }
}
