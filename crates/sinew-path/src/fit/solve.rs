//! Fitting the path polynomials to the exact evaluator.

use super::basis::ChebyshevBasis;
use super::{model_fingerprint, FitError, FitReport, MuscleFit, PathFit, FORMAT, MAX_OFF_BRANCH_SHARE, VERSION};
use crate::sampling::halton;
use crate::PathSet;
use nalgebra::{DMatrix, DVector};
use sinew_model::Model;

/// How fits are made.
#[derive(Clone, Debug)]
pub struct FitOptions {
    /// Fitting samples per polynomial term of the highest degree tried.
    pub samples_per_term: f64,
    /// Validation samples per term (separate Halton points; at least 300).
    pub validation_per_term: f64,
    /// How far the fitted box reaches beyond each coordinate's range (rad or m).
    pub margin: f64,
    /// Highest total degree tried, by number of spanned coordinates (index 1 to 7).
    pub max_degree: [usize; 8],
    /// The fit's target at the validation samples: largest length error (m) …
    pub length_tolerance: f64,
    /// … and largest moment-arm error (m). The lowest degree meeting both is kept, else the
    /// degree with the smallest error relative to them.
    pub moment_arm_tolerance: f64,
    /// Weight of a moment-arm equation against a length equation (a moment-arm error of
    /// `1/weight` m counts as a length error of 1 m).
    pub moment_arm_weight: f64,
    /// A sample whose moment arm exceeds this (m), or whose length is outside half to twice the
    /// muscle's median, is one of OpenSim's outlying branches.
    pub max_moment_arm: f64,
    /// Threads that evaluate the exact paths.
    pub threads: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            samples_per_term: 3.0,
            validation_per_term: 1.0,
            margin: 0.0,
            max_degree: [0, 14, 12, 10, 8, 7, 6, 5],
            length_tolerance: 0.05e-3,
            moment_arm_tolerance: 0.5e-3,
            moment_arm_weight: 0.1,
            max_moment_arm: 0.2,
            threads: 2,
        }
    }
}

/// What [`PathFit::fit`] reports as it goes.
#[derive(Clone, Debug)]
pub enum FitProgress<'a> {
    /// Exact paths are being sampled for a group of muscles spanning the same coordinates.
    Sampling {
        /// The group's muscles.
        muscles: &'a [String],
        /// Fitting plus validation samples.
        samples: usize,
    },
    /// A muscle's fit is made.
    Fitted {
        /// The muscle.
        muscle: &'a str,
        /// Its degree.
        degree: usize,
        /// How it compares with the exact evaluator.
        report: &'a FitReport,
    },
}

/// Exact lengths and moment arms (spanned coordinates) of some muscles at some samples.
struct Samples {
    /// `points[s]`: scaled coordinates in `[−1, 1]`.
    points: Vec<Vec<f64>>,
    /// `lengths[s][i]` for the group's `i`-th muscle.
    lengths: Vec<Vec<f64>>,
    /// `arms[s][i][k]`.
    arms: Vec<Vec<Vec<f64>>>,
}

