//! The partition of SO(2) into slices and the core shrink (METHOD.md section 2, steps 1 and 2;
//! Varava et al., "Free space of rigid objects: caging, path non-existence, and narrow passage
//! detection").

use std::f64::consts::{PI, TAU};

/// How SO(2) is cut into slices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Centred slices of half-width `h = pi / s`, uniform shrink `e = 2 sin(h/2) rho`.
    Tight,
    /// The paper: slices `[phi_k, phi_k + dphi]`, core at the left end, uniform shrink `eps`.
    Paper,
}

impl Mode {
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Tight => "tight",
            Mode::Paper => "paper",
        }
    }
}

/// One slice: the orientation interval `[lo, hi]` and the orientation `phi` of its core.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SliceInterval {
    pub phi: f64,
    pub lo: f64,
    pub hi: f64,
}

impl SliceInterval {
    /// `|U_k|`, the length of the interval.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }
    /// The largest angular distance from `phi` to a point of the interval.
    pub fn reach(&self) -> f64 {
        (self.phi - self.lo).max(self.hi - self.phi)
    }
}

/// The partition: every slice and the uniform shrink of the object discs.
#[derive(Clone, Debug)]
pub struct Partition {
    pub mode: Mode,
    pub slices: Vec<SliceInterval>,
    /// Every object disc shrinks by this much in every slice's core.
    pub shrink: f64,
    /// Paper mode: the slice width `dphi` (the last slice may be narrower).
    pub dphi: f64,
}

/// `2 sin(a/2) radius`: how far a point at `radius` from G moves when turning by `a`.
fn chord(a: f64, radius: f64) -> f64 {
    2.0 * (a / 2.0).sin() * radius
}

impl Partition {
    /// Tight mode with `s` centred slices: shrink `2 sin(h/2) rho`, `h = pi / s`.
    pub fn tight(s: usize, rho: f64) -> Partition {
        let s = s.max(1);
        let h = PI / s as f64;
        let slices = (0..s)
            .map(|k| {
                let phi = TAU * k as f64 / s as f64;
                SliceInterval {
                    phi,
                    lo: phi - h,
                    hi: phi + h,
                }
            })
            .collect();
        Partition {
            mode: Mode::Tight,
            slices,
            shrink: chord(h, rho),
            dphi: 2.0 * h,
        }
    }

    /// The smallest tight slice count whose shrink is at most `eps`.
    pub fn tight_count_for_eps(eps: f64, rho: f64) -> usize {
        if rho <= 0.0 || eps >= 2.0 * rho {
            return 1;
        }
        // 2 sin(pi / (2 s)) rho <= eps  <=>  s >= pi / (2 asin(eps / (2 rho))).
        let s_real = PI / (2.0 * (eps / (2.0 * rho)).asin());
        if !s_real.is_finite() || s_real > 1e12 {
            return usize::MAX;
        }
        let mut s = (s_real.ceil() as usize).max(1);
        while s > 1 && chord(PI / (s - 1) as f64, rho) <= eps {
            s -= 1;
        }
        while chord(PI / s as f64, rho) > eps {
            s += 1;
        }
        s
    }

    /// Paper mode with slice width `dphi`: `ceil(2 pi / dphi)` slices starting at 0, the last
    /// one ending at 2 pi (so it may be narrower), core at each left end, shrink `eps`.
    pub fn paper(dphi: f64, eps: f64) -> Partition {
        let s = Self::paper_count(dphi);
        let slices = (0..s)
            .map(|k| {
                let lo = k as f64 * dphi;
                let hi = if k + 1 == s {
                    TAU
                } else {
                    (k + 1) as f64 * dphi
                };
                SliceInterval { phi: lo, lo, hi }
            })
            .collect();
        Partition {
            mode: Mode::Paper,
            slices,
            shrink: eps,
            dphi,
        }
    }

    /// `ceil(2 pi / dphi)`, at least 1 (`usize::MAX` when absurd).
    pub fn paper_count(dphi: f64) -> usize {
        let s = (TAU / dphi).ceil();
        if !s.is_finite() || s > 1e12 {
            usize::MAX
        } else {
            // Guard against 2 pi / dphi landing a rounding step above an integer.
            let mut s = (s as usize).max(1);
            while s > 1 && (s - 1) as f64 * dphi >= TAU {
                s -= 1;
            }
            s
        }
    }

    /// The paper's slice width for `eps`: the largest `dphi` with `2 sin(dphi/2) diam <= eps`.
    pub fn paper_dphi(eps: f64, diam: f64) -> f64 {
        if diam <= 0.0 || eps >= 2.0 * diam {
            return TAU;
        }
        (2.0 * (eps / (2.0 * diam)).asin()).min(TAU)
    }

    pub fn len(&self) -> usize {
        self.slices.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slices.is_empty()
    }

    /// The slice whose interval contains `theta` (taken modulo 2 pi).
    pub fn slice_of(&self, theta: f64) -> usize {
        let s = self.slices.len();
        let t = crate::geometry::wrap_angle(theta);
        match self.mode {
            Mode::Tight => {
                let k = (t / (TAU / s as f64)).round() as usize;
                k % s
            }
            Mode::Paper => ((t / self.dphi).floor() as usize).min(s - 1),
        }
    }

    /// Pairs of adjacent slices `(k, k + 1 mod s)`, each unordered pair once.
    pub fn adjacent_pairs(&self) -> Vec<(usize, usize)> {
        let s = self.slices.len();
        match s {
            0 | 1 => vec![],
            2 => vec![(0, 1)],
            _ => (0..s).map(|k| (k, (k + 1) % s)).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tight_count_is_smallest() {
        for &(eps, rho) in &[(0.3, 4.0), (0.1, 1.0), (0.05, 7.5), (1.9, 1.0)] {
            let s = Partition::tight_count_for_eps(eps, rho);
            assert!(chord(PI / s as f64, rho) <= eps);
            if s > 1 {
                assert!(chord(PI / (s - 1) as f64, rho) > eps);
            }
        }
        assert_eq!(Partition::tight_count_for_eps(0.3, 0.0), 1);
    }

    #[test]
    fn slices_cover_the_circle() {
        for p in [
            Partition::tight(7, 2.0),
            Partition::paper(0.4, 0.1),
            Partition::paper(TAU / 5.0, 0.1),
        ] {
            let mut total = 0.0;
            for (k, sl) in p.slices.iter().enumerate() {
                total += sl.width();
                assert!(sl.lo <= sl.phi && sl.phi <= sl.hi);
                let mid = 0.5 * (sl.lo + sl.hi);
                assert_eq!(p.slice_of(mid), k, "{:?}", p.mode);
            }
            assert!((total - TAU).abs() < 1e-9, "{total}");
            for i in 0..1000 {
                let t = -10.0 + i as f64 * 0.0213;
                let k = p.slice_of(t);
                let w = crate::geometry::wrap_angle(t);
                let sl = p.slices[k];
                let inside = (w >= sl.lo - 1e-12 && w <= sl.hi + 1e-12)
                    || (w - TAU >= sl.lo - 1e-12 && w - TAU <= sl.hi + 1e-12);
                assert!(inside, "theta {t} -> slice {k} {sl:?}");
            }
        }
        assert_eq!(Partition::paper(TAU / 5.0, 0.1).len(), 5);
    }

    #[test]
    fn paper_dphi_meets_eps() {
        let d = Partition::paper_dphi(0.3, 5.0);
        assert!(chord(d, 5.0) <= 0.3 + 1e-15);
        assert!(chord(d * 1.0001, 5.0) > 0.3);
    }
}
