//! Regression tracking: compare a new result folder with an old one, case by case
//! (`cagebench compare OLD NEW [--time-tolerance 1.25]`).
//!
//! The new run fails on:
//! - any soundness violation (the score column, or a pair proved `disconnected` that the
//!   designed truth or the ground truth says is connected);
//! - a case that ran in the old folder and fails in the new;
//! - fewer components found, lower completeness, fewer probe pairs proved disconnected or
//!   fewer probes proved caged, for the same case;
//! - with `time_gate` only: a median total time ratio new / old above the tolerance, for cases
//!   whose old median is at least `min_time_ms` (shorter ones are too noisy to time). Without
//!   it the time ratios are advisory (listed, never failing): a reference measured on another
//!   or a differently loaded machine says little about this one's speed, and a slower machine
//!   would otherwise fail on time alone.
//!
//! It passes only when at least one case was compared and nothing regressed; a soundness
//! violation in the new folder fails it whatever else matches. When nothing can
//! be compared (the suites differ, no case id matches, a folder holds no run) the outcome is
//! [`CompareStatus::NothingCompared`], which the command line reports with its own exit code.
//! A markdown summary is produced either way.

use super::median;
use super::rows::{read_meta, PairRow, Results};
use super::table::{by_case, fmt_ms, CaseRuns};
use crate::error::Result;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Thresholds of a comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOptions {
    /// Largest allowed ratio of median times, new / old.
    pub time_tolerance: f64,
    /// Cases with an old median total time below this (ms) are not timed.
    pub min_time_ms: f64,
    /// Fail on time ratios above the tolerance (otherwise they are advisory).
    pub time_gate: bool,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            time_tolerance: 1.25,
            min_time_ms: 5.0,
            time_gate: false,
        }
    }
}

impl CompareOptions {
    /// Refuses NaN, infinite or non-positive tolerances and negative minimum times.
    pub fn check(&self) -> Result<()> {
        if !(self.time_tolerance.is_finite() && self.time_tolerance > 0.0) {
            return Err(crate::error::Error::Other(format!(
                "--time-tolerance {}: must be a positive finite ratio (e.g. 1.25)",
                self.time_tolerance
            )));
        }
        if !(self.min_time_ms.is_finite() && self.min_time_ms >= 0.0) {
            return Err(crate::error::Error::Other(format!(
                "--min-time-ms {}: must be a finite number of milliseconds, at least 0",
                self.min_time_ms
            )));
        }
        Ok(())
    }
}

/// One failed check.
#[derive(Clone, Debug, PartialEq)]
pub struct Regression {
    pub case_id: String,
    /// `soundness`, `failed`, `components`, `completeness`, `proofs`, `caged` or `time`.
    pub check: &'static str,
    pub old: String,
    pub new: String,
}

/// What a comparison found.
#[derive(Clone, Debug, PartialEq)]
pub enum CompareStatus {
    /// At least one case compared, nothing regressed.
    Pass,
    /// Some check failed.
    Regressed,
    /// Nothing could be compared; the reason.
    NothingCompared(String),
}

/// The verdict of a comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOutcome {
    /// `status == Pass`.
    pub ok: bool,
    pub status: CompareStatus,
    /// Cases present (by id) in both folders.
    pub matched: usize,
    pub regressions: Vec<Regression>,
    /// Time ratios above the tolerance when the time gate is off.
    pub advisories: Vec<Regression>,
    pub markdown: String,
}

/// Compares with the default minimum time (5 ms).
pub fn compare(old: &Path, new: &Path, time_tolerance: f64) -> Result<CompareOutcome> {
    compare_with(
        old,
        new,
        &CompareOptions {
            time_tolerance,
            ..CompareOptions::default()
        },
    )
}

fn proved_pairs(pairs: &[PairRow], case_id: &str, repeat: usize) -> BTreeSet<(String, String)> {
    pairs
        .iter()
        .filter(|p| p.case_id == case_id && p.repeat == repeat && p.verdict == "disconnected")
        .map(|p| (p.a.clone(), p.b.clone()))
        .collect()
}

fn min_of<T: Ord + Copy>(it: impl Iterator<Item = Option<T>>) -> Option<T> {
    it.flatten().min()
}

