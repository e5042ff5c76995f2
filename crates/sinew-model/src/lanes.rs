//! Arithmetic on lanes: `L` values of one quantity side by side, one per person, so that one
//! loop over the lanes does the same operation for `L` people (and LLVM turns it into vector
//! instructions).
//!
//! The 3-vector, quaternion and 3×3 operations here are nalgebra's formulas with the same
//! operations in the same order (products, then sums left to right), so each lane gives the
//! same bits as the nalgebra operation on that lane's scalars (up to the sign of a zero).

use nalgebra::{Isometry3, Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};
use std::sync::atomic::{AtomicU8, Ordering};

/// The vector registers the lane passes (and the other people-in-lanes loops) are compiled
/// for, narrowest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Registers {
    /// The portable version (on x86-64, SSE2's 128-bit registers).
    Portable,
    /// 256-bit registers: AVX2 with fused multiply-adds (FMA).
    Avx2,
    /// 512-bit registers: AVX-512 (F, VL, DQ) on top of AVX2 and FMA.
    Avx512,
}

/// Which version runs: 0 while undecided, else `1 +` the [`Registers`] as a number.
static CHOSEN: AtomicU8 = AtomicU8::new(UNDECIDED);
const UNDECIDED: u8 = 0;

impl Registers {
    fn code(self) -> u8 {
        1 + self as u8
    }

    fn from_code(code: u8) -> Registers {
        match code {
            1 => Registers::Portable,
            2 => Registers::Avx2,
            _ => Registers::Avx512,
        }
    }
}

/// The registers the loops in lanes run on: by default the widest the processor has (detected
/// once), for every thread. The operations are the same IEEE ones in the same order in every
/// version (Rust never fuses a multiply and an add on its own; where a loop fuses them on
/// purpose, every version with FMA does so alike), so each lane's results are the same bits
/// whatever the width; only the portable version of a fused loop rounds differently.
pub fn registers() -> Registers {
    match CHOSEN.load(Ordering::Relaxed) {
        UNDECIDED => {
            let widest = widest_registers();
            CHOSEN.store(widest.code(), Ordering::Relaxed);
            widest
        }
        chosen => Registers::from_code(chosen),
    }
}

/// Chooses the registers the loops in lanes run on, for every thread, at most the widest the
/// processor has: for tests and benchmarks that compare the versions. Returns the choice made.
pub fn use_registers(wanted: Registers) -> Registers {
    let chosen = wanted.min(widest_registers());
    CHOSEN.store(chosen.code(), Ordering::Relaxed);
    chosen
}

