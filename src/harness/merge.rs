//! Merging shard folders (`cagebench merge DIR... --out DIR`) into one result folder.
//!
//! The shards' `meta.json` must agree on everything that shapes the results (cagebench
//! version, git commit, suite name and hash, repeats, truth, case count, shard count); no two
//! folders may hold the same case, and a named shard `K/N` may be given once (unsharded folders,
//! one `--case` subset each, any number of times). Rows are written in suite order (case index, repeat), so a
//! merge of all shards equals an unsharded sequential run, times aside.

use super::rows::{self, Meta, Results};
use crate::error::{Error, Result};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// What a merge did.
#[derive(Clone, Debug, PartialEq)]
pub struct MergeSummary {
    pub folders: usize,
    pub cases: usize,
    pub runs: usize,
    /// Whether every shard 1..N of the suite is present.
    pub complete: bool,
}

fn agree(metas: &[(PathBuf, Meta)]) -> Result<()> {
    let (first_dir, first) = &metas[0];
    let key = |m: &Meta| -> Vec<(&'static str, String)> {
        vec![
            ("cagebench_version", m.cagebench_version.clone()),
            ("git_commit", m.git_commit.clone()),
            ("suite_name", m.suite_name.clone()),
            ("suite_hash", m.suite_hash.clone()),
            ("repeats", m.repeats.to_string()),
            ("truth", m.truth.to_string()),
            ("cases_total", m.cases_total.to_string()),
            (
                "shard count",
                m.shard
                    .split_once('/')
                    .map(|x| x.1.to_string())
                    .unwrap_or_default(),
            ),
        ]
    };
    let k0 = key(first);
    for (dir, m) in &metas[1..] {
        for ((field, a), (_, b)) in k0.iter().zip(key(m)) {
            if *a != b {
                return Err(Error::Other(format!(
                    "merge: {field} differs: `{a}` in {} but `{b}` in {}",
                    first_dir.display(),
                    dir.display()
                )));
            }
        }
    }
    // Named shards may appear once; unsharded folders (a `--case` subset each, as in the
    // one-case-per-job recipe) may be many: the case check in `merge` keeps them disjoint.
    let mut shards = BTreeSet::new();
    for (dir, m) in metas {
        if !m.shard.is_empty() && !shards.insert(m.shard.clone()) {
            return Err(Error::Other(format!(
                "merge: shard `{}` given twice (again in {})",
                m.shard,
                dir.display()
            )));
        }
    }
    Ok(())
}

/// Merges result folders into `out` (refusing a non-empty `out` without `force`).
pub fn merge(inputs: &[PathBuf], out: &Path, force: bool) -> Result<MergeSummary> {
    if inputs.is_empty() {
        return Err(Error::Other("merge: no folders given".to_string()));
    }
    let mut metas = Vec::new();
    for d in inputs {
        metas.push((d.clone(), rows::read_meta(d)?));
    }
    agree(&metas)?;
    let mut all = Results::default();
    let mut owner: BTreeMap<String, PathBuf> = BTreeMap::new();
    let mut passages: Vec<super::passages::PassageRow> = Vec::new();
    let mut any_passages = false;
    for d in inputs {
        let r = Results::load(d)?;
        any_passages |= d.join(super::passages::PASSAGES).exists();
        passages.extend(super::passages::load_passages(d)?);
        for row in &r.runs {
            if let Some(other) = owner.get(&row.case_id) {
                if other != d {
                    return Err(Error::Other(format!(
                        "merge: case `{}` is in both {} and {}",
                        row.case_id,
                        other.display(),
                        d.display()
                    )));
                }
            }
            owner.insert(row.case_id.clone(), d.clone());
        }
        all.runs.extend(r.runs);
        all.pairs.extend(r.pairs);
        all.components.extend(r.components);
    }
    let index: BTreeMap<String, usize> = all
        .runs
        .iter()
        .map(|r| (r.case_id.clone(), r.case_index))
        .collect();
    let at = |id: &str| index.get(id).copied().unwrap_or(usize::MAX);
    all.runs.sort_by_key(|r| (r.case_index, r.repeat));
    all.pairs.sort_by_key(|r| (at(&r.case_id), r.repeat));
    all.components.sort_by_key(|r| (at(&r.case_id), r.repeat));
    passages.sort_by_key(|r| (at(&r.case_id), r.repeat));

    if out.exists() {
        let non_empty = std::fs::read_dir(out)
            .map_err(|err| Error::Io {
                file: out.display().to_string(),
                err,
            })?
            .next()
            .is_some();
        if non_empty && !force {
            return Err(Error::Other(format!(
                "merge: {} is not empty: pass --force to replace its results",
                out.display()
            )));
        }
    }
    std::fs::create_dir_all(out).map_err(|err| Error::Io {
        file: out.display().to_string(),
        err,
    })?;
    let passages_file = out.join(super::passages::PASSAGES);
    if any_passages {
        rows::write_rows(
            &passages_file,
            &passages,
            &rows::header_of(&super::passages::example_passage()),
        )?;
    } else if passages_file.exists() {
        // A replaced folder (--force) keeps no passages rows of an earlier merge.
        std::fs::remove_file(&passages_file).map_err(|err| Error::Io {
            file: passages_file.display().to_string(),
            err,
        })?;
    }
    all.write(out)?;

    let count = metas[0]
        .1
        .shard
        .split_once('/')
        .and_then(|x| x.1.parse::<usize>().ok());
    let shards: BTreeSet<String> = metas.iter().map(|(_, m)| m.shard.clone()).collect();
    let complete = match count {
        Some(n) => (1..=n).all(|k| shards.contains(&format!("{k}/{n}"))),
        None => owner.len() == metas[0].1.cases_total,
    };
    let mut meta = metas[0].1.clone();
    meta.shard = String::new();
    meta.merged_from = metas
        .iter()
        .map(|(d, m)| {
            format!(
                "{} ({})",
                d.display(),
                if m.shard.is_empty() { "all" } else { &m.shard }
            )
        })
        .collect();
    let hosts: BTreeSet<String> = metas
        .iter()
        .flat_map(|(_, m)| std::iter::once(m.host.clone()).chain(m.hosts.clone()))
        .collect();
    meta.hosts = hosts.into_iter().collect();
    meta.start_time = metas
        .iter()
        .map(|(_, m)| m.start_time.clone())
        .min()
        .unwrap_or_default();
    if metas.iter().any(|(_, m)| m.schedule != meta.schedule) {
        meta.schedule = "mixed".to_string();
    }
    rows::write_meta(out, &meta)?;
    Ok(MergeSummary {
        folders: inputs.len(),
        cases: owner.len(),
        runs: all.runs.len(),
        complete,
    })
}
