//! A muscle's length and its slopes in one pass over the basis: the `1 + dims` dot products
//! of a fitted muscle share the basis values (the slopes' terms are a prefix of the length's),
//! so each chunk of basis values is loaded once for all of them. The coefficients are
//! interleaved chunk by chunk (`CHUNK` terms of the length, then of each slope) so that they
//! stream in order. On x86-64 with AVX2 and FMA (detected once) the loop is compiled for
//! 256-bit registers with fused multiply-adds; elsewhere portably. Both sum in the same order
//! on a given machine, so runs are bit-identical.

/// Terms per chunk: two 256-bit registers per output, so that `2·(1 + dims)` independent
/// multiply-add chains hide their latency.
pub(super) const CHUNK: usize = 8;

/// Interleaves `outputs` coefficient vectors, each of `terms` terms, chunk by chunk, zero-padded
/// to whole chunks: `out[(c · outputs + r) · CHUNK + i] = vectors[r][c · CHUNK + i]`.
pub(super) fn interleave(vectors: &[&[f64]], terms: usize) -> Vec<f64> {
    let chunks = terms.div_ceil(CHUNK);
    let mut out = vec![0.0; chunks * vectors.len() * CHUNK];
    for (r, vector) in vectors.iter().enumerate() {
        for (t, &c) in vector[..terms].iter().enumerate() {
            out[((t / CHUNK) * vectors.len() + r) * CHUNK + t % CHUNK] = c;
        }
    }
    out
}

/// `out[r] = Σ_t coefficients_r[t] · basis[t]` over the chunks of `interleaved` (made by
/// [`interleave`] for `out.len()` outputs); `basis` at least as long as the chunks cover.
pub(super) fn dots(interleaved: &[f64], basis: &[f64], out: &mut [f64]) {
    macro_rules! dispatch {
        ($($r:literal)*) => {
            match out.len() {
                $($r => {
                    let sums = dots_for::<$r>(interleaved, basis);
                    out.copy_from_slice(&sums);
                })*
                _ => unreachable!("a fitted muscle spans 1 to 7 coordinates"),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8);
}

/// [`dots`] for `R` outputs, choosing the compiled loop.
fn dots_for<const R: usize>(interleaved: &[f64], basis: &[f64]) -> [f64; R] {
    #[cfg(target_arch = "x86_64")]
    {
        static FUSED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        if *FUSED.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
            // SAFETY: the processor has both features (checked just above).
            return unsafe { dots_fused::<R>(interleaved, basis) };
        }
    }
    dots_in_chunks::<R, false>(interleaved, basis)
}

/// The loop in 256-bit registers with fused multiply-adds: per output two accumulators of four
/// lanes, each chunk's basis values loaded once for all outputs.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dots_fused<const R: usize>(interleaved: &[f64], basis: &[f64]) -> [f64; R] {
    use std::arch::x86_64::{__m256d, _mm256_fmadd_pd, _mm256_loadu_pd, _mm256_setzero_pd, _mm256_storeu_pd};
    let chunks = (interleaved.len() / (R * CHUNK)).min(basis.len() / CHUNK);
    let mut low: [__m256d; R] = [_mm256_setzero_pd(); R];
    let mut high: [__m256d; R] = [_mm256_setzero_pd(); R];
    let (coefficients, values) = (interleaved.as_ptr(), basis.as_ptr());
    for c in 0..chunks {
        // SAFETY: chunk `c` of `basis` (`CHUNK` values) and of `interleaved` (`R · CHUNK`)
        // are in bounds by `chunks` above; unaligned loads.
        unsafe {
            let b0 = _mm256_loadu_pd(values.add(c * CHUNK));
            let b1 = _mm256_loadu_pd(values.add(c * CHUNK + 4));
            let row = coefficients.add(c * R * CHUNK);
            for r in 0..R {
                low[r] = _mm256_fmadd_pd(_mm256_loadu_pd(row.add(r * CHUNK)), b0, low[r]);
                high[r] = _mm256_fmadd_pd(_mm256_loadu_pd(row.add(r * CHUNK + 4)), b1, high[r]);
            }
        }
    }
    let mut out = [0.0; R];
    for r in 0..R {
        let mut lanes = [0.0; 8];
        // SAFETY: `lanes` holds eight f64.
        unsafe {
            _mm256_storeu_pd(lanes.as_mut_ptr(), low[r]);
            _mm256_storeu_pd(lanes.as_mut_ptr().add(4), high[r]);
        }
        out[r] = lanes.iter().sum();
    }
    out
}