/// Runs `work` compiled for the registers [`registers`] chooses: `work` is inlined into a
/// function compiled for them (with what it calls that is `#[inline(always)]`), so its loops
/// over lanes take the chosen width. For the loops in lanes that need no version of their own.
#[inline(always)]
pub fn in_registers<T>(work: impl FnOnce() -> T) -> T {
    match registers() {
        // SAFETY: `registers` chooses only what the processor has.
        #[cfg(target_arch = "x86_64")]
        Registers::Avx512 => unsafe { in_avx512(work) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        Registers::Avx2 => unsafe { in_avx2(work) },
        _ => work(),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn in_avx2<T>(work: impl FnOnce() -> T) -> T {
    work()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq")]
unsafe fn in_avx512<T>(work: impl FnOnce() -> T) -> T {
    work()
}

/// The widest registers this processor has.
pub fn widest_registers() -> Registers {
    #[cfg(target_arch = "x86_64")]
    {
        let avx2 = is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma");
        let avx512 = is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl") && is_x86_feature_detected!("avx512dq");
        match (avx2, avx512) {
            (true, true) => Registers::Avx512,
            (true, false) => Registers::Avx2,
            _ => Registers::Portable,
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        Registers::Portable
    }
}

/// How the lane passes take the sines and cosines of joint angles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Sines {
    /// Lane by lane with `f64::sin_cos`, as the single-person pass: the same bits as it.
    #[default]
    Libm,
    /// On all lanes at once with [`Lanes::sin_cos_polynomial`]: faster, within 2.55 ulp of
    /// `f64::sin_cos`, so the results differ from the single-person pass's by rounding.
    Polynomial,
}

/// `L` values of one quantity, lane `l` belonging to person `l`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct Lanes<const L: usize>(pub [f64; L]);

impl<const L: usize> Default for Lanes<L> {
    fn default() -> Self {
        Lanes([0.0; L])
    }
}

impl<const L: usize> From<[f64; L]> for Lanes<L> {
    fn from(values: [f64; L]) -> Self {
        Lanes(values)
    }
}

impl<const L: usize> Lanes<L> {
    /// Every lane zero.
    pub const ZERO: Lanes<L> = Lanes([0.0; L]);

    /// Every lane `value`.
    #[inline(always)]
    pub fn splat(value: f64) -> Self {
        Lanes([value; L])
    }

    /// Lane `l` is `f(l)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Lanes(std::array::from_fn(f))
    }

    /// `f` applied to each lane.
    #[inline(always)]
    pub fn map(self, mut f: impl FnMut(f64) -> f64) -> Self {
        let mut out = self;
        for value in &mut out.0 {
            *value = f(*value);
        }
        out
    }

    /// The square root of each lane (IEEE, as `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        let mut out = self;
        for value in &mut out.0 {
            *value = value.sqrt();
        }
        out
    }

    /// `(sin, cos)` of each lane, lane by lane with `f64::sin_cos` (the same bits as it).
    #[inline(always)]
    pub fn sin_cos(self) -> (Self, Self) {
        let (mut sin, mut cos) = (Self::ZERO, Self::ZERO);
        for l in 0..L {
            (sin.0[l], cos.0[l]) = self.0[l].sin_cos();
        }
        (sin, cos)
    }

    /// `(sin, cos)` of each lane on all lanes at once, within 2.55 units in the last place of
    /// `f64::sin_cos` (2 measured, `tests/sines.rs`). `x = n·π/2 + r` with `n` rounded to
    /// nearest and `r` by Cody and Waite's reduction with `π/2` in four parts (the first three
    /// of 27 significant bits, so `n·C₁`, `n·C₂`, `n·C₃` are exact for `|n| < 2²⁶`, each
    /// subtraction is exact or rounds relative to `r`, and `r` is good to an ulp of itself
    /// even next to a multiple of `π/2`), then Cephes' minimax polynomials for `sin r` and `cos r` on
    /// `[−π/4, π/4]` (relative error ≤ 2.2e-16) and the quadrant's swap and signs. Lanes with
    /// `|x| > 10⁶` or not finite fall back to `f64::sin_cos`.
    #[inline(always)]
    pub fn sin_cos_polynomial(self) -> (Self, Self) {
        const SHIFTER: f64 = 6755399441055744.0; // 1.5·2⁵²: adding it rounds to an integer.
                                                 // π/2 = C1 + C2 + C3 + C4 to 2e-43; C1, C2, C3 of 27 significant bits.
        const C1: f64 = f64::from_bits(0x3FF9_21FB_5400_0000);
        const C2: f64 = f64::from_bits(0x3E11_0B46_1000_0000);
        const C3: f64 = f64::from_bits(0x3C5A_6263_3000_0000);
        const C4: f64 = f64::from_bits(0x3A94_5C06_E0E6_8948);
        const SIN: [f64; 6] =
            [1.5896230157654656e-10, -2.5050747762857807e-08, 2.7557313621385722e-06, -0.0001984126982958954, 0.008333333333322118, -0.1666666666666663];
        const COS: [f64; 6] =
            [-1.1358536521387682e-11, 2.087570084197473e-09, -2.755731417929674e-07, 2.4801587288851704e-05, -0.0013888888888873056, 0.041666666666666595];
        let (mut sin, mut cos) = (Self::ZERO, Self::ZERO);
        for l in 0..L {
            let x = self.0[l];
            let shifted = x * std::f64::consts::FRAC_2_PI + SHIFTER;
            // The low bits of `shifted` hold n (mod 4), two's complement for negative n.
            let quadrant = shifted.to_bits();
            let n = shifted - SHIFTER;
            let r = (((x - n * C1) - n * C2) - n * C3) - n * C4;
            let z = r * r;
            let (mut p, mut q) = (SIN[0], COS[0]);
            for k in 1..6 {
                p = p * z + SIN[k];
                q = q * z + COS[k];
            }
            let sin_r = r + r * (z * p);
            let cos_r = 1.0 - 0.5 * z + z * z * q;
            let (s, c) = if quadrant & 1 == 0 { (sin_r, cos_r) } else { (cos_r, -sin_r) };
            (sin.0[l], cos.0[l]) = if quadrant & 2 == 0 { (s, c) } else { (-s, -c) };
        }
        for l in 0..L {
            if self.0[l].is_nan() || self.0[l].abs() > 1e6 {
                (sin.0[l], cos.0[l]) = self.0[l].sin_cos();
            }
        }
        (sin, cos)
    }
}

macro_rules! lane_operator {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> $trait for Lanes<L> {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $method(self, rhs: Lanes<L>) -> Lanes<L> {
                let mut out = self;
                for l in 0..L {
                    out.0[l] = self.0[l] $op rhs.0[l];
                }
                out
            }
        }

        impl<const L: usize> $trait<f64> for Lanes<L> {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $method(self, rhs: f64) -> Lanes<L> {
                let mut out = self;
                for l in 0..L {
                    out.0[l] = self.0[l] $op rhs;
                }
                out
            }
        }

        impl<const L: usize> $trait<Lanes<L>> for f64 {
            type Output = Lanes<L>;
            #[inline(always)]
            fn $method(self, rhs: Lanes<L>) -> Lanes<L> {
                let mut out = rhs;
                for l in 0..L {
                    out.0[l] = self $op rhs.0[l];
                }
                out
            }
        }
    };
}

macro_rules! lane_assign_operator {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const L: usize> $trait for Lanes<L> {
            #[inline(always)]
            fn $method(&mut self, rhs: Lanes<L>) {
                for l in 0..L {
                    self.0[l] = self.0[l] $op rhs.0[l];
                }
            }
        }
    };
}

