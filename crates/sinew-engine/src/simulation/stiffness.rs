//! The muscles' stiffness and damping in the free coordinates, for the implicit part of the
//! step: with `k_l = ∂T/∂l ≥ 0` and `k_v = ∂T/∂l̇ ≥ 0` (the rising force-length and
//! force-velocity slopes, from the curves' derivatives; falling slopes are left explicit) and
//! `l̇ = −rᵀq̇`, `∂τ/∂q ≈ −Σ k_l r rᵀ` and `∂τ/∂q̇ = −Σ k_v r rᵀ`.
//!
//! The muscles on fitted paths come group by group: a group's muscles span the same few
//! coordinates (their moment arms are zero elsewhere), so their sums go into a small dense
//! block of those coordinates, added to the matrices once per group. The others (exact paths)
//! add their own `r rᵀ` over the coordinates their moment arms span.

use super::{PathModel, Simulation};
use sinew_path::fit::FittedPaths;

impl Simulation {
    /// `muscle_stiffness` and `muscle_damping` at the current lengths, speeds and activations.
    pub(super) fn linearize_muscles(&mut self) {
        self.muscle_stiffness.fill(0.0);
        self.muscle_damping.fill(0.0);
        if !self.options.muscles {
            return;
        }
        let mut slopes = std::mem::take(&mut self.implicit_slopes);
        for m in 0..slopes.len() {
            slopes[m] = (0.0, 0.0);
            if !self.enabled[m] {
                continue;
            }
            let (k_l, k_v) = self.held_law_slopes(m, self.lengths[m], self.muscle_speeds[m], self.activations[m]);
            slopes[m] = implicit_slopes(k_l, k_v);
        }
        let fit = if self.options.path_model == PathModel::Fitted { self.arm.fitted.as_deref() } else { None };
        let mut sums = MuscleSums {
            stiffness: self.muscle_stiffness.as_mut_slice(),
            damping: self.muscle_damping.as_mut_slice(),
            n: self.q.len(),
            spanned: &mut self.spanned,
        };
        if let Some(fit) = fit {
            for g in 0..fit.group_count() {
                let (coordinates, muscles) = (fit.group_coordinates(g), fit.group_muscles(g));
                macro_rules! block {
                    ($($d:literal)*) => {
                        match coordinates.len() {
                            $($d => sums.add_group::<$d>(fit, coordinates, muscles, &slopes, &self.applied_arms),)*
                            _ => muscles.iter().filter(|&&m| fit.is_reliable(m)).for_each(|&m| sums.add_muscle(&self.applied_arms[m], slopes[m])),
                        }
                    };
                }
                block!(1 2 3 4 5 6 7);
            }
        }
        for m in 0..slopes.len() {
            if fit.is_none_or(|fit| !fit.is_reliable(m)) {
                sums.add_muscle(&self.applied_arms[m], slopes[m]);
            }
        }
        self.implicit_slopes = slopes;
        let n = self.q.len();
        for matrix in [&mut self.muscle_stiffness, &mut self.muscle_damping] {
            mirror_upper_triangle(matrix.as_mut_slice(), n);
        }
    }
}

/// The slopes `(∂T/∂l, ∂T/∂l̇)` a muscle's tension is taken implicitly with: the rising ones
/// (falling slopes are left explicit), none at all where one is not finite (`(0, 0)` adds
/// nothing).
pub(super) fn implicit_slopes(by_length: f64, by_speed: f64) -> (f64, f64) {
    let (k_l, k_v) = (by_length.max(0.0), by_speed.max(0.0));
    if k_l.is_finite() && k_v.is_finite() {
        (k_l, k_v)
    } else {
        (0.0, 0.0)
    }
}

/// The lower triangle of the `n × n` column-major `entries` from the upper one: `(i, j)` from
/// `(j, i)`.
pub(super) fn mirror_upper_triangle(entries: &mut [f64], n: usize) {
    for j in 0..n {
        for i in j + 1..n {
            entries[j * n + i] = entries[i * n + j];
        }
    }
}

/// The upper triangles of the muscles' stiffness and damping (column-major, `n × n`) being
/// summed, and the scratch for one muscle's spanned coordinates.
struct MuscleSums<'a> {
    stiffness: &'a mut [f64],
    damping: &'a mut [f64],
    n: usize,
    spanned: &'a mut Vec<usize>,
}

