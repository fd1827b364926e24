//! `ring`: a closed ring obstacle with `gaps` openings of width `gap`, the object inside.
//!
//! The ring is the annulus `inner <= |p| <= inner + thickness` about the origin, cut into
//! simple polygons (annular sectors with polyline arcs). Each opening is a straight strip of
//! width `gap` along a radial direction (its two faces are parallel), at angles
//! `phase + 2 pi k / gaps`, the phase drawn from `seed`. With `gaps = 0` the ring is closed:
//! three overlapping sectors.
//!
//! The object is the 5-disc bar of radius-`r` discs (thickness `t = 2.04 r`, length
//! `8.04 r`, radius about G `rho_poly = 4.15 r`).
//!
//! **The rule (polygons).** Let `t` be the bar's thickness (its smallest width, which is also
//! the diameter of its inscribed disc).
//! - `gap < t`: **caged**. The bar contains a disc of diameter `t`. To escape, that disc's
//!   centre crosses the mid-radius circle; there the disc lies within the annulus radially
//!   (the ring is at least `t` thick, checked), so it lies in the free part of the annulus, i.e.
//!   in one opening strip, which is narrower than the disc.
//! - `gap > t`: **escapes**. At the centre the bar turns freely (`rho_poly` is below the
//!   ring's inner radius, checked), aligns with an opening and slides out along its centre
//!   line with clearance `(gap - t) / 2` on each side.
//!
//! Designed truth is given only outside the band `0.9 t <= gap <= 1.1 t`: inside it the probes
//! at the centre carry no region and the truth lists only the outside (the designer claims
//! nothing there). With the defaults (`gap = 1`, `r = 1`: `gap = 0.49 t`) the object is caged.

use super::shapes::{annular_sector, assemble, probe, region, Bar, Parts};
use super::{Family, FamilyParam, FamilyParams};
use crate::error::Result;
use crate::geometry::{Polygon, P2};
use crate::scene::Scene;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{PI, TAU};

/// Designed truth only when `gap / t` is outside `[1 - AMBIGUOUS, 1 + AMBIGUOUS]`.
const AMBIGUOUS: f64 = 0.1;
/// Largest accepted number of openings.
const MAX_GAPS: usize = 32;

pub struct Ring;

/// A sector of the ring between two opening strips: from the strip at angle `a0` (its left
/// face, offset `+gap/2` along the normal) to the strip at `a1` (right face, offset `-gap/2`).
fn sector_between_strips(
    inner: f64,
    outer: f64,
    a0: f64,
    a1: f64,
    gap: f64,
    chord: f64,
) -> Polygon {
    let h = 0.5 * gap;
    let ang = |rad: f64, a: f64, side: f64| a + side * h.atan2((rad * rad - h * h).sqrt());
    let (o0, o1) = (ang(outer, a0, 1.0), ang(outer, a1, -1.0));
    let (i0, i1) = (ang(inner, a0, 1.0), ang(inner, a1, -1.0));
    let no = (((o1 - o0) * outer / chord).ceil() as usize).max(1);
    let ni = (((i1 - i0) * inner / chord).ceil() as usize).max(1);
    let mut v = Vec::with_capacity(no + ni + 2);
    for k in 0..=no {
        let a = o0 + (o1 - o0) * k as f64 / no as f64;
        v.push(P2::new(outer * a.cos(), outer * a.sin()));
    }
    for k in (0..=ni).rev() {
        let a = i0 + (i1 - i0) * k as f64 / ni as f64;
        v.push(P2::new(inner * a.cos(), inner * a.sin()));
    }
    Polygon::new(v)
}