lane_operator!(Add, add, +);
lane_operator!(Sub, sub, -);
lane_operator!(Mul, mul, *);
lane_operator!(Div, div, /);
lane_assign_operator!(AddAssign, add_assign, +);
lane_assign_operator!(SubAssign, sub_assign, -);
lane_assign_operator!(MulAssign, mul_assign, *);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Lanes<L>;
    #[inline(always)]
    fn neg(self) -> Lanes<L> {
        let mut out = self;
        for value in &mut out.0 {
            *value = -*value;
        }
        out
    }
}

/// A 3-vector on lanes: `x`, `y`, `z` each holding `L` people's component.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vector3Lanes<const L: usize> {
    /// First component.
    pub x: Lanes<L>,
    /// Second component.
    pub y: Lanes<L>,
    /// Third component.
    pub z: Lanes<L>,
}

impl<const L: usize> Vector3Lanes<L> {
    /// Every lane zero.
    pub const ZERO: Vector3Lanes<L> = Vector3Lanes { x: Lanes::ZERO, y: Lanes::ZERO, z: Lanes::ZERO };

    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: &Vector3<f64>) -> Self {
        Vector3Lanes { x: Lanes::splat(v.x), y: Lanes::splat(v.y), z: Lanes::splat(v.z) }
    }

    /// Lane `l` as a vector.
    pub fn lane(&self, l: usize) -> Vector3<f64> {
        Vector3::new(self.x.0[l], self.y.0[l], self.z.0[l])
    }

    /// Sets lane `l` to `v`.
    pub fn set_lane(&mut self, l: usize, v: &Vector3<f64>) {
        (self.x.0[l], self.y.0[l], self.z.0[l]) = (v.x, v.y, v.z);
    }

    /// `self × rhs`, as nalgebra's `cross`.
    #[inline(always)]
    pub fn cross(&self, rhs: &Vector3Lanes<L>) -> Vector3Lanes<L> {
        let (a, b) = (self, rhs);
        Vector3Lanes { x: a.y * b.z - a.z * b.y, y: a.z * b.x - a.x * b.z, z: a.x * b.y - a.y * b.x }
    }

    /// `self · rhs`, as nalgebra's `dot`: `(x x' + y y') + z z'`.
    #[inline(always)]
    pub fn dot(&self, rhs: &Vector3Lanes<L>) -> Lanes<L> {
        self.x * rhs.x + self.y * rhs.y + self.z * rhs.z
    }

    /// `constant · self` for a vector the same in every lane: `(c_x x + c_y y) + c_z z`.
    #[inline(always)]
    pub fn dot_constant(&self, constant: &Vector3<f64>) -> Lanes<L> {
        constant.x * self.x + constant.y * self.y + constant.z * self.z
    }

    /// Each component times `s`, lane by lane.
    #[inline(always)]
    pub fn scale(&self, s: Lanes<L>) -> Vector3Lanes<L> {
        Vector3Lanes { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// The constant vector `v` times `s`, lane by lane (nalgebra's `v * s`).
    #[inline(always)]
    pub fn constant_scaled(v: &Vector3<f64>, s: Lanes<L>) -> Vector3Lanes<L> {
        Vector3Lanes { x: v.x * s, y: v.y * s, z: v.z * s }
    }
}

impl<const L: usize> Add for Vector3Lanes<L> {
    type Output = Vector3Lanes<L>;
    #[inline(always)]
    fn add(self, rhs: Self) -> Self {
        Vector3Lanes { x: self.x + rhs.x, y: self.y + rhs.y, z: self.z + rhs.z }
    }
}

impl<const L: usize> Sub for Vector3Lanes<L> {
    type Output = Vector3Lanes<L>;
    #[inline(always)]
    fn sub(self, rhs: Self) -> Self {
        Vector3Lanes { x: self.x - rhs.x, y: self.y - rhs.y, z: self.z - rhs.z }
    }
}

impl<const L: usize> AddAssign for Vector3Lanes<L> {
    #[inline(always)]
    fn add_assign(&mut self, rhs: Self) {
        self.x += rhs.x;
        self.y += rhs.y;
        self.z += rhs.z;
    }
}

impl<const L: usize> SubAssign for Vector3Lanes<L> {
    #[inline(always)]
    fn sub_assign(&mut self, rhs: Self) {
        self.x -= rhs.x;
        self.y -= rhs.y;
        self.z -= rhs.z;
    }
}

impl<const L: usize> Mul<f64> for Vector3Lanes<L> {
    type Output = Vector3Lanes<L>;
    #[inline(always)]
    fn mul(self, rhs: f64) -> Self {
        Vector3Lanes { x: self.x * rhs, y: self.y * rhs, z: self.z * rhs }
    }
}

impl<const L: usize> MulAssign<Lanes<L>> for Vector3Lanes<L> {
    #[inline(always)]
    fn mul_assign(&mut self, rhs: Lanes<L>) {
        self.x *= rhs;
        self.y *= rhs;
        self.z *= rhs;
    }
}

/// A unit quaternion on lanes, stored as nalgebra stores one: vector part `(i, j, k)` and
/// scalar `w`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuaternionLanes<const L: usize> {
    /// First imaginary component.
    pub i: Lanes<L>,
    /// Second imaginary component.
    pub j: Lanes<L>,
    /// Third imaginary component.
    pub k: Lanes<L>,
    /// Real part.
    pub w: Lanes<L>,
}

