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
//! On x86-64 with AVX2 and FMA the loops are compiled for 256-bit registers with fused
//! multiply-adds, eight people a block; with AVX-512 as well, for 512-bit registers, sixteen
//! people a block (one register of sixteen `f32` lanes, two of eight `f64`), so that each
//! coefficient is loaded once for twice the people. Elsewhere portably. The registers are
//! [`sinew_model::lanes::registers`]'s choice. Each lane's operations are the same in both
//! widths, so a person's results are the same bits in either.

use super::evaluate::{FastMuscle, FittedPaths, LaneCoefficients};
use super::fused::CHUNK;
use sinew_model::lanes::Registers;

/// People per block in 256-bit registers: eight lanes, two registers of `f64` (one of `f32`).
pub const LANES: usize = 8;

/// People per block in 512-bit registers ([`Registers::Avx512`]): sixteen lanes.
pub const WIDE_LANES: usize = 16;

/// People a batch evaluates at once with the registers [`sinew_model::lanes::registers`]
/// chooses: [`WIDE_LANES`] with AVX-512, else [`LANES`]. Batches of a multiple of it fill
/// every block; a user splitting people into batches takes batches of at least this many.
pub fn batch_block_size() -> usize {
    if sinew_model::lanes::registers() == Registers::Avx512 {
        WIDE_LANES
    } else {
        LANES
    }
}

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
    /// outside the fitted box (in its own units). Each of these is room for a block of
    /// [`WIDE_LANES`], read as lanes of the block's width (`[[f64; W]]`).
    scaled: Vec<Vec<f64>>,
    outside: Vec<Vec<f64>>,
    table: Vec<f64>,
    /// Per group, one block's basis values, and those after the first [`CHUNK`] in single
    /// precision (under [`FittedPaths::mixed_precision`]).
    values: Vec<Vec<f64>>,
    values32: Vec<Vec<f32>>,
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
            scaled: self.groups.iter().map(|g| vec![0.0; g.coordinates.len() * WIDE_LANES]).collect(),
            outside: self.groups.iter().map(|g| vec![0.0; g.coordinates.len() * WIDE_LANES]).collect(),
            table: vec![0.0; widest * WIDE_LANES],
            values: self.groups.iter().map(|g| vec![0.0; g.basis.terms(g.basis.degree()) * WIDE_LANES]).collect(),
            values32: self.groups.iter().map(|g| vec![0.0; g.basis.terms(g.basis.degree()).saturating_sub(CHUNK) * WIDE_LANES]).collect(),
        }
    }

    /// Lengths and moment arms of every muscle for every person of `state` at once, person
    /// `p`'s free coordinates (rad or m) at `free[j · people + p]` (structure of arrays):
    /// what [`FittedPaths::evaluate`] gives each person, to rounding.
    pub fn evaluate_batch(&self, free: &[f64], state: &mut BatchState) {
        assert_eq!(free.len(), self.free * state.people, "{} people of {} free coordinates", state.people, self.free);
        assert_eq!(state.free, self.free, "a batch state of other paths");
        match sinew_model::lanes::registers() {
            #[cfg(target_arch = "x86_64")]
            Registers::Avx512 => {
                let mut first = 0;
                while first < state.people {
                    // A block of sixteen while more than eight people are left, else of eight.
                    if state.people - first > LANES {
                        // SAFETY: `registers` chose AVX-512 only where the processor has it.
                        unsafe { block_avx512::<WIDE_LANES>(self, free, first, state) };
                        first += WIDE_LANES;
                    } else {
                        // SAFETY: as above.
                        unsafe { block_avx512::<LANES>(self, free, first, state) };
                        first += LANES;
                    }
                }
            }
            #[cfg(target_arch = "x86_64")]
            Registers::Avx2 => {
                for first in (0..state.people).step_by(LANES) {
                    // SAFETY: `registers` chose AVX2 and FMA only where the processor has them.
                    unsafe { block_avx2(self, free, first, state) };
                }
            }
            _ => {
                for first in (0..state.people).step_by(LANES) {
                    block::<LANES, PORTABLE>(self, free, first, state);
                }
            }
        }
    }
}

