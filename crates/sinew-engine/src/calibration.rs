//! Per-muscle parameters of the article's (MuJoCo's) muscle model, derived from an OpenSim
//! muscle.
//!
//! MuJoCo describes a muscle by its peak force, an operating range `[r0, r1]` of normalised
//! length, and the actuator's length range `[l_min, l_max]` that maps onto it: normalised
//! length `L = r0 + (l − l_min)/L0` with `L0 = (l_max − l_min)/(r1 − r0)`. sinew derives them so:
//!
//! - peak force: OpenSim's `max_isometric_force` (N);
//! - the curve shapes (`lmin` 0.5, `lmax` 1.6, `vmax` 1.5, `fpmax` 1.3, `fvmax` 1.2): MuJoCo's
//!   defaults, as the article uses them;
//! - the lengths, by [`LengthCalibration`]: either MuJoCo's way (the default) — the shortest and
//!   longest musculotendon length the muscle reaches over the joints' ranges, mapped onto MuJoCo's
//!   default operating range `[0.75, 1.05]` (the article's "scaled ranges"; sinew samples the free
//!   coordinates' box by a Halton sequence instead of MuJoCo's simulated length-range search) — or
//!   OpenSim's rigid-tendon fibre length, `L = (l − l_slack)/(l_opt·cos α_opt)`;
//! - activation and deactivation time constants: OpenSim's.

use crate::SimulationError;
use sinew_model::{Model, Skeleton};
use sinew_muscle::{ActivationDynamics, MuscleParameters};
use sinew_path::sampling::halton;
use sinew_path::PathSet;

/// How a muscle's normalised length is obtained from its musculotendon length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LengthCalibration {
    /// MuJoCo's: the length range over the joints' ranges (from `samples` poses plus the
    /// default one) mapped onto the operating range `[0.75, 1.05]`.
    Motion {
        /// Number of sampled poses.
        samples: usize,
    },
    /// OpenSim's rigid-tendon normalised fibre length `(l − l_slack)/(l_opt cos α_opt)`.
    FibreLength,
}

impl Default for LengthCalibration {
    /// MuJoCo's, from 256 poses.
    fn default() -> Self {
        LengthCalibration::Motion { samples: 256 }
    }
}

/// The muscle-model parameters of every muscle of a model, in model order.
#[derive(Clone, Debug, PartialEq)]
pub struct MuscleCalibration {
    /// Force-length-velocity parameters.
    pub parameters: Vec<MuscleParameters>,
    /// Activation time constants.
    pub activation: Vec<ActivationDynamics>,
}

/// MuJoCo's default operating range of normalised length.
const OPERATING_RANGE: [f64; 2] = [0.75, 1.05];

impl MuscleCalibration {
    /// Derives the parameters of `model`'s muscles (paths compiled in `paths`).
    pub fn derive(model: &Model, paths: &PathSet, lengths: LengthCalibration) -> Result<MuscleCalibration, SimulationError> {
        let ranges = match lengths {
            LengthCalibration::Motion { samples } => Some(length_ranges(model, paths, samples)),
            LengthCalibration::FibreLength => None,
        };
        let mut parameters = Vec::with_capacity(model.muscles.len());
        for (index, muscle) in model.muscles.iter().enumerate() {
            let (range, length_range) = match &ranges {
                Some(ranges) => {
                    let [low, high] = ranges[index];
                    let spread = high - low;
                    if spread.is_nan() || spread <= 1e-6 {
                        return Err(SimulationError::Model(format!(
                            "muscle `{}` keeps its length ({low:.4} m) over the whole range of motion; it cannot be calibrated by motion",
                            muscle.name
                        )));
                    }
                    (OPERATING_RANGE, [low, high])
                }
                None => {
                    let l0 = muscle.optimal_fiber_length * muscle.pennation_angle_at_optimal.cos();
                    let slack = muscle.tendon_slack_length;
                    (OPERATING_RANGE, [slack + OPERATING_RANGE[0] * l0, slack + OPERATING_RANGE[1] * l0])
                }
            };
            parameters.push(MuscleParameters {
                range,
                force: muscle.max_isometric_force,
                scale: 200.0,
                lmin: 0.5,
                lmax: 1.6,
                vmax: 1.5,
                fpmax: 1.3,
                fvmax: 1.2,
                length_range,
                acc0: 1.0,
            });
        }
        let activation = model
            .muscles
            .iter()
            .map(|m| ActivationDynamics { tau_activation: m.activation_time_constant, tau_deactivation: m.deactivation_time_constant, smoothing_width: 0.0 })
            .collect();
        Ok(MuscleCalibration { parameters, activation })
    }
}

