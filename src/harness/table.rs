//! Tables computed only from a result folder's CSVs (`cagebench table NAME DIR`).
//!
//! - `table1`: the paper's Table I (rows eps = `eps_frac` r, columns obstacle disc radius `R`,
//!   cells "N c.; T ms": components found among the probes and the median build time over
//!   the repeats);
//! - `table2`: the paper's Table II: volume bounds of the bounded components per eps, at
//!   `R = 4` (else the smallest `R` in the folder); components are named by the designed
//!   regions of their probes;
//! - `methods`: every scene x method: components found and true, completeness, soundness
//!   violations, median total time, volume bounds;
//! - `delta`: the delta-completeness sweep: margin `kappa` x eps, whether the passage was
//!   proved to separate the regions, against the theory's line (METHOD.md section 3);
//! - `passages`: the narrow-passage width intervals of `passages.csv` (issue 15): per case
//!   and pair the certified `[width_lower, width_upper]` (over the repeats, the smallest lower
//!   and the largest upper), the designed width, whether the interval holds it, the upper
//!   bound over the designed width, the bottleneck and the median time.
//!
//! A table is a value ([`Table`]) rendered as markdown, LaTeX or CSV.

use super::median;
use super::rows::{decode_params, ComponentRow, PairRow, Results, RunRow};
use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// Output format of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Markdown,
    Latex,
    Csv,
}

/// The table names `table` knows.
pub const NAMES: [&str; 6] = ["table1", "table2", "methods", "delta", "volume", "passages"];

/// A rendered-agnostic table.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    pub notes: Vec<String>,
}

fn latex_escape(s: &str) -> String {
    let mut o = String::new();
    for c in s.chars() {
        match c {
            '%' | '&' | '_' | '#' | '$' | '{' | '}' => {
                o.push('\\');
                o.push(c);
            }
            '~' => o.push_str("\\textasciitilde{}"),
            '^' => o.push_str("\\textasciicircum{}"),
            '\\' => o.push_str("\\textbackslash{}"),
            '|' => o.push_str("$|$"),
            _ => o.push(c),
        }
    }
    o
}

impl Table {
    pub fn render(&self, format: Format) -> String {
        match format {
            Format::Markdown => {
                let mut s = format!("### {}\n\n", self.title);
                s.push_str(&format!("| {} |\n", self.header.join(" | ")));
                s.push_str(&format!("|{}\n", "---|".repeat(self.header.len())));
                for r in &self.rows {
                    s.push_str(&format!("| {} |\n", r.join(" | ")));
                }
                for n in &self.notes {
                    s.push_str(&format!("\n{n}\n"));
                }
                s
            }
            Format::Latex => {
                let cols = format!("l{}", "c".repeat(self.header.len().saturating_sub(1)));
                let mut s = String::from("\\begin{table}[t]\n\\centering\n");
                s.push_str(&format!("\\caption{{{}}}\n", latex_escape(&self.title)));
                s.push_str(&format!("\\begin{{tabular}}{{{cols}}}\n\\hline\n"));
                let line = |r: &[String]| {
                    r.iter()
                        .map(|c| latex_escape(c))
                        .collect::<Vec<_>>()
                        .join(" & ")
                        + " \\\\\n"
                };
                s.push_str(&line(&self.header));
                s.push_str("\\hline\n");
                for r in &self.rows {
                    s.push_str(&line(r));
                }
                s.push_str("\\hline\n\\end{tabular}\n");
                for n in &self.notes {
                    s.push_str(&format!(
                        "\\par\\smallskip{{\\footnotesize {}}}\n",
                        latex_escape(n)
                    ));
                }
                s.push_str("\\end{table}\n");
                s
            }
            Format::Csv => {
                let mut w = csv::Writer::from_writer(Vec::new());
                let _ = w.write_record(&self.header);
                for r in &self.rows {
                    let _ = w.write_record(r);
                }
                String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
            }
        }
    }
}

