//! Closed intervals of reals with outward rounding, for predicates that floating point must
//! not fool: the result of every operation contains the exact result of the same operation on
//! any reals of its operands.
//!
//! Each endpoint is computed in round-to-nearest and then moved one unit in the last place
//! outwards (`next_down`, `next_up`). A correctly rounded result lies within half a unit of
//! the exact one (at a power of two, within half of the smaller unit below it), so the moved
//! endpoint lies beyond the exact value; an overflow to infinity only happens beyond `f64::MAX`,
//! and `next_down` of infinity is `f64::MAX`. NaN anywhere makes the result NaN, and every
//! predicate below is `false` on NaN, so a NaN never certifies anything.
//!
//! Written here rather than taken from a crate: `inari`, the maintained interval crate, needs a
//! nightly toolchain (inline assembly, unstable SIMD) and a target CPU of Haswell or later set
//! at build time; these few operations need neither (ARCHITECTURE.md).

use std::ops::{Add, Mul, Neg, Sub};

/// The closed interval `[lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

const NAN: Interval = Interval {
    lo: f64::NAN,
    hi: f64::NAN,
};

impl Interval {
    /// The single real `x`.
    pub fn point(x: f64) -> Self {
        Self { lo: x, hi: x }
    }

    /// Every point of the interval is below 0.
    pub fn certainly_negative(self) -> bool {
        self.hi < 0.0
    }

    /// Every point of the interval is above 0.
    pub fn certainly_positive(self) -> bool {
        self.lo > 0.0
    }

    /// `x^2` for `x` in the interval.
    pub fn sqr(self) -> Self {
        if self.lo.is_nan() || self.hi.is_nan() {
            return NAN;
        }
        let (a, b) = (self.lo * self.lo, self.hi * self.hi);
        if self.lo <= 0.0 && 0.0 <= self.hi {
            Self {
                lo: 0.0,
                hi: a.max(b).next_up(),
            }
        } else {
            Self {
                lo: a.min(b).next_down(),
                hi: a.max(b).next_up(),
            }
        }
    }

    /// `x / y` for `x` in `self` and `y` in `d`; `None` when `d` may hold 0 or either is NaN.
    pub fn checked_div(self, d: Self) -> Option<Self> {
        if !(d.certainly_positive() || d.certainly_negative()) {
            return None;
        }
        let q = bounds([
            self.lo / d.lo,
            self.lo / d.hi,
            self.hi / d.lo,
            self.hi / d.hi,
        ]);
        if q.lo.is_nan() {
            None
        } else {
            Some(q)
        }
    }

    /// The common part of two intervals; `None` when they are disjoint. A NaN endpoint counts
    /// as unbounded (`f64::max` and `f64::min` skip it), so NaN never makes a part vanish.
    pub fn intersect(self, o: Self) -> Option<Self> {
        let (lo, hi) = (self.lo.max(o.lo), self.hi.min(o.hi));
        if lo <= hi {
            Some(Self { lo, hi })
        } else {
            None
        }
    }
}

/// The interval spanned by four rounded values of an operation at the operands' endpoints,
/// moved outwards; NaN if any is NaN (`f64::min` would drop it).
fn bounds(v: [f64; 4]) -> Interval {
    if v.iter().any(|x| x.is_nan()) {
        return NAN;
    }
    Interval {
        lo: v[0].min(v[1]).min(v[2].min(v[3])).next_down(),
        hi: v[0].max(v[1]).max(v[2].max(v[3])).next_up(),
    }
}

impl Add for Interval {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            lo: (self.lo + o.lo).next_down(),
            hi: (self.hi + o.hi).next_up(),
        }
    }
}

impl Neg for Interval {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Sub for Interval {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + -o
    }
}

impl Mul for Interval {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        bounds([
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ])
    }
}
