//! Narrow passages (METHOD.md section 3, "Narrow passages"): for a pair of probes, an interval
//! `[width_lower, width_upper]` that contains the width of the widest passage between them
//! (the largest clearance any path between them keeps), and the same for each probe's way out.
//!
//! - Upper bound, slice method: one build with the delta-filtration (`slice::filtration`)
//!   answers every pair at once.
//! - Upper bound, any method: bisection on `grow` with repeated builds ([`bisect`]); a build
//!   that proves the pair disconnected (the probe caged) at `grow = delta` bounds the width by
//!   delta.
//! - Lower bound: a checked witness path for the object grown by delta, bisected on delta.

pub mod bisect;

use crate::collision::BallModel;
use crate::error::{Error, Result};
use crate::geometry::Pose;
use crate::method::Params;
use crate::scene::Scene;
use crate::truth::WitnessOptions;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Instant;

/// The name of the far end of an escape pair.
pub const INFINITY: &str = "infinity";

/// Where the passage that decided an upper bound is narrowest: the configuration of the join
/// (or edge) whose threshold decided it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bottleneck {
    /// The slice of the join (the first of the two slices of a cross-slice join).
    pub slice: Option<usize>,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    /// What decided it: "edge", "triangle", "join", "hull" (the way out), "probe" (the
    /// probe's own clearance), "bisection".
    pub kind: String,
}

/// What is known about one pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PairStatus {
    /// `width_lower` (maybe unknown) and `width_upper` bound the width.
    Interval,
    /// Not connected even at delta = 0: certified disconnected (or caged), no width.
    Disconnected,
    /// A probe is in collision.
    Collision,
}

/// The width interval of one pair of probes (`b` = [`INFINITY`] for the way out).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairWidth {
    pub a: String,
    pub b: String,
    pub status: PairStatus,
    /// Largest delta with a checked witness path for the object grown by delta; `None` when
    /// unknown (no witness within the budget).
    pub width_lower: Option<f64>,
    /// Certified upper bound on the width: 0 when `status` is `disconnected` (no passage at
    /// all), `None` in collision.
    pub width_upper: Option<f64>,
    /// "filtration" (one slice build) or "bisection" (repeated builds).
    pub upper_source: String,
    pub bottleneck: Option<Bottleneck>,
    /// The designed width of the passage, where the scene states one.
    pub designed_width: Option<f64>,
    /// Wall time spent on this pair's bounds, in milliseconds (shared builds counted once, in
    /// the report).
    pub time_ms: f64,
}

/// Options of a passages run.
#[derive(Clone, Debug)]
pub struct PassageOptions {
    pub method: String,
    /// `--set KEY=VALUE` pairs for the method (not `grow`: the bisection sets it).
    pub params: BTreeMap<String, String>,
    /// Pairs of probe names; `None`: every pair of probes.
    pub pairs: Option<Vec<[String; 2]>>,
    /// Also each probe's way out.
    pub escape: bool,
    /// Bisection stops when the interval is narrower than this times the probe clearance cap.
    pub rel_tol: f64,
    /// Builds the upper-bound bisection may spend per pair.
    pub max_builds: usize,
    /// Witness searches the lower-bound bisection may spend per pair.
    pub max_witnesses: usize,
    /// Seconds per witness search.
    pub witness_time: f64,
    /// The geometry the lower bound's witnesses are checked against: the ball model (the
    /// default; the interval then holds the ball model's width, and the upper bound also
    /// bounds the polygons' width, which is at most the ball model's) or the polygons (the
    /// lower bound then holds for the real geometry too).
    pub lower_geometry: crate::truth::Geometry,
    /// Slice method only: use bisection by rebuilds instead of the one-build filtration.
    pub force_bisection: bool,
    pub threads: usize,
    pub seed: u64,
}

