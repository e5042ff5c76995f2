//! [`PreparedMuscle::tension_and_slopes`] for every muscle of a model at once, eight muscles a
//! block (two 256-bit registers, or one 512-bit register where the processor has AVX-512, as
//! [`sinew_model::lanes::registers`] chooses): each constant in an array of eight (structure of
//! arrays), every piece of
//! the curves computed and the one that applies selected (no branch on the data, whose pattern
//! changes from tick to tick). The selected piece is the same operations as in the single
//! evaluation, so each muscle's results equal its bit for bit (`tests/prepared.rs`).

use crate::PreparedMuscle;

/// Muscles evaluated together.
const LANES: usize = 8;

type Lanes = [f64; LANES];

/// `[f(0), …, f(LANES − 1)]`.
macro_rules! lanes {
    (|$l:ident| $e:expr) => {
        std::array::from_fn::<f64, LANES, _>(|$l| $e)
    };
}

/// Eight muscles' constants (those of [`PreparedMuscle`]), one array of eight per constant.
#[derive(Clone, Debug, Default)]
struct Block {
    peak_force: Lanes,
    range_start: Lanes,
    length_start: Lanes,
    per_optimal: Lanes,
    per_gain_speed: Lanes,
    per_speed_scale: Lanes,
    lmin: Lanes,
    lmax: Lanes,
    low_knot: Lanes,
    high_knot: Lanes,
    per_width: [Lanes; 4],
    fpmax: Lanes,
    fvmax: Lanes,
    lengthening: Lanes,
    per_lengthening: Lanes,
}

/// The constants of many [`PreparedMuscle`]s in blocks of eight (the last padded with copies of
/// its first muscle, whose results are dropped).
#[derive(Clone, Debug, Default)]
pub struct PreparedMuscles {
    muscles: usize,
    blocks: Vec<Block>,
}

impl PreparedMuscles {
    /// The muscles `muscles`, in order.
    pub fn new(muscles: &[PreparedMuscle]) -> PreparedMuscles {
        let blocks = muscles
            .chunks(LANES)
            .map(|chunk| {
                let m = |l: usize| chunk.get(l).unwrap_or(&chunk[0]);
                Block {
                    peak_force: lanes!(|l| m(l).peak_force),
                    range_start: lanes!(|l| m(l).range_start),
                    length_start: lanes!(|l| m(l).length_start),
                    per_optimal: lanes!(|l| m(l).per_optimal),
                    per_gain_speed: lanes!(|l| m(l).per_gain_speed),
                    per_speed_scale: lanes!(|l| m(l).per_speed_scale),
                    lmin: lanes!(|l| m(l).lmin),
                    lmax: lanes!(|l| m(l).lmax),
                    low_knot: lanes!(|l| m(l).low_knot),
                    high_knot: lanes!(|l| m(l).high_knot),
                    per_width: std::array::from_fn(|k| lanes!(|l| m(l).per_width[k])),
                    fpmax: lanes!(|l| m(l).fpmax),
                    fvmax: lanes!(|l| m(l).fvmax),
                    lengthening: lanes!(|l| m(l).lengthening),
                    per_lengthening: lanes!(|l| m(l).per_lengthening),
                }
            })
            .collect();
        PreparedMuscles { muscles: muscles.len(), blocks }
    }

    /// Number of muscles.
    pub fn len(&self) -> usize {
        self.muscles
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.muscles == 0
    }

    /// Every muscle's `(T` in N, `∂T/∂l` in N/m, `∂T/∂l̇` in N s/m`)` at its `lengths` (m),
    /// `velocities` (m/s) and `activations` into `out`, one per muscle:
    /// [`PreparedMuscle::tension_and_slopes`] of each.
    pub fn tensions_and_slopes(&self, lengths: &[f64], velocities: &[f64], activations: &[f64], out: &mut [(f64, f64, f64)]) {
        let n = self.muscles;
        assert!(
            lengths.len() >= n && velocities.len() >= n && activations.len() >= n && out.len() >= n,
            "one length, velocity, activation and output per muscle ({n})"
        );
        sinew_model::lanes::in_registers(
            #[inline(always)]
            || self.tensions_portably(lengths, velocities, activations, out),
        )
    }

    #[inline(always)]
    fn tensions_portably(&self, lengths: &[f64], velocities: &[f64], activations: &[f64], out: &mut [(f64, f64, f64)]) {
        let n = self.muscles;
        for (c, block) in self.blocks.iter().enumerate() {
            let first = c * LANES;
            let at = |values: &[f64], l: usize| if first + l < n { values[first + l] } else { 0.0 };
            let (tension, by_length, by_speed) = block.tensions(lanes!(|l| at(lengths, l)), lanes!(|l| at(velocities, l)), lanes!(|l| at(activations, l)));
            for l in 0..LANES.min(n - first) {
                out[first + l] = (tension[l], by_length[l], by_speed[l]);
            }
        }
    }
}

