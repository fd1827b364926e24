//! The experiment harness: suites of cases to CSV, tables and plots computed only from the
//! CSV, shard merging and regression comparison.
//!
//! Pipeline (one module per stage):
//! - [`suite`]: a TOML suite file, validated (file, field, value in every error);
//! - [`case`]: its deterministic expansion into cases with stable ids and derived seeds;
//! - [`run`]: running the cases (scene build cached per scene, [`crate::solve::solve`] per
//!   repeat), appending every finished case to the CSVs at once, resume, shards;
//! - [`rows`]: the typed row of each CSV (`runs.csv`, `pairs.csv`, `components.csv`) and
//!   `meta.json`;
//! - [`merge`]: shard folders into one;
//! - [`table`] and [`plot`]: the paper's tables and figures, from the CSVs alone;
//! - [`compare`]: regression tracking between two result folders;
//! - [`truth_adapter`]: the one place that talks to [`crate::truth`];
//!
//! The command-line front end of the harness is `crate::cli::harness`.
//!
//! The harness never special-cases a method: it hands each method its `key = value`
//! parameters and records every resolved parameter that the method reports.

pub mod case;
pub mod compare;
pub mod merge;
pub mod passages;
pub mod plot;
pub mod rows;
pub mod run;
pub mod suite;
pub mod table;
pub mod truth_adapter;

use crate::error::Result;
use crate::method::Method;
use crate::scene::Scene;

/// FNV-1a, 64 bit: a small stable hash for case ids, derived seeds and suite file hashes
/// (stable across platforms and Rust versions, unlike `std`'s hasher).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A scene family as the harness sees it: its name and parameter keys.
#[derive(Clone, Debug)]
pub struct FamilyInfo {
    pub name: String,
    pub keys: Vec<String>,
}

/// Scene loader: a family spec `family:key=value,...` or a scene file path to a scene.
pub type SceneLoader = Box<dyn Fn(&str) -> Result<Scene> + Send + Sync>;

/// What a run draws on: the methods, the families and the scene loader. The standard registry
/// is the crate's ([`crate::solve::methods`], [`crate::families::families`],
/// [`crate::families::load_scene`]); tests pass their own.
pub struct Registry {
    pub methods: Vec<Box<dyn Method>>,
    pub families: Vec<FamilyInfo>,
    pub loader: SceneLoader,
}

impl Registry {
    /// The crate's methods, families and scene loader.
    pub fn standard() -> Self {
        let families = crate::families::families()
            .iter()
            .map(|f| FamilyInfo {
                name: f.name().to_string(),
                keys: f.parameters().iter().map(|p| p.key.to_string()).collect(),
            })
            .collect();
        Registry {
            methods: crate::solve::methods(),
            families,
            loader: Box::new(crate::families::load_scene),
        }
    }

    pub fn method(&self, name: &str) -> Option<&dyn Method> {
        self.methods
            .iter()
            .find(|m| m.name() == name)
            .map(|m| m.as_ref())
    }

    pub fn family(&self, name: &str) -> Option<&FamilyInfo> {
        self.families.iter().find(|f| f.name == name)
    }
}

impl Default for Registry {
    fn default() -> Self {
        Registry::standard()
    }
}

/// Median of a list of numbers (mean of the two middle values for an even count).
pub fn median(values: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_known_values() {
        // Reference values of FNV-1a 64.
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn median_odd_even_empty() {
        assert_eq!(median(&[]), None);
        assert_eq!(median(&[3.0]), Some(3.0));
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
    }
}
