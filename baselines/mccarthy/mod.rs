//! Baseline: McCarthy-style sampled alpha shape in (x, y, theta) (McCarthy, Bretl and
//! Hutchinson, "Proving path non-existence using sampling and alpha shapes", ICRA 2012;
//! METHOD.md section 4).
//!
//! Pipeline (one module per stage):
//! 1. [`sampling`]: seeded samples of `(x, y, theta)` over the obstacle discs' bounding box
//!    grown by the object's `diam` (so the box's sides are collision-free, and every pose
//!    outside it is free and joined to infinity) times `[0, 2 pi)`.
//! 2. [`depth`]: for each sample in collision (ball model, R-tree), a certified penetration
//!    `pd` (by default the depth in the union of grown obstacle discs; `depth=pair` for the
//!    max pair overlap that METHOD.md names); in the lifted metric `(x, y, rho theta)` the open ball of radius `pd / sqrt(2)` is
//!    in collision, because every object point moves at most
//!    `|dt| + 2 sin(|dth| / 2) rho <= |dt| + rho |dth| <= sqrt(2) |(dt, rho dth)|`; we keep
//!    `pd / sqrt(2) - tol`. Free samples get radius 0.
//! 3. [`delaunay`]: our own Bowyer-Watson on exact predicates, of the lifted samples, their
//!    copies across the theta seam and the box corners.
//! 4. [`complex`]: tetrahedra covered by their vertex balls ([`coverage`], sound for unequal
//!    radii) are dropped, faces covered by theirs are blocked, the rest is joined by
//!    union-find, seam planes matched, and whatever reaches the box's sides is infinity.
//!
//! A probe is caged iff its component is not infinity's; two probes are disconnected iff
//! their components differ (see [`complex`] for why both are sound).

pub mod complex;
pub mod coverage;
pub mod delaunay;
pub mod depth;
pub mod sampling;

use crate::collision::BallModel;
use crate::error::{Error, Result};
use crate::geometry::{wrap_angle, Bounds, Pose};
use crate::method::{
    ComponentInfo, Location, Method, ParamReader, ParamSpec, ParamValue, Params, Prepared,
    Solution, VolumeBounds,
};
use crate::scene::Scene;
use complex::{Complex, ComplexOptions, LiftedBox, LiftedLocation, LiftedPoints, Seam};
use depth::{Depth, Penetration};
use rayon::prelude::*;
use sampling::{sample_box, Sampler};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::time::Instant;

const NAME: &str = "mccarthy";
/// Default sample count: `paper:R=4` in about a second on one core.
pub const DEFAULT_SAMPLES: usize = 50_000;
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Seam copy layer thickness, in mean sample spacings.
pub const SEAM_MARGIN_SPACINGS: f64 = 2.0;

/// The McCarthy-style baseline (settings come from parameters; construct with `default()`).
#[derive(Clone, Copy, Debug, Default)]
pub struct McCarthyMethod {
    _private: (),
}

/// Resolved settings.
#[derive(Clone, Debug, PartialEq)]
pub struct McCarthySettings {
    pub samples: usize,
    pub seed: u64,
    pub sampler: Sampler,
    pub seam: Seam,
    pub depth: Depth,
    /// Relative tolerance; `tol = tolerance x scene scale`.
    pub tolerance: f64,
    pub tol: f64,
    /// The lifting factor: `rho`, or `0.1 diam` for an object whose discs are all centred at G
    /// (any value `>= rho` is sound).
    pub rho_lift: f64,
    /// Sampled footprint (collision-free on its sides).
    pub footprint: Bounds,
    /// Thickness of the seam copy layers (lifted units).
    pub seam_margin: f64,
    /// Every object disc grown by this much (`r_i + grow`; see the `grow` parameter).
    pub grow: f64,
}

/// Prepared on one scene.
pub struct McCarthyPrepared {
    pub settings: McCarthySettings,
    pen: Penetration,
    ball: BallModel,
}

