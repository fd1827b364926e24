//! The one trait every proving method implements (slice method, McCarthy-style alpha shape,
//! cell decomposition), and the verdicts they give.
//!
//! A method is used in three steps:
//! 1. [`Method::prepare`] (untimed): check parameters against the scene, resolve defaults and
//!    derived values (e.g. `eps` and the slice count), copy the geometry it needs;
//! 2. [`Prepared::build`] (timed by the caller): build the approximation of the free space and
//!    its connectivity; the solution records its own stage timings;
//! 3. queries on the [`Solution`]: locate a configuration in a component, ask whether a
//!    component is bounded, ask for volume bounds.
//!
//! Verdicts for pairs and for caging are derived from those queries in one place
//! ([`pair_verdict`], [`cage_verdict`]), so no caller special-cases a method.

use crate::error::{Error, Result};
use crate::geometry::Pose;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A parameter value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::Int(i) => write!(f, "{i}"),
            ParamValue::Float(x) => write!(f, "{x}"),
            ParamValue::Str(s) => write!(f, "{s}"),
        }
    }
}

/// Parameters by key, in key order (so that every output lists them the same way).
pub type Params = BTreeMap<String, ParamValue>;

/// Documentation of one method parameter.
#[derive(Clone, Debug, Serialize)]
pub struct ParamSpec {
    pub key: &'static str,
    /// Default value; `None` when the default is derived from other parameters or the scene.
    pub default: Option<ParamValue>,
    pub doc: &'static str,
}

/// Typed access to user-given parameters, with errors that name the method, key and value.
pub struct ParamReader<'a> {
    pub method: &'a str,
    pub given: &'a BTreeMap<String, String>,
}

impl<'a> ParamReader<'a> {
    fn bad(&self, key: &str, value: &str, reason: impl Into<String>) -> Error {
        Error::BadMethodParameter {
            method: self.method.to_string(),
            key: key.to_string(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
    /// Fails on keys that are not in `known`.
    pub fn check_known(&self, known: &[ParamSpec]) -> Result<()> {
        for (k, v) in self.given {
            if !known.iter().any(|s| s.key == k) {
                let names: Vec<&str> = known.iter().map(|s| s.key).collect();
                return Err(self.bad(k, v, format!("unknown key (known: {})", names.join(", "))));
            }
        }
        Ok(())
    }
    pub fn f64(&self, key: &str) -> Result<Option<f64>> {
        match self.given.get(key) {
            None => Ok(None),
            Some(v) => match v.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(self.bad(key, v, "expected a finite number")),
            },
        }
    }
    pub fn positive_f64(&self, key: &str) -> Result<Option<f64>> {
        match self.f64(key)? {
            Some(x) if x <= 0.0 => Err(self.bad(key, &x.to_string(), "must be positive")),
            other => Ok(other),
        }
    }
    pub fn usize(&self, key: &str) -> Result<Option<usize>> {
        match self.given.get(key) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<usize>()
                .map(Some)
                .map_err(|_| self.bad(key, v, "expected a non-negative integer")),
        }
    }
    pub fn u64(&self, key: &str) -> Result<Option<u64>> {
        match self.given.get(key) {
            None => Ok(None),
            Some(v) => v
                .trim()
                .parse::<u64>()
                .map(Some)
                .map_err(|_| self.bad(key, v, "expected a non-negative integer")),
        }
    }
    pub fn bool(&self, key: &str) -> Result<Option<bool>> {
        match self.given.get(key).map(|s| s.trim()) {
            None => Ok(None),
            Some("true") | Some("1") | Some("yes") => Ok(Some(true)),
            Some("false") | Some("0") | Some("no") => Ok(Some(false)),
            Some(v) => Err(self.bad(key, v, "expected true or false")),
        }
    }
    /// One of a fixed set of words.
    pub fn choice(&self, key: &str, allowed: &[&str]) -> Result<Option<String>> {
        match self.given.get(key) {
            None => Ok(None),
            Some(v) if allowed.contains(&v.trim()) => Ok(Some(v.trim().to_string())),
            Some(v) => Err(self.bad(key, v, format!("expected one of {}", allowed.join(", ")))),
        }
    }
    /// An error for a value that parsed but does not fit the scene or other parameters.
    pub fn reject(
        &self,
        key: &str,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Error {
        self.bad(key, &value.to_string(), reason)
    }
}

/// Where a configuration falls in a method's approximation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// Certainly in collision (for the ball model), or outside what the method represents as
    /// free.
    Collision,
    /// In the free component with this id.
    Component(usize),
}

/// What a method says about one of its components.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ComponentInfo {
    /// `true` only when the method proved the component does not reach infinity.
    pub bounded: bool,
}

