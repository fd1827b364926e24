//! `paper`: a reconstruction of the experiment of Varava, Carvalho, Pokorny, Kragic,
//! "Caging and path non-existence: a deterministic sampling-based verification algorithm"
//! (section "Experiments and Results", Tables I and II; the paper's figures are lost, so the
//! layout here is ours, designed to reproduce the pattern of Table I).
//!
//! Object: a horizontal bar, 5 discs of radius `r = 5` with centres `7.5` apart on the x axis,
//! inside a rectangle of half-extents `20.1 x 5.1` (thickness `t = 10.2`, its passing width).
//!
//! Workspace (all walls are rectangles; overlapping rectangles form the junctions):
//!
//! ```text
//!   y=82 +--------------------------------------------------------------+
//!        |                      outer wall, thickness 32                |
//!   y=50 |    +---------+ W12 +---------+  W23  +---------+             |
//!        |    | room 1  | 15  | room 2  |  25   | room 3  |  exit gap   |
//!   y=25 |    |        g12    |        g23      |        g34   -> region 4
//!        |    |         |     |         |       |         |             |
//!   y=0  |    +---------+     +---------+       +---------+             |
//!  y=-32 +--------------------------------------------------------------+
//!       x=-32  0        50 65 115      140     190       222
//! ```
//!
//! Regions 1, 2, 3 are the rooms (bounded), region 4 the outside (unbounded). The three
//! passages are gaps of width `g12`, `g23`, `g34` (defaults 6.15, 3, 3) centred at `y = 25`.
//! The exit `g34` lies between two door posts (explicit discs of radius `min(14.4, R)` centred
//! on the outer wall's mid-line, where the two wall pieces end). The whole layout is shifted
//! by [`ORIGIN`].
//!
//! **Designed truth (polygons): four mutually disconnected regions.** Every gap is at most
//! `0.9 t` (checked), and every wall is at least `15 >= t` thick. The bar contains a disc of
//! diameter `t` (its inscribed disc); to leave a room that disc's centre must cross the
//! mid-line of a wall, where the disc lies inside the wall's band and would have to fit in a
//! gap narrower than its diameter (at the exit the mid-line is solid up to the posts, whose
//! facing sides are `g34` apart). So no passage lets the real object through.
//!
//! **Why the slice method (paper mode) reproduces Table I.** A wall thinner than `2R` has
//! an empty cover (the cover is the polygon's opening by discs of radius `R`):
//! - `R = 15`: W12 (15) and W23 (25) vanish, the outer walls (32) stay: rooms 1, 2, 3 merge,
//!   region 4 stays apart: **2 components** at every eps.
//! - `R = 10`: W12 vanishes, W23 stays: {1, 2}, {3}, {4}: **3 components**.
//! - `R = 4`: every wall stays: **4 components** while no gap lets the core through.
//!
//! The core (discs of radius `r - eps`) aligned with a passage (the slice at `theta = 0`, the
//! left end of slice 0) slides through a gap of width `g` iff `g > 2 (r - eps)`: the cover
//! discs lie inside the polygons, so the cover's gap is at least `g`, and the boundary discs of
//! the end faces touch the faces, so it is exactly `g` there. Tilted slices need a wider gap.
//! With `g12 = 6.15` the 1-2 passage opens at `eps = r - g12 / 2 = 0.385 r`: closed at
//! 0.30, 0.33, 0.37 r (4 components), open at 0.40 and 0.43 r (3), as in Table I. The other
//! passages (3) would need `eps > 0.7 r`.
//!
//! **No designed width is stated.** Every door is narrower than the bar's discs (diameter
//! `2 r = 10 > 0.9 t`), so with a cover that keeps the walls the regions are disconnected for
//! the ball model too: there is no passage width, only a proof of disconnection. Where a cover
//! loses walls (`R = 15`, `R = 10`) the merged rooms' bottleneck is not a designed passage.