/// The instruction sets of [`block`]: portable, AVX2 with FMA, AVX-512 (as [`Registers`]).
const PORTABLE: u8 = 0;
const AVX2: u8 = 1;
const AVX512: u8 = 2;

/// [`block`] compiled for 256-bit registers with fused multiply-adds.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn block_avx2(paths: &FittedPaths, free: &[f64], first: usize, state: &mut BatchState) {
    block::<LANES, AVX2>(paths, free, first, state)
}

/// [`block`] compiled for 512-bit registers, `W` people a block.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq")]
unsafe fn block_avx512<const W: usize>(paths: &FittedPaths, free: &[f64], first: usize, state: &mut BatchState) {
    block::<W, AVX512>(paths, free, first, state)
}

/// People `first..first + W` (those there are): every group's basis, then every muscle. Lanes
/// past the last person evaluate at the box's centre and are not written.
#[inline(always)]
fn block<const W: usize, const ISA: u8>(paths: &FittedPaths, free: &[f64], first: usize, state: &mut BatchState) {
    let people = state.people;
    let n = W.min(people - first);
    let BatchState { scaled, outside, table, values, values32, lengths, moment_arms, .. } = state;
    let table = table.as_chunks_mut::<W>().0;
    for (g, group) in paths.groups.iter().enumerate() {
        let scaled = scaled[g].as_chunks_mut::<W>().0;
        let outside = outside[g].as_chunks_mut::<W>().0;
        for (k, &c) in group.coordinates.iter().enumerate() {
            let (centre, half) = (group.centre[k], group.half_width[k]);
            let row = &free[c * people + first..c * people + first + n];
            for l in 0..W {
                let q = if l < n { row[l] } else { centre };
                let x = (q - centre) / half;
                let inside = x.clamp(-1.0, 1.0);
                scaled[k][l] = inside;
                outside[k][l] = (x - inside) * half;
            }
        }
        let values = values[g].as_chunks_mut::<W>().0;
        group.basis.chebyshev_table_lanes(scaled, table);
        if paths.mixed {
            group.basis.values_lanes_with_singles(table, values, values32[g].as_chunks_mut::<W>().0, CHUNK);
        } else {
            group.basis.values_lanes(table, values);
        }
    }
    let coefficients = paths.lane_coefficients();
    for (m, muscle) in paths.muscles.iter().enumerate() {
        let dims = paths.groups[muscle.group].coordinates.len();
        // Where the group's single-precision basis starts (`values32[0]` is term `single_from`).
        let basis = &paths.groups[muscle.group].basis;
        let single_from = CHUNK.min(basis.terms(basis.degree()));
        let group_values = values[muscle.group].as_chunks::<W>().0;
        let group_values32 = values32[muscle.group].as_chunks::<W>().0;
        let mut sums = [[0.0; W]; 8];
        macro_rules! dispatch {
            ($($r:literal)*) => {
                match 1 + dims {
                    $($r => {
                        let s = muscle_sums::<$r, W, ISA>(muscle, &coefficients[m], paths.tail(m), group_values, group_values32, single_from, paths.mixed);
                        sums[..$r].copy_from_slice(&s);
                    })*
                    _ => unreachable!("a fitted muscle spans 1 to 7 coordinates"),
                }
            };
        }
        dispatch!(1 2 3 4 5 6 7 8);
        let outside = outside[muscle.group].as_chunks::<W>().0;
        let coordinates = &paths.groups[muscle.group].coordinates;
        // Coordinate by coordinate over the lanes (each lane's length summed in the
        // coordinates' order).
        let mut length = sums[0];
        for (k, &c) in coordinates.iter().enumerate() {
            let row = &mut moment_arms[(m * paths.free + c) * people + first..][..n];
            for l in 0..n {
                let slope = sums[1 + k][l];
                // Beyond the box the length continues along the face's slope.
                length[l] += slope * outside[k][l];
                row[l] = -slope;
            }
        }
        lengths[m * people + first..][..n].copy_from_slice(&length[..n]);
    }
}

