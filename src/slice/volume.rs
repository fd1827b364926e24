//! Certified volume bounds of a bounded component (METHOD.md section 3; the volume estimate of
//! Varava et al., made two-sided).
//!
//! Per slice k with orientation interval `U_k` and core orientation `phi_k`, the component's
//! region is a set of free triangles. Each triangle is classified by adaptive subdivision into
//! four similar sub-triangles, each enclosed by the disc `B(c, rho_t)` around its centroid:
//!
//! - **certainly free** when every object disc grown by its slice displacement
//!   `d_i = 2 sin(reach_k / 2) |Y_i|` (reach = largest angular distance from `phi_k` in `U_k`)
//!   clears every obstacle disc by more than `rho_t + tol` at `(c, phi_k)`: then every
//!   configuration of `B(c, rho_t) x U_k` is free for the ball model;
//! - **certainly in collision** when some core disc (radius `r_i - shrink`) penetrates some
//!   obstacle disc by more than `rho_t + tol` at `(c, phi_k)`: then `B(c, rho_t)` lies inside a
//!   collision disc of the slice, in collision at every orientation of `U_k`;
//! - otherwise split, down to `depth` levels, where it stays **uncertain**.
//!
//! `lower = sum_k |U_k| area(certainly free)`: configurations that are free (ball model) and
//! lie in the component's approximated region. It is a lower bound for the ball model only (the
//! real polygons may be larger than their discs).
//! `upper = sum_k |U_k| area(free triangles minus certainly in collision)`: every free
//! configuration mapped to the component lies in its regions, so this bounds the free volume of
//! the component for the ball model, and for the polygons too (their free space is smaller).
//! The gap is the uncertain area, which shrinks with the depth and with finer slices
//! (`d_i` and the shrink go to 0).

use super::cells::FreeTriangle;
use crate::collision::BallModel;
use crate::geometry::{Disc, P2};

/// Area bounds of one slice's part of a component, in the plane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AreaBounds {
    pub lower: f64,
    pub upper: f64,
}

/// What classifying a region needs about its slice.
pub struct SliceGeometry<'a> {
    pub ball: &'a BallModel,
    pub object: &'a [Disc],
    pub phi: f64,
    pub reach: f64,
    pub shrink: f64,
    pub tol: f64,
    pub depth: u32,
}

impl SliceGeometry<'_> {
    /// Whether every object disc at `(c, phi)` with radius `r_i + grow(i)` clears the
    /// obstacles by at least `at_least` (`all`), or some disc clears them by at most `at_least`
    /// (`!all`: used with a negative bound for "penetrates by more than"). Stops early.
    fn clearance_test(
        &self,
        c: &P2,
        grow: impl Fn(&Disc) -> f64,
        at_least: f64,
        all: bool,
    ) -> bool {
        let (s, co) = self.phi.sin_cos();
        let mut it = self.object.iter().map(|d| {
            let p = P2::new(c.x + co * d.x - s * d.y, c.y + s * d.x + co * d.y);
            (p, d.r + grow(d))
        });
        if all {
            // Every disc's signed distance >= at_least: no obstacle below it.
            it.all(|(p, r)| !self.ball.disc_reaches(&p, r, at_least, true))
        } else {
            it.any(|(p, r)| self.ball.disc_reaches(&p, r, at_least, false))
        }
    }

    fn classify(&self, t: [[f64; 2]; 3], depth: u32, out: &mut AreaBounds) {
        let area = 0.5
            * ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1])
                - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]))
                .abs();
        if area == 0.0 {
            return;
        }
        let c = P2::new(
            (t[0][0] + t[1][0] + t[2][0]) / 3.0,
            (t[0][1] + t[1][1] + t[2][1]) / 3.0,
        );
        let rho_t = t
            .iter()
            .map(|v| (v[0] - c.x).hypot(v[1] - c.y))
            .fold(0.0, f64::max);
        let chord = 2.0 * (self.reach / 2.0).sin();
        if self.clearance_test(&c, |d| chord * d.x.hypot(d.y), rho_t + self.tol, true) {
            out.lower += area;
            out.upper += area;
            return;
        }
        if self.clearance_test(&c, |_| -self.shrink, -(rho_t + self.tol), false) {
            return;
        }
        if depth == 0 {
            out.upper += area;
            return;
        }
        let m = |a: [f64; 2], b: [f64; 2]| [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        let (m01, m12, m20) = (m(t[0], t[1]), m(t[1], t[2]), m(t[2], t[0]));
        self.classify([t[0], m01, m20], depth - 1, out);
        self.classify([m01, t[1], m12], depth - 1, out);
        self.classify([m20, m12, t[2]], depth - 1, out);
        self.classify([m01, m12, m20], depth - 1, out);
    }

    /// Area bounds of the union of these free triangles (interior-disjoint).
    pub fn area_bounds<'t>(&self, tris: impl Iterator<Item = &'t FreeTriangle>) -> AreaBounds {
        let mut out = AreaBounds::default();
        for t in tris {
            self.classify(t.p, self.depth, &mut out);
        }
        // Round the float sums outwards.
        AreaBounds {
            lower: out.lower * (1.0 - 1e-12),
            upper: out.upper * (1.0 + 1e-12),
        }
    }
}