/// The shortest and longest length of each muscle over `samples` Halton poses of the free
/// coordinates' ranges and the default pose.
fn length_ranges(model: &Model, paths: &PathSet, samples: usize) -> Vec<[f64; 2]> {
    let skeleton: &Skeleton = paths.skeleton();
    let free = skeleton.free_coordinates().to_vec();
    let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
    let defaults: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let muscles = model.muscles.len();
    // The poses are shared out among up to four threads (every `threads`-th sample each): the
    // exact paths over 257 poses took 0.45 s of a door run's start on one thread. Each muscle's
    // lengths are sorted afterwards, so the ranges do not depend on the split.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4);
    let sample_lengths = |first: usize| {
        let mut state = skeleton.new_state();
        let mut results = vec![sinew_path::PathGeometry::default(); muscles];
        let mut lengths = vec![Vec::with_capacity(samples / threads + 1); muscles];
        for sample in (first..=samples).step_by(threads) {
            let pose: Vec<f64> =
                if sample == 0 { defaults.clone() } else { ranges.iter().enumerate().map(|(d, r)| r[0] + (r[1] - r[0]) * halton(sample, d)).collect() };
            skeleton.update(&pose, &mut state);
            paths.evaluate_geometry_all(&state, &mut results, 1);
            for (seen, result) in lengths.iter_mut().zip(&results) {
                seen.push(result.length);
            }
        }
        lengths
    };
    let parts: Vec<Vec<Vec<f64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (1..threads).map(|first| scope.spawn(move || sample_lengths(first))).collect();
        let mut parts = vec![sample_lengths(0)];
        parts.extend(handles.into_iter().map(|h| h.join().expect("a calibration thread panicked")));
        parts
    });
    let mut lengths = vec![Vec::with_capacity(samples + 1); muscles];
    for part in parts {
        for (all, seen) in lengths.iter_mut().zip(part) {
            all.extend(seen);
        }
    }
    lengths.into_iter().map(robust_range).collect()
}

/// The length range is taken between these quantiles of the sampled lengths, not the extremes:
/// OpenSim's wrapping has non-physiological branches at a few percent of poses (LAT1 reaches
/// 1.48 m, ECRL 0.91 m against a typical 0.3 m) that would stretch `L0` several times over.
const PERCENTILES: [f64; 2] = [0.01, 0.99];

/// Lengths farther from the median than this many median absolute deviations are left out
/// before the quantiles are taken: the samples on wrap branches far off the muscle's own
/// surface. For lengths spread evenly over a range the deviation is a quarter of the range, so
/// nothing within 2.5 ranges of the median is ever left out; the quantiles alone did not
/// suffice where more than 1% of the poses lie on such branches (TMIN's range came out ~100 m,
/// `L0` 4,500 optimal lengths; INFSP's and ECRL's 26-27: docs/static_optimization_vs_opensim.md).
const OUTLIER_DEVIATIONS: f64 = 10.0;

/// The `[PERCENTILES]` range of `seen` after the outliers (see [`OUTLIER_DEVIATIONS`]).
fn robust_range(mut seen: Vec<f64>) -> [f64; 2] {
    seen.sort_by(f64::total_cmp);
    let median = seen[seen.len() / 2];
    let mut deviations: Vec<f64> = seen.iter().map(|l| (l - median).abs()).collect();
    deviations.sort_by(f64::total_cmp);
    let deviation = deviations[deviations.len() / 2];
    let kept: Vec<f64> = if deviation > 0.0 { seen.iter().copied().filter(|l| (l - median).abs() <= OUTLIER_DEVIATIONS * deviation).collect() } else { seen };
    let at = |fraction: f64| kept[((kept.len() - 1) as f64 * fraction).round() as usize];
    [at(PERCENTILES[0]), at(PERCENTILES[1])]
}

#[cfg(test)]
mod tests {
    use super::robust_range;

    #[test]
    fn lengths_on_far_branches_are_left_out_of_the_range() {
        // 200 lengths evenly over 0.20-0.30 m and 20 (9%) on a branch at 1-5 m: the range is the
        // 1st-99th percentile of the 200.
        let mut seen: Vec<f64> = (0..200).map(|i| 0.20 + 0.10 * i as f64 / 199.0).collect();
        seen.extend((0..20).map(|i| 1.0 + 0.2 * i as f64));
        let [low, high] = robust_range(seen);
        assert!((low - 0.201).abs() < 1e-3 && (high - 0.299).abs() < 1e-3, "{low} {high}");
    }

    #[test]
    fn evenly_spread_lengths_keep_their_quantiles() {
        let seen: Vec<f64> = (0..257).map(|i| 0.3 + 0.2 * i as f64 / 256.0).collect();
        let mut sorted = seen.clone();
        sorted.sort_by(f64::total_cmp);
        let expected = [sorted[3], sorted[253]];
        assert_eq!(robust_range(seen), expected);
    }
}