impl<const L: usize> Default for QuaternionLanes<L> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<const L: usize> QuaternionLanes<L> {
    /// The identity rotation in every lane.
    pub const IDENTITY: QuaternionLanes<L> = QuaternionLanes { i: Lanes::ZERO, j: Lanes::ZERO, k: Lanes::ZERO, w: Lanes([1.0; L]) };

    /// `q` in every lane.
    #[inline(always)]
    pub fn splat(q: &UnitQuaternion<f64>) -> Self {
        QuaternionLanes { i: Lanes::splat(q.i), j: Lanes::splat(q.j), k: Lanes::splat(q.k), w: Lanes::splat(q.w) }
    }

    /// Lane `l` as a unit quaternion (taken as it is, not renormalised).
    pub fn lane(&self, l: usize) -> UnitQuaternion<f64> {
        UnitQuaternion::new_unchecked(Quaternion::new(self.w.0[l], self.i.0[l], self.j.0[l], self.k.0[l]))
    }

    /// The rotation by `angle` (each lane its own) about the unit `axis` (the same in every
    /// lane), as nalgebra's `UnitQuaternion::from_axis_angle`: `(cos(θ/2), axis·sin(θ/2))`,
    /// the sine and cosine taken as `sines` says.
    #[inline(always)]
    pub fn from_axis_angle(axis: &Vector3<f64>, angle: Lanes<L>, sines: Sines) -> Self {
        let half = angle / 2.0;
        let (sin, cos) = match sines {
            Sines::Libm => half.sin_cos(),
            Sines::Polynomial => half.sin_cos_polynomial(),
        };
        QuaternionLanes { i: axis.x * sin, j: axis.y * sin, k: axis.z * sin, w: cos }
    }