pub fn compare_with(
    old_dir: &Path,
    new_dir: &Path,
    opts: &CompareOptions,
) -> Result<CompareOutcome> {
    opts.check()?;
    let old = Results::load(old_dir)?;
    let new = Results::load(new_dir)?;
    let suites = match (read_meta(old_dir), read_meta(new_dir)) {
        (Ok(a), Ok(b)) => Some((a.suite_name, b.suite_name)),
        _ => None,
    };
    let old_cases: BTreeMap<String, CaseRuns> = by_case(&old)
        .into_iter()
        .map(|c| (c.first.case_id.clone(), c))
        .collect();
    let new_cases: Vec<CaseRuns> = by_case(&new);
    let mut regs: Vec<Regression> = Vec::new();
    let mut advisories: Vec<Regression> = Vec::new();
    let mut push = |case: &str, check: &'static str, old: String, new: String| {
        let r = Regression {
            case_id: case.to_string(),
            check,
            old,
            new,
        };
        if check == "time" && !opts.time_gate {
            advisories.push(r);
        } else {
            regs.push(r);
        }
    };

    // Soundness: every new case, whether or not the old folder has it.
    for c in &new_cases {
        if let Some(v) = c.soundness_violations().filter(|&v| v > 0) {
            push(
                &c.first.case_id,
                "soundness",
                "-".into(),
                format!("{v} violation(s)"),
            );
        }
    }
    for p in &new.pairs {
        if p.verdict == "disconnected" && (p.designed == "connected" || p.truth == "connected") {
            push(
                &p.case_id,
                "soundness",
                "-".into(),
                format!(
                    "pair {}-{} (repeat {}) proved disconnected but is connected",
                    p.a, p.b, p.repeat
                ),
            );
        }
    }

    let mut ratios = Vec::new();
    let mut timed = 0;
    let mut matched = 0;
    for c in &new_cases {
        let id = &c.first.case_id;
        let Some(o) = old_cases.get(id) else {
            continue;
        };
        matched += 1;
        if o.ok() && !c.ok() {
            let err = c
                .runs
                .iter()
                .find(|r| !r.ok())
                .map(|r| r.error.clone())
                .unwrap_or_default();
            push(id, "failed", "ok".into(), err);
            continue;
        }
        if !o.ok() {
            continue;
        }
        let oc = min_of(o.runs.iter().map(|r| r.components_found));
        let nc = min_of(c.runs.iter().map(|r| r.components_found));
        if let (Some(a), Some(b)) = (oc, nc) {
            if b < a {
                push(id, "components", a.to_string(), b.to_string());
            }
        }
        if let (Some(a), Some(b)) = (o.completeness(), c.completeness()) {
            if b < a - 1e-9 {
                push(id, "completeness", format!("{a:.4}"), format!("{b:.4}"));
            }
        }
        let op = proved_pairs(&old.pairs, id, o.first.repeat);
        let np = proved_pairs(&new.pairs, id, c.first.repeat);
        let lost: Vec<String> = op
            .difference(&np)
            .map(|(a, b)| format!("{a}-{b}"))
            .collect();
        if !lost.is_empty() {
            push(
                id,
                "proofs",
                format!("{} pair(s) proved", op.len()),
                format!("no longer proved: {}", lost.join(", ")),
            );
        }
        let og = min_of(o.runs.iter().map(|r| r.probes_caged));
        let ng = min_of(c.runs.iter().map(|r| r.probes_caged));
        if let (Some(a), Some(b)) = (og, ng) {
            if b < a {
                push(id, "caged", a.to_string(), b.to_string());
            }
        }
        if let (Some(a), Some(b)) = (o.median_total_ms(), c.median_total_ms()) {
            if a >= opts.min_time_ms && a > 0.0 {
                timed += 1;
                let ratio = b / a;
                ratios.push(ratio);
                if ratio > opts.time_tolerance {
                    push(
                        id,
                        "time",
                        format!("{} ms", fmt_ms(a)),
                        format!(
                            "{} ms (x{ratio:.2} > x{:.2})",
                            fmt_ms(b),
                            opts.time_tolerance
                        ),
                    );
                }
            }
        }
    }
    let only_old: Vec<&String> = old_cases
        .keys()
        .filter(|k| !new_cases.iter().any(|c| &&c.first.case_id == k))
        .collect();
    let only_new = new_cases
        .iter()
        .filter(|c| !old_cases.contains_key(&c.first.case_id))
        .count();

    // A soundness violation in the new folder is a regression whatever else matches.
    let unsound = regs.iter().any(|r| r.check == "soundness");
    let status = match &suites {
        _ if unsound => CompareStatus::Regressed,
        Some((a, b)) if a != b => CompareStatus::NothingCompared(format!(
            "the folders hold different suites (`{a}` and `{b}`)"
        )),
        _ if old.runs.is_empty() => {
            CompareStatus::NothingCompared(format!("{} holds no run", old_dir.display()))
        }
        _ if new.runs.is_empty() => {
            CompareStatus::NothingCompared(format!("{} holds no run", new_dir.display()))
        }
        _ if matched == 0 => CompareStatus::NothingCompared(
            "no case id of the new folder is in the old one".to_string(),
        ),
        _ if !regs.is_empty() => CompareStatus::Regressed,
        _ => CompareStatus::Pass,
    };
    if matched == 0 {
        // Nothing but soundness is judged without a matching case.
        regs.retain(|r| r.check == "soundness");
        advisories.clear();
    }
    let ok = status == CompareStatus::Pass;
    let mut md = String::from("## cagebench compare\n\n");
    let describe = |d: &Path| match read_meta(d) {
        Ok(m) => format!(
            "`{}` (suite {}, commit {}, {})",
            d.display(),
            m.suite_name,
            m.git_commit.chars().take(12).collect::<String>(),
            m.host
        ),
        Err(_) => format!("`{}`", d.display()),
    };
    md.push_str(&format!(
        "- old: {}\n- new: {}\n",
        describe(old_dir),
        describe(new_dir)
    ));
    md.push_str(&format!(
        "- cases compared: {matched}; timed (old median >= {} ms): {timed}; only in old: {}; only in new: {only_new}\n",
        opts.min_time_ms,
        only_old.len()
    ));
    if let Some(m) = median(&ratios) {
        let geo = (ratios.iter().map(|r| r.ln()).sum::<f64>() / ratios.len() as f64).exp();
        let max = ratios.iter().copied().fold(f64::MIN, f64::max);
        md.push_str(&format!(
            "- time ratio new / old: median x{m:.3}, geometric mean x{geo:.3}, worst x{max:.3} (tolerance x{:.2})\n",
            opts.time_tolerance
        ));
    }
    md.push_str(&format!(
        "- time checks: {}\n",
        if opts.time_gate {
            "gating (a ratio above the tolerance fails)"
        } else {
            "advisory (pass --time-gate to fail on them)"
        }
    ));
    md.push_str(&match &status {
        CompareStatus::Pass => "\n**PASS**\n".to_string(),
        CompareStatus::Regressed => format!("\n**FAIL**: {} regression(s)\n", regs.len()),
        CompareStatus::NothingCompared(why) => format!("\n**NOTHING COMPARED**: {why}\n"),
    });
    if !advisories.is_empty() {
        md.push_str(&format!(
            "\nTime ratios above x{:.2} (advisory):\n\n| case | old | new |\n|---|---|---|\n",
            opts.time_tolerance
        ));
        for r in &advisories {
            md.push_str(&format!("| `{}` | {} | {} |\n", r.case_id, r.old, r.new));
        }
    }
    if status == CompareStatus::Regressed {
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        for r in &regs {
            *counts.entry(r.check).or_default() += 1;
        }
        md.push_str("\n| check | regressions |\n|---|---|\n");
        for (k, v) in &counts {
            md.push_str(&format!("| {k} | {v} |\n"));
        }
        md.push_str("\n| case | check | old | new |\n|---|---|---|---|\n");
        for r in &regs {
            md.push_str(&format!(
                "| `{}` | {} | {} | {} |\n",
                r.case_id, r.check, r.old, r.new
            ));
        }
    }
    if !only_old.is_empty() {
        md.push_str(&format!(
            "\nCases of the old folder missing in the new one: {}\n",
            only_old
                .iter()
                .map(|s| format!("`{s}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    Ok(CompareOutcome {
        ok,
        status,
        matched,
        regressions: regs,
        advisories,
        markdown: md,
    })
}
