//! Deterministic expansion of a suite into cases.
//!
//! Order: `[[scene]]` entries as written, each scene grid in key order (the last key varies
//! fastest), then `[[method]]` entries as written with their grids the same way. A case is one
//! scene instance with one method instance; its `repeats` runs belong to it.
//!
//! Case id: a readable part (`family_key=value_..__method_key=value_..`) plus 10 hex digits
//! of FNV-1a 64 of the canonical description (scene spec, method and its given parameters in
//! key order, build threads, volumes, base seed). Ids do not depend on the suite's name or on
//! the case's position, so the same case keeps its id across suites and commits.
//!
//! Seeds: a family with a `seed` key gets `seed = fnv("scene/" + base seed + scene spec)`,
//! the same for every method on that scene (so methods are compared on one scene); a method
//! with a `seed` key gets the case seed `fnv("case/" + case id)`. Derived seeds keep 53 bits.
//! Seeds given in the suite win.

use super::suite::{MethodEntry, SceneEntry, SceneSource, Suite};
use super::{fnv1a64, Registry};
use crate::error::{Error, FieldProblem, Result};
use std::collections::{BTreeMap, BTreeSet};

/// One scene instance.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneInstance {
    /// What the loader gets: `family:key=value,...` (keys in order) or a file path.
    pub spec: String,
    /// The family, `None` for a scene file.
    pub family: Option<String>,
    /// Given family parameters, seed included when derived.
    pub params: BTreeMap<String, String>,
    /// Passages: the probe pairs to bound (empty: every pair).
    pub pairs: Vec<[String; 2]>,
}

/// One method instance.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodInstance {
    pub name: String,
    /// The parameters handed to the method, seed included when derived.
    pub given: BTreeMap<String, String>,
}

impl MethodInstance {
    /// `name` followed by its given parameters, e.g. `slice eps_frac=0.30 mode=paper`.
    pub fn label(&self) -> String {
        let mut s = self.name.clone();
        for (k, v) in &self.given {
            s.push_str(&format!(" {k}={v}"));
        }
        s
    }
}

/// One case of a suite.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Position in the suite's full expansion (shards keep it).
    pub index: usize,
    pub id: String,
    pub scene: SceneInstance,
    pub method: MethodInstance,
    /// The case seed (also the method's `seed` when it has one).
    pub seed: u64,
    pub repeats: usize,
    pub threads: usize,
    pub volumes: bool,
    pub truth: bool,
    /// Narrow-passage bounds of every run (the suite's `passages`).
    pub passages: bool,
}

/// A seed from a text: FNV-1a 64 cut to 53 bits, so that it survives every integer type a
/// method may parse it into (`i64`, JSON numbers).
pub fn derived_seed(text: &str) -> u64 {
    fnv1a64(text.as_bytes()) & ((1u64 << 53) - 1)
}

fn grid_points(
    fixed: &BTreeMap<String, String>,
    grid: &[(String, Vec<String>)],
) -> Vec<BTreeMap<String, String>> {
    let mut out = vec![fixed.clone()];
    for (k, values) in grid {
        let mut next = Vec::with_capacity(out.len() * values.len());
        for point in &out {
            for v in values {
                let mut p = point.clone();
                p.insert(k.clone(), v.clone());
                next.push(p);
            }
        }
        out = next;
    }
    out
}

fn joined(params: &BTreeMap<String, String>, sep: &str) -> String {
    params
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(sep)
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._=+-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect()
}