/// Renders the named table of a result folder.
pub fn table(name: &str, dir: &Path, format: Format) -> Result<String> {
    let results = Results::load(dir)?;
    let tables = if name == "passages" {
        let rows = super::passages::load_passages(dir)?;
        let t = passages(&results, &rows);
        if t.rows.is_empty() {
            return Err(Error::Other(format!(
                "table `passages`: {} has no passages.csv rows of its runs (run a suite with \
                 `passages = true`)",
                dir.display()
            )));
        }
        vec![t]
    } else {
        tables(name, &results)?
    };
    let sep = if format == Format::Csv { "\n" } else { "\n\n" };
    Ok(tables
        .iter()
        .map(|t| t.render(format))
        .collect::<Vec<_>>()
        .join(sep))
}

/// The named table(s) from loaded results.
pub fn tables(name: &str, r: &Results) -> Result<Vec<Table>> {
    let t = match name {
        "table1" => table1(r),
        "table2" => table2(r),
        "methods" => vec![methods(r)],
        "delta" => delta(r),
        "volume" => volume(r),
        "passages" => {
            return Err(Error::Other(
                "table `passages` reads passages.csv: use `table` with the result folder"
                    .to_string(),
            ))
        }
        other => {
            return Err(Error::Other(format!(
                "unknown table `{other}` (known: {})",
                NAMES.join(", ")
            )))
        }
    };
    if t.is_empty() || t.iter().all(|t| t.rows.is_empty()) {
        return Err(Error::Other(format!(
            "table `{name}`: no runs in this folder fit it ({})",
            match name {
                "table1" | "table2" =>
                    "needs runs with a scene parameter `R` and a method parameter `eps_frac`",
                "delta" =>
                    "needs runs with a scene parameter `kappa` and a method parameter `eps_frac`",
                "volume" => "needs runs with a method parameter `volume_refine`",
                _ => "needs successful runs",
            }
        )));
    }
    Ok(t)
}

/// A number's spelling as a sort key: numeric order first, then text.
pub fn num_key(s: &str) -> (i8, f64, String) {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => (0, x, s.to_string()),
        _ => (1, 0.0, s.to_string()),
    }
}

fn sort_num(v: &mut [String]) {
    v.sort_by(|a, b| {
        let (ka, kb) = (num_key(a), num_key(b));
        ka.0.cmp(&kb.0)
            .then(ka.1.total_cmp(&kb.1))
            .then(ka.2.cmp(&kb.2))
    });
    // `Vec::dedup` needs `&mut Vec`; callers dedup before.
}

fn uniq_sorted(mut v: Vec<String>) -> Vec<String> {
    v.sort();
    v.dedup();
    sort_num(&mut v);
    v
}

/// Milliseconds with a sensible precision.
pub fn fmt_ms(x: f64) -> String {
    if x < 10.0 {
        format!("{x:.2}")
    } else if x < 100.0 {
        format!("{x:.1}")
    } else {
        format!("{x:.0}")
    }
}

/// About four significant digits.
pub fn fmt_sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    let decimals = (3 - mag).clamp(0, 8) as usize;
    format!("{x:.decimals$}")
}

/// The runs of one case, with their aggregates.
#[derive(Clone, Debug)]
pub struct CaseRuns<'a> {
    pub first: &'a RunRow,
    pub runs: Vec<&'a RunRow>,
}