impl McCarthyMethod {
    fn specs() -> Vec<ParamSpec> {
        vec![
            ParamSpec {
                key: "samples",
                default: Some(ParamValue::Int(DEFAULT_SAMPLES as i64)),
                doc: "number of (x, y, theta) samples (seam copies and the 8 box corners come on top)",
            },
            ParamSpec {
                key: "seed",
                default: Some(ParamValue::Int(0)),
                doc: "seed of the samples (ChaCha8) and of the Delaunay insertion order",
            },
            ParamSpec {
                key: "sampler",
                default: Some(ParamValue::Str("uniform".into())),
                doc: "uniform (ChaCha8) or halton (bases 2, 3, 5, seeded shift)",
            },
            ParamSpec {
                key: "seam",
                default: Some(ParamValue::Str("periodic".into())),
                doc: "periodic: theta wraps (seam planes matched); open: ablation, the seam counts as an exit (sound, loses cages that need a full turn)",
            },
            ParamSpec {
                key: "depth",
                default: Some(ParamValue::Str("union".into())),
                doc: "certified penetration: union = depth of each object disc centre in the union of grown obstacle discs (within r + R_max); pair = METHOD.md's max pair overlap r_i + R_j - |c_i - X_j| (much smaller with sparse cover discs)",
            },
            ParamSpec {
                key: "tolerance",
                default: Some(ParamValue::Float(DEFAULT_TOLERANCE)),
                doc: "relative tolerance; the absolute one (tolerance x scene scale: bounds diagonal + 1e-5 x largest coordinate magnitude) is taken off every collision radius and added to every overlap test",
            },
            ParamSpec {
                key: "grow",
                default: Some(ParamValue::Float(0.0)),
                doc: "grow every object disc by DELTA >= 0 (r_i + DELTA): certificates then hold for the object offset by DELTA; penetration depths and the query collision test use the grown discs, the footprint grows by DELTA more, the lifting factor rho_lift stays that of the object as given",
            },
        ]
    }

    /// Resolves the parameters against a scene.
    pub fn settings(scene: &Scene, given: &BTreeMap<String, String>) -> Result<McCarthySettings> {
        let rd = ParamReader {
            method: NAME,
            given,
        };
        rd.check_known(&Self::specs())?;
        let refuse = |reason: String| Error::Refused {
            method: NAME.to_string(),
            scene: scene.name.clone(),
            reason,
        };
        let samples = rd.usize("samples")?.unwrap_or(DEFAULT_SAMPLES);
        if samples == 0 {
            return Err(rd.reject("samples", 0, "must be at least 1"));
        }
        if let Err(e) = crate::limits::check_count(
            "McCarthy samples",
            "samples",
            samples as f64,
            crate::limits::BYTES_PER_SAMPLE,
        ) {
            return Err(rd.reject("samples", samples, e));
        }
        let seed = rd.u64("seed")?.unwrap_or(0);
        let sampler = match rd.choice("sampler", &["uniform", "halton"])?.as_deref() {
            Some("halton") => Sampler::Halton,
            _ => Sampler::Uniform,
        };
        let seam = match rd.choice("seam", &["periodic", "open"])?.as_deref() {
            Some("open") => Seam::Open,
            _ => Seam::Periodic,
        };
        let depth = match rd.choice("depth", &["union", "pair"])?.as_deref() {
            Some("pair") => Depth::Pair,
            _ => Depth::Union,
        };
        let tolerance = rd.positive_f64("tolerance")?.unwrap_or(DEFAULT_TOLERANCE);
        let grow = match rd.f64("grow")? {
            Some(g) if g < 0.0 => return Err(rd.reject("grow", g, "must be >= 0")),
            Some(g) => g,
            None => 0.0,
        };
        let object = &scene.object;
        if object.discs.is_empty() {
            return Err(refuse("the object has no discs".into()));
        }
        let finite = |d: &crate::geometry::Disc| {
            d.r > 0.0 && d.x.is_finite() && d.y.is_finite() && d.r.is_finite()
        };
        if let Some((i, d)) = object.discs.iter().enumerate().find(|(_, d)| !finite(d)) {
            return Err(refuse(format!(
                "object disc {i} = {d:?} is not a finite disc of positive radius"
            )));
        }
        if let Some((j, d)) = scene
            .obstacles
            .discs
            .iter()
            .enumerate()
            .find(|(_, d)| !finite(d))
        {
            return Err(refuse(format!(
                "obstacle disc {j} = {d:?} is not a finite disc of positive radius"
            )));
        }
        // The ball model's obstacles only: outside their box grown by `diam` (+ `grow`: the
        // grown object reaches that much farther) every pose is free and joined to infinity
        // (the outside of a rectangle is connected and unbounded).
        let mut b = Bounds::empty();
        for d in &scene.obstacles.discs {
            b.include_disc(d);
        }
        if b.is_empty() {
            b = scene.bounds;
        }
        if b.is_empty() {
            return Err(refuse("the scene has no obstacles and empty bounds".into()));
        }
        let diam = object.diam();
        let tol = tolerance * scene.scale();
        let footprint = b.grown((diam + grow) * (1.0 + 1e-6) + tol);
        let rho = object.rho();
        let rho_lift = if rho > 1e-6 * diam { rho } else { 0.1 * diam };
        let period = TAU * rho_lift;
        let volume = footprint.width() * footprint.height() * period;
        let spacing = (volume / samples as f64).cbrt();
        let seam_margin = (SEAM_MARGIN_SPACINGS * spacing).min(0.5 * period);
        Ok(McCarthySettings {
            samples,
            seed,
            sampler,
            seam,
            depth,
            tolerance,
            tol,
            rho_lift,
            footprint,
            seam_margin,
            grow,
        })
    }
}

