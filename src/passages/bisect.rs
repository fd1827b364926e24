//! Bisection on the object's growth: an upper bound on a passage's width by repeated builds of
//! any method ([`upper_by_bisection`]), and a lower bound by witness paths at a clearance delta
//! ([`lower_by_witness`]).
//!
//! The width of the passage between `a` and `b` is the largest clearance any path from `a` to
//! `b` keeps all along (METHOD.md section 3, "Narrow passages").
//!
//! - **Upper.** A method built with `grow = d` that answers `disconnected` for (a, b) (or
//!   `caged` for a) proves that the object grown by `d` cannot go from `a` to `b`: every path
//!   comes closer than `d` to the obstacles somewhere, so the width is at most `d`. Every path
//!   starts at `a`, so the width is also at most `a`'s clearance (`cap`). The bisection keeps
//!   `hi` equal to `cap` or to a `d` with a certificate, so `width_upper = hi` is sound whether
//!   or not the method's answers are monotone in `d`; only the tightness depends on it.
//! - **Lower.** A path checked by the independent checker at clearance delta keeps clearance
//!   above delta all along, so the width exceeds delta. The bisection keeps the largest delta
//!   with a checked path; where no path is found (the budget ran out, or the passage is
//!   narrower) nothing is claimed.

use crate::error::{Error, Result};
use crate::geometry::Pose;
use crate::method::{cage_verdict, pair_verdict, CageVerdict, PairVerdict};
use crate::scene::Scene;
use crate::truth::{Geometry, WitnessOptions, WitnessPlanner};
use std::collections::BTreeMap;

/// The key of the growth parameter every method takes.
pub const GROW: &str = "grow";

/// What [`upper_by_bisection`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct UpperBisection {
    /// The build at `grow = 0` proved the pair disconnected (the probe caged): there is no
    /// passage, and `width_upper` is 0.
    pub proved_at_zero: bool,
    /// Certified upper bound on the width: `cap` when no build proved anything (the trivial
    /// bound), else the smallest growth at which a build proved the pair disconnected.
    pub width_upper: f64,
    /// Builds made (each a prepare and a build of the method).
    pub builds: usize,
    /// The largest growth at which a build did not prove it (the lower end of the final
    /// bracket; 0 when nothing was built or the build at 0 proved it). The method cannot
    /// tighten `width_upper` below this at its settings, if its answers are monotone.
    pub not_proved_below: f64,
}

/// What [`lower_by_witness`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct LowerBisection {
    /// The largest clearance delta with a checked witness path: the width exceeds it. `None`
    /// when no witness was found even at delta = 0.
    pub width_lower: Option<f64>,
    /// Witness searches made.
    pub witnesses: usize,
    /// The checked path of the best witness (from `a`, to `b` or out of the escape box).
    pub path: Option<Vec<Pose>>,
}

/// Whether `method` built with `grow = d` certifies (a, b) disconnected, or `a` caged when
/// `b` is `None`. A `collision` answer certifies nothing.
fn proved(
    scene: &Scene,
    method: &dyn crate::method::Method,
    given: &BTreeMap<String, String>,
    a: &Pose,
    b: Option<&Pose>,
    d: f64,
    threads: usize,
) -> Result<bool> {
    let mut params = given.clone();
    // `{}` prints the shortest decimal that parses back to the same f64.
    params.insert(GROW.to_string(), format!("{d}"));
    let solution = method.prepare(scene, &params)?.build(threads.max(1))?;
    let la = solution.locate(a);
    Ok(match b {
        Some(b) => pair_verdict(la, solution.locate(b)) == PairVerdict::Disconnected,
        None => cage_verdict(solution.as_ref(), la) == CageVerdict::Caged,
    })
}

