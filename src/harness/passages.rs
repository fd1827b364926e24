//! Narrow passages in the harness and the CLI (issue 15): the one call into
//! [`crate::passages`], the designed widths of a report's pairs, and the rows of
//! `passages.csv`.
//!
//! `passages.csv` ([`PassageRow`]) holds one row per run and pair (`b = infinity` for a way
//! out): the certified interval `[width_lower, width_upper]`, the scene's designed width and
//! where the upper bound's bottleneck is. It is written by suites with `passages = true`
//! next to the other CSVs, before `runs.csv`, so that resume keeps exactly the finished cases.

use super::rows::read_rows;
use crate::error::{Error, Result};
use crate::passages::{PairStatus, PairWidth, PassageOptions, PassagesReport, INFINITY};
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file name of the passages CSV.
pub const PASSAGES: &str = "passages.csv";

/// One pair of one run (`passages.csv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PassageRow {
    pub case_id: String,
    pub repeat: usize,
    pub method: String,
    pub a: String,
    /// A probe, or `infinity` for the way out.
    pub b: String,
    /// `interval`, `disconnected` or `collision`.
    pub status: String,
    pub width_lower: Option<f64>,
    pub width_upper: Option<f64>,
    pub designed_width: Option<f64>,
    pub bottleneck_slice: Option<usize>,
    pub bottleneck_x: Option<f64>,
    pub bottleneck_y: Option<f64>,
    pub bottleneck_theta: Option<f64>,
    pub time_ms: f64,
}

/// An empty row, for the header.
pub fn example_passage() -> PassageRow {
    PassageRow {
        case_id: String::new(),
        repeat: 0,
        method: String::new(),
        a: String::new(),
        b: String::new(),
        status: String::new(),
        width_lower: None,
        width_upper: None,
        designed_width: None,
        bottleneck_slice: None,
        bottleneck_x: None,
        bottleneck_y: None,
        bottleneck_theta: None,
        time_ms: 0.0,
    }
}

/// Reads `passages.csv` of a result folder (no file: no rows).
pub fn load_passages(dir: &Path) -> Result<Vec<PassageRow>> {
    read_rows(&dir.join(PASSAGES))
}

/// The word of a status, as written in the CSV and the JSON.
pub fn status_word(s: PairStatus) -> &'static str {
    match s {
        PairStatus::Interval => "interval",
        PairStatus::Disconnected => "disconnected",
        PairStatus::Collision => "collision",
    }
}

/// The designed width of the pair `a` - `b` (probe names; `b` may be [`INFINITY`]) from the
/// scene's [`crate::scene::DesignedWidth`]s: one naming the two probes, else one naming
/// their (different) regions, in either order. A probe without a region, two probes of one
/// region, or a pair no entry names have none.
pub fn designed_width(scene: &Scene, a: &str, b: &str) -> Option<f64> {
    let matches = |x: &str, y: &str| {
        scene
            .designed_widths
            .iter()
            .find(|w| (w.a == x && w.b == y) || (w.a == y && w.b == x))
            .map(|w| w.width)
    };
    if let Some(w) = matches(a, b) {
        return Some(w);
    }
    let region = |p: &str| -> Option<String> {
        if p == INFINITY {
            Some(INFINITY.to_string())
        } else {
            scene.probe(p)?.region.clone()
        }
    };
    let (ra, rb) = (region(a)?, region(b)?);
    if ra == rb {
        return None;
    }
    matches(&ra, &rb)
}

/// Fills every pair's `designed_width` from the scene.
pub fn fill_designed(scene: &Scene, report: &mut PassagesReport) {
    for p in &mut report.pairs {
        p.designed_width = designed_width(scene, &p.a, &p.b);
    }
}

/// The narrow-passage bounds of a scene, designed widths filled in.
pub fn compute(scene: &Scene, opts: &PassageOptions) -> Result<PassagesReport> {
    let mut report = crate::passages::compute(scene, opts)?;
    fill_designed(scene, &mut report);
    Ok(report)
}