/// The sums in `CHUNK` partial sums per output, each step a fused multiply-add when `FUSED`
/// (only where the processor has FMA: elsewhere `mul_add` is a slow library call).
#[inline(always)]
fn dots_in_chunks<const R: usize, const FUSED: bool>(interleaved: &[f64], basis: &[f64]) -> [f64; R] {
    let mut sums = [[0.0; CHUNK]; R];
    for (coefficients, values) in interleaved.chunks_exact(R * CHUNK).zip(basis.chunks_exact(CHUNK)) {
        for (r, sum) in sums.iter_mut().enumerate() {
            let row = &coefficients[r * CHUNK..(r + 1) * CHUNK];
            for i in 0..CHUNK {
                sum[i] = if FUSED { row[i].mul_add(values[i], sum[i]) } else { sum[i] + row[i] * values[i] };
            }
        }
    }
    let mut out = [0.0; R];
    for (o, sum) in out.iter_mut().zip(&sums) {
        *o = sum.iter().sum();
    }
    out
}

/// `to[i] = from[i] as f32` over the shorter of the two: in 256-bit registers where the
/// processor has AVX2 (detected once; the same rounding either way).
pub(super) fn narrow(from: &[f64], to: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    {
        static WIDE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        if *WIDE.get_or_init(|| is_x86_feature_detected!("avx2")) {
            // SAFETY: the processor has AVX2 (checked just above).
            return unsafe { narrow_wide(from, to) };
        }
    }
    narrow_portably(from, to)
}

/// [`narrow`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn narrow_wide(from: &[f64], to: &mut [f32]) {
    narrow_portably(from, to)
}

#[inline(always)]
fn narrow_portably(from: &[f64], to: &mut [f32]) {
    for (single, &double) in to.iter_mut().zip(from) {
        *single = double as f32;
    }
}

/// Terms per chunk of the single-precision part: two 256-bit registers of eight per output.
pub(super) const CHUNK32: usize = 16;

/// As [`interleave`], in single precision, for the terms `from..terms` of each vector in
/// chunks of [`CHUNK32`].
pub(super) fn interleave32(vectors: &[&[f64]], from: usize, terms: usize) -> Vec<f32> {
    let chunks = terms.saturating_sub(from).div_ceil(CHUNK32);
    let mut out = vec![0.0; chunks * vectors.len() * CHUNK32];
    for (r, vector) in vectors.iter().enumerate() {
        for t in from..terms {
            let k = t - from;
            out[((k / CHUNK32) * vectors.len() + r) * CHUNK32 + k % CHUNK32] = vector[t] as f32;
        }
    }
    out
}

/// `out[r] += Σ_t coefficients_r[t] · basis[t]` in single precision over the chunks of
/// `interleaved` (made by [`interleave32`] for `out.len()` outputs), the sum added in double.
pub(super) fn add_dots32(interleaved: &[f32], basis: &[f32], out: &mut [f64]) {
    macro_rules! dispatch {
        ($($r:literal)*) => {
            match out.len() {
                $($r => {
                    let sums = dots32_for::<$r>(interleaved, basis);
                    for (o, s) in out.iter_mut().zip(sums) {
                        *o += s;
                    }
                })*
                _ => unreachable!("a fitted muscle spans 1 to 7 coordinates"),
            }
        };
    }
    dispatch!(1 2 3 4 5 6 7 8);
}