impl PathFit {
    /// Fits every muscle path of `model` (compiled as `paths`). Takes seconds to a minute;
    /// `progress` hears of each group and muscle.
    pub fn fit(model: &Model, paths: &PathSet, options: &FitOptions, mut progress: impl FnMut(FitProgress)) -> Result<PathFit, FitError> {
        let skeleton = paths.skeleton();
        let free = skeleton.free_coordinates().to_vec();
        let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
        let defaults: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
        let muscles = paths.names().len();
        let spans = spanned_coordinates(paths, &ranges, options);
        let mut fits: Vec<Option<MuscleFit>> = vec![None; muscles];
        let mut groups: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
        for (m, span) in spans.iter().enumerate() {
            match groups.iter_mut().find(|(s, _)| s == span) {
                Some((_, members)) => members.push(m),
                None => groups.push((span.clone(), vec![m])),
            }
        }
        for (span, members) in &groups {
            let dims = span.len();
            let domain: Vec<[f64; 2]> = span.iter().map(|&k| [ranges[k][0] - options.margin, ranges[k][1] + options.margin]).collect();
            let degree = options.max_degree[dims.min(7)];
            let basis = ChebyshevBasis::new(dims, degree);
            let terms = basis.terms(degree);
            let fit_count = ((options.samples_per_term * terms as f64).ceil() as usize).max(200);
            let validation_count = ((options.validation_per_term * terms as f64).ceil() as usize).max(300);
            let names: Vec<String> = members.iter().map(|&m| paths.names()[m].clone()).collect();
            progress(FitProgress::Sampling { muscles: &names, samples: fit_count + validation_count });
            let sample = |first: usize, count: usize| sample_exact(paths, &defaults, span, &domain, members, first, count, options.threads);
            let fitting = sample(1, fit_count);
            // Validation points continue the same Halton sequence, so they fall between the fitted ones.
            let validation = sample(1 + fit_count, validation_count);
            // The branch of each path to follow is the one the model's default pose is on.
            let start: Vec<f64> = span.iter().zip(&domain).map(|(&c, [a, b])| (2.0 * (defaults[c] - a) / (b - a) - 1.0).clamp(-1.0, 1.0)).collect();
            let design = design_matrix(&basis, &fitting.points, &domain, options.moment_arm_weight);
            let normal = design.tr_mul(&design);
            for (i, &m) in members.iter().enumerate() {
                let fit = fit_muscle(&basis, &design, &normal, &fitting, &validation, i, &domain, &start, options);
                let (degree, coefficients, report) = fit;
                progress(FitProgress::Fitted { muscle: &paths.names()[m], degree, report: &report });
                let reliable = report.outliers as f64 <= MAX_OFF_BRANCH_SHARE * report.samples as f64;
                fits[m] = Some(MuscleFit {
                    name: paths.names()[m].clone(),
                    coordinates: span.clone(),
                    domain: domain.clone(),
                    degree,
                    coefficients,
                    report,
                    reliable,
                });
            }
        }
        Ok(PathFit {
            format: FORMAT.to_string(),
            version: VERSION,
            model_fingerprint: model_fingerprint(model),
            free_coordinates: free.iter().map(|&c| model.coordinates[c].name.clone()).collect(),
            muscles: fits.into_iter().map(|f| f.expect("every muscle is in a group")).collect(),
        })
    }
}

/// The free coordinates each muscle's length depends on: those with a moment arm over 1 µm at
/// any of 256 Halton poses over the free coordinates' ranges (outlying branches ignored).
fn spanned_coordinates(paths: &PathSet, ranges: &[[f64; 2]], options: &FitOptions) -> Vec<Vec<usize>> {
    let skeleton = paths.skeleton();
    let mut state = skeleton.new_state();
    let mut results = paths.new_results();
    let mut largest = vec![vec![0.0f64; ranges.len()]; results.len()];
    for s in 1..=256 {
        let pose: Vec<f64> = ranges.iter().enumerate().map(|(d, r)| r[0] + (r[1] - r[0]) * halton(s, d)).collect();
        skeleton.update(&pose, &mut state);
        paths.evaluate_all(&state, &mut results);
        for (seen, result) in largest.iter_mut().zip(&results) {
            if result.moment_arms.iter().all(|r| r.abs() <= options.max_moment_arm) {
                for (l, r) in seen.iter_mut().zip(&result.moment_arms) {
                    *l = l.max(r.abs());
                }
            }
        }
    }
    largest.iter().map(|seen| (0..ranges.len()).filter(|&k| seen[k] > 1e-6).collect()).collect()
}