/// One muscle's length (over all its terms, the slopes' and the tail) and its `R − 1` slopes
/// over the slopes' terms, in every lane of one block.
#[inline(always)]
fn muscle_sums<const R: usize, const W: usize, const ISA: u8>(
    muscle: &FastMuscle,
    coefficients: &LaneCoefficients,
    tail_coefficients: &[f64],
    values: &[[f64; W]],
    values32: &[[f32; W]],
    single_from: usize,
    mixed: bool,
) -> [[f64; W]; R] {
    let mut sums = [[0.0; W]; R];
    let shared = muscle.slope_terms;
    if mixed {
        let head = shared.min(CHUNK);
        accumulate::<R, 1, W, ISA>(&coefficients.lanes[..head * R], &values[..head], &mut sums);
        let mut rest = [[0.0f32; W]; R];
        accumulate32::<R, 2, W, ISA>(&coefficients.lanes32, &values32[..shared - head], &mut rest);
        // The length's highest-degree tail in single precision too (`LaneCoefficients::tail32`)
        // where the basis has its single-precision copy (from term `single_from` on), before
        // that in double precision.
        let split = shared.max(single_from).min(muscle.value_terms);
        let mut tail = [[0.0; W]; 1];
        accumulate::<1, 4, W, ISA>(&tail_coefficients[..split - shared], &values[shared..split], &mut tail);
        let mut tail32 = [[0.0f32; W]; 1];
        if muscle.value_terms > split {
            // Then `split ≥ single_from`.
            accumulate32::<1, 4, W, ISA>(&coefficients.tail32[split - shared..], &values32[split - single_from..muscle.value_terms - single_from], &mut tail32);
        }
        for r in 0..R {
            for l in 0..W {
                sums[r][l] += rest[r][l] as f64;
            }
        }
        for l in 0..W {
            sums[0][l] += tail[0][l] + tail32[0][l] as f64;
        }
    } else {
        accumulate::<R, 2, W, ISA>(&coefficients.lanes, &values[..shared], &mut sums);
        let mut tail = [[0.0; W]; 1];
        accumulate::<1, 4, W, ISA>(tail_coefficients, &values[shared..muscle.value_terms], &mut tail);
        for l in 0..W {
            sums[0][l] += tail[0][l];
        }
    }
    sums
}

/// `sums[r][l] += Σ_t coefficients[t · R + r] · values[t][l]`, in `S` partial sums over
/// alternate terms (term `t` into partial sum `t mod S`) with fused multiply-adds where the
/// processor has them (`ISA` AVX2 or AVX-512): `S · R` independent multiply-add chains per
/// register of lanes, enough to hide each one's latency (four cycles at two a cycle); portably
/// term after term.
#[inline(always)]
fn accumulate<const R: usize, const S: usize, const W: usize, const ISA: u8>(coefficients: &[f64], values: &[[f64; W]], sums: &mut [[f64; W]; R]) {
    #[cfg(target_arch = "x86_64")]
    {
        let (values, sums) = (values.as_flattened(), sums.as_flattened_mut());
        match (ISA, W) {
            // SAFETY: `ISA` is AVX2 only in `block_avx2` and AVX-512 only in `block_avx512`,
            // whose processors have those features; the widths are the registers' multiples.
            (AVX2, LANES) => return unsafe { accumulate_avx2::<R, S>(coefficients, values, sums) },
            (AVX512, LANES) => return unsafe { accumulate_avx512::<R, S, 1>(coefficients, values, sums) },
            (AVX512, WIDE_LANES) => return unsafe { accumulate_avx512::<R, S, 2>(coefficients, values, sums) },
            _ => {}
        }
    }
    for (c, v) in coefficients.chunks_exact(R).zip(values) {
        for r in 0..R {
            for l in 0..W {
                sums[r][l] += c[r] * v[l];
            }
        }
    }
}

