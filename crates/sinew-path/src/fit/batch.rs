//! Evaluating the fitted paths of many people of one model at once, the people in SIMD lanes.
//!
//! The fit is shared, so everything but the pose is the same for every person: a group's basis
//! recursion `values[t] = values[parent] · table[entry]` takes the same steps for each, and a
//! muscle's coefficients are the same for each. People are therefore taken [`LANES`] at a time,
//! in structure-of-arrays layout (`values[t][lane]`): each basis step is one product of lanes,
//! and each term of a muscle broadcasts its `1 + dims` coefficients and multiply-adds them into
//! every person's lane. Nothing is summed across lanes, no term is padded (only the last block
//! of people is), and a coefficient is loaded once per block of people instead of once per
//! person.
//!
//! The precision is the single evaluation's ([`FittedPaths::evaluate`]): the basis values are
//! bit for bit the same (the same operations in the same order, lane by lane); under
//! [`FittedPaths::mixed_precision`] the terms after the first [`CHUNK`] are summed in single
//! precision, as there. Only the order of the sums differs (term after term in each lane,
//! against chunks of terms summed across a register), which `tests/fitted_batch.rs` bounds.
//!
//! On x86-64 with AVX2 and FMA (detected once) the loops are compiled for 256-bit registers with
//! fused multiply-adds; elsewhere portably.

use super::evaluate::{FastMuscle, FittedPaths, LaneCoefficients};
use super::fused::CHUNK;

/// People per block: eight lanes, two 256-bit registers of `f64` (one of `f32`).
pub const LANES: usize = 8;

type Lanes = [f64; LANES];
type Lanes32 = [f32; LANES];

/// Lengths and moment arms of every muscle for a batch of people at once, in
/// structure-of-arrays layout (person fastest), and the scratch space to compute them.
#[derive(Clone, Debug)]
pub struct BatchState {
    people: usize,
    free: usize,
    /// `lengths[m · people + p]`: person `p`'s musculotendon length of muscle `m` (m).
    pub lengths: Vec<f64>,
    /// `moment_arms[(m · free + j) · people + p] = −∂L_m/∂q_j` for person `p` (m per rad; 0 for
    /// coordinates the muscle does not span).
    pub moment_arms: Vec<f64>,
    /// Per group and spanned coordinate, one block's scaled coordinates and how far each lies
    /// outside the fitted box (in its own units).
    scaled: Vec<Vec<Lanes>>,
    outside: Vec<Vec<Lanes>>,
    table: Vec<Lanes>,
    /// Per group, one block's basis values, and those after the first [`CHUNK`] in single
    /// precision (under [`FittedPaths::mixed_precision`]).
    values: Vec<Vec<Lanes>>,
    values32: Vec<Vec<Lanes32>>,
}

impl BatchState {
    /// Number of people.
    pub fn people(&self) -> usize {
        self.people
    }

    /// Person `p`'s length of muscle `m` (m).
    pub fn length(&self, p: usize, m: usize) -> f64 {
        self.lengths[m * self.people + p]
    }

    /// Person `p`'s moment arm of muscle `m` about free coordinate `j` (m per rad).
    pub fn moment_arm(&self, p: usize, m: usize, j: usize) -> f64 {
        self.moment_arms[(m * self.free + j) * self.people + p]
    }
}

impl FittedPaths {
    /// A state to evaluate `people` people into at once ([`FittedPaths::evaluate_batch`]).
    pub fn new_batch_state(&self, people: usize) -> BatchState {
        let widest = self.groups.iter().map(|g| g.coordinates.len() * (g.basis.degree() + 1)).max().unwrap_or(0);
        BatchState {
            people,
            free: self.free,
            lengths: vec![0.0; self.muscles.len() * people],
            moment_arms: vec![0.0; self.muscles.len() * self.free * people],
            scaled: self.groups.iter().map(|g| vec![[0.0; LANES]; g.coordinates.len()]).collect(),
            outside: self.groups.iter().map(|g| vec![[0.0; LANES]; g.coordinates.len()]).collect(),
            table: vec![[0.0; LANES]; widest],
            values: self.groups.iter().map(|g| vec![[0.0; LANES]; g.basis.terms(g.basis.degree())]).collect(),
            values32: self.groups.iter().map(|g| vec![[0.0; LANES]; g.basis.terms(g.basis.degree()).saturating_sub(CHUNK)]).collect(),
        }
    }

