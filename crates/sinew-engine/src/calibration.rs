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
//!   longest musculotendon length the muscle reaches over the joints' ranges (the engine's
//!   lengths: the path fit's where the model has one, else exact), mapped onto MuJoCo's
//!   default operating range `[0.75, 1.05]` (the article's "scaled ranges"; sinew samples the free
//!   coordinates' box by a Halton sequence instead of MuJoCo's simulated length-range search) — or
//!   OpenSim's rigid-tendon fibre length, `L = (l − l_slack)/(l_opt·cos α_opt)`;
//! - activation and deactivation time constants: OpenSim's.

use crate::{PathModel, SimulationError};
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
    /// Derives the parameters of `model`'s muscles (paths compiled in `paths`) for the engine's
    /// default path model, [`PathModel::Fitted`].
    pub fn derive(model: &Model, paths: &PathSet, lengths: LengthCalibration) -> Result<MuscleCalibration, SimulationError> {
        MuscleCalibration::derive_on(model, paths, lengths, PathModel::Fitted)
    }

    /// Derives the parameters for a simulation on `path_model`: the length ranges are those of
    /// the lengths it runs (the model's path fit, or exact wrapping).
    pub fn derive_on(model: &Model, paths: &PathSet, lengths: LengthCalibration, path_model: PathModel) -> Result<MuscleCalibration, SimulationError> {
        let fit = match path_model {
            PathModel::Fitted => sinew_path::fit::embedded_fit(model),
            PathModel::Exact => None,
        };
        let ranges = match lengths {
            LengthCalibration::Motion { samples } => Some(length_ranges(model, paths, samples, fit.as_deref())),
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
/// coordinates' ranges and the default pose: the lengths the engine runs, from the path fit
/// `fit` where it has one for the muscle (the model's embedded fit,
/// [`sinew_path::fit::embedded_fit`]: the continuous branch of OpenSim's paths, as MuJoCo's
/// `lengthrange` is taken from the simulator's own actuator lengths), from exact wrapping for
/// the others.
fn length_ranges(model: &Model, paths: &PathSet, samples: usize, fit: Option<&sinew_path::fit::FittedPaths>) -> Vec<[f64; 2]> {
    sampled_lengths(model, paths, samples, fit).into_iter().map(robust_range).collect()
}

/// Each muscle's lengths (m) at the default pose (sample 0) and `samples` Halton poses of the
/// free coordinates' ranges, in sample order: from `fit` where it is reliable for the muscle,
/// exact otherwise.
fn sampled_lengths(model: &Model, paths: &PathSet, samples: usize, fit: Option<&sinew_path::fit::FittedPaths>) -> Vec<Vec<f64>> {
    let skeleton: &Skeleton = paths.skeleton();
    let free = skeleton.free_coordinates().to_vec();
    let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
    let defaults: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let muscles = model.muscles.len();
    let fitted: Vec<bool> = (0..muscles).map(|m| fit.is_some_and(|f| f.is_reliable(m))).collect();
    let any_exact = fitted.iter().any(|f| !f);
    // Exact paths are slow (257 poses of MoBL-ARMS took 0.45 s on one thread): their poses
    // are shared out among up to four threads (every `threads`-th sample each), and put back
    // in sample order.
    let threads = if any_exact { std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4) } else { 1 };
    let sample_lengths = |first: usize| {
        let mut state = skeleton.new_state();
        let mut fit_state = fit.map(|f| f.new_state()).unwrap_or_default();
        let mut results = vec![sinew_path::PathGeometry::default(); muscles];
        let mut rows = Vec::with_capacity(samples / threads + 1);
        for sample in (first..=samples).step_by(threads) {
            let pose: Vec<f64> =
                if sample == 0 { defaults.clone() } else { ranges.iter().enumerate().map(|(d, r)| r[0] + (r[1] - r[0]) * halton(sample, d)).collect() };
            if any_exact {
                skeleton.update(&pose, &mut state);
                paths.evaluate_geometry_where(&state, &mut results, 1, |m| !fitted[m]);
            }
            if let Some(fit) = fit {
                fit.evaluate_where(&pose, &mut fit_state, |m| fitted[m]);
            }
            let row: Vec<f64> = (0..muscles).map(|m| if fitted[m] { fit_state.lengths[m] } else { results[m].length }).collect();
            rows.push((sample, row));
        }
        rows
    };
    let parts: Vec<Vec<(usize, Vec<f64>)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (1..threads).map(|first| scope.spawn(move || sample_lengths(first))).collect();
        let mut parts = vec![sample_lengths(0)];
        parts.extend(handles.into_iter().map(|h| h.join().expect("a calibration thread panicked")));
        parts
    });
    let mut lengths = vec![vec![0.0; samples + 1]; muscles];
    for (sample, row) in parts.into_iter().flatten() {
        for (all, length) in lengths.iter_mut().zip(row) {
            all[sample] = length;
        }
    }
    lengths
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
    use super::{robust_range, sampled_lengths};

    /// The default model's ranges from its path fit (what the engine runs) against those of
    /// exact wrapping. The fit follows the branch of the default pose (docs/wrap_jumps.md);
    /// exact wrapping at some of the 257 poses lands on other branches, and the quantiles keep
    /// what lies within 10 deviations of the median, which stretches the range. So: a muscle
    /// whose exact lengths stay within 3 mm of the fit's at every pose (one branch; the fit's
    /// own errors are 0.2-0.3 mm RMS, a few mm at worst) has its optimal length `L0` (range /
    /// 0.3) within 2% of the exact calibration's; the others are listed (the printout gives
    /// each one's difference and its farthest pose).
    #[test]
    fn fitted_ranges_agree_with_the_exact_ones_where_exact_wrapping_stays_on_one_branch() {
        let model = sinew_model::embedded::default_model();
        let paths = sinew_path::PathSet::new(&model).unwrap();
        let fit = sinew_path::fit::embedded_fit(&model).expect("the default model has its fit");
        let fitted = sampled_lengths(&model, &paths, 256, Some(&fit));
        let exact = sampled_lengths(&model, &paths, 256, None);
        let (mut one_branch, mut other_branches) = (0, Vec::new());
        for (m, muscle) in model.muscles.iter().enumerate() {
            let off = fitted[m].iter().zip(&exact[m]).map(|(f, e)| (f - e).abs()).fold(0.0, f64::max);
            let spread = |r: [f64; 2]| r[1] - r[0];
            let (f, e) = (robust_range(fitted[m].clone()), robust_range(exact[m].clone()));
            let difference = spread(f) / spread(e) - 1.0;
            if off <= 3e-3 {
                one_branch += 1;
                assert!(difference.abs() < 0.02, "{}: L0 from the fit {:.4} m, exact {:.4} m", muscle.name, spread(f) / 0.3, spread(e) / 0.3);
            } else {
                other_branches.push(format!("{} {:+.1}% (exact up to {:.0} mm off the fit)", muscle.name, 100.0 * difference, 1e3 * off));
            }
        }
        println!("{one_branch} muscles on one branch; on others: {other_branches:?}");
        // 29 of 50 when written (the other 21 each reach another branch at some pose: TMIN's
        // 180 m away); a guard that the comparison keeps most muscles, not a figure to meet.
        assert!(one_branch >= 25, "only {one_branch} muscles stay on the fit's branch");
    }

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