/// [`accumulate`] in single precision.
#[inline(always)]
fn accumulate32<const R: usize, const S: usize, const W: usize, const ISA: u8>(coefficients: &[f32], values: &[[f32; W]], sums: &mut [[f32; W]; R]) {
    #[cfg(target_arch = "x86_64")]
    {
        let (values, sums) = (values.as_flattened(), sums.as_flattened_mut());
        match (ISA, W) {
            // SAFETY: as in `accumulate`.
            (AVX2 | AVX512, LANES) => return unsafe { accumulate32_avx2::<R, S>(coefficients, values, sums) },
            (AVX512, WIDE_LANES) => return unsafe { accumulate32_avx512::<R, S>(coefficients, values, sums) },
            _ => {}
        }
    }
    for (c, v) in coefficients.chunks_exact(R).zip(values) {
        for r in 0..R {
            for l in 0..W {
                sums[r][l] += c[r] * v[l];
            }
        }
    }
}

/// [`accumulate`] for eight lanes in 256-bit registers (two per output and partial sum), each
/// coefficient broadcast to every lane; `values` and `sums` flattened (`[t · 8 + l]`,
/// `[r · 8 + l]`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn accumulate_avx2<const R: usize, const S: usize>(coefficients: &[f64], values: &[f64], sums: &mut [f64]) {
    use std::arch::x86_64::{_mm256_add_pd, _mm256_broadcast_sd, _mm256_fmadd_pd, _mm256_loadu_pd, _mm256_setzero_pd, _mm256_storeu_pd};
    let terms = (values.len() / LANES).min(coefficients.len() / R);
    assert!(sums.len() >= R * LANES, "{R} outputs of {LANES} lanes");
    let whole = terms / S * S;
    let (c, v) = (coefficients.as_ptr(), values.as_ptr());
    let mut low = [[_mm256_setzero_pd(); R]; S];
    let mut high = [[_mm256_setzero_pd(); R]; S];
    // SAFETY: `t < terms`, so term `t`'s `R` coefficients and `LANES` values are in bounds, and
    // so are the `R` outputs (asserted); unaligned loads.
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
            let out = sums.as_mut_ptr().add(r * LANES);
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

/// [`accumulate`] for `8 · H` lanes in 512-bit registers (`H` per output and partial sum), each
/// coefficient broadcast to every lane: the same operations lane by lane as
/// [`accumulate_avx2`]; `values` and `sums` flattened (`[t · 8H + l]`, `[r · 8H + l]`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f")]
#[inline]
unsafe fn accumulate_avx512<const R: usize, const S: usize, const H: usize>(coefficients: &[f64], values: &[f64], sums: &mut [f64]) {
    use std::arch::x86_64::{_mm512_add_pd, _mm512_fmadd_pd, _mm512_loadu_pd, _mm512_set1_pd, _mm512_setzero_pd, _mm512_storeu_pd};
    let width = 8 * H;
    let terms = (values.len() / width).min(coefficients.len() / R);
    assert!(sums.len() >= R * width, "{R} outputs of {width} lanes");
    let whole = terms / S * S;
    let (c, v) = (coefficients.as_ptr(), values.as_ptr());
    let mut acc = [[[_mm512_setzero_pd(); H]; R]; S];
    // SAFETY: as in `accumulate_avx2`, with `width` lanes a term.
    unsafe {
        let mut t = 0;
        while t < whole {
            for s in 0..S {
                let mut x = [_mm512_setzero_pd(); H];
                for (h, x) in x.iter_mut().enumerate() {
                    *x = _mm512_loadu_pd(v.add((t + s) * width + 8 * h));
                }
                for r in 0..R {
                    let k = _mm512_set1_pd(*c.add((t + s) * R + r));
                    for h in 0..H {
                        acc[s][r][h] = _mm512_fmadd_pd(k, x[h], acc[s][r][h]);
                    }
                }
            }
            t += S;
        }
        while t < terms {
            let mut x = [_mm512_setzero_pd(); H];
            for (h, x) in x.iter_mut().enumerate() {
                *x = _mm512_loadu_pd(v.add(t * width + 8 * h));
            }
            for r in 0..R {
                let k = _mm512_set1_pd(*c.add(t * R + r));
                for h in 0..H {
                    acc[0][r][h] = _mm512_fmadd_pd(k, x[h], acc[0][r][h]);
                }
            }
            t += 1;
        }
        for r in 0..R {
            for h in 0..H {
                let out = sums.as_mut_ptr().add(r * width + 8 * h);
                let mut a = _mm512_loadu_pd(out);
                for s in 0..S {
                    a = _mm512_add_pd(a, acc[s][r][h]);
                }
                _mm512_storeu_pd(out, a);
            }
        }
    }
}