/// The pairs of `--pairs a:b,c:d` (or a suite's `pairs`), checked against the scene's
/// probes: an unknown name is an error naming it and the known ones.
pub fn parse_pairs(scene: &Scene, text: &str) -> Result<Vec<[String; 2]>> {
    let items: Vec<&str> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    check_pairs(
        scene,
        &items
            .iter()
            .map(|s| match s.split_once(':') {
                Some((a, b)) => Ok([a.trim().to_string(), b.trim().to_string()]),
                None => Err(Error::Other(format!(
                    "pairs `{text}`: `{s}` is not a pair (expected a:b)"
                ))),
            })
            .collect::<Result<Vec<_>>>()?,
    )
}

/// Checks pairs of probe names against a scene (see [`parse_pairs`]).
pub fn check_pairs(scene: &Scene, pairs: &[[String; 2]]) -> Result<Vec<[String; 2]>> {
    let known: Vec<&str> = scene.probes.iter().map(|p| p.name.as_str()).collect();
    for [a, b] in pairs {
        for name in [a, b] {
            if name == INFINITY {
                return Err(Error::Other(format!(
                    "pair `{a}:{b}`: the way out is not a probe; use --escape (suites: \
                     `passages_escape = true`)"
                )));
            }
            if !known.contains(&name.as_str()) {
                return Err(Error::Other(format!(
                    "pair `{a}:{b}`: scene `{}` has no probe `{name}` (known: {})",
                    scene.name,
                    known.join(", ")
                )));
            }
        }
        if a == b {
            return Err(Error::Other(format!("pair `{a}:{b}`: a probe with itself")));
        }
    }
    Ok(pairs.to_vec())
}

/// The CSV rows of one run's report.
pub fn rows_of(case_id: &str, repeat: usize, report: &PassagesReport) -> Vec<PassageRow> {
    report
        .pairs
        .iter()
        .map(|p| {
            let b = p.bottleneck.as_ref();
            PassageRow {
                case_id: case_id.to_string(),
                repeat,
                method: report.method.clone(),
                a: p.a.clone(),
                b: p.b.clone(),
                status: status_word(p.status).to_string(),
                width_lower: p.width_lower,
                width_upper: p.width_upper,
                designed_width: p.designed_width,
                bottleneck_slice: b.and_then(|b| b.slice),
                bottleneck_x: b.map(|b| b.x),
                bottleneck_y: b.map(|b| b.y),
                bottleneck_theta: b.map(|b| b.theta),
                time_ms: p.time_ms,
            }
        })
        .collect()
}

/// The pair whose certified upper bound is smallest among those with a bottleneck: the
/// narrowest passage of the report.
pub fn narrowest(report: &PassagesReport) -> Option<&PairWidth> {
    report
        .pairs
        .iter()
        .filter(|p| p.bottleneck.is_some())
        .filter_map(|p| p.width_upper.map(|u| (u, p)))
        .min_by(|x, y| x.0.total_cmp(&y.0))
        .map(|(_, p)| p)
}