impl Default for PassageOptions {
    fn default() -> Self {
        PassageOptions {
            method: "slice".to_string(),
            params: BTreeMap::new(),
            pairs: None,
            escape: false,
            rel_tol: 1e-3,
            max_builds: 24,
            max_witnesses: 10,
            witness_time: 1.0,
            lower_geometry: crate::truth::Geometry::Ball,
            force_bisection: false,
            threads: 1,
            seed: 1,
        }
    }
}

/// Everything a passages run reports.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PassagesReport {
    pub scene: String,
    pub method: String,
    /// The method's resolved parameters (at grow = 0).
    pub params: Params,
    /// The passages run's own settings (tolerance, budgets, lower-bound geometry, seed).
    #[serde(default)]
    pub settings: Params,
    pub pairs: Vec<PairWidth>,
    /// Builds made for the upper bounds (1 for the filtration).
    pub builds: usize,
    /// Time of the upper bounds (filtration build, or all bisection builds), milliseconds.
    pub upper_ms: f64,
    /// Time of the witness bisections, milliseconds.
    pub lower_ms: f64,
    pub time_ms: f64,
}

/// The probe pairs a run answers: `(a, Some(b))` by probe index, `(a, None)` for a way out.
fn resolve_pairs(scene: &Scene, opts: &PassageOptions) -> Result<Vec<(usize, Option<usize>)>> {
    let index = |name: &str| -> Result<usize> {
        scene
            .probes
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = scene.probes.iter().map(|p| p.name.as_str()).collect();
                Error::Other(format!(
                    "scene `{}`: no probe named `{name}` (probes: {})",
                    scene.name,
                    if known.is_empty() {
                        "none".to_string()
                    } else {
                        known.join(", ")
                    }
                ))
            })
    };
    let n = scene.probes.len();
    let mut out = Vec::new();
    match &opts.pairs {
        Some(list) => {
            for [a, b] in list {
                let ia = index(a)?;
                if b == INFINITY {
                    out.push((ia, None));
                } else {
                    out.push((ia, Some(index(b)?)));
                }
            }
        }
        None => {
            for a in 0..n {
                for b in a + 1..n {
                    out.push((a, Some(b)));
                }
            }
        }
    }
    if opts.escape {
        for a in 0..n {
            if !out.contains(&(a, None)) {
                out.push((a, None));
            }
        }
    }
    Ok(out)
}

