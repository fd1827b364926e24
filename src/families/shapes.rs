//! Building blocks shared by the generated families: the bar object, wall rectangles,
//! annular sectors, and the final assembly of a [`Scene`] with a check that every probe is
//! free for both the ball model and the polygons.

use super::FamilyParams;
use crate::collision::BallModel;
use crate::error::{Error, Result};
use crate::geometry::{
    point_segment_distance, segments_intersect, Bounds, Disc, Polygon, Pose, P2,
};
use crate::scene::{
    CoverSettings, DesignedTruth, Object, Obstacles, Probe, ReferencePoint, Region, Scene,
    SceneSource,
};

/// The bar polygon is grown beyond the discs by this fraction of `r` on every side, so that
/// the object discs lie strictly inside the real object.
pub(crate) const BAR_MARGIN_FRAC: f64 = 0.02;

/// A bar object: `n` discs of radius `r` on the x axis, centred at the origin, inside a
/// rectangle of half-thickness `r (1 + BAR_MARGIN_FRAC)`.
#[derive(Clone, Debug)]
pub(crate) struct Bar {
    pub discs: Vec<Disc>,
    pub polygon: Polygon,
    /// Half of the rectangle's length.
    pub half_length: f64,
    /// Half of the rectangle's thickness; the bar's passing width is `2 * half_thickness`.
    pub half_thickness: f64,
}

impl Bar {
    /// `n` discs of radius `r`, centres `spacing` apart.
    pub fn by_discs(n: usize, r: f64, spacing: f64) -> Bar {
        let hh = r * (1.0 + BAR_MARGIN_FRAC);
        let span = (n.max(1) - 1) as f64 * spacing;
        let discs = (0..n.max(1))
            .map(|i| Disc::new(-0.5 * span + i as f64 * spacing, 0.0, r))
            .collect();
        let hl = 0.5 * span + hh;
        Bar {
            discs,
            polygon: Polygon::rect(-hl, -hh, hl, hh),
            half_length: hl,
            half_thickness: hh,
        }
    }

    /// A bar of total length `length` (the rectangle), discs at most `max_spacing` apart.
    pub fn by_length(length: f64, r: f64, max_spacing: f64) -> Bar {
        let hh = r * (1.0 + BAR_MARGIN_FRAC);
        let span = (length - 2.0 * hh).max(0.0);
        let n = ((span / max_spacing).ceil() as usize).max(1) + 1;
        let spacing = span / (n - 1) as f64;
        let mut bar = Bar::by_discs(n, r, spacing);
        // Keep the requested length exactly (n, spacing reproduce it up to rounding).
        let hl = 0.5 * length;
        bar.polygon = Polygon::rect(-hl, -hh, hl, hh);
        bar.half_length = hl;
        bar
    }

    /// The bar's passing width (its thickness): the smallest width over all orientations.
    pub fn thickness(&self) -> f64 {
        2.0 * self.half_thickness
    }

    /// Distance from G (the origin) to the farthest point of the polygon.
    pub fn radius(&self) -> f64 {
        self.half_length.hypot(self.half_thickness)
    }

    pub fn object(&self) -> Object {
        Object::from_input(
            self.discs.clone(),
            Some(self.polygon.clone()),
            None,
            ReferencePoint::Enclosing,
        )
    }
}

/// An annular sector between angles `a0 < a1` (radians) with radial end faces, arcs sampled
/// so that no chord is longer than `max_chord`.
pub(crate) fn annular_sector(inner: f64, outer: f64, a0: f64, a1: f64, max_chord: f64) -> Polygon {
    let n = (((a1 - a0) * outer / max_chord).ceil() as usize).max(1);
    let mut v = Vec::with_capacity(2 * n + 2);
    for k in 0..=n {
        let a = a0 + (a1 - a0) * k as f64 / n as f64;
        v.push(P2::new(outer * a.cos(), outer * a.sin()));
    }
    for k in (0..=n).rev() {
        let a = a0 + (a1 - a0) * k as f64 / n as f64;
        v.push(P2::new(inner * a.cos(), inner * a.sin()));
    }
    Polygon::new(v)
}

