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
//!
//! **Designed width** (`left` - `right`, ball model; [`super::widths`]). With `kappa > 0` the
//! bar at `theta = 0` on the mid-line keeps `(t + kappa) / 2 - r` plus the cover's inset of
//! the wall discs (about `1e-6 R`: cover discs are not tangent to the faces) from both walls,
//! and no path keeps more, since every disc centre crosses a cross-section where both walls
//! have a face disc; the value is measured on the scene's discs and stated only when the two
//! sides agree. Polygons: `kappa / 2` (the bar's inscribed disc, diameter `t`, crosses the
//! passage's middle). The probes reach the mid-line with more clearance (the bar turns about
//! a room's centre with `2 r`, the probes keep at least `1.5 r`), so the width is stated only
//! while it is at most [`WIDTH_MAX_FRAC`]` r`; for `kappa < 0` none is stated (the polygons are
//! blocked; the ball model, thinner by `0.02 r` on each side, may still pass).

use super::shapes::{assemble, probe, region, Bar, Parts};
use super::widths::{straight_passage, StraightPassage};
use super::{Family, FamilyParam, FamilyParams};
use crate::error::Result;
use crate::geometry::{Polygon, P2, V2};
use crate::scene::{DesignedWidth, Scene};
use std::f64::consts::FRAC_PI_2;

/// No truth when `|kappa| < KAPPA_MIN_FRAC * t`.
pub const KAPPA_MIN_FRAC: f64 = 1e-3;
/// Designed widths are stated only up to this many `r` (the probes keep at least `1.5 r`).
pub const WIDTH_MAX_FRAC: f64 = 1.4;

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
        let mut scene = assemble(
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
        )?;
        if known && kappa > 0.0 {
            let passage = StraightPassage {
                centre: P2::new(room + 0.5 * length, ym),
                axis: V2::new(1.0, 0.0),
                half_width: 0.5 * width,
                half_length: 0.5 * length,
            };
            let measured = straight_passage(&scene.obstacles.discs, &passage, r);
            if let Some(w) = measured.and_then(|m| m.stated(0.5 * width)) {
                if w <= WIDTH_MAX_FRAC * r {
                    scene.designed_widths.push(DesignedWidth {
                        a: "left".into(),
                        b: "right".into(),
                        width: w,
                        polygon_width: Some(0.5 * kappa),
                        derivation: format!(
                            "bar at theta = 0 on the passage's mid-line y = {ym}: (t + kappa)/2 - r \
                             = {} plus the wall discs' cover inset {:.3e} (measured on the discs; \
                             no path keeps more: both walls have a face disc at a common \
                             cross-section); polygons kappa/2",
                            0.5 * width - r,
                            w - (0.5 * width - r)
                        ),
                    });
                }
            }
        }
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::build_family;
    use crate::geometry::Pose;
    use crate::truth::planner::WitnessPlanner;
    use crate::truth::Geometry;

    fn width(spec: &str) -> DesignedWidth {
        let s = build_family(spec).unwrap();
        assert_eq!(s.designed_widths.len(), 1, "{spec}");
        s.designed_widths[0].clone()
    }

    #[test]
    fn corridor_widths_at_three_kappas() {
        // r = 1, t = 2.04: (t + kappa)/2 - r = 0.02 + kappa/2, plus an inset of about 1e-6 R.
        for (kappa, nominal) in [(0.25, 0.145), (1.0, 0.52), (2.0, 1.02)] {
            let w = width(&format!("corridor:kappa={kappa}"));
            assert_eq!((w.a.as_str(), w.b.as_str()), ("left", "right"));
            let inset = w.width - nominal;
            assert!(inset > 0.0 && inset < 1e-5, "kappa {kappa}: {w:?}");
            assert_eq!(w.polygon_width, Some(0.5 * kappa));
        }
        // Other radii scale: r = 2, R = 1, kappa = 1: 0.04 + 0.5.
        let w = width("corridor:kappa=1,r=2,R=1");
        assert!((w.width - 0.54).abs() < 1e-5, "{w:?}");
    }

    #[test]
    fn blocked_ambiguous_and_wide_corridors_state_nothing() {
        for spec in [
            "corridor:kappa=-0.5",
            "corridor:kappa=0.001",
            "corridor:kappa=3.5",
        ] {
            let s = build_family(spec).unwrap();
            assert!(s.designed_widths.is_empty(), "{spec}");
        }
    }

    /// The bar on the mid-line at the passage's middle (a face sample's cross-section) has
    /// ball clearance equal to the width; along the whole mid-line it keeps at least it; the
    /// probes keep more.
    #[test]
    fn bottleneck_pose_has_the_width_as_clearance() {
        for kappa in [0.25, 1.0, 2.0] {
            let s = build_family(&format!("corridor:kappa={kappa}")).unwrap();
            let w = s.designed_widths[0].width;
            let planner = WitnessPlanner::new(&s, Geometry::Ball);
            let (room, length, ym) = (12.0, 10.0, 6.0);
            let mid = planner.clearance(&Pose::new(room + 0.5 * length, ym, 0.0));
            assert!((mid - w).abs() < 1e-9, "kappa {kappa}: {mid} vs {w}");
            // From one room's centre to the other's on the mid-line.
            for k in 0..=2000 {
                let x = 6.0 + (room + length) * k as f64 / 2000.0;
                let c = planner.clearance(&Pose::new(x, ym, 0.0));
                assert!(c >= w - 1e-12, "kappa {kappa}: x {x}: {c} < {w}");
            }
            for p in &s.probes {
                assert!(planner.clearance(&p.pose) > w, "{}", p.name);
            }
        }
    }
}