    /// The Hamilton product `self · rhs` (apply `rhs`, then `self`), as nalgebra's.
    #[inline(always)]
    pub fn then(&self, rhs: &QuaternionLanes<L>) -> QuaternionLanes<L> {
        let (a, b) = (self, rhs);
        QuaternionLanes {
            w: a.w * b.w - a.i * b.i - a.j * b.j - a.k * b.k,
            i: a.w * b.i + a.i * b.w + a.j * b.k - a.k * b.j,
            j: a.w * b.j - a.i * b.k + a.j * b.w + a.k * b.i,
            k: a.w * b.k + a.i * b.j - a.j * b.i + a.k * b.w,
        }
    }

    /// `v` rotated, as nalgebra's `UnitQuaternion * Vector3`: `t = 2 q_v × v`,
    /// `v + w t + q_v × t` summed as `(w t + q_v × t) + v`.
    #[inline(always)]
    pub fn rotate(&self, v: &Vector3Lanes<L>) -> Vector3Lanes<L> {
        let axis = Vector3Lanes { x: self.i, y: self.j, z: self.k };
        let t = axis.cross(v) * 2.0;
        let cross = axis.cross(&t);
        t.scale(self.w) + cross + *v
    }

    /// The rotation matrix, as nalgebra's `to_rotation_matrix`.
    #[inline(always)]
    pub fn to_matrix(&self) -> Matrix3Lanes<L> {
        let (i, j, k, w) = (self.i, self.j, self.k, self.w);
        let (ww, ii, jj, kk) = (w * w, i * i, j * j, k * k);
        let (ij, wk, wj) = (i * j * 2.0, w * k * 2.0, w * j * 2.0);
        let (ik, jk, wi) = (i * k * 2.0, j * k * 2.0, w * i * 2.0);
        Matrix3Lanes {
            columns: [
                Vector3Lanes { x: ww + ii - jj - kk, y: wk + ij, z: ik - wj },
                Vector3Lanes { x: ij - wk, y: ww - ii + jj - kk, z: wi + jk },
                Vector3Lanes { x: wj + ik, y: jk - wi, z: ww - ii - jj + kk },
            ],
        }
    }
}

/// A rigid transform on lanes, as nalgebra's `Isometry3`: `x ↦ rotation · x + translation`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IsometryLanes<const L: usize> {
    /// The translation (in ground for a body pose: the body frame's origin).
    pub translation: Vector3Lanes<L>,
    /// The rotation.
    pub rotation: QuaternionLanes<L>,
}

