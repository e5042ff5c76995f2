//! Evaluating fitted paths: lengths and moment arms of every muscle from one basis evaluation
//! per group of muscles that span the same coordinates.

use super::basis::{ChebyshevBasis, LEVEL_PADDING};
use super::fused::{self, CHUNK, CHUNK32};
use super::{FitError, PathFit};

/// Fitted paths ready to evaluate (built from a [`PathFit`]).
#[derive(Clone, Debug)]
pub struct FittedPaths {
    pub(super) free: usize,
    pub(super) groups: Vec<Group>,
    pub(super) muscles: Vec<FastMuscle>,
    reliable: Vec<bool>,
    /// Whether the terms after the first [`CHUNK`] are summed in single precision
    /// ([`FittedPaths::mixed_precision`]).
    pub(super) mixed: bool,
    /// The batched evaluation's coefficients, per muscle (made when first needed).
    pub(super) lane_coefficients: std::sync::OnceLock<Vec<LaneCoefficients>>,
    /// Every muscle's coefficients beyond `shared`, in evaluation order, one array of each
    /// precision (two streams through memory for the processor to prefetch, not three per
    /// muscle): in `doubles` its head (`shared` over the first [`CHUNK`] terms) and its tail
    /// (the length's coefficients of the terms after the `slope_terms`); in `singles` the rest
    /// of the `slope_terms` in single precision ([`fused::interleave32`]), for
    /// [`FittedPaths::mixed_precision`].
    doubles: Vec<f64>,
    singles: Vec<f32>,
    /// Per muscle, where its head, tail and single-precision rest lie in them.
    mixed_at: Vec<[std::ops::Range<usize>; 3]>,
}

/// Muscles spanning the same coordinates over the same box share one basis.
#[derive(Clone, Debug)]
pub(super) struct Group {
    pub(super) coordinates: Vec<usize>,
    pub(super) centre: Vec<f64>,
    pub(super) half_width: Vec<f64>,
    pub(super) basis: ChebyshevBasis,
    /// The muscles of the group, in increasing order.
    pub(super) muscles: Vec<usize>,
}

#[derive(Clone, Debug)]
pub(super) struct FastMuscle {
    pub(super) group: usize,
    pub(super) value_terms: usize,
    pub(super) slope_terms: usize,
    /// Over the first `slope_terms` terms, the length's coefficients and those of `∂L/∂q_k`
    /// (already divided by the half-width) for each spanned coordinate `k`, interleaved for
    /// [`fused::dots`]. Its mixed-precision form and the length's coefficients of the terms
    /// after those are in [`FittedPaths`]'s two arrays.
    shared: Vec<f64>,
}

