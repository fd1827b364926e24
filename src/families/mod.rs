//! Generated scene families and the `SCENE` argument (`family[:key=value,...]` or a file).
//!
//! Every family is seeded and deterministic; every parameter has a documented default, listed
//! by `cagebench scenes`.

mod corridor;
mod discfield;
mod ladder;
mod maze;
mod paper;
mod ring;
mod shapes;
mod slot;
mod widths;

pub use corridor::{Corridor, KAPPA_MIN_FRAC, WIDTH_MAX_FRAC};
pub use discfield::Discfield;
pub use ladder::{ladder_bound, Ladder};
pub use maze::Maze;
pub use paper::Paper;
pub use ring::Ring;
pub use slot::{slot_escape_path, Slot};

use crate::error::{Error, Result};
use crate::scene::Scene;
use serde::Serialize;
use std::collections::BTreeMap;

/// Documentation of one family parameter.
#[derive(Clone, Debug, Serialize)]
pub struct FamilyParam {
    pub key: &'static str,
    pub default: String,
    pub doc: &'static str,
}

/// A generated scene family.
pub trait Family: Send + Sync {
    fn name(&self) -> &'static str;
    fn description(&self) -> &'static str;
    fn parameters(&self) -> Vec<FamilyParam>;
    /// Builds the scene. `params` holds every key of [`Family::parameters`], defaults filled in.
    fn build(&self, params: &FamilyParams) -> Result<Scene>;
}

/// Parameters of a family instance, defaults filled in, with typed access whose errors name
/// the scene spec, key and value.
#[derive(Clone, Debug)]
pub struct FamilyParams {
    pub spec: String,
    pub values: BTreeMap<String, String>,
}

impl FamilyParams {
    fn bad(&self, key: &str, reason: impl Into<String>) -> Error {
        Error::BadParameter {
            spec: self.spec.clone(),
            key: key.to_string(),
            value: self.values.get(key).cloned().unwrap_or_default(),
            reason: reason.into(),
        }
    }
    fn raw(&self, key: &str) -> Result<&str> {
        self.values
            .get(key)
            .map(|s| s.as_str())
            .ok_or_else(|| self.bad(key, "missing (family bug: no default)"))
    }
    pub fn f64(&self, key: &str) -> Result<f64> {
        match self.raw(key)?.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(self.bad(key, "expected a finite number")),
        }
    }
    pub fn positive(&self, key: &str) -> Result<f64> {
        let x = self.f64(key)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.bad(key, "must be positive"))
        }
    }
    pub fn usize(&self, key: &str) -> Result<usize> {
        self.raw(key)?
            .trim()
            .parse::<usize>()
            .map_err(|_| self.bad(key, "expected a non-negative integer"))
    }
    pub fn u64(&self, key: &str) -> Result<u64> {
        self.raw(key)?
            .trim()
            .parse::<u64>()
            .map_err(|_| self.bad(key, "expected a non-negative integer"))
    }
    pub fn string(&self, key: &str) -> Result<String> {
        Ok(self.raw(key)?.trim().to_string())
    }
    /// An error for a value that parsed but is out of range for the family.
    pub fn reject(&self, key: &str, reason: impl Into<String>) -> Error {
        self.bad(key, reason)
    }
}

/// Every registered family.
pub fn families() -> Vec<Box<dyn Family>> {
    vec![
        Box::new(Paper),
        Box::new(Ring),
        Box::new(Corridor),
        Box::new(Ladder),
        Box::new(Maze),
        Box::new(Slot),
        Box::new(Discfield),
    ]
}

pub fn family(name: &str) -> Result<Box<dyn Family>> {
    let all = families();
    let known: Vec<&str> = all.iter().map(|f| f.name()).collect();
    let known = known.join(", ");
    families()
        .into_iter()
        .find(|f| f.name() == name)
        .ok_or_else(|| Error::UnknownFamily {
            name: name.to_string(),
            known,
        })
}