/// Width intervals of probe pairs (and ways out) of a scene; see the module documentation.
pub fn compute(scene: &Scene, opts: &PassageOptions) -> Result<PassagesReport> {
    let t0 = Instant::now();
    if let Some(v) = opts.params.get("grow") {
        return Err(Error::BadMethodParameter {
            method: opts.method.clone(),
            key: "grow".into(),
            value: v.clone(),
            reason: "passages sets grow itself (the bisection's delta); leave it out".into(),
        });
    }
    let method = crate::solve::method(&opts.method)?;
    let params = method.prepare(scene, &opts.params)?.resolved_params();
    let pairs = resolve_pairs(scene, opts)?;
    let poses: Vec<Pose> = scene.probes.iter().map(|p| p.pose).collect();
    let ball = BallModel::new(scene);
    let tol = scene.tolerance();
    let clearance: Vec<f64> = poses.iter().map(|p| ball.signed_distance(p)).collect();
    let name = |i: Option<usize>| match i {
        Some(i) => scene.probes[i].name.clone(),
        None => INFINITY.to_string(),
    };
    let mut rows: Vec<PairWidth> = pairs
        .iter()
        .map(|&(a, b)| PairWidth {
            a: name(Some(a)),
            b: name(b),
            status: PairStatus::Interval,
            width_lower: None,
            width_upper: None,
            upper_source: String::new(),
            bottleneck: None,
            designed_width: None,
            time_ms: 0.0,
        })
        .collect();
    let in_collision = |i: usize| !(clearance[i].is_finite() && clearance[i] >= tol);
    let tu = Instant::now();
    let mut builds = 0;
    if opts.method == "slice" && !opts.force_bisection {
        let (sol, f) = crate::slice::SlicePrepared::new(scene, &opts.params)?
            .build_with_filtration(opts.threads)?;
        builds = 1;
        let w = f.widths(&sol, &poses);
        let n = poses.len();
        for (row, &(a, b)) in rows.iter_mut().zip(&pairs) {
            let bi = b.unwrap_or(n);
            row.upper_source = "filtration".into();
            if w.collision[a] || b.is_some_and(|b| w.collision[b]) {
                row.status = PairStatus::Collision;
                continue;
            }
            match w.bound[a][bi] {
                None => {
                    row.status = PairStatus::Disconnected;
                    row.width_upper = Some(0.0);
                }
                Some((t, d)) => {
                    row.width_upper = Some(t);
                    row.bottleneck = Some(Bottleneck {
                        slice: Some(d.slice),
                        x: d.x,
                        y: d.y,
                        theta: d.theta,
                        kind: d.kind.name().into(),
                    });
                }
            }
        }
    } else {
        for (row, &(a, b)) in rows.iter_mut().zip(&pairs) {
            let t = Instant::now();
            row.upper_source = "bisection".into();
            if in_collision(a) || b.is_some_and(in_collision) {
                row.status = PairStatus::Collision;
                continue;
            }
            let cap = b.map_or(clearance[a], |b| clearance[a].min(clearance[b]));
            let u = bisect::upper_by_bisection(
                scene,
                &opts.method,
                &opts.params,
                &poses[a],
                b.map(|b| &poses[b]),
                cap,
                opts.rel_tol,
                opts.max_builds,
                opts.threads,
            )?;
            builds += u.builds;
            if u.proved_at_zero {
                row.status = PairStatus::Disconnected;
                row.width_upper = Some(0.0);
            } else {
                row.width_upper = Some(u.width_upper);
            }
            row.time_ms += t.elapsed().as_secs_f64() * 1e3;
        }
    }
    let upper_ms = tu.elapsed().as_secs_f64() * 1e3;
    let tl = Instant::now();
    let witness = WitnessOptions::default()
        .with_seed(opts.seed)
        .with_max_time(opts.witness_time);
    for (row, &(a, b)) in rows.iter_mut().zip(&pairs) {
        let Some(upper) = row
            .width_upper
            .filter(|_| row.status == PairStatus::Interval)
        else {
            continue;
        };
        let t = Instant::now();
        let l = bisect::lower_by_witness(
            scene,
            opts.lower_geometry,
            &poses[a],
            b.map(|b| &poses[b]),
            upper,
            opts.rel_tol,
            opts.max_witnesses,
            &witness,
        );
        row.width_lower = l.width_lower;
        row.time_ms += t.elapsed().as_secs_f64() * 1e3;
    }
    let lower_ms = tl.elapsed().as_secs_f64() * 1e3;
    use crate::method::ParamValue;
    let mut settings = Params::new();
    settings.insert("rel_tol".into(), ParamValue::Float(opts.rel_tol));
    settings.insert("max_builds".into(), ParamValue::Int(opts.max_builds as i64));
    settings.insert(
        "max_witnesses".into(),
        ParamValue::Int(opts.max_witnesses as i64),
    );
    settings.insert("witness_time".into(), ParamValue::Float(opts.witness_time));
    settings.insert(
        "lower_geometry".into(),
        ParamValue::Str(opts.lower_geometry.name().into()),
    );
    settings.insert(
        "upper".into(),
        ParamValue::Str(
            if opts.method == "slice" && !opts.force_bisection {
                "filtration"
            } else {
                "bisection"
            }
            .into(),
        ),
    );
    settings.insert("escape".into(), ParamValue::Bool(opts.escape));
    settings.insert("threads".into(), ParamValue::Int(opts.threads as i64));
    settings.insert("seed".into(), ParamValue::Int(opts.seed as i64));
    Ok(PassagesReport {
        scene: scene.name.clone(),
        method: opts.method.clone(),
        params,
        settings,
        pairs: rows,
        builds,
        upper_ms,
        lower_ms,
        time_ms: t0.elapsed().as_secs_f64() * 1e3,
    })
}
