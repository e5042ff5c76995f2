//! The seeded search that starts a cold (or lost) marker-IK frame: a beam search down the
//! chain, stage by stage.
//!
//! Each free coordinate first moves one body of the chain (MoBL-ARMS: `shoulder_elv` the
//! clavicle, `elv_angle` the first humeral phantom, `shoulder_rot` the humerus, `elbow_flexion`
//! the ulna, `pro_sup` the radius, the wrist's two the proximal row). A stage is a run of those
//! coordinates and the bodies they reach first, closed once its bodies carry enough measured
//! markers to place them: 3 for the first stage (the chain's root has a whole frame to find),
//! 1 for a later one (it hangs on a parent already placed). The markers of a stage's bodies
//! move with its coordinates and those before it only, so the weighted cost summed stage by
//! stage is exact at every stage and only grows.
//!
//! The first stage draws [`SearchSettings::first`] poses of its coordinates (stratified over
//! the bounds, from a fixed seed), the rest at their defaults; each later stage draws
//! [`SearchSettings::per_coordinate`] values per coordinate for each of the
//! [`SearchSettings::beam`] best poses the stage before kept, recomputing only its own bodies
//! (the earlier bodies' poses are reused). A draw is dropped as soon as its partial cost passes
//! the worst pose kept so far. The best [`SearchSettings::refined`] whole poses (with the
//! model's default pose and the last solution, scored the same way) are the starts that
//! Levenberg-Marquardt refines: each for [`SearchSettings::race`]`.0` iterations, the best
//! [`SearchSettings::race`]`.1` of them then on to convergence.
//!
//! Beside the beam, [`SearchSettings::whole`] poses are drawn over every coordinate at once
//! and scored whole (the search this one replaced, smaller): its best few are refined too,
//! for the frames where the stages' partial costs mislead (the arm overhead, where
//! `elv_angle` and `shoulder_rot` trade places at the shoulder's other gimbal).
//!
//! With fewer than 3 markers on the bodies that any stage could close on, the whole chain is
//! one stage: a plain stratified search over every coordinate.

use crate::fit::{PointTarget, Targets};
use nalgebra::{Isometry3, Point3};
use sinew_model::Skeleton;

/// How the cold-start search of [`crate::MarkerIk`] is run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchSettings {
    /// Poses drawn for the first stage (the coordinates of the first bodies with 3 markers).
    pub first: usize,
    /// Values drawn per coordinate of a later stage, for each pose kept from the stage before.
    pub per_coordinate: usize,
    /// Poses kept from one stage for the next.
    pub beam: usize,
    /// Best poses of the beam search refined by Levenberg-Marquardt (fewer when fewer lie
    /// 0.4 rad apart in some coordinate).
    pub refined: usize,
    /// Poses drawn over every coordinate at once (stratified, scored whole), and how many of
    /// their best are refined too.
    pub whole: (usize, usize),
    /// Levenberg-Marquardt iterations every start gets, and how many of the best after them
    /// go on to convergence ([`crate::MarkerIk::max_iterations`]).
    pub race: (usize, usize),
}

impl Default for SearchSettings {
    /// 300 first-stage draws, 12 per later coordinate, a beam of 10, 6 refined, 200 whole
    /// draws of which the best 4 are refined, 6 iterations each and the best 3 on. Chosen on
    /// 2 × 1,200 random cold frames of MoBL-ARMS's 10 markers (poses uniform over the ranges,
    /// 2, 10 and 20 mm noise, two seeds) against the 2,000-draw whole-chain search this
    /// replaced (every start refined to convergence): the fit worse at 1 and 3 frames, better
    /// at 7 and 9 (each misses valleys the other finds; the beam alone, up to 12 refined, worse
    /// at 7 and 7; 400 and 300 draws, worse at 2 and 5), in half the time.
    fn default() -> Self {
        SearchSettings { first: 300, per_coordinate: 12, beam: 10, refined: 6, whole: (200, 4), race: (6, 3) }
    }
}

/// Where each free coordinate enters the chain, found once per skeleton.
pub(crate) struct Chain {
    /// Position in [`Skeleton::body_order`] of each body.
    position: Vec<usize>,
    /// Per free coordinate, the position of the first body it moves (the chain's length when
    /// it moves none).
    first_moved: Vec<usize>,
}

/// A run of the chain: the free coordinates it draws and the bodies `from..to` (positions in
/// [`Skeleton::body_order`]) whose markers score them.
struct Stage {
    coordinates: Vec<usize>,
    from: usize,
    to: usize,
    markers: usize,
}

/// A pose in the running: its cost so far, free coordinates and body poses.
struct Candidate {
    cost: f64,
    free: Vec<f64>,
    poses: Vec<Isometry3<f64>>,
}