/// Upper bound on the width of the widest passage from `a` to `b` (`b = None`: the way out,
/// proved = caged) by bisection on the method's `grow` with repeated builds.
///
/// `method` is looked up in the registry ([`crate::solve::method`]) and built with `given`
/// plus `grow`; `given` must not set `grow` itself. `cap` is the ball-model clearance of the
/// probes (their minimum; `width <= cap` always), finite and `>= 0`. The bisection runs on
/// `[0, cap]` until `hi - lo <= rel_tol * cap` or `max_builds` builds (the build at 0
/// included) are spent. Errors of a build (bad parameters, a refusal) are returned.
#[allow(clippy::too_many_arguments)]
pub fn upper_by_bisection(
    scene: &Scene,
    method: &str,
    given: &BTreeMap<String, String>,
    a: &Pose,
    b: Option<&Pose>,
    cap: f64,
    rel_tol: f64,
    max_builds: usize,
    threads: usize,
) -> Result<UpperBisection> {
    let m = crate::solve::method(method)?;
    if given.contains_key(GROW) {
        return Err(Error::BadMethodParameter {
            method: method.to_string(),
            key: GROW.to_string(),
            value: given[GROW].clone(),
            reason: "set by the bisection; do not give it".to_string(),
        });
    }
    if !(cap.is_finite() && cap >= 0.0) {
        return Err(Error::Other(format!(
            "bisection on grow: the clearance cap {cap} is not a finite number >= 0"
        )));
    }
    if !(rel_tol.is_finite() && rel_tol >= 0.0) {
        return Err(Error::Other(format!(
            "bisection on grow: rel_tol {rel_tol} is not a finite number >= 0"
        )));
    }
    let mut out = UpperBisection {
        proved_at_zero: false,
        width_upper: cap,
        builds: 0,
        not_proved_below: 0.0,
    };
    if max_builds == 0 {
        return Ok(out);
    }
    out.builds += 1;
    if proved(scene, m.as_ref(), given, a, b, 0.0, threads)? {
        out.proved_at_zero = true;
        out.width_upper = 0.0;
        return Ok(out);
    }
    let (mut lo, mut hi) = (0.0f64, cap);
    let stop = rel_tol * cap;
    while hi - lo > stop && out.builds < max_builds {
        let mid = 0.5 * (lo + hi);
        if !(mid > lo && mid < hi) {
            break; // the bracket is as narrow as f64 makes it
        }
        out.builds += 1;
        if proved(scene, m.as_ref(), given, a, b, mid, threads)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    out.width_upper = hi;
    out.not_proved_below = lo;
    Ok(out)
}

/// The seed of the `k`-th witness search: deterministic from `seed`, different per search.
fn search_seed(seed: u64, k: usize) -> u64 {
    seed ^ (k as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// Lower bound on the width of the widest passage from `a` to `b` (`b = None`: the way out)
/// by witness paths for `geometry` at a clearance delta: first at delta = 0 (no witness:
/// `width_lower` is `None`), then bisection on `[0, ceiling]` keeping the largest delta with
/// a checked witness, until the bracket is narrower than `rel_tol * ceiling` or
/// `max_witnesses` searches (the one at 0 included) are spent. Each search uses `options`
/// with its `clearance` set and its seed derived from `options.seed`. A `ceiling` that is
/// not a finite number `> 0` skips the bisection.
#[allow(clippy::too_many_arguments)]
pub fn lower_by_witness(
    scene: &Scene,
    geometry: Geometry,
    a: &Pose,
    b: Option<&Pose>,
    ceiling: f64,
    rel_tol: f64,
    max_witnesses: usize,
    options: &WitnessOptions,
) -> LowerBisection {
    let planner = WitnessPlanner::new(scene, geometry);
    let mut out = LowerBisection {
        width_lower: None,
        witnesses: 0,
        path: None,
    };
    let search = |delta: f64, k: usize| -> Option<Vec<Pose>> {
        let opts = WitnessOptions {
            seed: search_seed(options.seed, k),
            clearance: delta,
            ..options.clone()
        };
        let r = match b {
            Some(b) => planner.path(a, b, &opts),
            None => planner.escape(a, &opts),
        };
        r.is_witness().then(|| r.poses())
    };
    if max_witnesses == 0 {
        return out;
    }
    out.witnesses += 1;
    let Some(path) = search(0.0, 0) else {
        return out;
    };
    out.width_lower = Some(0.0);
    out.path = Some(path);
    if !(ceiling.is_finite() && ceiling > 0.0) {
        return out;
    }
    let (mut lo, mut hi) = (0.0f64, ceiling);
    let stop = rel_tol.max(0.0) * ceiling;
    while hi - lo > stop && out.witnesses < max_witnesses {
        let mid = 0.5 * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        let k = out.witnesses;
        out.witnesses += 1;
        match search(mid, k) {
            Some(path) => {
                lo = mid;
                out.width_lower = Some(mid);
                out.path = Some(path);
            }
            None => hi = mid,
        }
    }
    out
}
