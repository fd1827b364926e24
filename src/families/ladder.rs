//! `ladder`: an L-shaped corridor (a horizontal leg of width `a` and a vertical leg of width
//! `b`, closed at both ends) and a long bar that can or cannot carry its length around the
//! corner: truth that depends on rotation, not on width.
//!
//! The bar is `length` long and `t = 2.04 r` thick (discs of radius `r`, centres at most
//! `1.5 r` apart, inside the rectangle). Each leg reaches `length + max(a, b) + 2 r` beyond
//! the inner corner.
//!
//! **The classical bound** (the "moving a ladder around a corner" problem): a segment of
//! length `L` moves from one leg to the other of a right-angle corner between corridors of
//! widths `a` and `b` iff `L <= (a^(2/3) + b^(2/3))^(3/2)`. Necessity: a segment of direction
//! `theta` in `(0, pi/2)` inside the L has length at most `a / sin(theta) + b / cos(theta)`
//! (its part below the inner corner's height lies in a strip of width `a`, the rest in one of
//! width `b`), whose minimum over `theta` is the bound; the direction must sweep through the
//! minimiser (or, turning the other way, through directions where the bound is
//! `sqrt(a^2 + b^2)`, smaller still).
//!
//! **Designed truth (polygons), adjusted for the thickness conservatively:**
//! - **blocked** if `length >= 1.05 (a^(2/3) + b^(2/3))^(3/2)`: the bar contains its axis, a
//!   segment of length `length`, which cannot turn;
//! - **turns** if `length <= 0.95 ((a - t)^(2/3) + (b - t)^(2/3))^(3/2)`: the bar lies in the
//!   stadium of radius `t / 2` about its axis, and the axis may move anywhere in the L whose
//!   walls are pushed in by `t / 2` (widths `a - t`, `b - t`, legs still at least `length`
//!   long), where the classical motion exists;
//! - otherwise no truth for the legs (their probes carry no region).
//!
//! Regions: `legA` (horizontal leg, bar at `theta = 0`), `legB` (vertical leg, bar at
//! `theta = pi/2`), both bounded, and the `outside` (unbounded). Defaults (`a = b = 6`,
//! `length = 20`, `r = 1`): blocked (the bound is 16.97); `length = 10` turns (below 10.64).
//!
//! **No designed width is stated**: when the bar turns, its bottleneck is the corner, where
//! the clearance depends on the turning motion (a thick ladder problem with no closed form
//! we can certify), and the legs are closed, so no way out.

use super::shapes::{assemble, probe, region, Bar, Parts};
use super::{Family, FamilyParam, FamilyParams};
use crate::error::Result;
use crate::geometry::{Polygon, P2};
use crate::scene::Scene;
use std::f64::consts::FRAC_PI_2;

/// The classical bound `(a^(2/3) + b^(2/3))^(3/2)`.
pub fn ladder_bound(a: f64, b: f64) -> f64 {
    (a.powf(2.0 / 3.0) + b.powf(2.0 / 3.0)).powf(1.5)
}

/// Margin kept on either side of the bounds before the designer claims anything.
const MARGIN: f64 = 0.05;

pub struct Ladder;

impl Family for Ladder {
    fn name(&self) -> &'static str {
        "ladder"
    }

    fn description(&self) -> &'static str {
        "an L-shaped corridor (widths a, b) and a bar of `length`: it turns the corner iff \
         length is below the ladder bound (a^(2/3) + b^(2/3))^(3/2), thickness accounted for"
    }

    fn parameters(&self) -> Vec<FamilyParam> {
        let p = |key, default: &str, doc| FamilyParam {
            key,
            default: default.to_string(),
            doc,
        };
        vec![
            p(
                "a",
                "6",
                "width of the horizontal leg (at least 1.5 t, t = 2.04 r)",
            ),
            p("b", "6", "width of the vertical leg (at least 1.5 t)"),
            p(
                "length",
                "20",
                "bar length; blocked when >= 1.05 x the bound (16.97 for the defaults), turns \
                 when <= 0.95 x the thickness-adjusted bound (11.2)",
            ),
            p("r", "1", "object disc radius"),
            p("R", "0.5", "obstacle cover disc radius"),
        ]
    }

    fn build(&self, params: &FamilyParams) -> Result<Scene> {
        let a = params.positive("a")?;
        let b = params.positive("b")?;
        let length = params.positive("length")?;
        let r = params.positive("r")?;
        let big_r = params.positive("R")?;
        let t = 2.0 * r * (1.0 + super::shapes::BAR_MARGIN_FRAC);
        for (key, w) in [("a", a), ("b", b)] {
            if w < 1.5 * t {
                return Err(params.reject(key, format!("must be at least 1.5 t = {}", 1.5 * t)));
            }
            if w > 1000.0 * r {
                return Err(params.reject(key, format!("must be at most 1000 r = {}", 1000.0 * r)));
            }
        }
        if length < 2.0 * t {
            return Err(params.reject("length", format!("must be at least 2 t = {}", 2.0 * t)));
        }
        if length > 100.0 * a.max(b) {
            return Err(params.reject(
                "length",
                format!("must be at most 100 max(a, b) = {}", 100.0 * a.max(b)),
            ));
        }
        let bar = Bar::by_length(length, r, 1.5 * r);
        let blocked = length >= (1.0 + MARGIN) * ladder_bound(a, b);
        let turns = length <= (1.0 - MARGIN) * ladder_bound(a - t, b - t);
        let leg = length + a.max(b) + 2.0 * r;
        let w = (4.0 * big_r).max(2.0 * t);
        let top = a + leg;
        let polygons = vec![
            Polygon::rect(-leg - w, -w, b + w, 0.0),
            Polygon::rect(b, -w, b + w, top + w),
            Polygon::rect(-w, top, b + w, top + w),
            Polygon::rect(-leg - w, -w, -leg, a + w),
            Polygon::new(vec![
                P2::new(-leg - w, a),
                P2::new(0.0, a),
                P2::new(0.0, top + w),
                P2::new(-w, top + w),
                P2::new(-w, a + w),
                P2::new(-leg - w, a + w),
            ]),
        ];
        let known = blocked || turns;
        let (la, lb) = if known {
            (Some("legA"), Some("legB"))
        } else {
            (None, None)
        };
        let mut regions = vec![region("outside", false)];
        let mut connected = Vec::new();
        if known {
            regions.push(region("legA", true));
            regions.push(region("legB", true));
            if turns {
                connected.push(["legA".to_string(), "legB".to_string()]);
            }
        }
        let half = 0.5 * length;
        let probes = vec![
            probe("legA-far", -leg + half + 0.5 * r, 0.5 * a, 0.0, la),
            probe("legA-near", -half - 0.5 * r, 0.5 * a, 0.0, la),
            probe("legB-near", 0.5 * b, a + half + 0.5 * r, FRAC_PI_2, lb),
            probe("legB-far", 0.5 * b, top - half - 0.5 * r, FRAC_PI_2, lb),
            probe(
                "out-a",
                -w - 0.5 * leg,
                a + w + 0.5 * leg,
                0.0,
                Some("outside"),
            ),
            probe("out-b", -0.5 * leg, -w - 3.0 * r, 0.0, Some("outside")),
        ];
        assemble(
            self.name(),
            params,
            Parts {
                polygons,
                explicit: Vec::new(),
                big_r,
                bar,
                probes,
                regions,
                connected,
                bounds_margin: 5.0 * r,
            },
            0.01 * r,
        )
    }
}