use super::shapes::{assemble, probe, region, Bar, Parts};
use super::{Family, FamilyParam, FamilyParams};
use crate::error::Result;
use crate::geometry::{Disc, Polygon};
use crate::scene::Scene;
use std::f64::consts::FRAC_PI_2;

/// Object disc radius.
const R_OBJ: f64 = 5.0;
/// Room side.
const ROOM: f64 = 50.0;
/// Thickness of the wall between rooms 1 and 2 (kept only by covers with `R < 7.5`).
const T12: f64 = 15.0;
/// Thickness of the wall between rooms 2 and 3 (kept by covers with `R < 12.5`).
const T23: f64 = 25.0;
/// Thickness of the outer walls (kept by covers with `R < 16`).
const T_OUT: f64 = 32.0;
/// Height of the passages' centre line.
const Y_PASS: f64 = 0.5 * ROOM;
/// The exit's door posts: explicit discs of radius `min(POST_FRAC x T_OUT, R)` on the
/// outer wall's mid-line, ending the two wall pieces, whose facing sides are exactly `g34`
/// apart. They keep the exit's width exact in the ball model whatever the cover does at the
/// pieces' end faces (see [`ORIGIN`]); their radius follows `R` so that the ball model keeps
/// (nearly) equal radii, which the slice method's unweighted Delaunay needs to stay tight.
const POST_FRAC: f64 = 0.45;
/// Where the layout's origin (the lower-left corner of room 1) is placed. It was chosen when
/// the cover lost boundary samples to rounding (fixed since, see the cover regression tests);
/// it is kept so that the probes and the published coordinates of this family stay put.
const ORIGIN: (f64, f64) = (-80.0, 0.0);
/// Largest accepted gap, as a fraction of the bar's thickness.
const MAX_GAP_FRAC: f64 = 0.9;

pub struct Paper;

