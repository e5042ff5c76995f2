//! Choosing the segment a torus assignment wraps, OpenSim's way, without wrapping candidates
//! that cannot win.
//!
//! OpenSim wraps a torus over every segment in range and keeps the one adding the least length
//! (a torus wrap is never mandatory; ties go to the earlier segment). Each wrap is two line
//! searches for the local cylinder, then a cylinder wrap whose tangent adjustment may run 100
//! rounds. The tangent points `r1`, `r2` lie on the local cylinder (radius `R`) and the helix
//! between them is at least as long as their chord, so the path `a → r1 → r2 → b` is at least
//! `|a − r1| + |r1 − b| ≥ 2√(c² + ρ²)` long, with `c = |a − b|/2` and `ρ = D − R` the least
//! distance from the line `ab` to the cylinder (`D`: from that line to the axis). The change is
//! therefore at least `2√(c² + ρ²) − 2c`. Candidates are wrapped in increasing order of this
//! bound, and the rest skipped once the bound exceeds the least change found (by a margin far
//! above rounding): the choice is the one OpenSim's loop makes.
//!
//! Measuring a candidate's change freezes its ends' ground positions ([`WrapWork::ground`]), so
//! a candidate with an end not frozen yet is always wrapped, exactly as OpenSim does.

use super::{key, Code, PointInput, WrapInput, WrapWork};
use crate::wrap::real::V3;
use crate::wrap::torus::LocalCylinder;
use crate::wrap::Outcome;
use nalgebra::{Isometry3, Point3, Vector3};

/// Skip a candidate only when its bound exceeds the least change by this much (m): the bound's
/// own rounding is below 1e-11 m for the geometry it is computed for.
const MARGIN: f64 = 1e-9;

/// One candidate segment of a torus assignment.
#[derive(Clone, Debug)]
pub(super) struct Candidate {
    /// The segment (index of its first element in the path).
    p: usize,
    /// Lower bound on the change in length if it wraps (−∞: always wrap it).
    bound: f64,
    /// Its ends in the torus frame, and their cache key.
    ends: [V3<f64>; 2],
    id: [u64; 6],
    /// The outcome when already known, else the local cylinder to wrap over.
    stage: Result<Outcome<f64>, LocalCylinder<f64>>,
}

impl WrapWork {
    /// [`WrapWork::choose_segment`] for a torus assignment `k`: the same choice and code.
    pub(super) fn choose_torus_segment(
        &mut self,
        k: usize,
        segments: std::ops::Range<usize>,
        points: &PointInput,
        wraps: &[WrapInput],
        single_wrap: bool,
        surface_pose: &Isometry3<f64>,
    ) -> (Code, Option<(usize, Outcome<f64>)>) {
        let input = &wraps[k];
        let to_local = |x: &Vector3<f64>| surface_pose.inverse_transform_point(&Point3::from(*x)).coords;
        let inner_radius = match input.surface.shape {
            sinew_model::WrapShape::Torus { inner_radius, .. } => inner_radius,
            _ => unreachable!("a torus assignment"),
        };
        let mut candidates = std::mem::take(&mut self.torus_candidates);
        candidates.clear();
        let mut code = Code::NoWrap;
        for p in segments {
            if self.is_arc(p, wraps) {
                continue;
            }
            let (a, b) = (self.path[p], self.path[p + 1]);
            let (pa, pb) = (self.current(a, points, wraps).0, self.current(b, points, wraps).0);
            let id = key(&pa, &pb);
            let ends = [V3::from_value(&to_local(&pa)), V3::from_value(&to_local(&pb))];
            let stage = match self.seen.iter().find(|(w, kk, _)| *w == k && *kk == id) {
                Some((_, _, outcome)) => Ok(*outcome),
                None => match input.surface.torus_cylinder(&ends[0], &ends[1]).flatten() {
                    Some(local) => Err(local),
                    None => {
                        self.seen.push((k, id, Outcome::NoWrap));
                        Ok(Outcome::NoWrap)
                    }
                },
            };
            // Every torus outcome but "no wrap" has the code of a wrap, usable or not.
            code = match &stage {
                Ok(outcome) => outcome.code(),
                Err(_) => Code::Wrapped,
            };
            let bound = match &stage {
                Ok(Outcome::Wrapped(Some(_))) => f64::NEG_INFINITY,
                Ok(_) => continue, // never chosen
                Err(local) => match (self.frozen_ground(a, points), self.frozen_ground(b, points)) {
                    (Some(ga), Some(gb)) => detour_bound(&to_local(&ga), &to_local(&gb), local, inner_radius),
                    _ => f64::NEG_INFINITY,
                },
            };
            candidates.push(Candidate { p, bound, ends, id, stage });
        }
        candidates.sort_by(|x, y| x.bound.total_cmp(&y.bound).then(x.p.cmp(&y.p)));
        let mut best: Option<(usize, Outcome<f64>)> = None;
        let mut least_change = f64::INFINITY;
        for candidate in &candidates {
            if candidate.bound - MARGIN > least_change {
                break;
            }
            let outcome = match &candidate.stage {
                Ok(outcome) => *outcome,
                Err(local) => {
                    let outcome = input.surface.wrap_torus_over(local, &candidate.ends[0], &candidate.ends[1], single_wrap);
                    self.seen.push((k, candidate.id, outcome));
                    outcome
                }
            };
            if let Outcome::Wrapped(Some(t)) = outcome {
                let p = candidate.p;
                let change = self.length_change((self.path[p], self.path[p + 1]), &t, surface_pose, points, wraps);
                let earlier = best.is_none_or(|(q, _)| p < q);
                if change < least_change || (change == least_change && earlier) {
                    least_change = change;
                    best = Some((p, outcome));
                }
            }
        }
        self.torus_candidates = candidates;
        (code, best)
    }
}

