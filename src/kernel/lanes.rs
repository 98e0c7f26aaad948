//! `L` f32 lanes computed in lockstep, for the CPU's batched BEM solve (`bem::solve_batch`).
//!
//! Every operation is one IEEE-754 operation per lane in a loop the compiler turns into one
//! vector instruction, and branches are selections, so lane `l` of a batch computes exactly
//! what `L = 1` computes for the same inputs: the batch changes how many elements are solved
//! at once, never a result. No fused multiply-add is formed (Rust never contracts `a * b + c`),
//! so AVX2, SSE2 and scalar code give the same bits.

#![allow(
    clippy::needless_range_loop,
    reason = "lane loops are what the compiler vectorizes"
)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// `L` f32 lanes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V<const L: usize>(pub [f32; L]);

/// `L` lane conditions, all bits set where one holds (as vector compares produce them, so
/// that selections compile to bit operations).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct M<const L: usize>(pub [u32; L]);

impl<const L: usize> V<L> {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        V([x; L])
    }

    /// `f` of every lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Self {
        let mut o = [0.0f32; L];
        for l in 0..L {
            o[l] = f(self.0[l]);
        }
        V(o)
    }

    /// `f` of every pair of lanes.
    #[inline(always)]
    pub fn zip(self, b: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut o = [0.0f32; L];
        for l in 0..L {
            o[l] = f(self.0[l], b.0[l]);
        }
        V(o)
    }

    /// The condition `f` of every pair of lanes.
    #[inline(always)]
    pub fn test(self, b: Self, f: impl Fn(f32, f32) -> bool) -> M<L> {
        let mut o = [0u32; L];
        for l in 0..L {
            o[l] = if f(self.0[l], b.0[l]) { u32::MAX } else { 0 };
        }
        M(o)
    }

    /// Square root.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }

    /// Absolute value.
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f32::abs)
    }

    /// Largest integer not above.
    #[inline(always)]
    pub fn floor(self) -> Self {
        self.map(f32::floor)
    }

    /// Lane-wise maximum (`f32::max`).
    #[inline(always)]
    pub fn max(self, b: Self) -> Self {
        self.zip(b, f32::max)
    }

    /// Lane-wise minimum (`f32::min`).
    #[inline(always)]
    pub fn min(self, b: Self) -> Self {
        self.zip(b, f32::min)
    }

    /// `self < b`.
    #[inline(always)]
    pub fn lt(self, b: Self) -> M<L> {
        self.test(b, |x, y| x < y)
    }

    /// `self <= b`.
    #[inline(always)]
    pub fn le(self, b: Self) -> M<L> {
        self.test(b, |x, y| x <= y)
    }

    /// `self > b`.
    #[inline(always)]
    pub fn gt(self, b: Self) -> M<L> {
        self.test(b, |x, y| x > y)
    }

    /// `self >= b`.
    #[inline(always)]
    pub fn ge(self, b: Self) -> M<L> {
        self.test(b, |x, y| x >= y)
    }

    /// `self != b`.
    #[inline(always)]
    pub fn ne(self, b: Self) -> M<L> {
        self.test(b, |x, y| x != y)
    }
}

impl<const L: usize> M<L> {
    /// Lanes where `self` holds take `a`, the others `b`.
    #[inline(always)]
    pub fn select(self, a: V<L>, b: V<L>) -> V<L> {
        let mut o = [0.0f32; L];
        for l in 0..L {
            let m = self.0[l];
            o[l] = f32::from_bits((a.0[l].to_bits() & m) | (b.0[l].to_bits() & !m));
        }
        V(o)
    }

    /// Every lane holds.
    #[inline(always)]
    pub fn all(self) -> bool {
        let mut a = u32::MAX;
        for l in 0..L {
            a &= self.0[l];
        }
        a != 0
    }

    /// Some lane holds.
    #[inline(always)]
    pub fn any(self) -> bool {
        let mut a = 0u32;
        for l in 0..L {
            a |= self.0[l];
        }
        a != 0
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for V<L> {
            type Output = V<L>;
            #[inline(always)]
            fn $f(self, b: V<L>) -> V<L> {
                self.zip(b, |x, y| x $op y)
            }
        }
        impl<const L: usize> $tr<f32> for V<L> {
            type Output = V<L>;
            #[inline(always)]
            fn $f(self, b: f32) -> V<L> {
                self.map(|x| x $op b)
            }
        }
        impl<const L: usize> $tr<V<L>> for f32 {
            type Output = V<L>;
            #[inline(always)]
            fn $f(self, b: V<L>) -> V<L> {
                b.map(|y| self $op y)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for V<L> {
    type Output = V<L>;
    #[inline(always)]
    fn neg(self) -> V<L> {
        self.map(|x| -x)
    }
}

macro_rules! mask_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for M<L> {
            type Output = M<L>;
            #[inline(always)]
            fn $f(self, b: M<L>) -> M<L> {
                let mut o = [0u32; L];
                for l in 0..L {
                    o[l] = self.0[l] $op b.0[l];
                }
                M(o)
            }
        }
    };
}
mask_op!(BitAnd, bitand, &);
mask_op!(BitOr, bitor, |);

impl<const L: usize> Not for M<L> {
    type Output = M<L>;
    #[inline(always)]
    fn not(self) -> M<L> {
        let mut o = [0u32; L];
        for l in 0..L {
            o[l] = !self.0[l];
        }
        M(o)
    }
}