/// [`accumulate32`] for eight lanes in 256-bit registers (one per output and partial sum), each
/// coefficient broadcast to every lane; flattened as [`accumulate_avx2`]'s.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn accumulate32_avx2<const R: usize, const S: usize>(coefficients: &[f32], values: &[f32], sums: &mut [f32]) {
    use std::arch::x86_64::{_mm256_add_ps, _mm256_broadcast_ss, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_setzero_ps, _mm256_storeu_ps};
    let terms = (values.len() / LANES).min(coefficients.len() / R);
    assert!(sums.len() >= R * LANES, "{R} outputs of {LANES} lanes");
    let whole = terms / S * S;
    let (c, v) = (coefficients.as_ptr(), values.as_ptr());
    let mut acc = [[_mm256_setzero_ps(); R]; S];
    // SAFETY: as in `accumulate_avx2`.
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
            let out = sums.as_mut_ptr().add(r * LANES);
            let mut a = _mm256_loadu_ps(out);
            for s in 0..S {
                a = _mm256_add_ps(a, acc[s][r]);
            }
            _mm256_storeu_ps(out, a);
        }
    }
}

/// [`accumulate32`] for sixteen lanes in 512-bit registers (one per output and partial sum):
/// the same operations lane by lane as [`accumulate32_avx2`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f")]
#[inline]
unsafe fn accumulate32_avx512<const R: usize, const S: usize>(coefficients: &[f32], values: &[f32], sums: &mut [f32]) {
    use std::arch::x86_64::{_mm512_add_ps, _mm512_fmadd_ps, _mm512_loadu_ps, _mm512_set1_ps, _mm512_setzero_ps, _mm512_storeu_ps};
    let terms = (values.len() / WIDE_LANES).min(coefficients.len() / R);
    assert!(sums.len() >= R * WIDE_LANES, "{R} outputs of {WIDE_LANES} lanes");
    let whole = terms / S * S;
    let (c, v) = (coefficients.as_ptr(), values.as_ptr());
    let mut acc = [[_mm512_setzero_ps(); R]; S];
    // SAFETY: as in `accumulate_avx2`, with sixteen lanes a term.
    unsafe {
        let mut t = 0;
        while t < whole {
            for s in 0..S {
                let x = _mm512_loadu_ps(v.add((t + s) * WIDE_LANES));
                for r in 0..R {
                    acc[s][r] = _mm512_fmadd_ps(_mm512_set1_ps(*c.add((t + s) * R + r)), x, acc[s][r]);
                }
            }
            t += S;
        }
        while t < terms {
            let x = _mm512_loadu_ps(v.add(t * WIDE_LANES));
            for r in 0..R {
                acc[0][r] = _mm512_fmadd_ps(_mm512_set1_ps(*c.add(t * R + r)), x, acc[0][r]);
            }
            t += 1;
        }
        for r in 0..R {
            let out = sums.as_mut_ptr().add(r * WIDE_LANES);
            let mut a = _mm512_loadu_ps(out);
            for s in 0..S {
                a = _mm512_add_ps(a, acc[s][r]);
            }
            _mm512_storeu_ps(out, a);
        }
    }
}