    /// Lengths and moment arms of every muscle for every person of `state` at once, person
    /// `p`'s free coordinates (rad or m) at `free[j · people + p]` (structure of arrays):
    /// what [`FittedPaths::evaluate`] gives each person, to rounding.
    pub fn evaluate_batch(&self, free: &[f64], state: &mut BatchState) {
        assert_eq!(free.len(), self.free * state.people, "{} people of {} free coordinates", state.people, self.free);
        assert_eq!(state.free, self.free, "a batch state of other paths");
        #[cfg(target_arch = "x86_64")]
        {
            static FUSED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
            if *FUSED.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
                for first in (0..state.people).step_by(LANES) {
                    // SAFETY: the processor has both features (checked just above).
                    unsafe { block_fused(self, free, first, state) };
                }
                return;
            }
        }
        for first in (0..state.people).step_by(LANES) {
            block::<false>(self, free, first, state);
        }
    }
}

/// [`block`] compiled for 256-bit registers with fused multiply-adds.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn block_fused(paths: &FittedPaths, free: &[f64], first: usize, state: &mut BatchState) {
    block::<true>(paths, free, first, state)
}

/// People `first..first + LANES` (those there are): every group's basis, then every muscle.
/// Lanes past the last person evaluate at the box's centre and are not written.
#[inline(always)]
fn block<const FUSED: bool>(paths: &FittedPaths, free: &[f64], first: usize, state: &mut BatchState) {
    let people = state.people;
    let n = LANES.min(people - first);
    for (g, group) in paths.groups.iter().enumerate() {
        for (k, &c) in group.coordinates.iter().enumerate() {
            let (centre, half) = (group.centre[k], group.half_width[k]);
            let row = &free[c * people + first..c * people + first + n];
            for l in 0..LANES {
                let q = if l < n { row[l] } else { centre };
                let x = (q - centre) / half;
                let inside = x.clamp(-1.0, 1.0);
                state.scaled[g][k][l] = inside;
                state.outside[g][k][l] = (x - inside) * half;
            }
        }
        group.basis.chebyshev_table_lanes(&state.scaled[g], &mut state.table);
        group.basis.values_lanes(&state.table, &mut state.values[g]);
        if paths.mixed {
            let terms = group.basis.terms(group.basis.degree());
            // Over the flattened lanes, so that it compiles to whole-register conversions.
            let doubles = state.values[g][CHUNK.min(terms)..terms].as_flattened();
            for (single, &double) in state.values32[g].as_flattened_mut().iter_mut().zip(doubles) {
                *single = double as f32;
            }
        }
    }
    let coefficients = paths.lane_coefficients();
    for (m, muscle) in paths.muscles.iter().enumerate() {
        let dims = paths.groups[muscle.group].coordinates.len();
        // Where the group's single-precision basis starts (`values32[0]` is term `single_from`).
        let basis = &paths.groups[muscle.group].basis;
        let single_from = CHUNK.min(basis.terms(basis.degree()));
        let mut sums = [[0.0; LANES]; 8];
        macro_rules! dispatch {
            ($($r:literal)*) => {
                match 1 + dims {
                    $($r => {
                        let s = muscle_sums::<$r, FUSED>(muscle, &coefficients[m], paths.tail(m), &state.values[muscle.group], &state.values32[muscle.group], single_from, paths.mixed);
                        sums[..$r].copy_from_slice(&s);
                    })*
                    _ => unreachable!("a fitted muscle spans 1 to 7 coordinates"),
                }
            };
        }
        dispatch!(1 2 3 4 5 6 7 8);
        let outside = &state.outside[muscle.group];
        let coordinates = &paths.groups[muscle.group].coordinates;
        // Coordinate by coordinate over the lanes (each lane's length summed in the
        // coordinates' order).
        let mut length = sums[0];
        for (k, &c) in coordinates.iter().enumerate() {
            let row = &mut state.moment_arms[(m * paths.free + c) * people + first..][..n];
            for l in 0..n {
                let slope = sums[1 + k][l];
                // Beyond the box the length continues along the face's slope.
                length[l] += slope * outside[k][l];
                row[l] = -slope;
            }
        }
        state.lengths[m * people + first..][..n].copy_from_slice(&length[..n]);
    }
}