/// For the batched evaluation ([`super::batch`]), per muscle: the same `1 + dims` coefficient
/// vectors over the first `slope_terms` terms, term-major (`lanes[t · (1 + dims) + r]`, the
/// coefficients a term broadcasts to every person's lane), and in single precision over the
/// terms from [`CHUNK`] on (`lanes32[(t − CHUNK) · (1 + dims) + r]`). Made at the first batch,
/// apart from the single-person coefficients so that these stay together in memory.
#[derive(Clone, Debug)]
pub(super) struct LaneCoefficients {
    pub(super) lanes: Vec<f64>,
    pub(super) lanes32: Vec<f32>,
    /// The length's coefficients of the terms after the `slope_terms` (its highest degree), in
    /// single precision: the batch's sums of them are in single precision (each term at most
    /// ~1e-3 m, so the sum's rounding stays near 1e-8 m).
    pub(super) tail32: Vec<f32>,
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
    /// Per group, the basis values after the first [`CHUNK`] in single precision (zero-padded
    /// to whole chunks of [`CHUNK32`]), under [`FittedPaths::mixed_precision`].
    values32: Vec<Vec<f32>>,
    /// The two levels of [`ChebyshevBasis::values_by_levels`] before a group's last.
    levels: [Vec<f64>; 2],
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
                    groups.push(Group {
                        coordinates: muscle.coordinates.clone(),
                        centre,
                        half_width,
                        basis: ChebyshevBasis::new(dims, 0),
                        muscles: Vec::new(),
                    });
                    groups.len() - 1
                }
            };
            if groups[group].basis.degree() < muscle.degree {
                groups[group].basis = ChebyshevBasis::nested(muscle.coordinates.len(), muscle.degree);
            }
            groups[group].muscles.push(membership.len());
            membership.push(group);
        }
        let (mut doubles, mut singles) = (Vec::new(), Vec::new());
        let append = |arena: &mut Vec<f64>, values: &[f64]| {
            arena.extend_from_slice(values);
            arena.len() - values.len()..arena.len()
        };
        let mut mixed_at = Vec::with_capacity(fit.muscles.len());
        let muscles: Vec<FastMuscle> = fit
            .muscles
            .iter()
            .zip(membership)
            .map(|(muscle, group)| {
                // A muscle's terms are a prefix of its group's (terms are ordered by degree).
                // Its coefficients come in the lexicographic order of `ChebyshevBasis::new`
                // and the group evaluates its basis in the nested order: the same terms degree
                // by degree, so each vector is permuted within its degrees.
                let basis = &groups[group].basis;
                let lexicographic = ChebyshevBasis::new(basis.dims(), muscle.degree);
                let value_terms = basis.terms(muscle.degree);
                let slope_terms = basis.terms(muscle.degree.saturating_sub(1));
                let slopes = groups[group].half_width.iter().enumerate().map(|(k, half)| {
                    lexicographic.derivative_coefficients(&muscle.coefficients, muscle.degree, k).iter().map(|c| c / half).collect::<Vec<f64>>()
                });
                let vectors: Vec<Vec<f64>> =
                    std::iter::once(muscle.coefficients.clone()).chain(slopes).map(|v| lexicographic.reordered_as(basis, &v)).collect();
                let vectors: Vec<&[f64]> = vectors.iter().map(|v| &v[..]).collect();
                let shared = fused::interleave(&vectors, slope_terms);
                let head = append(&mut doubles, &fused::interleave(&vectors, slope_terms.min(CHUNK)));
                let tail = append(&mut doubles, &vectors[0][slope_terms..value_terms]);
                let rest32 = fused::interleave32(&vectors, CHUNK, slope_terms);
                singles.extend_from_slice(&rest32);
                mixed_at.push([head, tail, singles.len() - rest32.len()..singles.len()]);
                FastMuscle { group, value_terms, slope_terms, shared }
            })
            .collect();
        Ok(FittedPaths {
            free,
            groups,
            muscles,
            doubles,
            singles,
            mixed_at,
            reliable: fit.muscles.iter().map(|m| m.reliable).collect(),
            mixed: false,
            lane_coefficients: std::sync::OnceLock::new(),
        })
    }

    /// These paths summing every term after each muscle's first eight (`CHUNK`: the constant,
    /// linear and leading quadratic terms, whose coefficients are the length's and moment
    /// arms' bulk) in single precision, eight lanes to a register, and adding the sums in
    /// double: the engine's evaluation. Its difference from the double-precision evaluation
    /// is bounded in `crates/sinew-path/tests/fitted_precision.rs` (under a hundredth of the
    /// fits' own tolerances against OpenSim).
    pub fn mixed_precision(mut self) -> FittedPaths {
        self.mixed = true;
        self
    }

    /// The batched evaluation's coefficients ([`LaneCoefficients`]), made from the interleaved
    /// ones at the first call.
    pub(super) fn lane_coefficients(&self) -> &[LaneCoefficients] {
        self.lane_coefficients.get_or_init(|| {
            self.muscles
                .iter()
                .enumerate()
                .map(|(m, muscle)| {
                    let outputs = 1 + self.groups[muscle.group].coordinates.len();
                    // `shared[((t / CHUNK) · outputs + r) · CHUNK + t % CHUNK]` is term `t` of vector `r`.
                    let at = |t: usize, r: usize| muscle.shared[((t / CHUNK) * outputs + r) * CHUNK + t % CHUNK];
                    let lanes = (0..muscle.slope_terms).flat_map(|t| (0..outputs).map(move |r| at(t, r))).collect();
                    let lanes32 = (CHUNK.min(muscle.slope_terms)..muscle.slope_terms).flat_map(|t| (0..outputs).map(move |r| at(t, r) as f32)).collect();
                    let tail32 = self.tail(m).iter().map(|&c| c as f32).collect();
                    LaneCoefficients { lanes, lanes32, tail32 }
                })
                .collect()
        })
    }

    /// Muscle `m`'s length coefficients of the terms after its `slope_terms` (its highest
    /// degree), in the nested order.
    pub(super) fn tail(&self, m: usize) -> &[f64] {
        &self.doubles[self.mixed_at[m][1].clone()]
    }

    /// Whether [`FittedPaths::mixed_precision`] is on.
    pub fn is_mixed_precision(&self) -> bool {
        self.mixed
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
            values: self.groups.iter().map(|g| vec![0.0; (g.basis.terms(g.basis.degree()) + LEVEL_PADDING).div_ceil(CHUNK) * CHUNK]).collect(),
            levels: std::array::from_fn(|_| vec![0.0; self.groups.iter().map(|g| g.basis.level_scratch()).max().unwrap_or(0)]),
            sums: vec![0.0; 1 + self.groups.iter().map(|g| g.coordinates.len()).max().unwrap_or(0)],
            values32: self.groups.iter().map(|g| vec![0.0; g.basis.terms(g.basis.degree()).saturating_sub(CHUNK).div_ceil(CHUNK32) * CHUNK32]).collect(),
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
        self.evaluate_groups_where(free, state, |_| true, due)
    }

    /// Number of groups: muscles spanning the same coordinates over the same box share one
    /// basis evaluation.
    pub fn group_count(&self) -> usize {
        self.groups.len()
    }

    /// The group of muscle `m`.
    pub fn muscle_group(&self, m: usize) -> usize {
        self.muscles[m].group
    }

    /// The free coordinates group `g`'s muscles span (indices into the free coordinates).
    pub fn group_coordinates(&self, g: usize) -> &[usize] {
        &self.groups[g].coordinates
    }

    /// The muscles of group `g`, in increasing order.
    pub fn group_muscles(&self, g: usize) -> &[usize] {
        &self.groups[g].muscles
    }

    /// As [`FittedPaths::evaluate_where`], evaluating only the groups `group_due` selects and,
    /// in them, the muscles `due` selects (the others keep their values).
    pub fn evaluate_groups_where(&self, free: &[f64], state: &mut FittedState, group_due: impl Fn(usize) -> bool, due: impl Fn(usize) -> bool) {
        debug_assert_eq!(free.len(), self.free);
        for (g, group) in self.groups.iter().enumerate() {
            if !group_due(g) {
                continue;
            }
            for (k, &c) in group.coordinates.iter().enumerate() {
                let x = (free[c] - group.centre[k]) / group.half_width[k];
                let inside = x.clamp(-1.0, 1.0);
                state.scaled[g][k] = inside;
                state.outside[g][k] = (x - inside) * group.half_width[k];
            }
            group.basis.chebyshev_table(&state.scaled[g], &mut state.table);
            let [lower, upper] = &mut state.levels;
            group.basis.values_by_levels(&state.table, &mut state.values[g], lower, upper);
            if self.mixed {
                let terms = group.basis.terms(group.basis.degree());
                fused::narrow(&state.values[g][CHUNK.min(terms)..terms], &mut state.values32[g]);
            }
        }
        for (m, muscle) in self.muscles.iter().enumerate() {
            if !(group_due(muscle.group) && due(m)) {
                continue;
            }
            let group = &self.groups[muscle.group];
            let values = &state.values[muscle.group];
            let sums = &mut state.sums[..1 + group.coordinates.len()];
            let [head, tail, rest] = &self.mixed_at[m];
            let tail = &self.doubles[tail.clone()];
            if self.mixed {
                fused::dots(&self.doubles[head.clone()], values, sums);
                fused::add_dots32(&self.singles[rest.clone()], &state.values32[muscle.group], sums);
            } else {
                fused::dots(&muscle.shared, values, sums);
            }
            let mut length = sums[0] + dot(tail, &values[muscle.slope_terms..muscle.value_terms]);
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