/// `if condition { a } else { b }` for values already computed (a select, not a branch).
#[inline(always)]
fn select(condition: bool, a: f64, b: f64) -> f64 {
    if condition {
        a
    } else {
        b
    }
}

impl Block {
    /// [`PreparedMuscle::tension_and_slopes`] of the eight, every piece computed and selected.
    #[inline(always)]
    fn tensions(&self, length: Lanes, velocity: Lanes, activation: Lanes) -> (Lanes, Lanes, Lanes) {
        let l = lanes!(|i| self.range_start[i] + (length[i] - self.length_start[i]) * self.per_optimal[i]);
        let (fl, fl_slope) = self.active(&l);
        let (fp, fp_slope) = self.passive(&l);
        let gain_speed = lanes!(|i| velocity[i] * self.per_gain_speed[i]);
        let v = lanes!(|i| velocity[i] * self.per_speed_scale[i]);
        let gain_fv = self.velocity(&gain_speed);
        let fv = self.velocity(&v);
        let fv_slope = self.velocity_slope(&v);
        let force = &self.peak_force;
        let tension = lanes!(|i| force[i] * fl[i] * gain_fv[i] * activation[i] + force[i] * fp[i]);
        let by_length = lanes!(|i| force[i] * (fl_slope[i] * fv[i] * activation[i] + fp_slope[i]) * self.per_optimal[i]);
        let by_speed = lanes!(|i| force[i] * fl[i] * fv_slope[i] * activation[i] * self.per_speed_scale[i]);
        (tension, by_length, by_speed)
    }

    /// The active force-length multiplier and its slope (`PreparedMuscle::active`).
    #[inline(always)]
    fn active(&self, l: &Lanes) -> (Lanes, Lanes) {
        let w = &self.per_width;
        let x0 = lanes!(|i| (l[i] - self.lmin[i]) * w[0][i]);
        let x1 = lanes!(|i| (1.0 - l[i]) * w[1][i]);
        let x2 = lanes!(|i| (l[i] - 1.0) * w[2][i]);
        let x3 = lanes!(|i| (self.lmax[i] - l[i]) * w[3][i]);
        let pick = |i: usize, a: f64, b: f64, c: f64, d: f64| {
            let inside = self.lmin[i] <= l[i] && l[i] <= self.lmax[i];
            let piece = select(l[i] <= self.low_knot[i], a, select(l[i] <= 1.0, b, select(l[i] <= self.high_knot[i], c, d)));
            select(inside, piece, 0.0)
        };
        let value = lanes!(|i| pick(i, 0.5 * x0[i] * x0[i], 1.0 - 0.5 * x1[i] * x1[i], 1.0 - 0.5 * x2[i] * x2[i], 0.5 * x3[i] * x3[i]));
        let slope = lanes!(|i| pick(i, x0[i] * w[0][i], x1[i] * w[1][i], -x2[i] * w[2][i], -x3[i] * w[3][i]));
        (value, slope)
    }

    /// The passive multiplier and its slope (`PreparedMuscle::passive`).
    #[inline(always)]
    fn passive(&self, l: &Lanes) -> (Lanes, Lanes) {
        let w = &self.per_width[2];
        let x = lanes!(|i| (l[i] - 1.0) * w[i]);
        let y = lanes!(|i| (l[i] - self.high_knot[i]) * w[i]);
        let pick = |i: usize, rising: f64, linear: f64| select(l[i] <= 1.0, 0.0, select(l[i] <= self.high_knot[i], rising, linear));
        let value = lanes!(|i| pick(i, self.fpmax[i] * 0.5 * x[i] * x[i], self.fpmax[i] * (0.5 + y[i])));
        let slope = lanes!(|i| pick(i, self.fpmax[i] * x[i] * w[i], self.fpmax[i] * w[i]));
        (value, slope)
    }

    /// The force-velocity multiplier (`PreparedMuscle::velocity`).
    #[inline(always)]
    fn velocity(&self, v: &Lanes) -> Lanes {
        lanes!(|i| {
            let y = self.lengthening[i];
            let shortening = (v[i] + 1.0) * (v[i] + 1.0);
            let lengthening = self.fvmax[i] - (y - v[i]) * (y - v[i]) * self.per_lengthening[i];
            select(v[i] <= -1.0, 0.0, select(v[i] <= 0.0, shortening, select(v[i] <= y, lengthening, self.fvmax[i])))
        })
    }

    /// Its slope (`PreparedMuscle::velocity_slope`).
    #[inline(always)]
    fn velocity_slope(&self, v: &Lanes) -> Lanes {
        lanes!(|i| {
            let y = self.lengthening[i];
            select(v[i] <= -1.0, 0.0, select(v[i] <= 0.0, 2.0 * (v[i] + 1.0), select(v[i] <= y, 2.0 * (y - v[i]) * self.per_lengthening[i], 0.0)))
        })
    }
}
