//! Evaluating fitted paths: lengths and moment arms of every muscle from one basis evaluation
//! per group of muscles that span the same coordinates.

use super::basis::ChebyshevBasis;
use super::fused::{self, CHUNK};
use super::{FitError, PathFit};

/// Fitted paths ready to evaluate (built from a [`PathFit`]).
#[derive(Clone, Debug)]
pub struct FittedPaths {
    free: usize,
    groups: Vec<Group>,
    muscles: Vec<FastMuscle>,
    reliable: Vec<bool>,
}

/// Muscles spanning the same coordinates over the same box share one basis.
#[derive(Clone, Debug)]
struct Group {
    coordinates: Vec<usize>,
    centre: Vec<f64>,
    half_width: Vec<f64>,
    basis: ChebyshevBasis,
}

#[derive(Clone, Debug)]
struct FastMuscle {
    group: usize,
    value_terms: usize,
    slope_terms: usize,
    /// Over the first `slope_terms` terms, the length's coefficients and those of `∂L/∂q_k`
    /// (already divided by the half-width) for each spanned coordinate `k`, interleaved for
    /// [`fused::dots`].
    shared: Vec<f64>,
    /// The length's coefficients of the terms after those.
    tail: Vec<f64>,
}

/// Lengths and moment arms of every muscle at one pose, and the scratch space to compute them.
#[derive(Clone, Debug, Default)]
pub struct FittedState {
    /// Musculotendon length per muscle (m).
    pub lengths: Vec<f64>,
    /// `moment_arms[muscle * free + j] = −∂L/∂q_j` (m per rad; 0 for coordinates not spanned).
    pub moment_arms: Vec<f64>,
    table: Vec<f64>,
    values: Vec<Vec<f64>>,
    scaled: Vec<Vec<f64>>,
    /// Per group, how far each coordinate lies outside the fitted box (in its own units).
    outside: Vec<Vec<f64>>,
    /// A muscle's length and slopes over the shared terms.
    sums: Vec<f64>,
}

impl FittedPaths {
    /// Prepares `fit` for evaluation (differentiating its polynomials once).
    pub fn new(fit: &PathFit) -> Result<FittedPaths, FitError> {
        let free = fit.free_coordinates.len();
        let mut groups: Vec<Group> = Vec::new();
        let mut membership = Vec::with_capacity(fit.muscles.len());
        for muscle in &fit.muscles {
            if muscle.coordinates.iter().any(|&c| c >= free) {
                return Err(FitError::Format { what: format!("muscle {}", muscle.name), why: "spans a coordinate the fit does not have".into() });
            }
            let centre: Vec<f64> = muscle.domain.iter().map(|[a, b]| 0.5 * (a + b)).collect();
            let half_width: Vec<f64> = muscle.domain.iter().map(|[a, b]| 0.5 * (b - a)).collect();
            let same = |g: &Group| g.coordinates == muscle.coordinates && g.centre == centre && g.half_width == half_width;
            let group = match groups.iter().position(same) {
                Some(g) => g,
                None => {
                    let dims = muscle.coordinates.len();
                    groups.push(Group { coordinates: muscle.coordinates.clone(), centre, half_width, basis: ChebyshevBasis::new(dims, 0) });
                    groups.len() - 1
                }
            };
            if groups[group].basis.degree() < muscle.degree {
                groups[group].basis = ChebyshevBasis::new(muscle.coordinates.len(), muscle.degree);
            }
            membership.push(group);
        }
        let muscles = fit
            .muscles
            .iter()
            .zip(membership)
            .map(|(muscle, group)| {
                // A muscle's terms are a prefix of its group's (terms are ordered by degree).
                let basis = &groups[group].basis;
                let value_terms = basis.terms(muscle.degree);
                let slope_terms = basis.terms(muscle.degree.saturating_sub(1));
                let slopes: Vec<Vec<f64>> = groups[group]
                    .half_width
                    .iter()
                    .enumerate()
                    .map(|(k, half)| basis.derivative_coefficients(&muscle.coefficients, muscle.degree, k).iter().map(|c| c / half).collect())
                    .collect();
                let vectors: Vec<&[f64]> = std::iter::once(&muscle.coefficients[..]).chain(slopes.iter().map(|s| &s[..])).collect();
                let shared = fused::interleave(&vectors, slope_terms);
                FastMuscle { group, value_terms, slope_terms, shared, tail: muscle.coefficients[slope_terms..value_terms].to_vec() }
            })
            .collect();
        Ok(FittedPaths { free, groups, muscles, reliable: fit.muscles.iter().map(|m| m.reliable).collect() })
    }

