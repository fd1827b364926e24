//! `corridor`: two square rooms joined by a straight passage whose width is the object's
//! passing width plus a signed margin `kappa`; the family for delta-completeness experiments
//! (METHOD.md section 3: passages blocked by a margin kappa, sweep eps).
//!
//! The object is the 5-disc bar of radius-`r` discs; its passing width is its thickness
//! `t = 2.04 r` (the rectangle's; the ball model alone would pass `2 r`). The rooms are
//! `12 r` squares (the bar, radius `4.15 r`, turns about a room's centre); the passage is
//! `length` long and `t + kappa` wide, centred on the rooms' mid-line.
//!
//! **Designed truth (polygons).**
//! - `kappa > 0`: **connected**. The bar at `theta = 0` on the mid-line slides from one room
//!   to the other with clearance `kappa / 2` above and below.
//! - `kappa < 0`: **disconnected**. The bar contains a disc of diameter `t`. Going from one
//!   room to the other, its centre crosses the passage's middle cross-section, where the
//!   dividing wall (at least `t` long, checked) spans the whole height between the outer
//!   walls except the passage; the disc would have to fit in a passage narrower than itself.
//! - `|kappa| < 1e-3 t`: no truth is given (probes carry no region): a documented margin
//!   that keeps the designer's claims away from the boundary case.

use super::shapes::{assemble, probe, region, Bar, Parts};
use super::{Family, FamilyParam, FamilyParams};
use crate::error::Result;
use crate::geometry::Polygon;
use crate::scene::Scene;
use std::f64::consts::FRAC_PI_2;

/// No truth when `|kappa| < KAPPA_MIN_FRAC * t`.
pub const KAPPA_MIN_FRAC: f64 = 1e-3;

pub struct Corridor;

impl Family for Corridor {
    fn name(&self) -> &'static str {
        "corridor"
    }

    fn description(&self) -> &'static str {
        "two rooms joined by a straight passage of width t + kappa (t = 2.04 r, the bar's \
         thickness): connected iff kappa > 0; for delta-completeness sweeps"
    }

    fn parameters(&self) -> Vec<FamilyParam> {
        let p = |key, default: &str, doc| FamilyParam {
            key,
            default: default.to_string(),
            doc,
        };
        vec![
            p(
                "kappa",
                "-0.5",
                "passage width minus the bar's thickness (negative: blocked by |kappa|); in \
                 (-0.9 t, 6 r - t]",
            ),
            p(
                "length",
                "10",
                "length of the passage (at least the bar's thickness)",
            ),
            p("r", "1", "object disc radius"),
            p("R", "0.5", "obstacle cover disc radius"),
        ]
    }

    fn build(&self, params: &FamilyParams) -> Result<Scene> {
        let kappa = params.f64("kappa")?;
        let length = params.positive("length")?;
        let r = params.positive("r")?;
        let big_r = params.positive("R")?;
        let bar = Bar::by_discs(5, r, 1.5 * r);
        let t = bar.thickness();
        let room = 12.0 * r;
        if kappa <= -0.9 * t {
            return Err(params.reject("kappa", format!("must be above -0.9 t = {}", -0.9 * t)));
        }
        if t + kappa > 0.5 * room {
            return Err(params.reject(
                "kappa",
                format!(
                    "must be at most 6 r - t = {} (half the room height)",
                    0.5 * room - t
                ),
            ));
        }
        if length < t {
            return Err(params.reject(
                "length",
                format!(
                    "must be at least the bar's thickness {t} (the blocking argument needs it)"
                ),
            ));
        }
        if length > 1000.0 * r {
            return Err(params.reject("length", format!("must be at most 1000 r = {}", 1000.0 * r)));
        }
        let width = t + kappa;
        let wall = (4.0 * big_r).max(2.0 * t);
        let xr = room + length; // right room starts
        let xe = xr + room; // right room ends
        let ym = 0.5 * room;
        let polygons = vec![
            Polygon::rect(-wall, -wall, xe + wall, 0.0),
            Polygon::rect(-wall, room, xe + wall, room + wall),
            Polygon::rect(-wall, -wall, 0.0, room + wall),
            Polygon::rect(xe, -wall, xe + wall, room + wall),
            Polygon::rect(room, -0.5 * wall, xr, ym - 0.5 * width),
            Polygon::rect(room, ym + 0.5 * width, xr, room + 0.5 * wall),
        ];
        let known = kappa.abs() >= KAPPA_MIN_FRAC * t;
        let (left, right) = if known {
            (Some("left"), Some("right"))
        } else {
            (None, None)
        };
        let mut regions = Vec::new();
        let mut connected = Vec::new();
        if known {
            regions.push(region("left", true));
            regions.push(region("right", true));
            if kappa > 0.0 {
                connected.push(["left".to_string(), "right".to_string()]);
            }
        }
        let (cl, cr) = (0.5 * room, xr + 0.5 * room);
        let d = 0.5 * r;
        let probes = vec![
            probe("left-a", cl, ym, 0.0, left),
            probe("left-b", cl - d, ym + d, FRAC_PI_2, left),
            probe("right-a", cr, ym, 0.0, right),
            probe("right-b", cr + d, ym - d, 2.0, right),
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
                bounds_margin: 2.0 * r,
            },
            0.01 * r,
        )
    }
}
