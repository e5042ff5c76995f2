//! Fitted muscle paths: each muscle's length as a polynomial of the free coordinates it spans,
//! fitted to the exact OpenSim-semantics evaluator ([`crate::PathSet::evaluate`]), with moment arms as
//! the polynomial's exact derivatives.
//!
//! OpenSim's wrapping costs about 0.6 ms for all 50 MoBL-ARMS paths, and it jumps to
//! non-physiological branches at a few percent of poses (TMIN reaches 180 m, LAT1 1.5 m, ECRL
//! 0.9 m). The fast path of the engine therefore evaluates a smooth model of each path instead, the
//! approach of Sobinov et al. (2020, "Approximating complex musculoskeletal biomechanics using
//! multidimensional autogenerating polynomials", PLoS Comput Biol 16(12): e1008350):
//!
//! - `L_m(q) = Σ c_t Π_k T_{e_tk}(x_k)`, Chebyshev polynomials `T_n` of total degree `≤ d_m` in the
//!   coordinates the muscle spans, scaled to `x ∈ [−1, 1]` over their ranges (plus a margin);
//!   outside that box the length continues linearly from the box's face, so it stays C¹ and bounded;
//! - `r_m = −∂L_m/∂q`, the polynomial's derivative, exact for the fitted length: the generalized
//!   force of a tension `F` is `r F`, which does no work the length does not account for;
//! - the coefficients minimise the squared error of length and of `0.1 ×` moment arm at Halton
//!   samples of the spanned coordinates' box (exact `−dL/dq` from the dual-number evaluator), with
//!   OpenSim's outlying branches trimmed (samples whose length or moment arm is implausible, then
//!   those whose length is far off the fit); the degree is the lowest that meets the tolerance
//!   on separate validation samples.
//!
//! Fits are made by [`PathFit::fit`] (`sinew fit-paths`), stored as JSON beside the model, and
//! checked against the model by a fingerprint; [`FittedPaths`] evaluates them.

mod basis;
mod batch;
mod evaluate;
mod fused;
mod solve;

pub use batch::{batch_block_size, BatchState, LANES, WIDE_LANES};
pub use evaluate::{FittedPaths, FittedState};
pub use solve::{FitOptions, FitProgress};

use serde::{Deserialize, Serialize};

/// The format name written in every fit file.
pub const FORMAT: &str = "sinew-path-fit";
/// The version of the fit format this build reads and writes.
pub const VERSION: u32 = 1;

/// Polynomial fits of every muscle path of one model (the stored form).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathFit {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] when written.
    pub version: u32,
    /// The model's fingerprint ([`model_fingerprint`]); a fit is only used for its own model.
    pub model_fingerprint: String,
    /// Names of the model's free coordinates, in order.
    pub free_coordinates: Vec<String>,
    /// One fit per muscle, in model order.
    pub muscles: Vec<MuscleFit>,
}

/// One muscle's fitted length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleFit {
    /// The muscle's name.
    pub name: String,
    /// Indices into the free coordinates of those the length depends on.
    pub coordinates: Vec<usize>,
    /// Per spanned coordinate, the lower and upper edge of the fitted box (rad or m).
    pub domain: Vec<[f64; 2]>,
    /// Total degree of the polynomial.
    pub degree: usize,
    /// Chebyshev coefficients, terms ordered by total degree then lexicographically (m).
    pub coefficients: Vec<f64>,
    /// How well the fit reproduces the exact evaluator.
    pub report: FitReport,
    /// Whether the engine should use this fit: false when over half of the fitting samples lie
    /// off the branch followed from the default pose (the polynomial would then be continuing
    /// its branch over most of the box with no samples); such a muscle is evaluated exactly.
    /// Where fewer are off it (SUP: 48%, OpenSim switching branch at pro_sup 4°; ECRL: 22%, a
    /// torus wrap jumping by 0.59 m), the fit continues the followed branch smoothly.
    pub reliable: bool,
}

/// The largest share of fitting samples off the followed branch for a fit to be reliable.
pub const MAX_OFF_BRANCH_SHARE: f64 = 0.5;