impl<const L: usize> IsometryLanes<L> {
    /// `x` in every lane.
    #[inline(always)]
    pub fn splat(x: &Isometry3<f64>) -> Self {
        IsometryLanes { translation: Vector3Lanes::splat(&x.translation.vector), rotation: QuaternionLanes::splat(&x.rotation) }
    }

    /// Lane `l` as an isometry.
    pub fn lane(&self, l: usize) -> Isometry3<f64> {
        Isometry3::from_parts(self.translation.lane(l).into(), self.rotation.lane(l))
    }

    /// `self · rhs` (apply `rhs`, then `self`), as nalgebra's: `(t + R t', R R')`.
    #[inline(always)]
    pub fn then(&self, rhs: &IsometryLanes<L>) -> IsometryLanes<L> {
        IsometryLanes { translation: self.translation + self.rotation.rotate(&rhs.translation), rotation: self.rotation.then(&rhs.rotation) }
    }

    /// The point `p` mapped, as nalgebra's `Isometry * Point`: `R p + t`.
    #[inline(always)]
    pub fn transform_point(&self, p: &Vector3Lanes<L>) -> Vector3Lanes<L> {
        self.rotation.rotate(p) + self.translation
    }
}

/// A 3×3 matrix on lanes, by columns as nalgebra stores one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Matrix3Lanes<const L: usize> {
    /// The three columns.
    pub columns: [Vector3Lanes<L>; 3],
}

impl<const L: usize> Matrix3Lanes<L> {
    /// `self · v`, as nalgebra's (column by column: `(c₀ v₀ + c₁ v₁) + c₂ v₂`).
    #[inline(always)]
    pub fn times(&self, v: &Vector3Lanes<L>) -> Vector3Lanes<L> {
        let [c0, c1, c2] = &self.columns;
        Vector3Lanes { x: c0.x * v.x + c1.x * v.y + c2.x * v.z, y: c0.y * v.x + c1.y * v.y + c2.y * v.z, z: c0.z * v.x + c1.z * v.y + c2.z * v.z }
    }

    /// `self · m` for a matrix `m` the same in every lane, as nalgebra's product.
    #[inline(always)]
    pub fn times_constant(&self, m: &Matrix3<f64>) -> Matrix3Lanes<L> {
        let mut out = Matrix3Lanes::default();
        for (j, column) in out.columns.iter_mut().enumerate() {
            *column = self.times_column(m[(0, j)], m[(1, j)], m[(2, j)]);
        }
        out
    }

    /// `self · (a, b, c)` for a vector the same in every lane.
    #[inline(always)]
    fn times_column(&self, a: f64, b: f64, c: f64) -> Vector3Lanes<L> {
        let [c0, c1, c2] = &self.columns;
        Vector3Lanes { x: c0.x * a + c1.x * b + c2.x * c, y: c0.y * a + c1.y * b + c2.y * c, z: c0.z * a + c1.z * b + c2.z * c }
    }

    /// `self · mᵀ`, as nalgebra's `self * m.transpose()`.
    #[inline(always)]
    pub fn times_transpose(&self, m: &Matrix3Lanes<L>) -> Matrix3Lanes<L> {
        let [m0, m1, m2] = &m.columns;
        // Column j of mᵀ is row j of m.
        let rows = [Vector3Lanes { x: m0.x, y: m1.x, z: m2.x }, Vector3Lanes { x: m0.y, y: m1.y, z: m2.y }, Vector3Lanes { x: m0.z, y: m1.z, z: m2.z }];
        Matrix3Lanes { columns: [self.times(&rows[0]), self.times(&rows[1]), self.times(&rows[2])] }
    }

    /// Lane `l` as a matrix.
    pub fn lane(&self, l: usize) -> Matrix3<f64> {
        Matrix3::from_columns(&[self.columns[0].lane(l), self.columns[1].lane(l), self.columns[2].lane(l)])
    }
}