/// Whether a row's interval holds its designed width (`None` without a designed width or an
/// interval): the check `width_lower <= designed <= width_upper` (an unknown lower bound
/// counts as 0). A pair certified `disconnected` that has a designed (positive) width fails
/// it: the claim contradicts the designer.
pub fn holds_designed(row: &PassageRow) -> Option<bool> {
    let d = row.designed_width?;
    if row.status == status_word(PairStatus::Disconnected) {
        return Some(d <= 0.0);
    }
    let up = row.width_upper?;
    Some(row.width_lower.unwrap_or(0.0) <= d && d <= up)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::families::build_family;
    use crate::passages::Bottleneck;

    pub(crate) fn pair(a: &str, b: &str, lower: Option<f64>, upper: Option<f64>) -> PairWidth {
        PairWidth {
            a: a.into(),
            b: b.into(),
            status: PairStatus::Interval,
            width_lower: lower,
            width_upper: upper,
            upper_source: "filtration".into(),
            bottleneck: upper.map(|u| Bottleneck {
                slice: Some(3),
                x: 17.0,
                y: 6.0,
                theta: u,
                kind: "join".into(),
            }),
            designed_width: None,
            time_ms: 1.5,
        }
    }

    #[test]
    fn designed_width_by_probes_regions() {
        let s = build_family("corridor:kappa=1").unwrap();
        let w = s.designed_widths[0].width;
        assert_eq!(designed_width(&s, "left-a", "right-b"), Some(w));
        assert_eq!(designed_width(&s, "right-b", "left-b"), Some(w));
        // Same region, or the way out (none stated for the closed corridor).
        assert_eq!(designed_width(&s, "left-a", "left-b"), None);
        assert_eq!(designed_width(&s, "left-a", INFINITY), None);
        let ring = build_family("ring:gap=3").unwrap();
        let e = ring.designed_widths[0].width;
        assert_eq!(designed_width(&ring, "in-a", INFINITY), Some(e));
        assert_eq!(designed_width(&ring, "out-b", "in-c"), Some(e));
        assert_eq!(designed_width(&ring, "out-a", INFINITY), None);
    }

    #[test]
    fn pairs_are_checked_by_name() {
        let s = build_family("corridor:kappa=1").unwrap();
        assert_eq!(
            parse_pairs(&s, "left-a:right-a, left-b:right-b").unwrap(),
            vec![
                ["left-a".to_string(), "right-a".to_string()],
                ["left-b".to_string(), "right-b".to_string()]
            ]
        );
        let e = parse_pairs(&s, "left-a:nosuch").unwrap_err().to_string();
        assert!(
            e.contains("nosuch") && e.contains("known: left-a, left-b, right-a, right-b"),
            "{e}"
        );
        assert!(parse_pairs(&s, "left-a").is_err());
        assert!(parse_pairs(&s, "left-a:left-a").is_err());
        let e = parse_pairs(&s, "left-a:infinity").unwrap_err().to_string();
        assert!(e.contains("--escape"), "{e}");
    }

    #[test]
    fn rows_and_narrowest() {
        let s = build_family("corridor:kappa=1").unwrap();
        let mut report = PassagesReport {
            scene: s.name.clone(),
            method: "slice".into(),
            params: Default::default(),
            settings: Default::default(),
            pairs: vec![
                pair("left-a", "right-a", Some(0.5), Some(0.53)),
                pair("left-a", "left-b", None, Some(1.4)),
                PairWidth {
                    status: PairStatus::Disconnected,
                    ..pair("left-b", "right-b", None, None)
                },
            ],
            builds: 1,
            upper_ms: 3.0,
            lower_ms: 4.0,
            time_ms: 7.0,
        };
        fill_designed(&s, &mut report);
        assert_eq!(
            report.pairs[0].designed_width,
            Some(s.designed_widths[0].width)
        );
        assert_eq!(report.pairs[1].designed_width, None);
        let rows = rows_of("c1", 2, &report);
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[0].status, "interval");
        assert_eq!(rows[2].status, "disconnected");
        assert_eq!(rows[0].bottleneck_slice, Some(3));
        assert_eq!(rows[2].bottleneck_x, None);
        assert_eq!(holds_designed(&rows[0]), Some(true));
        assert_eq!(holds_designed(&rows[1]), None);
        // A certified disconnection of a pair with a designed width (left-b and right-b are
        // in the regions left and right) contradicts it; without one it says nothing.
        assert_eq!(rows[2].designed_width, Some(s.designed_widths[0].width));
        assert_eq!(holds_designed(&rows[2]), Some(false));
        let plain = PassageRow {
            designed_width: None,
            ..rows[2].clone()
        };
        assert_eq!(holds_designed(&plain), None);
        assert_eq!(narrowest(&report).unwrap().b, "right-a");
    }
}
