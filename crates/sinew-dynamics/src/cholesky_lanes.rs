//! [`cholesky::solve_subset`](crate::cholesky::solve_subset) on lanes: `M[moving, moving] x =
//! b[moving]` for `L` people at once, the same `moving` for all. No pivoting, so the sequence of
//! operations is fixed by the size and every lane runs it: `A = L Lᵀ` column by column, then
//! `L y = b`, `Lᵀ x = y`, by the single-person solve's own code (`cholesky`'s `factor_lower` and
//! `substitute`, written for any [`Entry`]), so each lane's `x` equals
//! [`Workspace::solve`](crate::Workspace::solve)'s bit for bit. A lane whose block is
//! not positive definite is reported and its `x` is unspecified; the other lanes are unaffected.

use crate::cholesky::{factor_lower, substitute, Entry};
use crate::lanes::WorkspaceLanes;
use crate::RigidBodies;
use sinew_model::lanes::Lanes;
use sinew_model::Skeleton;

/// The scratch of [`solve_subset_lanes`]: the factor `L` (row-major `k × k`), the pivots'
/// reciprocals and a substitution scratch, for up to the size it was made for.
#[derive(Clone, Debug)]
pub struct FactorLanes<const L: usize> {
    lower: Vec<Lanes<L>>,
    inverse: Vec<Lanes<L>>,
    y: Vec<Lanes<L>>,
}

impl<const L: usize> FactorLanes<L> {
    /// Room for up to `n` coordinates.
    pub fn new(n: usize) -> FactorLanes<L> {
        FactorLanes { lower: vec![Lanes::ZERO; n * n], inverse: vec![Lanes::ZERO; n], y: vec![Lanes::ZERO; n] }
    }
}

impl<const L: usize> Entry for Lanes<L> {
    type Positive = [bool; L];
    const NEG_ZERO: Lanes<L> = Lanes([-0.0; L]);
    const ALL_POSITIVE: [bool; L] = [true; L];
    #[inline(always)]
    fn sqrt(self) -> Lanes<L> {
        Lanes::sqrt(self)
    }
    #[inline(always)]
    fn reciprocal(self) -> Lanes<L> {
        1.0 / self
    }
    #[inline(always)]
    fn keep_positive(self, positive: &mut [bool; L]) {
        for (ok, p) in positive.iter_mut().zip(self.0) {
            *ok &= p > 0.0 && p.is_finite();
        }
    }
}

/// [`cholesky::solve_subset`](crate::cholesky::solve_subset) for `L` people at once: solves
/// `A[moving, moving] x = rhs[moving]` in every lane into `out` (zero outside `moving`), `A`
/// the symmetric `n × n` `matrix` (column-major, `matrix[i + j·n]`, its lower triangle read),
/// each lane's `x` the single-person solve's bit for bit. Lane `l` of the answer is `false`
/// when that lane's block is not positive definite (a pivot `≤ 0` or not finite); its `out`
/// lanes are then unspecified. `factor` must have room for `moving.len()` coordinates.
pub fn solve_subset_lanes<const L: usize>(
    matrix: &[Lanes<L>],
    n: usize,
    moving: &[usize],
    rhs: &[Lanes<L>],
    out: &mut [Lanes<L>],
    factor: &mut FactorLanes<L>,
) -> [bool; L] {
    out.fill(Lanes::ZERO);
    let k = moving.len();
    assert!(k <= n && matrix.len() >= n * n && rhs.len() >= n && out.len() >= n && factor.inverse.len() >= k, "moving is a subset of the free coordinates");
    let FactorLanes { lower, inverse, y } = factor;
    // Compiled for the chosen registers (the closure and the generic pieces inlined into it).
    sinew_model::lanes::in_registers(
        #[inline(always)]
        || {
            let positive = factor_lower(|i, j| matrix[i + j * n], moving, lower, inverse);
            substitute(lower, inverse, moving, rhs, y, out);
            positive
        },
    )
}

impl<const L: usize> WorkspaceLanes<L> {
    /// Solves `M[moving, moving] x = rhs[moving]` in every lane into `out` (zero outside
    /// `moving`), as [`Workspace::solve`](crate::Workspace::solve) does for one person
    /// ([`solve_subset_lanes`] on the lanes' `M`). Lane `l` of the answer is `false` when that
    /// lane's block of `M` is not positive definite (a pivot `≤ 0` or not finite); its `out`
    /// lanes are then unspecified.
    pub fn solve(&mut self, moving: &[usize], rhs: &[Lanes<L>], out: &mut [Lanes<L>]) -> [bool; L] {
        solve_subset_lanes(&self.mass, self.free_count(), moving, rhs, out, &mut self.factor)
    }
}

impl RigidBodies {
    /// [`RigidBodies::accelerations_into`] for `L` people: `q̈ = M⁻¹ (τ − C − ∂V/∂q)` into
    /// `out` (`[j]` holding coordinate `j` of every person), through
    /// [`RigidBodies::equations_of_motion_lanes`] and [`WorkspaceLanes::solve`]. Lane `l` of
    /// the answer is `false` when that lane's `M` is not positive definite. Does not allocate.
    pub fn accelerations_lanes<const L: usize>(
        &self,
        skeleton: &Skeleton,
        q: &[Lanes<L>],
        qdot: &[Lanes<L>],
        tau: &[Lanes<L>],
        workspace: &mut WorkspaceLanes<L>,
        out: &mut [Lanes<L>],
    ) -> [bool; L] {
        self.equations_of_motion_lanes(skeleton, q, qdot, workspace);
        let mut rhs = std::mem::take(&mut workspace.rhs);
        for (i, r) in rhs.iter_mut().enumerate() {
            *r = tau[i] - workspace.bias[i] - workspace.gravity[i];
        }
        let everyone = std::mem::take(&mut workspace.everyone);
        let positive = workspace.solve(&everyone, &rhs, out);
        (workspace.rhs, workspace.everyone) = (rhs, everyone);
        positive
    }
}