impl MuscleSums<'_> {
    /// The reliable muscles among `muscles`, fitted over `coordinates` (`D` of them), summed in
    /// a `D × D` block and subtracted from the upper triangles.
    fn add_group<const D: usize>(&mut self, fit: &FittedPaths, coordinates: &[usize], muscles: &[usize], slopes: &[(f64, f64)], arms: &super::MomentArms) {
        let columns: [usize; D] = std::array::from_fn(|i| coordinates[i]);
        let (mut stiffness, mut damping) = ([[0.0; D]; D], [[0.0; D]; D]);
        for &m in muscles {
            let (k_l, k_v) = slopes[m];
            if (k_l == 0.0 && k_v == 0.0) || !fit.is_reliable(m) {
                continue;
            }
            let r: [f64; D] = std::array::from_fn(|i| arms[m][columns[i]]);
            for j in 0..D {
                for i in 0..=j {
                    let rr = r[i] * r[j];
                    stiffness[j][i] += k_l * rr;
                    damping[j][i] += k_v * rr;
                }
            }
        }
        for j in 0..D {
            for i in 0..=j {
                // The upper triangle, column-major, whatever the order of the coordinates.
                let (row, column) = (columns[i].min(columns[j]), columns[i].max(columns[j]));
                self.stiffness[column * self.n + row] -= stiffness[j][i];
                self.damping[column * self.n + row] -= damping[j][i];
            }
        }
    }

    /// One muscle's `r rᵀ` with `slopes` over the coordinates its moment arms `r` span (the
    /// others would add exact zeros), subtracted from the upper triangles.
    fn add_muscle(&mut self, r: &[f64], (k_l, k_v): (f64, f64)) {
        if k_l == 0.0 && k_v == 0.0 {
            return;
        }
        let n = self.n;
        self.spanned.clear();
        self.spanned.extend((0..n).filter(|&j| r[j] != 0.0));
        for (b, &j) in self.spanned.iter().enumerate() {
            for &i in &self.spanned[..=b] {
                let rr = r[i] * r[j];
                self.stiffness[j * n + i] -= k_l * rr;
                self.damping[j * n + i] -= k_v * rr;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SimulationOptions;

    /// The group blocks against every muscle's own `r rᵀ` (the sums before the blocks), at a
    /// moving, activated state of the embedded MoBL-ARMS on its fitted paths: the same sums in
    /// another order, so equal to rounding (1e-12 of the largest entry: a few ulps of 50 terms).
    #[test]
    fn group_blocks_equal_each_muscles_own_sums() {
        let model = sinew_model::embedded::default_model();
        let options = SimulationOptions { path_model: PathModel::Fitted, ..SimulationOptions::default() };
        let mut sim = Simulation::new(&model, options).unwrap();
        let n = sim.q.len();
        let q: Vec<f64> = sim.q.iter().enumerate().map(|(j, q)| q + 0.2 * (j as f64 - 3.0).sin()).collect();
        let qdot: Vec<f64> = (0..n).map(|j| 0.7 * (j as f64 + 1.0).cos()).collect();
        sim.set_state(&q, &qdot).unwrap();
        let activations: Vec<f64> = (0..sim.lengths.len()).map(|m| 0.1 + 0.8 * ((m * 7 % 11) as f64 / 10.0)).collect();
        sim.set_activations(&activations).unwrap();
        sim.evaluate_muscles();
        assert!(sim.arm.fitted.as_ref().is_some_and(|f| (0..sim.lengths.len()).all(|m| f.is_reliable(m))));
        let (blocks, block_damping) = (sim.muscle_stiffness.clone(), sim.muscle_damping.clone());
        let (mut stiffness, mut damping) = (nalgebra::DMatrix::zeros(n, n), nalgebra::DMatrix::zeros(n, n));
        let mut spanned = Vec::new();
        let mut sums = MuscleSums { stiffness: stiffness.as_mut_slice(), damping: damping.as_mut_slice(), n, spanned: &mut spanned };
        for m in 0..sim.lengths.len() {
            sums.add_muscle(&sim.applied_arms[m], sim.implicit_slopes[m]);
        }
        for j in 0..n {
            for i in 0..j {
                stiffness[(j, i)] = stiffness[(i, j)];
                damping[(j, i)] = damping[(i, j)];
            }
        }
        for (by_blocks, by_muscles) in [(&blocks, &stiffness), (&block_damping, &damping)] {
            let largest = by_muscles.amax();
            assert!(largest > 0.0, "an activated arm has muscle stiffness and damping");
            let worst = (by_blocks - by_muscles).amax();
            assert!(worst <= 1e-12 * largest, "blocks {worst:.3e} from the muscles' own sums (largest {largest:.3e})");
        }
    }
}