/// Splits `family:key=value,key=value` into the family name and its given parameters.
pub fn parse_spec(spec: &str) -> Result<(String, BTreeMap<String, String>)> {
    let (name, rest) = match spec.split_once(':') {
        Some((n, r)) => (n.trim(), r),
        None => (spec.trim(), ""),
    };
    let mut given = BTreeMap::new();
    for part in rest.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (k, v) = part.split_once('=').ok_or_else(|| Error::BadParameter {
            spec: spec.to_string(),
            key: part.to_string(),
            value: String::new(),
            reason: "expected key=value".to_string(),
        })?;
        if given
            .insert(k.trim().to_string(), v.trim().to_string())
            .is_some()
        {
            return Err(Error::BadParameter {
                spec: spec.to_string(),
                key: k.trim().to_string(),
                value: v.trim().to_string(),
                reason: "given twice".to_string(),
            });
        }
    }
    Ok((name.to_string(), given))
}

/// Builds a family scene from its spec, checking the keys and filling in defaults.
pub fn build_family(spec: &str) -> Result<Scene> {
    let (name, given) = parse_spec(spec)?;
    let fam = family(&name)?;
    let docs = fam.parameters();
    let mut values: BTreeMap<String, String> = docs
        .iter()
        .map(|p| (p.key.to_string(), p.default.clone()))
        .collect();
    for (k, v) in given {
        if !values.contains_key(&k) {
            let keys: Vec<&str> = docs.iter().map(|p| p.key).collect();
            return Err(Error::BadParameter {
                spec: spec.to_string(),
                key: k,
                value: v,
                reason: format!(
                    "unknown key for family `{name}` (known: {})",
                    keys.join(", ")
                ),
            });
        }
        values.insert(k, v);
    }
    fam.build(&FamilyParams {
        spec: spec.to_string(),
        values,
    })
}

/// Resolves a `SCENE` argument: an OMPL.app problem (`.cfg`), an exported instance (`.json`),
/// an OMPL circle scene (`.txt`), each optionally with cover radii (`file.cfg:R=..,r=..`, see
/// [`crate::interop`]), a scene file (`.toml`), else a family spec.
pub fn load_scene(spec: &str) -> Result<Scene> {
    let scene = load_scene_unchecked(spec)?;
    crate::limits::check_scene(&scene).map_err(|e| match e {
        Error::Limit(m) if spec != scene.name => Error::Limit(format!("{spec}: {m}")),
        e => e,
    })?;
    Ok(scene)
}

/// [`load_scene`] without the scene-level limit check ([`crate::limits::check_scene`]).
fn load_scene_unchecked(spec: &str) -> Result<Scene> {
    let path = std::path::Path::new(spec);
    if let Some(scene) = crate::interop::load_file_scene(spec) {
        return scene;
    }
    let looks_like_file = spec.ends_with(".toml") || path.is_file();
    if looks_like_file {
        return crate::scene::load_scene_file(path);
    }
    if path.is_dir() {
        return Err(Error::Other(format!(
            "{spec}: is a folder; SCENE is a scene file (.toml, .json, .cfg) or a family spec \
             such as `paper:R=4` (see `cagebench scenes`)"
        )));
    }
    build_family(spec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_parsing() {
        let (n, g) = parse_spec("ring:gaps=2, gap=1.5,seed=3").unwrap();
        assert_eq!(n, "ring");
        assert_eq!(g["gaps"], "2");
        assert_eq!(g["gap"], "1.5");
        assert_eq!(g["seed"], "3");
        assert!(parse_spec("ring:gaps").is_err());
        assert!(parse_spec("ring:a=1,a=2").is_err());
        let (n, g) = parse_spec("paper").unwrap();
        assert_eq!(n, "paper");
        assert!(g.is_empty());
    }

    #[test]
    fn unknown_family_is_named() {
        let e = build_family("nosuch:a=1").unwrap_err().to_string();
        assert!(e.contains("nosuch"), "{e}");
    }
}