impl Family for Ring {
    fn name(&self) -> &'static str {
        "ring"
    }

    fn description(&self) -> &'static str {
        "a ring with `gaps` straight openings of width `gap` around a 5-disc bar; caged iff \
         gap < the bar's thickness 2.04 r (truth only outside 0.9..1.1 of that)"
    }

    fn parameters(&self) -> Vec<FamilyParam> {
        let p = |key, default: &str, doc| FamilyParam {
            key,
            default: default.to_string(),
            doc,
        };
        vec![
            p(
                "gaps",
                "2",
                "number of openings (0 = closed ring), at most 32",
            ),
            p("gap", "1", "width of each opening; caged iff gap < 2.04 r"),
            p("r", "1", "object disc radius"),
            p("R", "0.5", "obstacle cover disc radius"),
            p(
                "inner",
                "6",
                "inner radius of the ring; must exceed the bar's radius 4.15 r",
            ),
            p(
                "thickness",
                "3",
                "radial thickness of the ring; at least 2.04 r",
            ),
            p("seed", "0", "seed of the openings' angular phase"),
        ]
    }

    fn build(&self, params: &FamilyParams) -> Result<Scene> {
        let gaps = params.usize("gaps")?;
        let gap = params.positive("gap")?;
        let r = params.positive("r")?;
        let big_r = params.positive("R")?;
        let inner = params.positive("inner")?;
        let thickness = params.positive("thickness")?;
        let seed = params.u64("seed")?;
        let bar = Bar::by_discs(5, r, 1.5 * r);
        let t = bar.thickness();
        // Arc chords: sag at most 1e-3 r below the nominal radii.
        let chord = (8.0 * 1e-3 * r * inner).sqrt().min(0.5 * inner);
        let sag = inner - (inner * inner - 0.25 * chord * chord).sqrt();
        if gaps > MAX_GAPS {
            return Err(params.reject("gaps", format!("must be at most {MAX_GAPS}")));
        }
        if bar.radius() + 0.05 * r >= inner - sag {
            return Err(params.reject(
                "inner",
                format!(
                    "must exceed the bar's radius {} by 0.05 r, so that it turns inside",
                    bar.radius()
                ),
            ));
        }
        if thickness < t + sag {
            return Err(params.reject(
                "thickness",
                format!(
                    "must be at least the bar's thickness {} (the caging argument needs it)",
                    t + sag
                ),
            ));
        }
        let outer = inner + thickness;
        // The arcs' chord count, before any vertex is made.
        crate::limits::check_count(
            "the ring's polygons",
            "vertices",
            2.0 * TAU * outer / chord + 8.0 * (gaps as f64 + 3.0),
            crate::limits::BYTES_PER_DISC,
        )
        .map_err(|e| params.reject(if r < 1e-2 { "r" } else { "inner" }, e))?;
        if gaps > 0 {
            if gap >= inner {
                return Err(params.reject("gap", format!("must be below the inner radius {inner}")));
            }
            let h = 0.5 * gap;
            let lost = 2.0 * h.atan2((inner * inner - h * h).sqrt());
            let arc = (TAU / gaps as f64 - lost) * inner;
            if arc < 2.0 * big_r.max(r) {
                return Err(params.reject(
                    "gaps",
                    format!(
                        "{gaps} openings of width {gap} leave sectors with an inner arc of {arc}, \
                         shorter than 2 max(R, r)"
                    ),
                ));
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let phase: f64 = if gaps > 0 {
            rng.random::<f64>() * TAU / gaps as f64
        } else {
            0.0
        };
        let polygons: Vec<Polygon> = if gaps == 0 {
            (0..3)
                .map(|k| {
                    let a0 = TAU * k as f64 / 3.0 - 0.1;
                    annular_sector(inner, outer, a0, a0 + TAU / 3.0 + 0.2, chord)
                })
                .collect()
        } else {
            (0..gaps)
                .map(|k| {
                    let a0 = phase + TAU * k as f64 / gaps as f64;
                    let a1 = a0 + TAU / gaps as f64;
                    sector_between_strips(inner, outer, a0, a1, gap, chord)
                })
                .collect()
        };
        let ratio = gap / t;
        let escapes = gaps > 0 && ratio > 1.0 + AMBIGUOUS;
        let caged = gaps == 0 || ratio < 1.0 - AMBIGUOUS;
        let inside = if caged || escapes {
            Some("inside")
        } else {
            None
        };
        let mut regions = vec![region("outside", false)];
        let mut connected = Vec::new();
        if caged {
            regions.push(region("inside", true));
        } else if escapes {
            regions.push(region("inside", false));
            connected.push(["inside".to_string(), "outside".to_string()]);
        }
        let far = outer + 2.0 * bar.radius();
        // Inside probes stay within half the turning slack of the centre.
        let k = r.min(0.8 * (inner - sag - bar.radius()));
        let probes = vec![
            probe("in-a", 0.0, 0.0, 0.0, inside),
            probe("in-b", 0.3 * k, -0.2 * k, PI / 3.0, inside),
            probe("in-c", -0.4 * k, 0.3 * k, 2.0, inside),
            probe("out-a", 0.0, far, 0.0, Some("outside")),
            probe("out-b", far, 0.0, 0.5 * PI, Some("outside")),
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
                bounds_margin: 2.0 * (far - outer),
            },
            0.01 * r,
        )
    }
}