/// `2√(c² + ρ²) − 2c` for the segment `a`–`b` and `local`'s cylinder of `radius` (all in the
/// torus frame; see the module documentation); −∞ where the lines are too near parallel (or
/// the segment too short) for the distance between them to be accurate.
fn detour_bound(a: &Vector3<f64>, b: &Vector3<f64>, local: &LocalCylinder<f64>, radius: f64) -> f64 {
    let (centre, axis) = (local.centre.value(), local.axes[2].value());
    let chord = b - a;
    let normal = chord.cross(&axis);
    if !(normal.norm() > 1e-6 * chord.norm() && chord.norm() > 1e-9) {
        return f64::NEG_INFINITY;
    }
    let distance = (a - centre).dot(&normal).abs() / normal.norm();
    let rho = distance - radius;
    let half = chord.norm() / 2.0;
    let bound = if rho > 0.0 { 2.0 * rho * rho / ((half * half + rho * rho).sqrt() + half) } else { 0.0 };
    if bound.is_finite() {
        bound
    } else {
        f64::NEG_INFINITY
    }
}

#[cfg(test)]
mod tests {
    use crate::wrap::apply::{PointInput, WrapWork};
    use crate::PathSet;
    use sinew_model::embedded;

    /// The pruned choice is OpenSim's exhaustive one: same path elements and the same length,
    /// bit for bit, for every MoBL-ARMS path (11 have a torus) at 300 seeded poses.
    #[test]
    fn pruned_torus_choice_is_the_exhaustive_one() {
        let model = embedded::default_model();
        let paths = PathSet::new(&model).unwrap();
        let skeleton = paths.skeleton();
        let mut state = skeleton.new_state();
        let mut seed = 99u64;
        let mut random = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut pruned, mut exhaustive) = (WrapWork::default(), WrapWork { exhaustive_torus: true, ..WrapWork::default() });
        for _ in 0..300 {
            let q: Vec<f64> = skeleton
                .free_coordinates()
                .iter()
                .map(|&c| model.coordinates[c].range[0] + (model.coordinates[c].range[1] - model.coordinates[c].range[0]) * random())
                .collect();
            skeleton.update(&q, &mut state);
            for (m, path) in paths.paths.iter().enumerate() {
                let positions: Vec<_> = path.points.iter().map(|p| paths.locate(p, &state).map(|(x, _)| x)).collect();
                let wraps = paths.wrap_inputs(path, &state);
                let points = PointInput { positions: &positions, jacobians: &[], free: 0 };
                let (a, b) = (pruned.apply_geometry(&points, &wraps), exhaustive.apply_geometry(&points, &wraps));
                assert_eq!(a.to_bits(), b.to_bits(), "{}: {a} vs {b}", paths.names[m]);
                assert_eq!(pruned.path, exhaustive.path, "{}", paths.names[m]);
            }
        }
    }
}