/// One muscle's length (over all its terms, the slopes' and the tail) and its `R − 1` slopes
/// over the slopes' terms, in every lane of one block.
#[inline(always)]
fn muscle_sums<const R: usize, const FUSED: bool>(
    muscle: &FastMuscle,
    coefficients: &LaneCoefficients,
    tail_coefficients: &[f64],
    values: &[Lanes],
    values32: &[Lanes32],
    single_from: usize,
    mixed: bool,
) -> [Lanes; R] {
    let mut sums = [[0.0; LANES]; R];
    let shared = muscle.slope_terms;
    if mixed {
        let head = shared.min(CHUNK);
        accumulate::<R, 1, FUSED>(&coefficients.lanes[..head * R], &values[..head], &mut sums);
        let mut rest = [[0.0f32; LANES]; R];
        accumulate32::<R, 2, FUSED>(&coefficients.lanes32, &values32[..shared - head], &mut rest);
        // The length's highest-degree tail in single precision too (`LaneCoefficients::tail32`)
        // where the basis has its single-precision copy (from term `single_from` on), before
        // that in double precision.
        let split = shared.max(single_from).min(muscle.value_terms);
        let mut tail = [[0.0; LANES]; 1];
        accumulate::<1, 4, FUSED>(&tail_coefficients[..split - shared], &values[shared..split], &mut tail);
        let mut tail32 = [[0.0f32; LANES]; 1];
        if muscle.value_terms > split {
            // Then `split ≥ single_from`.
            accumulate32::<1, 4, FUSED>(&coefficients.tail32[split - shared..], &values32[split - single_from..muscle.value_terms - single_from], &mut tail32);
        }
        for r in 0..R {
            for l in 0..LANES {
                sums[r][l] += rest[r][l] as f64;
            }
        }
        for l in 0..LANES {
            sums[0][l] += tail[0][l] + tail32[0][l] as f64;
        }
    } else {
        accumulate::<R, 2, FUSED>(&coefficients.lanes, &values[..shared], &mut sums);
        let mut tail = [[0.0; LANES]; 1];
        accumulate::<1, 4, FUSED>(tail_coefficients, &values[shared..muscle.value_terms], &mut tail);
        for l in 0..LANES {
            sums[0][l] += tail[0][l];
        }
    }
    sums
}

/// `sums[r][l] += Σ_t coefficients[t · R + r] · values[t][l]`, in `S` partial sums over
/// alternate terms (term `t` into partial sum `t mod S`) where the processor has AVX2 and FMA
/// (`FUSED`): `S · R` independent multiply-add chains per register of lanes, enough to hide
/// each one's latency (four cycles at two a cycle); elsewhere term after term.
#[inline(always)]
fn accumulate<const R: usize, const S: usize, const FUSED: bool>(coefficients: &[f64], values: &[Lanes], sums: &mut [Lanes; R]) {
    #[cfg(target_arch = "x86_64")]
    if FUSED {
        // SAFETY: `FUSED` only in `block_fused`, whose processor has both features.
        return unsafe { accumulate_fused::<R, S>(coefficients, values, sums) };
    }
    for (c, v) in coefficients.chunks_exact(R).zip(values) {
        for r in 0..R {
            for l in 0..LANES {
                sums[r][l] += c[r] * v[l];
            }
        }
    }
}

/// [`accumulate`] in single precision.
#[inline(always)]
fn accumulate32<const R: usize, const S: usize, const FUSED: bool>(coefficients: &[f32], values: &[Lanes32], sums: &mut [Lanes32; R]) {
    #[cfg(target_arch = "x86_64")]
    if FUSED {
        // SAFETY: `FUSED` only in `block_fused`, whose processor has both features.
        return unsafe { accumulate32_fused::<R, S>(coefficients, values, sums) };
    }
    for (c, v) in coefficients.chunks_exact(R).zip(values) {
        for r in 0..R {
            for l in 0..LANES {
                sums[r][l] += c[r] * v[l];
            }
        }
    }
}