impl<'a> CaseRuns<'a> {
    pub fn median_build_ms(&self) -> Option<f64> {
        median(
            &self
                .runs
                .iter()
                .filter_map(|r| r.build_ms)
                .collect::<Vec<_>>(),
        )
    }
    pub fn median_total_ms(&self) -> Option<f64> {
        median(
            &self
                .runs
                .iter()
                .filter_map(|r| r.total_ms)
                .collect::<Vec<_>>(),
        )
    }
    /// Components found, as one number or a range when repeats disagree.
    pub fn components_text(&self) -> String {
        let c: Vec<usize> = self
            .runs
            .iter()
            .filter_map(|r| r.components_found)
            .collect();
        match (c.iter().min(), c.iter().max()) {
            (Some(a), Some(b)) if a == b => a.to_string(),
            (Some(a), Some(b)) => format!("{a}-{b}"),
            _ => "-".to_string(),
        }
    }
    pub fn soundness_violations(&self) -> Option<usize> {
        self.runs
            .iter()
            .filter_map(|r| r.soundness_violations)
            .max()
    }
    pub fn completeness(&self) -> Option<f64> {
        let c: Vec<f64> = self.runs.iter().filter_map(|r| r.completeness).collect();
        c.iter().copied().reduce(f64::min)
    }
    /// Whether every run succeeded.
    pub fn ok(&self) -> bool {
        self.runs.iter().all(|r| r.ok())
    }
}

/// Runs grouped by case, in case order.
pub fn by_case(r: &Results) -> Vec<CaseRuns<'_>> {
    let mut m: BTreeMap<(usize, &str), Vec<&RunRow>> = BTreeMap::new();
    for row in &r.runs {
        m.entry((row.case_index, row.case_id.as_str()))
            .or_default()
            .push(row);
    }
    m.into_values()
        .map(|mut runs| {
            runs.sort_by_key(|r| r.repeat);
            CaseRuns {
                first: runs[0],
                runs,
            }
        })
        .collect()
}

/// Rows of one run (case, repeat) of a CSV.
pub fn of_run<'a, T>(
    rows: &'a [T],
    case_id: &str,
    repeat: usize,
    get: impl Fn(&T) -> (&str, usize),
) -> Vec<&'a T> {
    rows.iter()
        .filter(|x| {
            let (c, k) = get(x);
            c == case_id && k == repeat
        })
        .collect()
}

pub fn components_of<'a>(r: &'a Results, case: &CaseRuns) -> Vec<&'a ComponentRow> {
    of_run(&r.components, &case.first.case_id, case.first.repeat, |c| {
        (c.case_id.as_str(), c.repeat)
    })
}

pub fn pairs_of<'a>(r: &'a Results, case: &CaseRuns) -> Vec<&'a PairRow> {
    of_run(&r.pairs, &case.first.case_id, case.first.repeat, |c| {
        (c.case_id.as_str(), c.repeat)
    })
}

/// A component's name: its probes' designed regions, else its probes.
pub fn component_label(c: &ComponentRow) -> String {
    if c.regions.is_empty() {
        c.probes.replace(';', "+")
    } else {
        c.regions.replace(';', "+")
    }
}

/// The method label without the swept key, for grouping.
fn method_group(r: &RunRow, swept: &str) -> String {
    let mut s = r.method.clone();
    for (k, v) in decode_params(&r.method_given) {
        if k != swept && k != "seed" {
            s.push_str(&format!(" {k}={v}"));
        }
    }
    s
}

/// The cases of a two-parameter sweep (scene key x method key), grouped by method label.
pub struct Sweep<'a> {
    pub group: String,
    pub scene_values: Vec<String>,
    pub method_values: Vec<String>,
    pub cells: BTreeMap<(String, String), CaseRuns<'a>>,
}

/// Cases that have scene parameter `scene_key` and method parameter `method_key`.
pub fn sweep<'a>(r: &'a Results, scene_key: &str, method_key: &str) -> Vec<Sweep<'a>> {
    let mut groups: BTreeMap<String, Sweep<'a>> = BTreeMap::new();
    for case in by_case(r) {
        if !case.ok() {
            continue;
        }
        let (Some(sv), Some(mv)) = (
            case.first.scene_param(scene_key),
            case.first.method_param(method_key),
        ) else {
            continue;
        };
        let g = method_group(case.first, method_key);
        let entry = groups.entry(g.clone()).or_insert_with(|| Sweep {
            group: g,
            scene_values: Vec::new(),
            method_values: Vec::new(),
            cells: BTreeMap::new(),
        });
        entry.scene_values.push(sv.clone());
        entry.method_values.push(mv.clone());
        entry.cells.insert((sv, mv), case);
    }
    groups
        .into_values()
        .map(|mut s| {
            s.scene_values = uniq_sorted(s.scene_values);
            s.method_values = uniq_sorted(s.method_values);
            s
        })
        .collect()
}