/// How a fit compares with the exact evaluator (at samples it was not fitted to).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// Samples fitted to.
    pub samples: usize,
    /// Of those, samples left out as OpenSim's outlying branches.
    pub outliers: usize,
    /// Validation samples compared.
    pub validation_samples: usize,
    /// Of those, left out as outlying branches (the same test as for fitting).
    pub validation_outliers: usize,
    /// RMS and largest length error at the validation samples (m).
    pub length_rms: f64,
    /// Largest length error (m).
    pub length_max: f64,
    /// RMS moment-arm error over the spanned coordinates (m).
    pub moment_arm_rms: f64,
    /// Largest moment-arm error (m).
    pub moment_arm_max: f64,
}

/// A 64-bit FNV-1a fingerprint of the model's JSON form, in hexadecimal: any change to the
/// model makes a stored fit inapplicable.
pub fn model_fingerprint(model: &sinew_model::Model) -> String {
    let json = serde_json::to_string(model).expect("a model always serialises");
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in json.bytes() {
        hash ^= byte as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{hash:016x}")
}

/// Why a fit cannot be made, read or used.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// The file is not a fit of this format or version.
    #[error("{what}: {why}")]
    Format {
        /// What was being read.
        what: String,
        /// What is wrong with it.
        why: String,
    },
    /// The fit was made for another model.
    #[error("the path fit was made for model {fit} but this model's fingerprint is {model}; refit it with `sinew fit-paths`")]
    OtherModel {
        /// The fit's fingerprint.
        fit: String,
        /// The model's.
        model: String,
    },
}

impl PathFit {
    /// Reads a fit from its JSON text (`what` names the source in errors).
    pub fn from_json(text: &str, what: &str) -> Result<PathFit, FitError> {
        let fit: PathFit = serde_json::from_str(text).map_err(|e| FitError::Format { what: what.to_string(), why: e.to_string() })?;
        if fit.format != FORMAT || fit.version != VERSION {
            return Err(FitError::Format {
                what: what.to_string(),
                why: format!("format {} version {}, expected {FORMAT} version {VERSION}", fit.format, fit.version),
            });
        }
        for (m, muscle) in fit.muscles.iter().enumerate() {
            let dims = muscle.coordinates.len();
            let expected = basis::ChebyshevBasis::new(dims.min(basis::MAX_DIMS), muscle.degree.min(63)).terms(muscle.degree);
            let bad = dims > basis::MAX_DIMS
                || muscle.degree > 63
                || muscle.domain.len() != dims
                || muscle.coordinates.iter().any(|&c| c >= fit.free_coordinates.len())
                || muscle.coefficients.len() != expected
                || muscle.domain.iter().any(|[a, b]| !a.is_finite() || !b.is_finite() || a >= b)
                || muscle.coefficients.iter().any(|c| !c.is_finite());
            if bad {
                return Err(FitError::Format {
                    what: format!("{what}: muscles[{m}] ({})", muscle.name),
                    why: "inconsistent coordinates, domain, degree or coefficients".into(),
                });
            }
        }
        Ok(fit)
    }

    /// The fit as JSON text.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a fit always serialises")
    }

    /// Checks that this fit belongs to `model`.
    pub fn check_model(&self, model: &sinew_model::Model) -> Result<(), FitError> {
        let fingerprint = model_fingerprint(model);
        if fingerprint != self.model_fingerprint {
            return Err(FitError::OtherModel { fit: self.model_fingerprint.clone(), model: fingerprint });
        }
        Ok(())
    }
}

/// The fit of the embedded MoBL-ARMS model, made by `sinew fit-paths` from
/// `assets/models/mobl_arms.json`.
pub const MOBL_ARMS_FIT_JSON: &str = include_str!("../../../../assets/models/mobl_arms.paths.json");

/// The embedded fit that belongs to `model`, if any (parsed once per process), in
/// [`FittedPaths::mixed_precision`], as the engine runs it.
pub fn embedded_fit(model: &sinew_model::Model) -> Option<std::sync::Arc<FittedPaths>> {
    static MOBL_ARMS: std::sync::OnceLock<Option<(String, std::sync::Arc<FittedPaths>)>> = std::sync::OnceLock::new();
    let embedded = MOBL_ARMS.get_or_init(|| {
        let fit = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded mobl_arms.paths.json").ok()?;
        let fast = FittedPaths::new(&fit).ok()?.mixed_precision();
        Some((fit.model_fingerprint, std::sync::Arc::new(fast)))
    });
    let (fingerprint, fast) = embedded.as_ref()?;
    (model.muscles.len() == fast.muscle_count() && model_fingerprint(model) == *fingerprint).then(|| fast.clone())
}