impl Chain {
    /// The chain of `skeleton`, probed at the free coordinates `default` (each coordinate
    /// moved by ±0.3 in turn; the first body whose pose changes is where it enters).
    pub(crate) fn new(skeleton: &Skeleton, default: &[f64]) -> Chain {
        let order: Vec<usize> = skeleton.body_order().collect();
        let mut position = vec![usize::MAX; skeleton.body_names().len()];
        for (k, &b) in order.iter().enumerate() {
            position[b] = k;
        }
        let base = skeleton.body_poses(&skeleton.complete(default));
        let first_moved = (0..default.len())
            .map(|j| {
                [0.3, -0.3]
                    .iter()
                    .filter_map(|delta| {
                        let mut moved = default.to_vec();
                        moved[j] += delta;
                        let poses = skeleton.body_poses(&skeleton.complete(&moved));
                        order.iter().position(|&b| (poses[b].to_homogeneous() - base[b].to_homogeneous()).abs().max() > 1e-12)
                    })
                    .min()
                    .unwrap_or(order.len())
            })
            .collect();
        Chain { position, first_moved }
    }

    /// The stages for the measured `targets` (see the module documentation).
    fn stages(&self, targets: &Targets) -> Vec<Stage> {
        let length = self.position.iter().filter(|&&p| p != usize::MAX).count();
        let mut on = vec![0usize; length];
        for t in &targets.points {
            if let Some(b) = t.body {
                on[self.position[b]] += 1;
            }
        }
        let mut entries: Vec<usize> = self.first_moved.iter().copied().filter(|&k| k < length).collect();
        entries.sort_unstable();
        entries.dedup();
        let mut stages: Vec<Stage> = Vec::new();
        let mut open: Option<Stage> = None;
        for (g, &k) in entries.iter().enumerate() {
            let next = entries.get(g + 1).copied().unwrap_or(length);
            let from = if stages.is_empty() && open.is_none() { 0 } else { k };
            let stage = open.get_or_insert(Stage { coordinates: Vec::new(), from, to: k, markers: 0 });
            stage.coordinates.extend((0..self.first_moved.len()).filter(|&j| self.first_moved[j] == k));
            stage.to = next;
            stage.markers += on[k..next].iter().sum::<usize>();
            if stage.markers >= if stages.is_empty() { 3 } else { 1 } {
                stages.extend(open.take());
            }
        }
        match (open, stages.last_mut()) {
            // Trailing coordinates whose bodies carry no marker: nothing to score them by.
            (Some(rest), Some(_)) if rest.markers == 0 => {}
            // Too few markers for the first stage to close: the whole chain is one stage.
            (Some(rest), None) => stages.push(Stage { from: 0, ..rest }),
            (Some(rest), Some(_)) => stages.push(rest),
            (None, _) => {}
        }
        stages
    }
}

/// The search's state for one frame: the targets by body and scratch buffers.
struct Scorer<'a> {
    skeleton: &'a Skeleton,
    chain: &'a Chain,
    on_body: Vec<Vec<&'a PointTarget>>,
    /// The cost of the targets on ground (the same for every pose).
    fixed: f64,
    q: Vec<f64>,
    poses: Vec<Isometry3<f64>>,
}

impl Scorer<'_> {
    /// `parent`'s cost plus that of the bodies `stage.from..stage.to` at `free` (which differs
    /// from the parent's only in the stage's coordinates), or `None` once it reaches `threshold`.
    fn score(&mut self, parent: &Candidate, free: &[f64], from: usize, to: usize, threshold: f64) -> Option<f64> {
        self.skeleton.complete_into(free, &mut self.q);
        self.poses.copy_from_slice(&parent.poses);
        let (on_body, position) = (&self.on_body, &self.chain.position);
        let mut cost = parent.cost;
        let mut reached = from >= to;
        self.skeleton.body_poses_from_while(from, &self.q, &mut self.poses, |b, poses| {
            for t in &on_body[b] {
                cost += ((poses[b] * Point3::from(t.location)).coords - t.measured).scale(t.weight).norm_squared();
            }
            reached = position[b] + 1 >= to;
            cost < threshold && !reached
        });
        (reached && cost < threshold).then_some(cost)
    }
}

/// Inserts `(cost, free, poses)` into `best` (sorted by cost) if it is among the `width` best.
fn keep_best(best: &mut Vec<Candidate>, width: usize, candidate: Candidate) {
    let at = best.partition_point(|c| c.cost <= candidate.cost);
    if at < width {
        best.insert(at, candidate);
        best.truncate(width);
    }
}

/// How much larger than the poses it keeps a stage's pool of best draws is, for
/// [`diverse`] to choose from.
const POOL: usize = 4;

/// The least difference (rad, in some coordinate) between two poses a stage keeps: many
/// draws in one valley are one start (0.4 rad: the valleys of the arm's ambiguities, a
/// forearm turned half round or a shoulder near its gimbal, lie farther apart).
const SEPARATION: f64 = 0.4;

/// From `sorted` (by cost), the best, then each next best at least [`SEPARATION`] from every
/// one taken in some coordinate, up to `count`: poses in different valleys, not many in one.
fn diverse(sorted: Vec<Candidate>, count: usize) -> Vec<Candidate> {
    let mut chosen: Vec<Candidate> = Vec::with_capacity(count);
    for candidate in sorted {
        if chosen.len() == count {
            break;
        }
        if chosen.iter().all(|c| c.free.iter().zip(&candidate.free).any(|(a, b)| (a - b).abs() > SEPARATION)) {
            chosen.push(candidate);
        }
    }
    chosen
}