fn eps_label(v: &str) -> String {
    match v.parse::<f64>() {
        Ok(x) => format!("{x:.2} r"),
        Err(_) => v.to_string(),
    }
}

fn table1(r: &Results) -> Vec<Table> {
    sweep(r, "R", "eps_frac")
        .into_iter()
        .map(|s| {
            let mut cols = s.scene_values.clone();
            cols.reverse(); // R = 15, 10, 4 as in the paper
            let mut header = vec!["eps".to_string()];
            header.extend(cols.iter().map(|c| format!("R = {c}")));
            let rows = s
                .method_values
                .iter()
                .map(|e| {
                    let mut row = vec![eps_label(e)];
                    for c in &cols {
                        row.push(match s.cells.get(&(c.clone(), e.clone())) {
                            Some(case) => format!(
                                "{} c.; {} ms",
                                case.components_text(),
                                case.median_build_ms().map(fmt_ms).unwrap_or("-".into())
                            ),
                            None => "-".to_string(),
                        });
                    }
                    row
                })
                .collect();
            let repeats = s.cells.values().map(|c| c.runs.len()).max().unwrap_or(0);
            Table {
                title: format!("Table I: components found and build time ({})", s.group),
                header,
                rows,
                notes: vec![format!(
                    "N c.: components among the probes; T: median build time over {repeats} repeat(s)."
                )],
            }
        })
        .collect()
}

fn pick_r(values: &[String]) -> Option<String> {
    values
        .iter()
        .find(|v| v.parse::<f64>().ok() == Some(4.0))
        .or_else(|| values.first())
        .cloned()
}

fn table2(r: &Results) -> Vec<Table> {
    sweep(r, "R", "eps_frac")
        .into_iter()
        .filter_map(|s| {
            let rv = pick_r(&s.scene_values)?;
            let mut labels: Vec<String> = Vec::new();
            let mut unbounded: Vec<String> = Vec::new();
            let mut per_eps: Vec<(String, BTreeMap<String, String>)> = Vec::new();
            for e in &s.method_values {
                let Some(case) = s.cells.get(&(rv.clone(), e.clone())) else {
                    continue;
                };
                let mut cells = BTreeMap::new();
                for c in components_of(r, case) {
                    let l = component_label(c);
                    if !c.bounded {
                        if !unbounded.contains(&l) {
                            unbounded.push(l);
                        }
                        continue;
                    }
                    if !labels.contains(&l) {
                        labels.push(l.clone());
                    }
                    let text = match (c.volume_lower, c.volume_upper) {
                        (Some(lo), Some(up)) => format!("[{}, {}]", fmt_sig(lo), fmt_sig(up)),
                        (None, Some(up)) => format!("<= {}", fmt_sig(up)),
                        _ => "bounded".to_string(),
                    };
                    cells.insert(l, text);
                }
                per_eps.push((e.clone(), cells));
            }
            let mut header = vec!["eps".to_string()];
            header.extend(labels.iter().map(|l| format!("component {l}")));
            let rows = per_eps
                .iter()
                .map(|(e, cells)| {
                    let mut row = vec![eps_label(e)];
                    row.extend(
                        labels
                            .iter()
                            .map(|l| cells.get(l).cloned().unwrap_or("-".into())),
                    );
                    row
                })
                .collect();
            let mut notes = vec![
                "Cells: certified [lower, upper] volume bounds of the ball model's free space in \
                 (x, y, theta); unit: area x radians (the scene's length unit squared times \
                 radians); components named by the designed regions of their probes (a+b: merged)."
                    .to_string(),
            ];
            if !unbounded.is_empty() {
                notes.push(format!("Unbounded components: {}.", unbounded.join(", ")));
            }
            Some(Table {
                title: format!(
                    "Table II: volume bounds of the bounded components, R = {rv} ({})",
                    s.group
                ),
                header,
                rows,
                notes,
            })
        })
        .collect()
}