fn scene_instances(
    entry: &SceneEntry,
    suite: &Suite,
    registry: &Registry,
) -> Vec<(SceneInstance, String)> {
    match &entry.source {
        SceneSource::File { written, path } => {
            let stem = std::path::Path::new(written)
                .file_stem()
                .map(|s| s.to_string_lossy().to_string())
                .unwrap_or_else(|| written.clone());
            vec![(
                SceneInstance {
                    spec: path.display().to_string(),
                    family: None,
                    params: BTreeMap::new(),
                    pairs: entry.pairs.clone(),
                },
                format!("file={written}|{stem}"),
            )]
        }
        SceneSource::Family(family) => {
            let has_seed = registry
                .family(family)
                .is_some_and(|f| f.keys.iter().any(|k| k == "seed"));
            grid_points(&entry.params, &entry.grid)
                .into_iter()
                .map(|mut params| {
                    let canonical = format!("{family}:{}", joined(&params, ","));
                    if has_seed && !params.contains_key("seed") {
                        let seed = derived_seed(&format!("scene/{}/{canonical}", suite.seed));
                        params.insert("seed".to_string(), seed.to_string());
                    }
                    let spec = if params.is_empty() {
                        family.clone()
                    } else {
                        format!("{family}:{}", joined(&params, ","))
                    };
                    let mut readable: BTreeMap<String, String> = params.clone();
                    if !entry.params.contains_key("seed")
                        && !entry.grid.iter().any(|(k, _)| k == "seed")
                    {
                        readable.remove("seed");
                    }
                    let label = if readable.is_empty() {
                        family.clone()
                    } else {
                        format!("{family}_{}", joined(&readable, "_"))
                    };
                    (
                        SceneInstance {
                            spec,
                            family: Some(family.clone()),
                            params,
                            pairs: entry.pairs.clone(),
                        },
                        format!("{canonical}|{label}"),
                    )
                })
                .collect()
        }
    }
}

fn method_instances(entry: &MethodEntry) -> Vec<MethodInstance> {
    grid_points(&entry.params, &entry.grid)
        .into_iter()
        .map(|given| MethodInstance {
            name: entry.name.clone(),
            given,
        })
        .collect()
}

/// Expands a suite into its cases, in the documented order. Fails on unknown families,
/// methods or keys, and on two cases with the same id.
pub fn expand(suite: &Suite, registry: &Registry) -> Result<Vec<Case>> {
    suite.check(registry)?;
    // The grid's size from its axes alone, before any case is made.
    let points = |grid: &[(String, Vec<String>)]| {
        grid.iter()
            .map(|(_, v)| v.len().max(1) as f64)
            .product::<f64>()
    };
    let scenes: f64 = suite
        .scenes
        .iter()
        .map(|s| match &s.source {
            SceneSource::Family(_) => points(&s.grid),
            _ => 1.0,
        })
        .sum();
    let methods: f64 = suite.methods.iter().map(|m| points(&m.grid)).sum();
    crate::limits::check_count(
        &format!(
            "suite {}: {scenes} scene(s) x {methods} method setting(s)",
            suite.file
        ),
        "cases",
        scenes * methods,
        512.0,
    )
    .map_err(crate::error::Error::Limit)?;
    let mut cases = Vec::new();
    let mut seen = BTreeSet::new();
    for (si, s) in suite.scenes.iter().enumerate() {
        for (scene, key) in scene_instances(s, suite, registry) {
            let (canonical_scene, scene_label) = key.split_once('|').unwrap_or((&key, &key));
            for m in &suite.methods {
                let method_has_seed = registry
                    .method(&m.name)
                    .is_some_and(|x| x.parameters().iter().any(|p| p.key == "seed"));
                for mut method in method_instances(m) {
                    let mut canonical = format!(
                        "scene={canonical_scene};method={}:{};threads={};volumes={};seed={}",
                        method.name,
                        joined(&method.given, ","),
                        suite.threads,
                        suite.volumes,
                        suite.seed
                    );
                    // Passage pairs, when given, shape the results (other ids unchanged).
                    if !scene.pairs.is_empty() {
                        let pairs: Vec<String> = scene
                            .pairs
                            .iter()
                            .map(|[a, b]| format!("{a}:{b}"))
                            .collect();
                        canonical.push_str(&format!(";pairs={}", pairs.join(",")));
                    }
                    let hash = fnv1a64(canonical.as_bytes());
                    let mut readable = method.name.clone();
                    if !method.given.is_empty() {
                        readable.push('_');
                        readable.push_str(&joined(&method.given, "_"));
                    }
                    let id = format!(
                        "{}__{}__{:010x}",
                        sanitize(scene_label),
                        sanitize(&readable),
                        hash >> 24
                    );
                    if !seen.insert(id.clone()) {
                        return Err(Error::Invalid {
                            file: suite.file.clone(),
                            problems: vec![FieldProblem::new(
                                format!("scene[{si}]"),
                                &id,
                                "two entries give the same case",
                            )],
                        });
                    }
                    if suite.truth || suite.passages.is_some() {
                        if let Some(g) = method
                            .given
                            .get("grow")
                            .filter(|g| !g.trim().parse::<f64>().is_ok_and(|x| x == 0.0))
                        {
                            // Truth witnesses are for the object as given, and passages set
                            // grow themselves: a grown build fits neither.
                            return Err(Error::Invalid {
                                file: suite.file.clone(),
                                problems: vec![FieldProblem::new(
                                    format!("method `{}`: grow", method.name),
                                    g,
                                    if suite.passages.is_some() {
                                        "passages = true grows the object itself; leave grow out"
                                    } else {
                                        "truth = true scores against witnesses for the object as \
                                         given, not the grown one; set truth = false (or use \
                                         passages = true for widths)"
                                    },
                                )],
                            });
                        }
                    }
                    let seed = derived_seed(&format!("case/{id}"));
                    if method_has_seed && !method.given.contains_key("seed") {
                        method.given.insert("seed".to_string(), seed.to_string());
                    }
                    cases.push(Case {
                        index: cases.len(),
                        id,
                        scene: scene.clone(),
                        method,
                        seed,
                        repeats: suite.repeats,
                        threads: suite.threads,
                        volumes: suite.volumes,
                        truth: suite.truth,
                        passages: suite.passages.is_some(),
                    });
                }
            }
        }
    }
    Ok(cases)
}