/// Exact lengths and moment arms of `members` at Halton samples `first..first + count` of
/// `domain` over the coordinates `span` (the others at their defaults).
#[allow(clippy::too_many_arguments)]
fn sample_exact(
    paths: &PathSet,
    defaults: &[f64],
    span: &[usize],
    domain: &[[f64; 2]],
    members: &[usize],
    first: usize,
    count: usize,
    threads: usize,
) -> Samples {
    let threads = threads.clamp(1, 16);
    let chunk = count.div_ceil(threads);
    let parts: Vec<Samples> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                scope.spawn(move || {
                    let skeleton = paths.skeleton();
                    let mut state = skeleton.new_state();
                    let mut result = crate::PathResult::default();
                    let mut out = Samples { points: Vec::new(), lengths: Vec::new(), arms: Vec::new() };
                    for s in (first + t * chunk)..(first + ((t + 1) * chunk).min(count)) {
                        let point: Vec<f64> = (0..span.len()).map(|k| 2.0 * halton(s, k) - 1.0).collect();
                        let mut pose = defaults.to_vec();
                        for (k, &c) in span.iter().enumerate() {
                            pose[c] = domain[k][0] + (domain[k][1] - domain[k][0]) * 0.5 * (point[k] + 1.0);
                        }
                        skeleton.update(&pose, &mut state);
                        let mut lengths = Vec::with_capacity(members.len());
                        let mut arms = Vec::with_capacity(members.len());
                        for &m in members {
                            paths.evaluate(&state, m, &mut result);
                            lengths.push(result.length);
                            arms.push(span.iter().map(|&c| result.moment_arms[c]).collect());
                        }
                        out.points.push(point);
                        out.lengths.push(lengths);
                        out.arms.push(arms);
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("a sampling thread does not panic")).collect()
    });
    let mut all = Samples { points: Vec::new(), lengths: Vec::new(), arms: Vec::new() };
    for part in parts {
        all.points.extend(part.points);
        all.lengths.extend(part.lengths);
        all.arms.extend(part.arms);
    }
    all
}

/// Rows per sample: the length's terms, then each coordinate's `weight · ∂term/∂q_k`.
fn design_matrix(basis: &ChebyshevBasis, points: &[Vec<f64>], domain: &[[f64; 2]], weight: f64) -> DMatrix<f64> {
    let dims = basis.dims();
    let terms = basis.terms(basis.degree());
    let rows_per = 1 + dims;
    let mut design = DMatrix::zeros(points.len() * rows_per, terms);
    let stride = basis.degree() + 1;
    let mut table = vec![0.0; dims * stride];
    let mut row = vec![0.0; terms];
    for (s, x) in points.iter().enumerate() {
        basis.chebyshev_table(x, &mut table);
        basis.values(&table, &mut row);
        for (t, v) in row.iter().enumerate() {
            design[(s * rows_per, t)] = *v;
        }
        for k in 0..dims {
            basis.derivatives(x, k, &mut row);
            let scale = weight * 2.0 / (domain[k][1] - domain[k][0]);
            for (t, v) in row.iter().enumerate() {
                design[(s * rows_per + 1 + k, t)] = v * scale;
            }
        }
    }
    design
}

/// The right-hand side for the group's muscle `i`: lengths and `weight · ∂L/∂q = −weight · r`.
fn targets(samples: &Samples, i: usize, weight: f64) -> DVector<f64> {
    let dims = samples.arms.first().map_or(0, |a| a[i].len());
    let mut y = DVector::zeros(samples.points.len() * (1 + dims));
    for s in 0..samples.points.len() {
        y[s * (1 + dims)] = samples.lengths[s][i];
        for k in 0..dims {
            y[s * (1 + dims) + 1 + k] = -weight * samples.arms[s][i][k];
        }
    }
    y
}

/// Whether a sample is on one of OpenSim's outlying branches by its own values.
fn implausible(length: f64, arms: &[f64], median: f64, options: &FitOptions) -> bool {
    !length.is_finite() || length < 0.5 * median || length > 2.0 * median || arms.iter().any(|r| !r.is_finite() || r.abs() > options.max_moment_arm)
}