/// A fixed-seed uniform generator on [0, 1).
struct Seeded(u64);

impl Seeded {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `n` draws stratified in each of `spans` (Latin hypercube): draw `i`'s value of coordinate
    /// `c` lies in stratum `perm_c(i)` of its span.
    fn stratified(&mut self, n: usize, spans: &[[f64; 2]]) -> Vec<Vec<f64>> {
        let mut draws = vec![vec![0.0; spans.len()]; n];
        for (c, [lo, hi]) in spans.iter().enumerate() {
            let mut strata: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                strata.swap(i, (self.uniform() * (i + 1) as f64) as usize);
            }
            for (draw, stratum) in draws.iter_mut().zip(strata) {
                draw[c] = lo + (hi - lo) * (stratum as f64 + self.uniform()) / n as f64;
            }
        }
        draws
    }
}

/// The starts for a cold or lost frame (see the module documentation): `bounds` per free
/// coordinate (±π where unbounded), `default` the model's pose, `extra` other poses to score
/// (the last solution).
pub(crate) fn starts(
    skeleton: &Skeleton,
    chain: &Chain,
    settings: &SearchSettings,
    bounds: &[[f64; 2]],
    default: &[f64],
    extra: &[Vec<f64>],
    targets: &Targets,
) -> Vec<Vec<f64>> {
    let bodies = skeleton.body_names().len();
    let mut scorer =
        Scorer { skeleton, chain, on_body: vec![Vec::new(); bodies], fixed: 0.0, q: skeleton.complete(default), poses: vec![Isometry3::identity(); bodies] };
    for t in &targets.points {
        match t.body {
            Some(b) => scorer.on_body[b].push(t),
            None => scorer.fixed += ((t.location - t.measured) * t.weight).norm_squared(),
        }
    }
    let span = |b: [f64; 2]| [b[0].max(-std::f64::consts::PI), b[1].min(std::f64::consts::PI)];
    let root = Candidate { cost: scorer.fixed, free: default.to_vec(), poses: skeleton.body_poses(&scorer.q) };
    let (width, refined) = (settings.beam.max(1), settings.refined.max(1));
    let mut seeded = Seeded(0x5eed_1c0d);
    let mut beam = vec![root];
    let stages = chain.stages(targets);
    for (s, stage) in stages.iter().enumerate() {
        let draws = if s == 0 { settings.first } else { settings.per_coordinate * stage.coordinates.len() };
        let spans: Vec<[f64; 2]> = stage.coordinates.iter().map(|&j| span(bounds[j])).collect();
        let pool = POOL * width;
        let mut next: Vec<Candidate> = Vec::with_capacity(pool + 1);
        for parent in &beam {
            for values in seeded.stratified(draws, &spans) {
                let threshold = if next.len() < pool { f64::INFINITY } else { next[pool - 1].cost };
                let mut free = parent.free.clone();
                for (&j, v) in stage.coordinates.iter().zip(values) {
                    free[j] = v;
                }
                if let Some(cost) = scorer.score(parent, &free, stage.from, stage.to, threshold) {
                    keep_best(&mut next, pool, Candidate { cost, free, poses: scorer.poses.clone() });
                }
            }
        }
        beam = diverse(next, width);
    }
    // The default pose and the last solution compete for the same places, scored whole.
    let length = skeleton.body_order().count();
    for pose in std::iter::once(default).chain(extra.iter().map(Vec::as_slice)) {
        let start = Candidate { cost: scorer.fixed, free: pose.to_vec(), poses: vec![Isometry3::identity(); bodies] };
        if let Some(cost) = scorer.score(&start, pose, 0, length, f64::INFINITY) {
            keep_best(&mut beam, usize::MAX, Candidate { cost, ..start });
        }
    }
    let mut starts: Vec<Vec<f64>> = diverse(beam, refined).into_iter().map(|c| c.free).collect();
    // Poses drawn over the whole chain at once: a second opinion where the stages' partial
    // costs mislead (the arm overhead, at the shoulder's other gimbal).
    let (whole, top) = settings.whole;
    let all_spans: Vec<[f64; 2]> = bounds.iter().map(|&b| span(b)).collect();
    let mut best: Vec<Candidate> = Vec::new();
    let start = Candidate { cost: scorer.fixed, free: default.to_vec(), poses: vec![Isometry3::identity(); bodies] };
    for free in seeded.stratified(if top > 0 { whole } else { 0 }, &all_spans) {
        let threshold = if best.len() < top { f64::INFINITY } else { best[top - 1].cost };
        if let Some(cost) = scorer.score(&start, &free, 0, length, threshold) {
            keep_best(&mut best, top, Candidate { cost, free, poses: Vec::new() });
        }
    }
    starts.extend(best.into_iter().map(|c| c.free));
    starts
}