    /// Number of muscles.
    pub fn muscle_count(&self) -> usize {
        self.muscles.len()
    }

    /// Whether muscle `m`'s fit is one to use (see [`super::MuscleFit::reliable`]).
    pub fn is_reliable(&self, m: usize) -> bool {
        self.reliable[m]
    }

    /// A state to evaluate into, sized for these paths.
    pub fn new_state(&self) -> FittedState {
        let widest = self.groups.iter().map(|g| g.coordinates.len() * (g.basis.degree() + 1)).max().unwrap_or(0);
        FittedState {
            lengths: vec![0.0; self.muscles.len()],
            moment_arms: vec![0.0; self.muscles.len() * self.free],
            table: vec![0.0; widest],
            // Zero-padded to whole chunks: [`fused::dots`] reads them whole.
            values: self.groups.iter().map(|g| vec![0.0; g.basis.terms(g.basis.degree()).div_ceil(CHUNK) * CHUNK]).collect(),
            sums: vec![0.0; 1 + self.groups.iter().map(|g| g.coordinates.len()).max().unwrap_or(0)],
            scaled: self.groups.iter().map(|g| vec![0.0; g.coordinates.len()]).collect(),
            outside: self.groups.iter().map(|g| vec![0.0; g.coordinates.len()]).collect(),
        }
    }

    /// Lengths and moment arms of every muscle at the free coordinates `free` (rad or m).
    pub fn evaluate(&self, free: &[f64], state: &mut FittedState) {
        self.evaluate_where(free, state, |_| true)
    }

    /// As [`FittedPaths::evaluate`], for the muscles `due` selects (the others keep their values).
    pub fn evaluate_where(&self, free: &[f64], state: &mut FittedState, due: impl Fn(usize) -> bool) {
        debug_assert_eq!(free.len(), self.free);
        for (g, group) in self.groups.iter().enumerate() {
            for (k, &c) in group.coordinates.iter().enumerate() {
                let x = (free[c] - group.centre[k]) / group.half_width[k];
                let inside = x.clamp(-1.0, 1.0);
                state.scaled[g][k] = inside;
                state.outside[g][k] = (x - inside) * group.half_width[k];
            }
            group.basis.chebyshev_table(&state.scaled[g], &mut state.table);
            group.basis.values(&state.table, &mut state.values[g]);
        }
        for (m, muscle) in self.muscles.iter().enumerate() {
            if !due(m) {
                continue;
            }
            let group = &self.groups[muscle.group];
            let values = &state.values[muscle.group];
            let sums = &mut state.sums[..1 + group.coordinates.len()];
            fused::dots(&muscle.shared, values, sums);
            let mut length = sums[0] + dot(&muscle.tail, &values[muscle.slope_terms..muscle.value_terms]);
            let arms = &mut state.moment_arms[m * self.free..(m + 1) * self.free];
            for (k, &c) in group.coordinates.iter().enumerate() {
                let slope = sums[1 + k];
                // Beyond the box the length continues along the face's slope.
                length += slope * state.outside[muscle.group][k];
                arms[c] = -slope;
            }
            state.lengths[m] = length;
        }
    }
}

/// `Σ a_i b_i`: with AVX2 and FMA where the processor has them (detected once), else in
/// portable code. Both sum in the same order on a given machine, so runs are bit-identical.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        static FUSED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        if *FUSED.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
            // SAFETY: the processor has both features (checked just above).
            return unsafe { dot_fused(a, b) };
        }
    }
    dot_in_eights::<false>(a, b)
}

/// The sum compiled for 256-bit registers with fused multiply-adds.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dot_fused(a: &[f64], b: &[f64]) -> f64 {
    dot_in_eights::<true>(a, b)
}

/// The sum in eight independent partial sums (so that it vectorises), each step a fused
/// multiply-add when `FUSED` (only where the processor has FMA: elsewhere `mul_add` is a
/// slow library call).
#[inline(always)]
fn dot_in_eights<const FUSED: bool>(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut sums = [0.0; 8];
    let chunks = n / 8 * 8;
    for (x, y) in a[..chunks].chunks_exact(8).zip(b[..chunks].chunks_exact(8)) {
        for i in 0..8 {
            sums[i] = if FUSED { x[i].mul_add(y[i], sums[i]) } else { sums[i] + x[i] * y[i] };
        }
    }
    let rest: f64 = a[chunks..].iter().zip(&b[chunks..]).map(|(x, y)| x * y).sum();
    sums.iter().sum::<f64>() + rest
}
