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
//! **Designed width** (escapes only; `inside` - `infinity` and `inside` - `outside`, ball
//! model; [`super::widths`]): the widest way out is through an opening along its centre
//! line, which keeps `gap / 2 - r` plus the cover's inset of the face discs (measured on the
//! scene's discs, the largest over the openings); no path keeps more, since every disc centre
//! crosses a cross-section of some opening where both faces have a disc. Polygons:
//! `(gap - t) / 2`. Stated only while it is below the clearance the inside probes keep on
//! their way to the centre and while the bar turns there (the nearest wall disc minus the
//! farthest object point from the ring's centre), and below the outside probes' clearance
//! (from them the bar moves straight away from the ring, its clearance growing).
//!
//! Designed truth is given only outside the band `0.9 t <= gap <= 1.1 t`: inside it the probes
//! at the centre carry no region and the truth lists only the outside (the designer claims
//! nothing there). With the defaults (`gap = 1`, `r = 1`: `gap = 0.49 t`) the object is caged.

use super::shapes::{annular_sector, assemble, probe, region, Bar, Parts};
use super::widths::{straight_passage, PassageWidth, StraightPassage};
use super::{Family, FamilyParam, FamilyParams};
use crate::collision::BallModel;
use crate::error::Result;
use crate::geometry::{Polygon, P2, V2};
use crate::scene::{DesignedWidth, Scene};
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
                bounds_margin: 2.0 * (far - outer),
            },
            0.01 * r,
        )?;
        if escapes {
            let h = 0.5 * gap;
            let (u0, u1) = (
                (inner * inner - h * h).sqrt(),
                (outer * outer - h * h).sqrt(),
            );
            let mut best: Option<PassageWidth> = None;
            for k in 0..gaps {
                let a = phase + TAU * k as f64 / gaps as f64;
                let axis = V2::new(a.cos(), a.sin());
                let passage = StraightPassage {
                    centre: P2::origin() + axis * (0.5 * (u0 + u1)),
                    axis,
                    half_width: h,
                    half_length: 0.5 * (u1 - u0),
                };
                let Some(w) = straight_passage(&scene.obstacles.discs, &passage, r) else {
                    best = None;
                    break;
                };
                // The widest way out: the largest over the openings, on both sides.
                best = Some(match best {
                    None => w,
                    Some(b) => PassageWidth {
                        lower: b.lower.max(w.lower),
                        upper: b.upper.max(w.upper),
                    },
                });
            }
            if let Some(w) = best.and_then(|b| b.stated(h)) {
                if let Some(dw) = escape_width(&scene, w, h, gap, t) {
                    scene.designed_widths.extend(dw);
                }
            }
        }
        Ok(scene)
    }
}

/// The ring's designed widths when the opening of width `w` is the bottleneck (see the
/// module doc): below the inside probes' and the turning clearance, and the outside probes'.
fn escape_width(scene: &Scene, w: f64, h: f64, gap: f64, t: f64) -> Option<Vec<DesignedWidth>> {
    // Nearest wall disc boundary from the ring's centre.
    let near = scene
        .obstacles
        .discs
        .iter()
        .map(|d| d.center().coords.norm() - d.r)
        .fold(f64::INFINITY, f64::min);
    // Farthest object point from the ring's centre at a pose (G at the centre when turning).
    let reach = |pose: &crate::geometry::Pose| {
        scene
            .object
            .discs_at(pose)
            .iter()
            .map(|d| d.center().coords.norm() + d.r)
            .fold(0.0, f64::max)
    };
    let turning = near - reach(&crate::geometry::Pose::new(0.0, 0.0, 0.0));
    let ball = BallModel::new(scene);
    let mut inside = turning;
    let mut outside = f64::INFINITY;
    for p in &scene.probes {
        match p.region.as_deref() {
            // Clearance against the ring kept on the straight way to the centre (concave).
            Some("inside") => inside = inside.min(near - reach(&p.pose)),
            Some("outside") => outside = outside.min(ball.signed_distance(&p.pose)),
            _ => {}
        }
    }
    if !(w < inside && w < outside) {
        return None;
    }
    let derivation = format!(
        "bar along an opening's centre line: gap/2 - r = {} plus the face discs' cover inset \
         {:.3e} (measured on the discs, widest opening; no path keeps more: both faces have a \
         disc at a common cross-section); the inside keeps {inside:.4} >= it; polygons \
         (gap - t)/2",
        h - scene.object.discs.iter().map(|d| d.r).fold(0.0, f64::max),
        w - (h - scene.object.discs.iter().map(|d| d.r).fold(0.0, f64::max)),
    );
    Some(
        ["infinity", "outside"]
            .iter()
            .map(|b| DesignedWidth {
                a: "inside".into(),
                b: b.to_string(),
                width: w,
                polygon_width: Some(0.5 * (gap - t)),
                derivation: derivation.clone(),
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::build_family;
    use crate::geometry::Pose;
    use crate::truth::planner::WitnessPlanner;
    use crate::truth::Geometry;

    #[test]
    fn escaping_ring_states_its_opening() {
        // gap = 3, r = 1: gap/2 - r = 0.5 plus the inset.
        let s = build_family("ring:gap=3").unwrap();
        assert_eq!(s.designed_widths.len(), 2);
        let w = &s.designed_widths[0];
        assert_eq!((w.a.as_str(), w.b.as_str()), ("inside", "infinity"));
        assert_eq!(s.designed_widths[1].b, "outside");
        assert!(w.width - 0.5 > 0.0 && w.width - 0.5 < 1e-5, "{w:?}");
        assert!((w.polygon_width.unwrap() - 0.48).abs() < 1e-12);
        // Along the escape route (centre line of an opening, from the ring's centre to past
        // the outer radius) the bar keeps at least the width; at the faces' middle exactly.
        let planner = WitnessPlanner::new(&s, Geometry::Ball);
        // The openings' directions, recomputed as the family draws them (seed 0, 2 gaps).
        let phase = ChaCha8Rng::seed_from_u64(0).random::<f64>() * TAU / 2.0;
        let mut best_route = f64::NEG_INFINITY;
        for k in 0..2 {
            let dir = phase + TAU * k as f64 / 2.0;
            let worst = (0..=3000)
                .map(|j| {
                    let u = 12.0 * j as f64 / 3000.0;
                    planner.clearance(&Pose::new(u * dir.cos(), u * dir.sin(), dir))
                })
                .fold(f64::INFINITY, f64::min);
            best_route = best_route.max(worst);
        }
        assert!(best_route >= w.width - 1e-12, "{best_route} < {}", w.width);
        // Sampled every 4e-3 along the route: the face discs are 0.25 apart, so the sampled
        // minimum is within 1e-5 of the true one.
        assert!(best_route <= w.width + 1e-5, "{best_route} > {}", w.width);
        for p in &s.probes {
            assert!(planner.clearance(&p.pose) > w.width, "{}", p.name);
        }
    }

    #[test]
    fn caged_and_ambiguous_rings_state_nothing() {
        for spec in ["ring", "ring:gap=2.1", "ring:gaps=0", "ring:gap=5.5"] {
            let s = build_family(spec).unwrap();
            assert!(
                s.designed_widths.is_empty(),
                "{spec}: {:?}",
                s.designed_widths
            );
        }
    }
}
