//! The scalar the wrap algorithms are written over: `f64`, or a forward-mode dual number that
//! carries exact first derivatives through every step (iterations included), which is how
//! sinew gets the derivatives of OpenSim's wrap constructions without finite differences.

// Derivative arrays are updated index by index alongside their operands.
#![allow(clippy::needless_range_loop)]

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Index, IndexMut, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real number for the wrap algorithms. Comparisons and branches use [`Real::v`], the value.
pub trait Real:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + MulAssign<f64>
    + DivAssign<f64>
{
    /// A constant.
    fn c(value: f64) -> Self;
    /// The value.
    fn v(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Arc cosine (no clamping: outside [−1, 1] gives NaN, as OpenSim's does).
    fn acos(self) -> Self;
    /// Arc sine.
    fn asin(self) -> Self;
    /// `atan2(self, x)`.
    fn atan2(self, x: Self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self {
        if self.v() < 0.0 {
            -self
        } else {
            self
        }
    }
    /// The same number with any non-finite derivative replaced by 0 (identity for `f64`).
    fn sanitized(self) -> Self {
        self
    }
    /// Whether `self` and `other` are the same bit for bit (value and derivatives).
    fn identical(self, other: Self) -> bool;
    /// Integer power.
    fn powi(self, n: i32) -> Self {
        let mut result = Self::c(1.0);
        for _ in 0..n {
            result *= self;
        }
        result
    }
}

impl Real for f64 {
    fn c(value: f64) -> f64 {
        value
    }
    fn v(self) -> f64 {
        self
    }
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    fn acos(self) -> f64 {
        f64::acos(self)
    }
    fn asin(self) -> f64 {
        f64::asin(self)
    }
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }
    fn sin(self) -> f64 {
        f64::sin(self)
    }
    fn cos(self) -> f64 {
        f64::cos(self)
    }
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    fn powi(self, n: i32) -> f64 {
        f64::powi(self, n)
    }
    fn identical(self, other: f64) -> bool {
        self.to_bits() == other.to_bits()
    }
}

/// A dual number `v + Σ d_i ε_i`: a value and its derivatives with respect to `N` inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub v: f64,
    /// The derivatives.
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The `i`-th input with value `v`.
    pub fn input(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        d[i] = 1.0;
        Dual { v, d }
    }

    fn chain(self, v: f64, slope: f64) -> Self {
        Dual { v, d: self.d.map(|d| d * slope) }
    }
}

impl<const N: usize> Real for Dual<N> {
    fn c(value: f64) -> Self {
        Dual { v: value, d: [0.0; N] }
    }
    fn v(self) -> f64 {
        self.v
    }
    // Where a derivative is infinite (sqrt at 0, acos and asin at ±1) the geometry is at a
    // branch point (a path point on a surface, a tangent at the end of its range); the
    // derivative is taken as 0 there, a one-sided choice that keeps lengths' rates finite.
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        self.chain(s, if s > 0.0 { 0.5 / s } else { 0.0 })
    }
    fn acos(self) -> Self {
        let c = 1.0 - self.v * self.v;
        self.chain(self.v.acos(), if c > 0.0 { -1.0 / c.sqrt() } else { 0.0 })
    }
    fn asin(self) -> Self {
        let c = 1.0 - self.v * self.v;
        self.chain(self.v.asin(), if c > 0.0 { 1.0 / c.sqrt() } else { 0.0 })
    }
    fn atan2(self, x: Self) -> Self {
        let r2 = self.v * self.v + x.v * x.v;
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = (x.v * self.d[i] - self.v * x.d[i]) / r2;
        }
        Dual { v: self.v.atan2(x.v), d }
    }
    fn sin(self) -> Self {
        self.chain(self.v.sin(), self.v.cos())
    }
    fn cos(self) -> Self {
        self.chain(self.v.cos(), -self.v.sin())
    }
    fn powi(self, n: i32) -> Self {
        self.chain(self.v.powi(n), n as f64 * self.v.powi(n - 1))
    }
    fn sanitized(self) -> Self {
        Dual { v: self.v, d: self.d.map(|d| if d.is_finite() { d } else { 0.0 }) }
    }
    fn identical(self, other: Self) -> bool {
        self.v.identical(other.v) && self.d.iter().zip(&other.d).all(|(a, b)| a.identical(*b))
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for i in 0..N {
            d[i] += o.d[i];
        }
        Dual { v: self.v + o.v, d }
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for i in 0..N {
            d[i] -= o.d[i];
        }
        Dual { v: self.v - o.v, d }
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = self.d[i] * o.v + self.v * o.d[i];
        }
        Dual { v: self.v * o.v, d }
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let v = self.v / o.v;
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = (self.d[i] - v * o.d[i]) / o.v;
        }
        Dual { v, d }
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual { v: -self.v, d: self.d.map(|d| -d) }
    }
}
impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    fn add(self, o: f64) -> Self {
        Dual { v: self.v + o, d: self.d }
    }
}
impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    fn sub(self, o: f64) -> Self {
        Dual { v: self.v - o, d: self.d }
    }
}
impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    fn mul(self, o: f64) -> Self {
        Dual { v: self.v * o, d: self.d.map(|d| d * o) }
    }
}
impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    fn div(self, o: f64) -> Self {
        Dual { v: self.v / o, d: self.d.map(|d| d / o) }
    }
}
macro_rules! assign {
    ($trait:ident, $method:ident, $op:tt, $rhs:ty) => {
        impl<const N: usize> $trait<$rhs> for Dual<N> {
            fn $method(&mut self, o: $rhs) {
                *self = *self $op o;
            }
        }
    };
}
assign!(AddAssign, add_assign, +, Dual<N>);
assign!(SubAssign, sub_assign, -, Dual<N>);
assign!(MulAssign, mul_assign, *, Dual<N>);
assign!(DivAssign, div_assign, /, Dual<N>);
assign!(MulAssign, mul_assign, *, f64);
assign!(DivAssign, div_assign, /, f64);