/// [`accumulate`] in 256-bit registers (two per output and partial sum: eight lanes of `f64`),
/// each coefficient broadcast to every lane.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn accumulate_fused<const R: usize, const S: usize>(coefficients: &[f64], values: &[Lanes], sums: &mut [Lanes; R]) {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_broadcast_sd, _mm256_fmadd_pd, _mm256_loadu_pd, _mm256_setzero_pd, _mm256_storeu_pd};
    let terms = values.len().min(coefficients.len() / R);
    let whole = terms / S * S;
    let (c, v) = (coefficients.as_ptr(), values.as_ptr() as *const f64);
    let mut low = [[_mm256_setzero_pd(); R]; S];
    let mut high = [[_mm256_setzero_pd(); R]; S];
    // SAFETY: `t < terms`, so term `t`'s `R` coefficients and `LANES` values are in bounds
    // (`values` is a slice of `[f64; LANES]`, contiguous); unaligned loads.
    unsafe {
        let mut t = 0;
        while t < whole {
            for s in 0..S {
                let (v0, v1) = (_mm256_loadu_pd(v.add((t + s) * LANES)), _mm256_loadu_pd(v.add((t + s) * LANES + 4)));
                for r in 0..R {
                    let k = _mm256_broadcast_sd(&*c.add((t + s) * R + r));
                    low[s][r] = _mm256_fmadd_pd(k, v0, low[s][r]);
                    high[s][r] = _mm256_fmadd_pd(k, v1, high[s][r]);
                }
            }
            t += S;
        }
        while t < terms {
            let (v0, v1) = (_mm256_loadu_pd(v.add(t * LANES)), _mm256_loadu_pd(v.add(t * LANES + 4)));
            for r in 0..R {
                let k = _mm256_broadcast_sd(&*c.add(t * R + r));
                low[0][r] = _mm256_fmadd_pd(k, v0, low[0][r]);
                high[0][r] = _mm256_fmadd_pd(k, v1, high[0][r]);
            }
            t += 1;
        }
        for r in 0..R {
            let out = sums[r].as_mut_ptr();
            let (mut a, mut b) = (_mm256_loadu_pd(out), _mm256_loadu_pd(out.add(4)));
            for s in 0..S {
                a = _mm256_add_pd(a, low[s][r]);
                b = _mm256_add_pd(b, high[s][r]);
            }
            _mm256_storeu_pd(out, a);
            _mm256_storeu_pd(out.add(4), b);
        }
    }
}

/// [`accumulate32`] in 256-bit registers (one per output and partial sum: eight lanes of
/// `f32`), each coefficient broadcast to every lane.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn accumulate32_fused<const R: usize, const S: usize>(coefficients: &[f32], values: &[Lanes32], sums: &mut [Lanes32; R]) {
    use std::arch::x86_64::{_mm256_add_ps, _mm256_broadcast_ss, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_setzero_ps, _mm256_storeu_ps};
    let terms = values.len().min(coefficients.len() / R);
    let whole = terms / S * S;
    let (c, v) = (coefficients.as_ptr(), values.as_ptr() as *const f32);
    let mut acc = [[_mm256_setzero_ps(); R]; S];
    // SAFETY: as in `accumulate_fused`.
    unsafe {
        let mut t = 0;
        while t < whole {
            for s in 0..S {
                let x = _mm256_loadu_ps(v.add((t + s) * LANES));
                for r in 0..R {
                    acc[s][r] = _mm256_fmadd_ps(_mm256_broadcast_ss(&*c.add((t + s) * R + r)), x, acc[s][r]);
                }
            }
            t += S;
        }
        while t < terms {
            let x = _mm256_loadu_ps(v.add(t * LANES));
            for r in 0..R {
                acc[0][r] = _mm256_fmadd_ps(_mm256_broadcast_ss(&*c.add(t * R + r)), x, acc[0][r]);
            }
            t += 1;
        }
        for r in 0..R {
            let out = sums[r].as_mut_ptr();
            let mut a = _mm256_loadu_ps(out);
            for s in 0..S {
                a = _mm256_add_ps(a, acc[s][r]);
            }
            _mm256_storeu_ps(out, a);
        }
    }
}