/// Certified volume bounds of a component in (x, y, theta), theta in radians.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VolumeBounds {
    pub lower: f64,
    pub upper: f64,
}

/// A built approximation that answers queries.
pub trait Solution: Send + Sync {
    /// Locates a configuration (theta taken modulo 2 pi).
    fn locate(&self, pose: &Pose) -> Location;
    /// Information about the component with this id (as returned by `locate`).
    fn component(&self, id: usize) -> ComponentInfo;
    /// Certified volume bounds of a bounded component, where the method gives them.
    fn volume_bounds(&self, id: usize) -> Option<VolumeBounds>;
    /// Stage timings in milliseconds, measured inside the build, in pipeline order.
    fn stage_timings(&self) -> Vec<(String, f64)>;
    /// Counts worth reporting (slices, triangles, cells by label, ...).
    fn stats(&self) -> serde_json::Value;
}

/// A method ready to build on one scene.
pub trait Prepared: Send {
    /// Every parameter that shapes the result, defaults and derived values resolved.
    fn resolved_params(&self) -> Params;
    /// The timed build. `threads` is the parallelism the build may use.
    fn build(self: Box<Self>, threads: usize) -> Result<Box<dyn Solution>>;
}

/// A proving method.
pub trait Method: Send + Sync {
    fn name(&self) -> &'static str;
    fn description(&self) -> &'static str;
    fn parameters(&self) -> Vec<ParamSpec>;
    /// Untimed preparation. `given` holds the user's `--set KEY=VALUE` pairs.
    fn prepare(&self, scene: &Scene, given: &BTreeMap<String, String>)
        -> Result<Box<dyn Prepared>>;
}

/// Verdict for "are c1 and c2 path-connected?".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PairVerdict {
    /// Proved: no path exists.
    Disconnected,
    /// Maybe connected.
    Unknown,
    /// Connected, with a checked witness path (only the ground-truth planner says this).
    Connected,
    /// One of the configurations is in collision.
    Collision,
}

/// Verdict for "is c caged?".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CageVerdict {
    /// Proved: the object cannot escape to infinity.
    Caged,
    /// Maybe escapes.
    MayEscape,
    /// Escapes, with a checked witness path (only the ground-truth planner says this).
    Escapes,
    /// The configuration is in collision.
    Collision,
}

impl std::fmt::Display for PairVerdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = serde_json::to_value(self).expect("verdict serializes");
        write!(f, "{}", s.as_str().unwrap_or("?"))
    }
}

impl std::fmt::Display for CageVerdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = serde_json::to_value(self).expect("verdict serializes");
        write!(f, "{}", s.as_str().unwrap_or("?"))
    }
}

/// A rayon pool of `threads` workers (at least one) for a method's build or the solve's
/// volume stage; `who` names the caller in the error.
pub fn thread_pool(threads: usize, who: &str) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| Error::Other(format!("{who}: cannot start {threads} threads: {e}")))
}

/// The pair verdict from two locations.
pub fn pair_verdict(a: Location, b: Location) -> PairVerdict {
    match (a, b) {
        (Location::Collision, _) | (_, Location::Collision) => PairVerdict::Collision,
        (Location::Component(x), Location::Component(y)) if x != y => PairVerdict::Disconnected,
        _ => PairVerdict::Unknown,
    }
}

/// The caging verdict from a location.
pub fn cage_verdict(solution: &dyn Solution, a: Location) -> CageVerdict {
    match a {
        Location::Collision => CageVerdict::Collision,
        Location::Component(c) if solution.component(c).bounded => CageVerdict::Caged,
        Location::Component(_) => CageVerdict::MayEscape,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_names() {
        assert_eq!(PairVerdict::Disconnected.to_string(), "disconnected");
        assert_eq!(CageVerdict::MayEscape.to_string(), "may-escape");
        assert_eq!(
            pair_verdict(Location::Component(1), Location::Component(1)),
            PairVerdict::Unknown
        );
        assert_eq!(
            pair_verdict(Location::Component(1), Location::Component(2)),
            PairVerdict::Disconnected
        );
        assert_eq!(
            pair_verdict(Location::Collision, Location::Component(2)),
            PairVerdict::Collision
        );
    }

    #[test]
    fn param_reader_errors_name_key_and_value() {
        let mut given = BTreeMap::new();
        given.insert("eps_frac".to_string(), "abc".to_string());
        let r = ParamReader {
            method: "slice",
            given: &given,
        };
        let e = r.f64("eps_frac").unwrap_err().to_string();
        assert!(
            e.contains("eps_frac") && e.contains("abc") && e.contains("slice"),
            "{e}"
        );
    }
}