/// Fits the group's muscle `i`: (degree, coefficients, report).
#[allow(clippy::too_many_arguments)]
fn fit_muscle(
    basis: &ChebyshevBasis,
    design: &DMatrix<f64>,
    normal: &DMatrix<f64>,
    fitting: &Samples,
    validation: &Samples,
    i: usize,
    domain: &[[f64; 2]],
    start: &[f64],
    options: &FitOptions,
) -> (usize, Vec<f64>, FitReport) {
    let dims = basis.dims();
    let rows_per = 1 + dims;
    let weight = options.moment_arm_weight;
    let mut y = targets(fitting, i, weight);
    let half_width: Vec<f64> = domain.iter().map(|[a, b]| 0.5 * (b - a)).collect();
    let mut sorted: Vec<f64> = fitting.lengths.iter().map(|l| l[i]).filter(|l| l.is_finite()).collect();
    sorted.sort_by(f64::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    let plausible: Vec<bool> = (0..fitting.points.len()).map(|s| !implausible(fitting.lengths[s][i], &fitting.arms[s][i], median, options)).collect();
    // Implausible samples' targets are zeroed so that removing their rows cancels exactly.
    for (s, &keep) in plausible.iter().enumerate() {
        if !keep {
            y.rows_mut(s * rows_per, rows_per).fill(0.0);
        }
    }
    let mut outlier: Vec<bool> =
        branch_followed_from(basis, design, &y, &plausible, fitting, i, start, &half_width, rows_per).into_iter().map(|on| !on).collect();
    // Normal equations of the kept samples: the group's, less the outliers' rows: all of an
    // implausible sample's, only the length row of a plausible one off the followed branch.
    // Its moment arms stay, so that beyond a branch switch the fit follows the slope of the
    // path OpenSim takes there, offset by the jump, instead of extrapolating freely.
    let mut kept_normal = normal.clone();
    let mut kept_rhs = design.tr_mul(&y);
    let mut removed = vec![false; outlier.len()];
    for s in (0..outlier.len()).filter(|&s| !plausible[s]) {
        let rows = design.rows(s * rows_per, rows_per);
        kept_normal -= rows.tr_mul(&rows);
        removed[s] = true;
    }
    let top = basis.degree();
    let mut coefficients = DVector::zeros(basis.terms(top));
    for _round in 0..4 {
        for s in 0..outlier.len() {
            if outlier[s] && !removed[s] {
                let row = design.row(s * rows_per);
                kept_normal -= row.tr_mul(&row);
                kept_rhs -= row.transpose() * y[s * rows_per];
                removed[s] = true;
            }
        }
        coefficients = solve_prefix(basis, &kept_normal, &kept_rhs, basis.terms(top));
        // Residuals of the length rows at the kept samples.
        let residuals: Vec<f64> =
            (0..outlier.len()).filter(|&s| !outlier[s]).map(|s| (design.row(s * rows_per).dot(&coefficients.transpose()) - y[s * rows_per]).abs()).collect();
        let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len().max(1) as f64).sqrt();
        let threshold = (8.0 * rms).clamp(1e-3, BRANCH_JUMP);
        let mut changed = false;
        for s in 0..outlier.len() {
            if !outlier[s] && (design.row(s * rows_per).dot(&coefficients.transpose()) - y[s * rows_per]).abs() > threshold {
                outlier[s] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    // A validation sample this far from the fit is on an outlying branch, not a fitting error.
    let threshold = BRANCH_JUMP;
    // The lowest degree meeting the tolerances at the validation samples; failing that (a path
    // OpenSim makes discontinuous), the lowest whose RMS errors relative to them are within 5%
    // of the best degree's: more terms then buy nothing but evaluation time.
    let mut tried: Vec<(f64, usize, DVector<f64>, FitReport)> = Vec::new();
    for degree in 1..=top {
        let terms = basis.terms(degree);
        let c = if degree == top { coefficients.clone() } else { solve_prefix(basis, &kept_normal, &kept_rhs, terms) };
        let mut report = validate(basis, &c, validation, i, domain, median, threshold, options);
        report.samples = outlier.len();
        report.outliers = outlier.iter().filter(|&&o| o).count();
        if report.length_max <= options.length_tolerance && report.moment_arm_max <= options.moment_arm_tolerance {
            tried.clear();
            tried.push((0.0, degree, c, report));
            break;
        }
        let score = report.length_rms / options.length_tolerance + report.moment_arm_rms / options.moment_arm_tolerance;
        tried.push((score, degree, c, report));
    }
    let lowest = tried.iter().map(|t| t.0).fold(f64::INFINITY, f64::min);
    let best = tried.into_iter().find(|t| t.0 <= 1.05 * lowest);
    let (_, degree, c, report) = best.expect("at least one degree is tried");
    (degree, c.iter().copied().collect(), report)
}

/// Which samples lie on the branch of the path that contains the pose `start` (scaled
/// coordinates): the branch is followed outwards from `start` in growing boxes, each box's
/// samples kept when within [`BRANCH_JUMP`] of a low-degree fit to the previous box's kept
/// samples. Where OpenSim's wrapping switches branch (SUP jumps 41 mm at pro_sup 4°, ECRL and
/// TMIN by up to metres), the samples beyond the switch are left out instead of averaged in.
#[allow(clippy::too_many_arguments)]
fn branch_followed_from(
    basis: &ChebyshevBasis,
    design: &DMatrix<f64>,
    y: &DVector<f64>,
    plausible: &[bool],
    fitting: &Samples,
    i: usize,
    start: &[f64],
    half_width: &[f64],
    rows_per: usize,
) -> Vec<bool> {
    let distance: Vec<f64> = fitting.points.iter().map(|x| x.iter().zip(start).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)).collect();
    let mut member: Vec<bool> = plausible.to_vec();
    let Some(nearest) = (0..member.len()).filter(|&s| plausible[s]).min_by(|&a, &b| distance[a].total_cmp(&distance[b])) else {
        return member;
    };
    // Until there is a fit, samples are judged by the first-order prediction from the sample
    // nearest the start, `L_n − r_n·(q − q_n)`.
    let linear = |s: usize| {
        let change: f64 = (0..start.len()).map(|k| fitting.arms[nearest][i][k] * (fitting.points[s][k] - fitting.points[nearest][k]) * half_width[k]).sum();
        fitting.lengths[nearest][i] - change
    };
    let mut fit: Option<(usize, DVector<f64>)> = None;
    for radius in [0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0] {
        for s in 0..member.len() {
            let predicted = match &fit {
                Some((terms, c)) => design.row(s * rows_per).columns(0, *terms).dot(&c.transpose()),
                None => linear(s),
            };
            member[s] = plausible[s] && distance[s] <= radius + 1e-12 && (predicted - y[s * rows_per]).abs() <= BRANCH_JUMP;
        }
        let kept: Vec<usize> = (0..member.len()).filter(|&s| member[s]).collect();
        // A degree the kept samples determine three times over, at most 5 (a guide, not the fit).
        let equations = kept.len() * rows_per;
        let degree = (1..=basis.degree().min(5)).rev().find(|&d| 3 * basis.terms(d) <= equations).unwrap_or(0);
        if degree == 0 {
            continue;
        }
        let terms = basis.terms(degree);
        let rows: Vec<usize> = kept.iter().flat_map(|&s| (s * rows_per)..(s * rows_per + rows_per)).collect();
        let a = design.select_rows(&rows).columns(0, terms).into_owned();
        let b = DVector::from_iterator(rows.len(), rows.iter().map(|&r| y[r]));
        fit = Some((terms, solve_prefix(basis, &a.tr_mul(&a), &a.tr_mul(&b), terms)));
    }
    member
}

/// Solves the leading `terms × terms` block of the normal equations, with a smoothness prior:
/// `λ·(1 + deg_t)⁴` times the block's mean diagonal added to term `t`'s diagonal. Where samples
/// cover the box the prior changes nothing measurable (λ = 1e-8: the highest degrees are damped
/// by about 1e-4 of their data weight); where a path's branch has no samples (beyond a branch
/// switch) it keeps the polynomial from swinging, so the followed branch continues gently.
fn solve_prefix(basis: &ChebyshevBasis, normal: &DMatrix<f64>, rhs: &DVector<f64>, terms: usize) -> DVector<f64> {
    let mut block = normal.view((0, 0), (terms, terms)).into_owned();
    let mean = (0..terms).map(|t| block[(t, t)]).sum::<f64>() / terms as f64;
    for t in 0..terms {
        block[(t, t)] += SMOOTHNESS * mean * ((1 + basis.term_degree(t)) as f64).powi(4);
    }
    let b = rhs.rows(0, terms).into_owned();
    match block.clone().cholesky() {
        Some(cholesky) => cholesky.solve(&b),
        None => block.svd(true, true).solve(&b, 1e-14).unwrap_or_else(|_| DVector::zeros(terms)),
    }
}

/// The weight λ of [`solve_prefix`]'s smoothness prior.
const SMOOTHNESS: f64 = 1e-8;

/// Compares a fit with the exact values at the validation samples.
#[allow(clippy::too_many_arguments)]
fn validate(
    basis: &ChebyshevBasis,
    c: &DVector<f64>,
    validation: &Samples,
    i: usize,
    domain: &[[f64; 2]],
    median: f64,
    threshold: f64,
    options: &FitOptions,
) -> FitReport {
    let dims = basis.dims();
    let terms = c.len();
    let stride = basis.degree() + 1;
    let mut table = vec![0.0; dims * stride];
    let mut row = vec![0.0; basis.terms(basis.degree())];
    let (mut length_sq, mut arm_sq, mut length_max, mut arm_max, mut compared, mut outliers) = (0.0, 0.0, 0.0f64, 0.0f64, 0, 0);
    for s in 0..validation.points.len() {
        let x = &validation.points[s];
        basis.chebyshev_table(x, &mut table);
        basis.values(&table, &mut row);
        let length: f64 = c.iter().zip(&row[..terms]).map(|(a, b)| a * b).sum();
        let exact = validation.lengths[s][i];
        if implausible(exact, &validation.arms[s][i], median, options) || (length - exact).abs() > threshold {
            outliers += 1;
            continue;
        }
        compared += 1;
        length_sq += (length - exact).powi(2);
        length_max = length_max.max((length - exact).abs());
        for (k, range) in domain.iter().enumerate().take(dims) {
            basis.derivatives(x, k, &mut row);
            let slope: f64 = c.iter().zip(&row[..terms]).map(|(a, b)| a * b).sum::<f64>() * 2.0 / (range[1] - range[0]);
            let error = (-slope - validation.arms[s][i][k]).abs();
            arm_sq += error * error;
            arm_max = arm_max.max(error);
        }
    }
    FitReport {
        samples: 0,
        outliers: 0,
        validation_samples: validation.points.len(),
        validation_outliers: outliers,
        length_rms: (length_sq / compared.max(1) as f64).sqrt(),
        length_max,
        moment_arm_rms: (arm_sq / (compared * dims).max(1) as f64).sqrt(),
        moment_arm_max: arm_max,
    }
}

/// A length this far (m) from a smooth fit is one of OpenSim's outlying branches: the largest
/// smooth fitting errors are a fraction of a millimetre, the branches centimetres to metres away.
const BRANCH_JUMP: f64 = 5e-3;