/// One row of the volume convergence: a case with `volume_refine` and its medians.
pub struct VolumeLevel<'a> {
    pub refine: f64,
    pub case: CaseRuns<'a>,
}

/// Cases with a method parameter `volume_refine`, grouped by scene and the other method
/// parameters, in refine order.
pub fn volume_levels(r: &Results) -> Vec<(String, Vec<VolumeLevel<'_>>)> {
    let mut groups: BTreeMap<String, Vec<VolumeLevel<'_>>> = BTreeMap::new();
    for case in by_case(r) {
        if !case.ok() {
            continue;
        }
        let Some(refine) = case
            .first
            .method_param("volume_refine")
            .and_then(|v| v.parse::<f64>().ok())
        else {
            continue;
        };
        let g = format!(
            "{}, {}",
            scene_label(case.first),
            method_group(case.first, "volume_refine")
        );
        groups
            .entry(g)
            .or_default()
            .push(VolumeLevel { refine, case });
    }
    groups
        .into_iter()
        .map(|(g, mut v)| {
            v.sort_by(|a, b| a.refine.total_cmp(&b.refine));
            (g, v)
        })
        .collect()
}

impl CaseRuns<'_> {
    pub fn median_volume_ms(&self) -> Option<f64> {
        median(
            &self
                .runs
                .iter()
                .filter_map(|r| r.volume_ms)
                .collect::<Vec<_>>(),
        )
    }
}

/// The volume bounds' convergence: ratio upper / lower per bounded component and the
/// volume stage's median time against `volume_refine`.
fn volume(r: &Results) -> Vec<Table> {
    volume_levels(r)
        .into_iter()
        .map(|(group, levels)| {
            let mut labels: Vec<String> = Vec::new();
            for l in &levels {
                for c in components_of(r, &l.case).into_iter().filter(|c| c.bounded) {
                    let lab = component_label(c);
                    if !labels.contains(&lab) {
                        labels.push(lab);
                    }
                }
            }
            let mut header: Vec<String> =
                ["volume_refine", "build ms", "volume ms", "volume / build"]
                    .iter()
                    .map(|s| s.to_string())
                    .collect();
            header.extend(
                labels
                    .iter()
                    .map(|l| format!("{l}: upper / lower [lower, upper]")),
            );
            let repeats = levels.iter().map(|l| l.case.runs.len()).max().unwrap_or(0);
            let rows = levels
                .iter()
                .map(|l| {
                    let (b, v) = (l.case.median_build_ms(), l.case.median_volume_ms());
                    let mut row = vec![
                        format!("{}", l.refine),
                        b.map(fmt_ms).unwrap_or("-".into()),
                        v.map(fmt_ms).unwrap_or("-".into()),
                        match (b, v) {
                            (Some(b), Some(v)) if b > 0.0 => format!("{:.1}", v / b),
                            _ => "-".into(),
                        },
                    ];
                    let comps = components_of(r, &l.case);
                    for lab in &labels {
                        let c = comps
                            .iter()
                            .find(|c| c.bounded && &component_label(c) == lab);
                        row.push(
                            match c.and_then(|c| Some((c.volume_lower?, c.volume_upper?))) {
                                Some((lo, up)) if lo > 0.0 => {
                                    format!("{:.3} [{}, {}]", up / lo, fmt_sig(lo), fmt_sig(up))
                                }
                                Some((lo, up)) => format!("inf [{}, {}]", fmt_sig(lo), fmt_sig(up)),
                                None => "-".into(),
                            },
                        );
                    }
                    row
                })
                .collect();
            Table {
                title: format!("Volume bounds against volume_refine ({group})"),
                header,
                rows,
                notes: vec![format!(
                    "Times: medians over {repeats} repeat(s), one thread; the volume stage covers \
                     every bounded component with probes. Bounds in area x radians."
                )],
            }
        })
        .collect()
}