/// A share of the cases: shard `index` of `count` (1-based) takes the cases whose position
/// modulo `count` is `index - 1` (round robin, so every shard gets a mix of the suite).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` with 1 <= K <= N.
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = |why: &str| Error::Other(format!("--shard `{s}`: {why}"));
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected K/N, e.g. 1/4"))?;
        let index: usize = k
            .trim()
            .parse()
            .map_err(|_| bad("K is not a positive integer"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N is not a positive integer"))?;
        if count == 0 || index == 0 || index > count {
            return Err(bad("need 1 <= K <= N"));
        }
        Ok(Shard { index, count })
    }

    /// The shard of a Slurm array task: `SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1` of
    /// `SLURM_ARRAY_TASK_COUNT` (`None` outside an array job).
    pub fn from_env() -> Result<Option<Shard>> {
        let get = |k: &str| std::env::var(k).ok().filter(|v| !v.trim().is_empty());
        let (Some(id), Some(count)) = (get("SLURM_ARRAY_TASK_ID"), get("SLURM_ARRAY_TASK_COUNT"))
        else {
            return Ok(None);
        };
        let num = |k: &str, v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| Error::Other(format!("{k} = `{v}`: not a non-negative integer")))
        };
        let id = num("SLURM_ARRAY_TASK_ID", &id)?;
        let count = num("SLURM_ARRAY_TASK_COUNT", &count)?;
        let min = match get("SLURM_ARRAY_TASK_MIN") {
            Some(m) => num("SLURM_ARRAY_TASK_MIN", &m)?,
            None => 1,
        };
        if id < min {
            return Err(Error::Other(format!(
                "SLURM_ARRAY_TASK_ID = {id} is below SLURM_ARRAY_TASK_MIN = {min}"
            )));
        }
        Shard::parse(&format!("{}/{count}", id - min + 1)).map(Some)
    }

    pub fn contains(&self, case_index: usize) -> bool {
        case_index % self.count == self.index - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_points_last_key_fastest() {
        let fixed: BTreeMap<String, String> = [("m".to_string(), "x".to_string())].into();
        let grid = vec![
            ("a".to_string(), vec!["1".to_string(), "2".to_string()]),
            (
                "b".to_string(),
                vec!["p".to_string(), "q".to_string(), "r".to_string()],
            ),
        ];
        let pts = grid_points(&fixed, &grid);
        assert_eq!(pts.len(), 6);
        assert_eq!(pts[0]["a"], "1");
        assert_eq!(pts[1]["b"], "q");
        assert_eq!(pts[3]["a"], "2");
        assert!(pts.iter().all(|p| p["m"] == "x"));
        assert_eq!(grid_points(&fixed, &[]).len(), 1);
    }

    #[test]
    fn shard_parse_and_partition() {
        assert!(Shard::parse("0/2").is_err());
        assert!(Shard::parse("3/2").is_err());
        assert!(Shard::parse("1-2").is_err());
        let a = Shard::parse("1/3").unwrap();
        let b = Shard::parse("2/3").unwrap();
        let c = Shard::parse("3/3").unwrap();
        for i in 0..20 {
            let n = [a, b, c].iter().filter(|s| s.contains(i)).count();
            assert_eq!(n, 1, "case {i}");
        }
        assert_eq!(b.to_string(), "2/3");
    }
}