/// [`add_dots32`]'s sums for `R` outputs, choosing the compiled loop.
fn dots32_for<const R: usize>(interleaved: &[f32], basis: &[f32]) -> [f64; R] {
    #[cfg(target_arch = "x86_64")]
    {
        static FUSED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        if *FUSED.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")) {
            // SAFETY: the processor has both features (checked just above).
            return unsafe { dots32_fused::<R>(interleaved, basis) };
        }
    }
    let mut sums = [[0.0f32; CHUNK32]; R];
    for (coefficients, values) in interleaved.chunks_exact(R * CHUNK32).zip(basis.chunks_exact(CHUNK32)) {
        for (r, sum) in sums.iter_mut().enumerate() {
            let row = &coefficients[r * CHUNK32..(r + 1) * CHUNK32];
            for i in 0..CHUNK32 {
                sum[i] += row[i] * values[i];
            }
        }
    }
    let mut out = [0.0; R];
    for (o, sum) in out.iter_mut().zip(&sums) {
        *o = sum.iter().map(|&x| x as f64).sum();
    }
    out
}

/// [`add_dots32`]'s loop in 256-bit registers of eight single-precision lanes with fused
/// multiply-adds, two accumulators per output.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dots32_fused<const R: usize>(interleaved: &[f32], basis: &[f32]) -> [f64; R] {
    use std::arch::x86_64::{__m256, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_setzero_ps, _mm256_storeu_ps};
    let chunks = (interleaved.len() / (R * CHUNK32)).min(basis.len() / CHUNK32);
    let mut low: [__m256; R] = [_mm256_setzero_ps(); R];
    let mut high: [__m256; R] = [_mm256_setzero_ps(); R];
    let (coefficients, values) = (interleaved.as_ptr(), basis.as_ptr());
    for c in 0..chunks {
        // SAFETY: chunk `c` of `basis` (`CHUNK32` values) and of `interleaved` (`R · CHUNK32`)
        // are in bounds by `chunks` above; unaligned loads.
        unsafe {
            let b0 = _mm256_loadu_ps(values.add(c * CHUNK32));
            let b1 = _mm256_loadu_ps(values.add(c * CHUNK32 + 8));
            let row = coefficients.add(c * R * CHUNK32);
            for r in 0..R {
                low[r] = _mm256_fmadd_ps(_mm256_loadu_ps(row.add(r * CHUNK32)), b0, low[r]);
                high[r] = _mm256_fmadd_ps(_mm256_loadu_ps(row.add(r * CHUNK32 + 8)), b1, high[r]);
            }
        }
    }
    let mut out = [0.0; R];
    for r in 0..R {
        let mut lanes = [0.0f32; 16];
        // SAFETY: `lanes` holds sixteen f32.
        unsafe {
            _mm256_storeu_ps(lanes.as_mut_ptr(), low[r]);
            _mm256_storeu_ps(lanes.as_mut_ptr().add(8), high[r]);
        }
        out[r] = lanes.iter().map(|&x| x as f64).sum();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_dots_equal_plain_sums() {
        let terms = 21; // not a whole number of chunks
        let basis: Vec<f64> = (0..24).map(|t| if t < terms { 1.0 + 0.1 * t as f64 } else { 7.0 }).collect();
        let vectors: Vec<Vec<f64>> = (0..3).map(|r| (0..terms).map(|t| (r * 31 + t) as f64 * 0.01 - 0.2).collect()).collect();
        let refs: Vec<&[f64]> = vectors.iter().map(|v| v.as_slice()).collect();
        let interleaved = interleave(&refs, terms);
        let mut out = [0.0; 3];
        dots(&interleaved, &basis, &mut out);
        for (r, vector) in vectors.iter().enumerate() {
            let plain: f64 = vector.iter().zip(&basis).map(|(c, b)| c * b).sum();
            // Different summation order: equal to rounding (a few ulps of the terms' sum).
            assert!((out[r] - plain).abs() < 1e-12, "output {r}: {} against {plain}", out[r]);
        }
    }
}