/// Smallest distance between the boundaries of two polygons, `0.0` when they cross or one
/// contains a vertex of the other (brute force: every edge pair).
pub(crate) fn polygon_clearance(a: &Polygon, b: &Polygon) -> f64 {
    let ba = a.bounds();
    let bb = b.bounds();
    let gap_x = (bb.xmin - ba.xmax).max(ba.xmin - bb.xmax).max(0.0);
    let gap_y = (bb.ymin - ba.ymax).max(ba.ymin - bb.ymax).max(0.0);
    let box_gap = gap_x.hypot(gap_y);
    if box_gap > 0.0 {
        // A lower bound is enough for a free answer; the exact value is not needed far away.
        return box_gap;
    }
    if b.contains(&a.vertices()[0]) || a.contains(&b.vertices()[0]) {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (p, q) in a.edges() {
        for (s, t) in b.edges() {
            if segments_intersect(&p, &q, &s, &t) {
                return 0.0;
            }
            let d = point_segment_distance(&p, &s, &t)
                .min(point_segment_distance(&q, &s, &t))
                .min(point_segment_distance(&s, &p, &q))
                .min(point_segment_distance(&t, &p, &q));
            best = best.min(d);
        }
    }
    best
}

/// Everything a family supplies to [`assemble`].
pub(crate) struct Parts {
    pub polygons: Vec<Polygon>,
    /// Obstacle discs that are part of the real geometry (e.g. door posts).
    pub explicit: Vec<Disc>,
    pub big_r: f64,
    pub bar: Bar,
    pub probes: Vec<Probe>,
    pub regions: Vec<Region>,
    pub connected: Vec<[String; 2]>,
    /// Extra room around the obstacles in the scene bounds.
    pub bounds_margin: f64,
}

pub(crate) fn probe(
    name: impl Into<String>,
    x: f64,
    y: f64,
    theta: f64,
    region: Option<&str>,
) -> Probe {
    Probe {
        name: name.into(),
        pose: Pose::new(x, y, theta),
        region: region.map(str::to_string),
    }
}

pub(crate) fn region(name: &str, bounded: bool) -> Region {
    Region {
        name: name.to_string(),
        bounded,
    }
}

/// Builds the scene and checks the family's own promises: every polygon valid, every probe
/// inside the bounds and free for the ball model and for the polygons (with `probe_margin`
/// of clearance to the obstacle polygons). A failure is a family bug, reported as an error
/// naming the family spec.
pub(crate) fn assemble(
    family: &str,
    params: &FamilyParams,
    parts: Parts,
    probe_margin: f64,
) -> Result<Scene> {
    let spec = &params.spec;
    for (i, p) in parts.polygons.iter().enumerate() {
        if let Some(problem) = p.validation_problems().first() {
            return Err(Error::Other(format!(
                "scene `{spec}`: family bug: obstacle polygon {i} is invalid: {problem}"
            )));
        }
    }
    let obstacles = Obstacles::try_new(parts.polygons, parts.explicit, parts.big_r)
        .map_err(|e| Error::Limit(format!("scene `{spec}`: {e}")))?;
    let warnings = Scene::cover_warnings(&obstacles, parts.big_r);
    let object = parts.bar.object();
    let mut bounds: Bounds = obstacles.bounds().grown(parts.bounds_margin);
    for p in &parts.probes {
        bounds.include_point(&P2::new(p.pose.x, p.pose.y));
    }
    let scene = Scene {
        name: spec.clone(),
        source: SceneSource::Family {
            family: family.to_string(),
            params: params.values.clone(),
        },
        bounds,
        obstacles,
        object,
        cover: CoverSettings {
            obstacle_radius: parts.big_r,
            object_radius: parts.bar.discs[0].r,
        },
        probes: parts.probes,
        truth: DesignedTruth {
            regions: parts.regions,
            connected: parts.connected,
        },
        warnings,
        known_paths: vec![],
        queries: vec![],
        designed_widths: vec![],
    };
    check_probes_free(&scene, probe_margin)?;
    Ok(scene)
}

/// A discs-only family scene (the explicit obstacle discs and the object discs are the real
/// geometry): bounds from the obstacles grown by 1 and the probes; probes not yet checked.
pub(crate) fn discs_scene(
    family: &str,
    params: &FamilyParams,
    obstacles: Obstacles,
    object: Object,
    cover: CoverSettings,
    probes: Vec<Probe>,
    truth: DesignedTruth,
) -> Scene {
    let mut bounds: Bounds = obstacles.bounds().grown(1.0);
    for p in &probes {
        bounds.include_point(&P2::new(p.pose.x, p.pose.y));
    }
    Scene {
        name: params.spec.clone(),
        source: SceneSource::Family {
            family: family.to_string(),
            params: params.values.clone(),
        },
        bounds,
        obstacles,
        object,
        cover,
        probes,
        truth,
        warnings: Vec::new(),
        known_paths: vec![],
        queries: vec![],
        designed_widths: vec![],
    }
}

pub(crate) fn check_probes_free(scene: &Scene, margin: f64) -> Result<()> {
    let ball = BallModel::new(scene);
    let poly = scene.object.polygon.as_ref();
    for p in &scene.probes {
        let sd = ball.signed_distance(&p.pose);
        if sd <= 0.0 {
            return Err(Error::Other(format!(
                "scene `{}`: family bug: probe `{}` collides with the ball model ({sd})",
                scene.name, p.name
            )));
        }
        if let Some(poly) = poly {
            let placed = poly.transformed(&p.pose);
            for (i, o) in scene.obstacles.polygons.iter().enumerate() {
                let c = polygon_clearance(&placed, o);
                if c <= margin {
                    return Err(Error::Other(format!(
                        "scene `{}`: family bug: probe `{}` is within {c} of obstacle polygon {i}",
                        scene.name, p.name
                    )));
                }
            }
            for (i, d) in scene.obstacles.explicit_discs.iter().enumerate() {
                let c = d.center();
                let gap = placed.boundary_distance(&c) - d.r;
                if placed.contains(&c) || gap <= margin {
                    return Err(Error::Other(format!(
                        "scene `{}`: family bug: probe `{}` is within {gap} of obstacle disc {i}",
                        scene.name, p.name
                    )));
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_discs_inside_polygon() {
        let b = Bar::by_discs(5, 5.0, 7.5);
        assert_eq!(b.discs.len(), 5);
        for d in &b.discs {
            let c = d.center();
            assert!(b.polygon.contains(&c));
            assert!(b.polygon.boundary_distance(&c) > d.r);
        }
        assert!((b.thickness() - 10.2).abs() < 1e-12);
        let l = Bar::by_length(20.0, 1.0, 1.5);
        assert!((l.half_length - 10.0).abs() < 1e-12);
        for d in &l.discs {
            assert!(l.polygon.boundary_distance(&d.center()) > d.r);
        }
    }

    #[test]
    fn clearance_of_separated_and_crossing_squares() {
        let a = Polygon::rect(0.0, 0.0, 1.0, 1.0);
        let b = Polygon::rect(0.0, 1.5, 1.0, 2.5);
        assert!((polygon_clearance(&a, &b) - 0.5).abs() < 1e-12);
        let c = Polygon::rect(0.5, 0.5, 2.0, 2.0);
        assert_eq!(polygon_clearance(&a, &c), 0.0);
        let inner = Polygon::rect(0.2, 0.2, 0.3, 0.3);
        assert_eq!(polygon_clearance(&a, &inner), 0.0);
    }

    #[test]
    fn sector_is_simple() {
        let s = annular_sector(5.0, 8.0, 0.1, 6.0, 0.5);
        assert!(s.is_valid());
    }
}