fn scene_label(r: &RunRow) -> String {
    if r.family.is_empty() {
        return r.scene.clone();
    }
    let given: Vec<String> = r
        .scene_spec
        .split_once(':')
        .map(|(_, rest)| {
            rest.split(',')
                .filter(|kv| !kv.starts_with("seed="))
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default();
    if given.is_empty() {
        r.family.clone()
    } else {
        format!("{}:{}", r.family, given.join(","))
    }
}

fn methods(r: &Results) -> Table {
    let mut rows = Vec::new();
    for case in by_case(r) {
        let f = case.first;
        if !case.ok() {
            rows.push(vec![
                scene_label(f),
                f.method_label(),
                "error".into(),
                "-".into(),
                "-".into(),
                "-".into(),
                "-".into(),
                f.error.chars().take(60).collect(),
            ]);
            continue;
        }
        let volumes: Vec<String> = components_of(r, &case)
            .iter()
            .filter(|c| c.bounded)
            .map(|c| match (c.volume_lower, c.volume_upper) {
                (Some(lo), Some(up)) => {
                    format!("{}: [{}, {}]", component_label(c), fmt_sig(lo), fmt_sig(up))
                }
                _ => format!("{}: -", component_label(c)),
            })
            .collect();
        rows.push(vec![
            scene_label(f),
            f.method_label(),
            case.components_text(),
            f.components_true
                .map(|c| c.to_string())
                .unwrap_or("-".into()),
            case.completeness()
                .map(|c| format!("{c:.3}"))
                .unwrap_or("-".into()),
            case.soundness_violations()
                .map(|c| c.to_string())
                .unwrap_or("-".into()),
            case.median_total_ms().map(fmt_ms).unwrap_or("-".into()),
            if volumes.is_empty() {
                "-".into()
            } else {
                volumes.join("; ")
            },
        ]);
    }
    Table {
        title: "Methods on the same scenes".to_string(),
        header: [
            "scene",
            "method",
            "components found",
            "components true",
            "completeness",
            "soundness violations",
            "median time (ms)",
            "volume bounds of bounded components",
        ]
        .map(String::from)
        .to_vec(),
        rows,
        notes: vec![
            "Time: median total (build + queries + volumes) over the repeats. \"-\": not available (no ground truth in this run, no bounded component, or no volumes computed)."
                .to_string(),
        ],
    }
}

/// Outcome of one delta-sweep cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeltaCell {
    /// Every cross-region probe pair proved disconnected.
    Proved,
    NotProved,
    /// A cross-region pair the designer says is connected was "proved" disconnected.
    Unsound,
    /// No cross-region pair (all in collision, or one region).
    NoPair,
}

/// Whether a run proved the regions separate.
pub fn delta_cell(pairs: &[&PairRow]) -> DeltaCell {
    let cross: Vec<&&PairRow> = pairs
        .iter()
        .filter(|p| !p.region_a.is_empty() && !p.region_b.is_empty() && p.region_a != p.region_b)
        .filter(|p| p.verdict != "collision")
        .collect();
    if cross.is_empty() {
        return DeltaCell::NoPair;
    }
    if cross.iter().any(|p| {
        p.verdict == "disconnected" && (p.designed == "connected" || p.truth == "connected")
    }) {
        return DeltaCell::Unsound;
    }
    if cross.iter().all(|p| p.verdict == "disconnected") {
        DeltaCell::Proved
    } else {
        DeltaCell::NotProved
    }
}

/// The object's shrink `e` of a run: the method's `shrink` parameter if it reports one, else
/// its absolute `eps`, else `eps_frac` times the smallest object disc radius.
pub fn shrink_of(r: &RunRow) -> Option<f64> {
    let p = |k: &str| r.method_param(k).and_then(|v| v.parse::<f64>().ok());
    p("shrink")
        .or_else(|| p("eps"))
        .or_else(|| Some(p("eps_frac")? * r.object_min_radius?))
}

/// The theory's line for the corridor family: the shrunk object (discs `r - e`) passes a
/// passage whose width misses the object's passing width by `|kappa|` iff `|kappa| <= 2 e`, so
/// disconnection can be proved only below `kappa = -2 e`, and delta-completeness (METHOD.md
/// section 3) says a fine enough partition proves it there.
pub fn theory_kappa(e: f64) -> f64 {
    -2.0 * e
}

fn delta(r: &Results) -> Vec<Table> {
    sweep(r, "kappa", "eps_frac")
        .into_iter()
        .map(|s| {
            let mut header = vec!["kappa".to_string()];
            header.extend(s.method_values.iter().map(|e| format!("eps = {}", eps_label(e))));
            let mut line: Vec<Option<f64>> = Vec::new();
            for e in &s.method_values {
                let es: Vec<f64> = s
                    .cells
                    .iter()
                    .filter(|((_, m), _)| m == e)
                    .filter_map(|(_, c)| shrink_of(c.first))
                    .collect();
                line.push(median(&es).map(theory_kappa));
            }
            let mut rows = Vec::new();
            let mut misses = 0;
            for k in &s.scene_values {
                let kv = k.parse::<f64>().ok();
                let mut row = vec![k.clone()];
                for (j, e) in s.method_values.iter().enumerate() {
                    let Some(case) = s.cells.get(&(k.clone(), e.clone())) else {
                        row.push("-".into());
                        continue;
                    };
                    let expected = matches!((kv, line[j]), (Some(kv), Some(l)) if kv < l);
                    row.push(match delta_cell(&pairs_of(r, case)) {
                        DeltaCell::Proved => "proved".into(),
                        DeltaCell::NotProved if expected => {
                            misses += 1;
                            "no*".into()
                        }
                        DeltaCell::NotProved => "no".into(),
                        DeltaCell::Unsound => "UNSOUND".into(),
                        DeltaCell::NoPair => "n/a".into(),
                    });
                }
                rows.push(row);
            }
            let mut theory = vec!["theory: proved below kappa".to_string()];
            theory.extend(line.iter().map(|l| l.map(fmt_sig).unwrap_or("-".into())));
            rows.push(theory);
            Table {
                title: format!("Delta-completeness: passage margin kappa x eps ({})", s.group),
                header,
                rows,
                notes: vec![format!(
                    "proved: every probe pair across the passage proved disconnected. Theory's line: \
                     kappa = -2 e, e the object's shrink (eps in paper mode); a shrunk object cannot \
                     pass below it, where a fine enough partition proves disconnection (METHOD.md \
                     section 3). no*: below the line but not proved ({misses} cell(s))."
                )],
            }
        })
        .collect()
}

/// Text of an optional width.
fn fmt_opt(x: Option<f64>) -> String {
    x.map(fmt_sig).unwrap_or_else(|| "-".to_string())
}

/// The `passages` table: one row per case and pair of `passages.csv` (see the module doc).
pub fn passages(r: &Results, rows: &[super::passages::PassageRow]) -> Table {
    use super::passages::holds_designed;
    let cases = by_case(r);
    let mut out = Vec::new();
    for case in &cases {
        let mine: Vec<&super::passages::PassageRow> = rows
            .iter()
            .filter(|p| p.case_id == case.first.case_id)
            .collect();
        // Pairs in their first appearance order.
        let mut order: Vec<(&str, &str)> = Vec::new();
        for p in &mine {
            if !order.contains(&(p.a.as_str(), p.b.as_str())) {
                order.push((p.a.as_str(), p.b.as_str()));
            }
        }
        for (a, b) in order {
            let reps: Vec<&&super::passages::PassageRow> =
                mine.iter().filter(|p| p.a == a && p.b == b).collect();
            let first = reps[0];
            let status = if reps.iter().all(|p| p.status == first.status) {
                first.status.clone()
            } else {
                "mixed".to_string()
            };
            // Over the repeats: the weakest claims (smallest lower, largest upper).
            let lower = if reps.iter().all(|p| p.width_lower.is_some()) {
                reps.iter().filter_map(|p| p.width_lower).reduce(f64::min)
            } else {
                None
            };
            let upper = reps.iter().filter_map(|p| p.width_upper).reduce(f64::max);
            let designed = first.designed_width;
            let combined = super::passages::PassageRow {
                width_lower: lower,
                width_upper: upper,
                ..(*first).clone()
            };
            let holds = match holds_designed(&combined) {
                Some(true) => "yes",
                Some(false) => "NO",
                None => "-",
            };
            let ratio = match (upper, designed) {
                (Some(u), Some(d)) if d > 0.0 => format!("{:.3}", u / d),
                _ => "-".to_string(),
            };
            let bottleneck = match (
                first.bottleneck_x,
                first.bottleneck_y,
                first.bottleneck_theta,
            ) {
                (Some(x), Some(y), Some(t)) => format!(
                    "{}({}, {}, {:.3} rad)",
                    first
                        .bottleneck_slice
                        .map(|k| format!("slice {k} "))
                        .unwrap_or_default(),
                    fmt_sig(x),
                    fmt_sig(y),
                    t
                ),
                _ => "-".to_string(),
            };
            let times: Vec<f64> = reps.iter().map(|p| p.time_ms).collect();
            out.push(vec![
                case.first.scene_spec.clone(),
                case.first.method_label(),
                format!("{a} - {b}"),
                status,
                format!("[{}, {}]", fmt_opt(lower), fmt_opt(upper)),
                fmt_opt(designed),
                holds.to_string(),
                ratio,
                bottleneck,
                median(&times)
                    .map(fmt_ms)
                    .unwrap_or_else(|| "-".to_string()),
            ]);
        }
    }
    Table {
        title: "Narrow passages: certified width intervals".to_string(),
        header: [
            "scene",
            "method",
            "pair",
            "status",
            "[lower, upper]",
            "designed",
            "holds",
            "upper / designed",
            "bottleneck",
            "time (ms)",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: out,
        notes: vec![
            "Widths are clearances (scene length units) of the ball model: the largest \
             clearance a path between the pair keeps; `infinity` is the way out."
                .to_string(),
            "holds: lower <= designed <= upper (an unknown lower bound, `-`, counts as 0); \
             over the repeats the smallest lower and the largest upper are shown."
                .to_string(),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats() {
        let t = Table {
            title: "T_1 & co".into(),
            header: vec!["a".into(), "b".into()],
            rows: vec![vec!["1".into(), "x, y".into()]],
            notes: vec!["n".into()],
        };
        let md = t.render(Format::Markdown);
        assert!(
            md.contains("| a | b |") && md.contains("|---|---|") && md.contains("| 1 | x, y |"),
            "{md}"
        );
        let tex = t.render(Format::Latex);
        assert!(
            tex.contains("T\\_1 \\& co") && tex.contains("1 & x, y \\\\"),
            "{tex}"
        );
        let csv = t.render(Format::Csv);
        assert_eq!(csv, "a,b\n1,\"x, y\"\n");
    }

    #[test]
    fn numbers() {
        assert_eq!(fmt_sig(68676.4), "68676");
        assert_eq!(fmt_sig(12.3456), "12.35");
        assert_eq!(fmt_sig(0.012345), "0.01235");
        assert_eq!(fmt_ms(2.5), "2.50");
        assert_eq!(fmt_ms(1354.2), "1354");
        let mut v = vec!["10".to_string(), "4".to_string(), "15".to_string()];
        sort_num(&mut v);
        assert_eq!(v, ["4", "10", "15"]);
    }
}