impl Method for McCarthyMethod {
    fn name(&self) -> &'static str {
        NAME
    }

    fn description(&self) -> &'static str {
        "sampled (x, y, theta), certified collision balls, 3-D Delaunay, covered cells dropped (McCarthy et al. 2012)"
    }

    fn parameters(&self) -> Vec<ParamSpec> {
        Self::specs()
    }

    fn prepare(
        &self,
        scene: &Scene,
        given: &BTreeMap<String, String>,
    ) -> Result<Box<dyn Prepared>> {
        Ok(Box::new(McCarthyPrepared::new(scene, given)?))
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

impl McCarthyPrepared {
    pub fn new(scene: &Scene, given: &BTreeMap<String, String>) -> Result<McCarthyPrepared> {
        let settings = McCarthyMethod::settings(scene, given)?;
        // The grown object's discs: a certified penetration of them keeps the grown object in
        // collision under any motion moving each disc centre less than it, and the centres
        // move no more than with `rho` of the object as given (the lifting factor).
        let object = scene.object.grown_discs(settings.grow);
        Ok(McCarthyPrepared {
            pen: Penetration::new(
                &scene.obstacles.discs,
                &object,
                settings.depth,
                settings.tol,
            ),
            ball: BallModel::from_discs(scene.obstacles.discs.clone(), object),
            settings,
        })
    }

    fn lifted_box(&self) -> LiftedBox {
        let s = &self.settings;
        let period = TAU * s.rho_lift;
        LiftedBox {
            lo: [s.footprint.xmin, s.footprint.ymin, -s.seam_margin],
            hi: [s.footprint.xmax, s.footprint.ymax, period + s.seam_margin],
            period,
        }
    }

    /// The timed build, returning the concrete solution.
    pub fn build_solution(self, threads: usize) -> Result<McCarthySolution> {
        let pool = crate::method::thread_pool(threads, "mccarthy")?;
        pool.install(|| self.build_in_pool())
    }

    fn build_in_pool(self) -> Result<McCarthySolution> {
        let s = self.settings.clone();
        let bx = self.lifted_box();
        let t0 = Instant::now();
        let poses = sample_box(
            s.sampler,
            s.samples,
            s.seed,
            [s.footprint.xmin, s.footprint.ymin, 0.0],
            [s.footprint.xmax, s.footprint.ymax, TAU],
        );
        let sample_ms = ms(t0);

        let t1 = Instant::now();
        let radius_at = |x: f64, y: f64, theta: f64| -> (bool, f64) {
            match self.pen.at(&Pose::new(x, y, theta)) {
                Some(pd) => (true, (pd / std::f64::consts::SQRT_2 - s.tol).max(0.0)),
                None => (false, 0.0),
            }
        };
        let hits: Vec<(bool, f64)> = poses
            .par_iter()
            .map(|p| radius_at(p[0], p[1], p[2]))
            .collect();
        let corner_radii: [f64; 8] = bx
            .corners()
            .map(|c| radius_at(c[0], c[1], c[2] / s.rho_lift).1);
        let collision_samples = hits.iter().filter(|h| h.0).count();
        let certified = hits.iter().filter(|h| h.1 > 0.0).count();
        let collision_ms = ms(t1);

        let t2 = Instant::now();
        let lifted: Vec<[f64; 3]> = poses
            .iter()
            .map(|p| [p[0], p[1], p[2] * s.rho_lift])
            .collect();
        let lp = LiftedPoints::with_seam_copies(
            lifted,
            hits.iter().map(|h| h.1).collect(),
            &bx,
            corner_radii,
        );
        let dt = delaunay::Delaunay3::new(&lp.points, s.seed)?;
        let delaunay_ms = ms(t2);

        let t3 = Instant::now();
        let cx = Complex::build(
            dt,
            &lp,
            &bx,
            &ComplexOptions {
                seam: s.seam,
                tol: s.tol,
            },
        );
        let complex_ms = ms(t3);
        Ok(McCarthySolution {
            stats: serde_json::json!({
                "samples": s.samples,
                "collision_samples": collision_samples,
                "certified_balls": certified,
                "seam_copies": lp.copies,
                "points": lp.points.len(),
                "tetrahedra": cx.stats.finite_tets,
                "free_tetrahedra": cx.stats.free_tets,
                "covered_tetrahedra": cx.stats.covered_tets,
                "blocked_faces": cx.stats.blocked_faces,
                "seam_pairs": cx.stats.seam_pairs,
                "components": cx.stats.components,
                "bounded_components": cx.stats.bounded_components,
                "walk_fallbacks": cx.triangulation().fallback_scans(),
            }),
            complex: cx,
            pen: self.pen,
            ball: self.ball,
            tol: s.tol,
            rho_lift: s.rho_lift,
            timings: vec![
                ("sample".into(), sample_ms),
                ("collision".into(), collision_ms),
                ("delaunay".into(), delaunay_ms),
                ("complex".into(), complex_ms),
            ],
        })
    }
}

impl Prepared for McCarthyPrepared {
    fn resolved_params(&self) -> Params {
        let s = &self.settings;
        let mut p = Params::new();
        p.insert("samples".into(), ParamValue::Int(s.samples as i64));
        p.insert("seed".into(), ParamValue::Int(s.seed as i64));
        p.insert("sampler".into(), ParamValue::Str(s.sampler.name().into()));
        p.insert(
            "seam".into(),
            ParamValue::Str(match s.seam {
                Seam::Periodic => "periodic".into(),
                Seam::Open => "open".into(),
            }),
        );
        p.insert("depth".into(), ParamValue::Str(s.depth.name().into()));
        p.insert("tolerance".into(), ParamValue::Float(s.tolerance));
        p.insert("tol".into(), ParamValue::Float(s.tol));
        p.insert("rho_lift".into(), ParamValue::Float(s.rho_lift));
        p.insert("seam_margin".into(), ParamValue::Float(s.seam_margin));
        p.insert("grow".into(), ParamValue::Float(s.grow));
        p.insert(
            "footprint".into(),
            ParamValue::Str(format!("{:?}", s.footprint.to_array())),
        );
        p
    }

    fn build(self: Box<Self>, threads: usize) -> Result<Box<dyn Solution>> {
        Ok(Box::new(self.build_solution(threads)?))
    }
}

/// A built McCarthy-style approximation.
pub struct McCarthySolution {
    complex: Complex,
    pen: Penetration,
    /// Every query pose is tested against the ball model first (clearance below `tol`:
    /// collision).
    ball: BallModel,
    tol: f64,
    rho_lift: f64,
    timings: Vec<(String, f64)>,
    stats: serde_json::Value,
}

impl McCarthySolution {
    pub fn complex(&self) -> &Complex {
        &self.complex
    }

    /// The lifted point of a pose (theta wrapped into `[0, 2 pi)`).
    pub fn lift(&self, pose: &Pose) -> [f64; 3] {
        [pose.x, pose.y, wrap_angle(pose.theta) * self.rho_lift]
    }
}

impl Solution for McCarthySolution {
    /// `Collision` when the ball model says so (a certified penetration, or a clearance below
    /// the tolerance); otherwise the component of the tetrahedron
    /// holding the lifted pose (main theta range), infinity outside the sampled box. A pose
    /// that is free yet inside a covered tetrahedron cannot happen (the balls are certified);
    /// should rounding ever produce one, it is given infinity's component.
    fn locate(&self, pose: &Pose) -> Location {
        let finite = pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite();
        if self.pen.at(pose).is_some() || (finite && self.ball.query_collides(pose, self.tol)) {
            return Location::Collision;
        }
        match self.complex.locate(&self.lift(pose)) {
            LiftedLocation::Covered => Location::Component(self.complex.infinity()),
            LiftedLocation::Component(c) => Location::Component(c),
        }
    }

    fn component(&self, id: usize) -> ComponentInfo {
        ComponentInfo {
            bounded: self.complex.component(id).is_some_and(|c| c.bounded),
        }
    }

    /// Upper bound: the volume, in (x, y, theta) units, of the component's free tetrahedra
    /// clipped to the main slab `0 <= rho theta <= 2 pi rho` (exact clipping of each
    /// tetrahedron by the two seam planes), divided by the lifting factor `rho`. Every free
    /// configuration of the true (ball-model) component lies in one of those tetrahedra, so
    /// this bounds the true component's volume from above, for the ball model and hence for
    /// the polygons. No free volume is certified: the lower bound is 0.
    fn volume_bounds(&self, id: usize) -> Option<VolumeBounds> {
        let c = self.complex.component(id)?;
        c.bounded.then(|| VolumeBounds {
            lower: 0.0,
            upper: c.lifted_volume / self.rho_lift,
        })
    }

    fn stage_timings(&self) -> Vec<(String, f64)> {
        self.timings.clone()
    }

    fn stats(&self) -> serde_json::Value {
        self.stats.clone()
    }
}
