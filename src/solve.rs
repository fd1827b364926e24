//! Running a method on a scene: prepare (untimed), build (timed), answer the probes' queries,
//! and the one report type every method shares.

use crate::error::{Error, Result};
use crate::method::{
    cage_verdict, pair_verdict, CageVerdict, Location, Method, PairVerdict, Params, Solution,
};
use crate::scene::Scene;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;

/// Every registered method.
pub fn methods() -> Vec<Box<dyn Method>> {
    vec![
        Box::new(crate::slice::SliceMethod),
        Box::new(crate::baselines::cells::CellMethod::default()),
        Box::new(crate::baselines::mccarthy::McCarthyMethod::default()),
    ]
}

/// The method with this name.
pub fn method(name: &str) -> Result<Box<dyn Method>> {
    let all = methods();
    let known: Vec<&str> = all.iter().map(|m| m.name()).collect();
    let known = known.join(", ");
    methods()
        .into_iter()
        .find(|m| m.name() == name)
        .ok_or_else(|| Error::UnknownMethod {
            name: name.to_string(),
            known,
        })
}

/// Options of a solve run.
#[derive(Clone, Debug)]
pub struct SolveOptions {
    /// Threads the build may use (default 1).
    pub threads: usize,
    /// Compute volume bounds of the probes' bounded components (default true).
    pub volumes: bool,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            threads: 1,
            volumes: true,
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct ProbeReport {
    pub name: String,
    pub region: Option<String>,
    pub verdict: CageVerdict,
    /// The method's component id, `null` in collision.
    pub component: Option<usize>,
}

#[derive(Clone, Debug, Serialize)]
pub struct PairReport {
    pub a: String,
    pub b: String,
    pub verdict: PairVerdict,
}

#[derive(Clone, Debug, Serialize)]
pub struct ComponentReport {
    pub id: usize,
    pub bounded: bool,
    pub probes: Vec<String>,
    pub volume_upper: Option<f64>,
    pub volume_lower: Option<f64>,
}

/// The report every method run produces.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub scene: String,
    pub method: String,
    /// Every parameter that shaped the result, plus `threads`.
    pub params: Params,
    /// Milliseconds: `total` (build + volumes + queries), `build`, one key per build stage,
    /// `volume`, `query`; `prepare` is untimed preparation, not part of `total`.
    pub timing_ms: BTreeMap<String, f64>,
    /// Distinct components among the probes not in collision (the paper's "c." column).
    pub components_found: usize,
    pub probes: Vec<ProbeReport>,
    pub pairs: Vec<PairReport>,
    /// The components that hold probes.
    pub components: Vec<ComponentReport>,
    pub stats: serde_json::Value,
}

/// A finished run: the report and the solution it came from (for further queries).
pub struct Run {
    pub report: Report,
    pub solution: Box<dyn Solution>,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Runs `method` on `scene` with the user's parameters.
pub fn solve(
    scene: &Scene,
    method: &dyn Method,
    given: &BTreeMap<String, String>,
    options: &SolveOptions,
) -> Result<Run> {
    let t0 = Instant::now();
    let prepared = method.prepare(scene, given)?;
    let prepare_ms = ms(t0);
    let mut params = prepared.resolved_params();
    params.insert(
        "threads".to_string(),
        crate::method::ParamValue::Int(options.threads as i64),
    );
    let t1 = Instant::now();
    let solution = prepared.build(options.threads.max(1))?;
    let build_ms = ms(t1);

    let t2 = Instant::now();
    let locations: Vec<Location> = scene
        .probes
        .iter()
        .map(|p| solution.locate(&p.pose))
        .collect();
    let probes: Vec<ProbeReport> = scene
        .probes
        .iter()
        .zip(&locations)
        .map(|(p, &loc)| ProbeReport {
            name: p.name.clone(),
            region: p.region.clone(),
            verdict: cage_verdict(solution.as_ref(), loc),
            component: match loc {
                Location::Component(c) => Some(c),
                Location::Collision => None,
            },
        })
        .collect();
    let mut pairs = Vec::new();
    for i in 0..scene.probes.len() {
        for j in (i + 1)..scene.probes.len() {
            pairs.push(PairReport {
                a: scene.probes[i].name.clone(),
                b: scene.probes[j].name.clone(),
                verdict: pair_verdict(locations[i], locations[j]),
            });
        }
    }
    let query_ms = ms(t2);

    let mut by_component: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for (p, loc) in scene.probes.iter().zip(&locations) {
        if let Location::Component(c) = loc {
            by_component.entry(*c).or_default().push(p.name.clone());
        }
    }
    let t3 = Instant::now();
    // Components' volume bounds are independent: one per worker of the build's thread count.
    let pool = crate::method::thread_pool(options.threads, "volume bounds")?;
    let entries: Vec<(&usize, &Vec<String>)> = by_component.iter().collect();
    let components: Vec<ComponentReport> = pool.install(|| {
        entries
            .par_iter()
            .map(|&(&id, names)| {
                let bounded = solution.component(id).bounded;
                let vb = if bounded && options.volumes {
                    solution.volume_bounds(id)
                } else {
                    None
                };
                ComponentReport {
                    id,
                    bounded,
                    probes: names.clone(),
                    volume_upper: vb.map(|v| v.upper),
                    volume_lower: vb.map(|v| v.lower),
                }
            })
            .collect()
    });
    let volume_ms = ms(t3);
    let found: BTreeSet<usize> = by_component.keys().copied().collect();

    let mut timing_ms = BTreeMap::new();
    for (k, v) in solution.stage_timings() {
        timing_ms.insert(k, v);
    }
    timing_ms.insert("prepare".to_string(), prepare_ms);
    timing_ms.insert("build".to_string(), build_ms);
    timing_ms.insert("query".to_string(), query_ms);
    timing_ms.insert("volume".to_string(), volume_ms);
    timing_ms.insert("total".to_string(), build_ms + query_ms + volume_ms);

    Ok(Run {
        report: Report {
            scene: scene.name.clone(),
            method: method.name().to_string(),
            params,
            timing_ms,
            components_found: found.len(),
            probes,
            pairs,
            components,
            stats: solution.stats(),
        },
        solution,
    })
}