/// A 3-vector of [`Real`]s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<T> {
    /// x.
    pub x: T,
    /// y.
    pub y: T,
    /// z.
    pub z: T,
}

impl<T: Real> V3<T> {
    /// `(x, y, z)`.
    pub fn new(x: T, y: T, z: T) -> Self {
        V3 { x, y, z }
    }
    /// The zero vector.
    pub fn zeros() -> Self {
        Self::c(0.0, 0.0, 0.0)
    }
    /// A constant vector.
    pub fn c(x: f64, y: f64, z: f64) -> Self {
        V3 { x: T::c(x), y: T::c(y), z: T::c(z) }
    }
    /// `(0, 0, 1)`.
    pub fn z_axis() -> Self {
        Self::c(0.0, 0.0, 1.0)
    }
    /// Dot product.
    pub fn dot(&self, o: &Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product.
    pub fn cross(&self, o: &Self) -> Self {
        V3::new(self.y * o.z - self.z * o.y, self.z * o.x - self.x * o.z, self.x * o.y - self.y * o.x)
    }
    /// Squared length.
    pub fn norm_squared(&self) -> T {
        self.dot(self)
    }
    /// Length.
    pub fn norm(&self) -> T {
        self.norm_squared().sqrt()
    }
    /// `self · k` for a constant `k`.
    pub fn s(&self, k: f64) -> Self {
        V3::new(self.x * k, self.y * k, self.z * k)
    }
    /// Componentwise product.
    pub fn component_mul(&self, o: &Self) -> Self {
        V3::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
    /// Componentwise quotient.
    pub fn component_div(&self, o: &Self) -> Self {
        V3::new(self.x / o.x, self.y / o.y, self.z / o.z)
    }
    /// Whether both vectors are the same bit for bit ([`Real::identical`]).
    pub fn identical(&self, o: &Self) -> bool {
        self.x.identical(o.x) && self.y.identical(o.y) && self.z.identical(o.z)
    }
    /// The values, as a vector of `f64`.
    pub fn values(&self) -> V3<f64> {
        V3::new(self.x.v(), self.y.v(), self.z.v())
    }
    /// The values, as nalgebra's vector.
    pub fn value(&self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.x.v(), self.y.v(), self.z.v())
    }
    /// A constant from nalgebra's vector.
    pub fn from_value(v: &nalgebra::Vector3<f64>) -> Self {
        Self::c(v.x, v.y, v.z)
    }
}

impl<T: Real> Add for V3<T> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl<T: Real> Sub for V3<T> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl<T: Real> Neg for V3<T> {
    type Output = Self;
    fn neg(self) -> Self {
        V3::new(-self.x, -self.y, -self.z)
    }
}
impl<T: Real> Mul<T> for V3<T> {
    type Output = Self;
    fn mul(self, s: T) -> Self {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
}
impl<T: Real> Div<T> for V3<T> {
    type Output = Self;
    fn div(self, s: T) -> Self {
        V3::new(self.x / s, self.y / s, self.z / s)
    }
}
impl<T: Real> AddAssign for V3<T> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<T: Real> SubAssign for V3<T> {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<T> Index<usize> for V3<T> {
    type Output = T;
    fn index(&self, i: usize) -> &T {
        match i {
            0 => &self.x,
            1 => &self.y,
            _ => &self.z,
        }
    }
}
impl<T> IndexMut<usize> for V3<T> {
    fn index_mut(&mut self, i: usize) -> &mut T {
        match i {
            0 => &mut self.x,
            1 => &mut self.y,
            _ => &mut self.z,
        }
    }
}