impl Family for Paper {
    fn name(&self) -> &'static str {
        "paper"
    }

    fn description(&self) -> &'static str {
        "the paper's experiment: a 5-disc bar, three rooms and the outside separated by walls of \
         thickness 15, 25 and 32 with three narrow passages; R = 15 / 10 / 4 keeps 1 / 2 / 3 of \
         the wall kinds (Table I: 2 / 3 / 4 components at eps = 0.30 r)"
    }

    fn parameters(&self) -> Vec<FamilyParam> {
        vec![
            FamilyParam {
                key: "R",
                default: "4".to_string(),
                doc: "obstacle cover disc radius; the paper uses 15, 10 and 4 (must be below 16)",
            },
            FamilyParam {
                key: "g12",
                default: "6.15".to_string(),
                doc: "gap of the passage between rooms 1 and 2 (opens for the paper-mode core at \
                      eps = r - g12/2 = 0.385 r); at most 0.9 t = 9.18",
            },
            FamilyParam {
                key: "g23",
                default: "3".to_string(),
                doc: "gap of the passage between rooms 2 and 3; at most 9.18",
            },
            FamilyParam {
                key: "g34",
                default: "3".to_string(),
                doc: "gap of the exit from room 3 to the outside (region 4); at most 9.18",
            },
        ]
    }

    fn build(&self, params: &FamilyParams) -> Result<Scene> {
        let big_r = params.positive("R")?;
        if big_r >= 0.5 * T_OUT {
            return Err(params.reject(
                "R",
                format!(
                    "must be below {}: the outer walls (thickness {T_OUT}) would vanish from \
                     the cover",
                    0.5 * T_OUT
                ),
            ));
        }
        let bar = Bar::by_discs(5, R_OBJ, 1.5 * R_OBJ);
        let max_gap = MAX_GAP_FRAC * bar.thickness();
        let mut gaps = [0.0; 3];
        for (k, key) in ["g12", "g23", "g34"].iter().enumerate() {
            let g = params.positive(key)?;
            if g > max_gap {
                return Err(params.reject(
                    key,
                    format!(
                        "must be at most {max_gap} (0.9 x the bar's thickness), so that the real \
                         bar cannot pass"
                    ),
                ));
            }
            gaps[k] = g;
        }
        let [g12, g23, g34] = gaps;
        let (ox, oy) = ORIGIN;
        let x1 = ROOM; // W12 starts
        let x2 = x1 + T12 + ROOM; // W23 starts
        let x3 = x2 + T23 + ROOM; // right outer wall starts
        let xr = x3 + T_OUT;
        let (y_lo, y_hi) = (-T_OUT, ROOM + T_OUT);
        // Interior walls reach halfway into the outer walls, so their covers join.
        let (ji_lo, ji_hi) = (-0.5 * T_OUT, ROOM + 0.5 * T_OUT);
        let mut polygons = vec![
            Polygon::rect(-T_OUT, y_lo, xr, 0.0),
            Polygon::rect(-T_OUT, ROOM, xr, y_hi),
            Polygon::rect(-T_OUT, y_lo, 0.0, y_hi),
        ];
        let mut posts = Vec::new();
        // A wall from x0 to x0 + thick with a passage of width g at Y_PASS: two rectangles
        // ending at the centres of two posts (discs of radius 0.45 thick on the wall's
        // mid-line) whose facing sides are exactly g apart.
        let mut wall = |x0: f64, thick: f64, lo: f64, hi: f64, g: f64, post: bool| {
            let rp = if post {
                (POST_FRAC * thick).min(big_r)
            } else {
                0.0
            };
            let (yl, yh) = (Y_PASS - 0.5 * g - rp, Y_PASS + 0.5 * g + rp);
            polygons.push(Polygon::rect(x0, lo, x0 + thick, yl));
            polygons.push(Polygon::rect(x0, yh, x0 + thick, hi));
            if post {
                let xm = x0 + 0.5 * thick;
                posts.push(Disc::new(xm, yl, rp));
                posts.push(Disc::new(xm, yh, rp));
            }
        };
        wall(x3, T_OUT, y_lo, y_hi, g34, true);
        wall(x1, T12, ji_lo, ji_hi, g12, false);
        wall(x2, T23, ji_lo, ji_hi, g23, false);
        let polygons: Vec<Polygon> = polygons.iter().map(|p| p.translated(ox, oy)).collect();
        let posts: Vec<Disc> = posts
            .iter()
            .map(|d| Disc::new(d.x + ox, d.y + oy, d.r))
            .collect();

        let centres = [0.5 * ROOM, x1 + T12 + 0.5 * ROOM, x2 + T23 + 0.5 * ROOM];
        let yc = Y_PASS + oy;
        let mut probes = Vec::new();
        for (k, cx) in centres.iter().enumerate() {
            let reg = format!("region{}", k + 1);
            // The bar turns freely about the room centre: its radius 20.74 < ROOM / 2.
            probes.push(probe(format!("r{}a", k + 1), cx + ox, yc, 0.0, Some(&reg)));
            probes.push(probe(
                format!("r{}b", k + 1),
                cx + ox,
                yc,
                FRAC_PI_2,
                Some(&reg),
            ));
        }
        let top = y_hi + 20.0 + oy;
        probes.push(probe(
            "r4a",
            0.5 * (x1 + x2) + ox,
            top,
            0.0,
            Some("region4"),
        ));
        probes.push(probe("r4b", xr + 25.0 + ox, yc, FRAC_PI_2, Some("region4")));
        let regions = vec![
            region("region1", true),
            region("region2", true),
            region("region3", true),
            region("region4", false),
        ];
        assemble(
            self.name(),
            params,
            Parts {
                polygons,
                explicit: posts,
                big_r,
                bar,
                probes,
                regions,
                connected: Vec::new(),
                bounds_margin: 40.0,
            },
            1.0,
        )
    }
}
