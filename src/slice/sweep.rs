//! The rotation band of the volume bounds, by swept boundaries (METHOD.md section 3).
//!
//! Over a sub-interval `V = [psi - h, psi + h]` the collision discs of one object disc `i` all
//! translate together: at `theta = psi + t` they are the discs at `psi` moved by
//! `d_i(t) = Rot(psi) Y_i - Rot(theta) Y_i`. So the union `U_i` of object disc `i`'s collision
//! discs moves rigidly, and a point changes state at `theta` only where some `U_i` swept over
//! it:
//!
//! - a point `q` free at `psi` and in collision at `theta` lies in `(U_i + d_i) minus U_i` for
//!   some `i`, which is covered by the segments `p + s d_i`, `s` in `(0, 1]`, from the points
//!   `p` of the boundary of `U_i` whose outer normal `n` has `n . d_i > 0`; so its area is at
//!   most `integral over the boundary of (n . d_i)^+` (the map `(p, s) -> p + s d_i` has
//!   Jacobian `|n . d_i|`);
//! - a point in collision at `psi` and free at `theta`, charged to one `U_k` that holds it, lies
//!   in `U_k minus (U_k + d_k)`, of area at most `integral of (-n . d_k)^+`.
//!
//! With `u = Rot(psi) Y_i` and `u'` its quarter turn, `n . d_i = (1 - cos t) n . u - sin t n . u'`,
//! so the integral over `V` of `(+-n . d_i)^+` is at most
//! `(1 - cos h) |n . u'| + 2 (h - sin h) |n . u| <= |Y_i| (h^2 / 2 |sin(phi - beta)| + h^3 / 3
//! |cos(phi - beta)|)` at the boundary point of normal angle `phi` (`beta` the angle of `u`).
//! This is a sixth of the band the grown and shrunk discs cost (`2 h * h |Y_i|` per unit of
//! boundary), averaged over the normal's directions.
//!
//! Only the boundary that can matter is integrated: `p` lies on the boundary of `U_i` (no other
//! disc of object disc `i` holds it), within `|d_i| <= h |Y_i|` of the point `q` it sweeps, so
//! within that distance of the component's triangles, and, because `q` is free at `psi` (lower
//! side) or free at `theta` (upper side), outside every disc of another object disc `k`
//! shrunk by `h |Y_i|` (lower) or `h (|Y_i| + |Y_k|)` (upper). Both sides test against the
//! latter, smaller discs (for the lower side they hold less, which only adds band), so one
//! set of arcs bounds both: about 1 % off the lower bound on paper:R=4, for one covered
//! interval per pair of discs instead of two. Every such test is
//! conservative: the union is that of the discs grown by `tol` (`W` of [`super::exposed`],
//! which holds the exact collision discs), a covered interval counts shrunk by its error
//! bound, a covering disc is shrunk by a further `tol`, and the arcs' integrals carry a
//! relative margin. The arcs and the tests are computed in [`super::exposed::exposed_pass`],
//! which measures the area from the same arcs.

use std::f64::consts::PI;

/// Band areas (area x radians) over one sub-interval: what the lower bound loses and what the
/// upper bound may gain against `|V| area(T minus union at psi)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Band {
    pub loss: f64,
    pub gain: f64,
}

/// `integral from 0 to x of |sin|`, for any real `x`.
pub(super) fn abs_sin_integral(x: f64) -> f64 {
    let k = (x / PI).floor();
    2.0 * k + (1.0 - (x - k * PI).cos())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn abs_sin_integral_matches_quadrature() {
        for x in [-7.3, -3.2, -0.4, 0.0, 0.9, 3.5, 6.2, 12.0] {
            let n = 200_000;
            let dx = x / n as f64;
            let q: f64 = (0..n)
                .map(|i| ((i as f64 + 0.5) * dx).sin().abs() * dx)
                .sum();
            assert!((abs_sin_integral(x) - q).abs() < 1e-8, "{x}");
        }
    }
}
