//! SVG figures from a result folder's CSVs (`cagebench plot NAME DIR --out FILE.svg`), drawn
//! with plotters:
//! - `time-eps`: median build time vs eps, one line per `R` (the paper's Table I as a figure);
//! - `components-eps`: components found vs eps, one line per `R`;
//! - `volume-eps`: upper and lower volume bounds of each bounded component vs eps (`R = 4`,
//!   else the smallest `R`): the two should converge as eps falls;
//! - `delta`: the delta-completeness map, kappa vs eps, proved or not, with the theory's line;
//! - `time-completeness`: completeness vs median time, one series per method;
//! - `volume-refine`: the volume bounds' ratio upper / lower of each bounded component vs
//!   `volume_refine`;
//! - `volume-time`: the volume stage's and the build's median time vs `volume_refine`;
//! - `passages`: the narrow-passage width intervals of `passages.csv` vs eps (runs with an
//!   `eps_frac`): per scene and method, one pair (the first with a designed width), its upper
//!   bound (solid) and lower bound (dashed, hollow markers), and the designed width as a grey
//!   dashed line.

use super::median;
use super::rows::Results;
use super::table::{
    component_label, components_of, delta_cell, pairs_of, shrink_of, sweep, theory_kappa,
    volume_levels, DeltaCell,
};
use crate::error::{Error, Result};
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// The plot names `plot` knows.
pub const NAMES: [&str; 8] = [
    "time-eps",
    "components-eps",
    "volume-eps",
    "delta",
    "time-completeness",
    "volume-refine",
    "volume-time",
    "passages",
];

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

type Points = Vec<(f64, f64)>;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Marker {
    Filled,
    Hollow,
    Cross,
}

struct Series {
    label: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    line: bool,
    dashed: bool,
    marker: Option<Marker>,
}

impl Series {
    fn line(label: String, points: Vec<(f64, f64)>, color: RGBColor) -> Series {
        Series {
            label,
            points,
            color,
            line: true,
            dashed: false,
            marker: Some(Marker::Filled),
        }
    }
}

fn plot_err(e: impl std::fmt::Display) -> Error {
    Error::Other(format!("plot: {e}"))
}

fn range(values: impl Iterator<Item = f64>, zero: bool) -> (f64, f64) {
    let v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    let (mut lo, mut hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let pad = if hi > lo {
        0.06 * (hi - lo)
    } else {
        0.5 * hi.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

fn draw(
    out: &Path,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    y_zero: bool,
) -> Result<()> {
    if series.iter().all(|s| s.points.is_empty()) {
        return Err(Error::Other(format!(
            "plot `{title}`: no data in this folder"
        )));
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|err| Error::Io {
            file: dir.display().to_string(),
            err,
        })?;
    }
    let (x0, x1) = range(
        series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
        false,
    );
    let (y0, y1) = range(
        series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
        y_zero,
    );
    let root = SVGBackend::new(out, (860, 580)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(18)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style(("sans-serif", 17))
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(plot_err)?;
    for s in series {
        let color = s.color;
        let mut labelled = false;
        if s.line && s.points.len() > 1 {
            let style = color.stroke_width(2);
            let anno = if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(s.points.clone(), 8, 5, style))
                    .map_err(plot_err)?
            } else {
                chart
                    .draw_series(LineSeries::new(s.points.clone(), style))
                    .map_err(plot_err)?
            };
            if !s.label.is_empty() {
                let dashed = s.dashed;
                anno.label(s.label.clone()).legend(move |(x, y)| {
                    if dashed {
                        PathElement::new(
                            vec![(x, y), (x + 7, y), (x + 12, y), (x + 20, y)],
                            color.stroke_width(2),
                        )
                    } else {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    }
                });
                labelled = true;
            }
        }
        if let Some(m) = s.marker {
            let anno = match m {
                Marker::Filled => chart
                    .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, color.filled())))
                    .map_err(plot_err)?,
                Marker::Hollow => chart
                    .draw_series(
                        s.points
                            .iter()
                            .map(|&p| Circle::new(p, 5, color.stroke_width(2))),
                    )
                    .map_err(plot_err)?,
                Marker::Cross => chart
                    .draw_series(
                        s.points
                            .iter()
                            .map(|&p| Circle::new(p, 6, color.stroke_width(3))),
                    )
                    .map_err(plot_err)?,
            };
            if !labelled && !s.label.is_empty() {
                anno.label(s.label.clone()).legend(move |(x, y)| match m {
                    Marker::Filled => Circle::new((x + 10, y), 4, color.filled()),
                    _ => Circle::new((x + 10, y), 5, color.stroke_width(2)),
                });
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(plot_err)?;
    root.present().map_err(plot_err)?;
    Ok(())
}

fn f(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Draws the named figure of a result folder into `out` (SVG).
pub fn plot(name: &str, dir: &Path, out: &Path) -> Result<()> {
    let r = Results::load(dir)?;
    let eps_desc = "eps (fraction of the object disc radius r)";
    match name {
        "time-eps" | "components-eps" => {
            let mut series = Vec::new();
            for s in sweep(&r, "R", "eps_frac") {
                let mut rs = s.scene_values.clone();
                rs.reverse();
                for rv in rs {
                    let pts: Vec<(f64, f64)> = s
                        .method_values
                        .iter()
                        .filter_map(|e| {
                            let case = s.cells.get(&(rv.clone(), e.clone()))?;
                            let y = if name == "time-eps" {
                                case.median_build_ms()?
                            } else {
                                let c: Vec<f64> = case
                                    .runs
                                    .iter()
                                    .filter_map(|x| x.components_found)
                                    .map(|x| x as f64)
                                    .collect();
                                median(&c)?
                            };
                            Some((f(e)?, y))
                        })
                        .collect();
                    let label = format!(
                        "R = {rv}{}",
                        if s.group == "slice mode=paper" {
                            String::new()
                        } else {
                            format!(" ({})", s.group)
                        }
                    );
                    series.push(Series::line(
                        label,
                        pts,
                        PALETTE[series.len() % PALETTE.len()],
                    ));
                }
            }
            if name == "time-eps" {
                draw(
                    out,
                    "Build time vs eps",
                    eps_desc,
                    "median build time (ms)",
                    &series,
                    true,
                )
            } else {
                draw(
                    out,
                    "Components found vs eps",
                    eps_desc,
                    "components among the probes",
                    &series,
                    true,
                )
            }
        }
        "volume-eps" => {
            let mut series = Vec::new();
            for s in sweep(&r, "R", "eps_frac") {
                let rv = s
                    .scene_values
                    .iter()
                    .find(|v| f(v) == Some(4.0))
                    .or(s.scene_values.first())
                    .cloned();
                let Some(rv) = rv else { continue };
                let mut by_label: BTreeMap<String, (Points, Points)> = BTreeMap::new();
                for e in &s.method_values {
                    let (Some(case), Some(x)) = (s.cells.get(&(rv.clone(), e.clone())), f(e))
                    else {
                        continue;
                    };
                    for c in components_of(&r, case).into_iter().filter(|c| c.bounded) {
                        let entry = by_label.entry(component_label(c)).or_default();
                        if let Some(up) = c.volume_upper {
                            entry.0.push((x, up));
                        }
                        if let Some(lo) = c.volume_lower {
                            entry.1.push((x, lo));
                        }
                    }
                }
                for (label, (up, lo)) in by_label {
                    let color = PALETTE[(series.len() / 2) % PALETTE.len()];
                    series.push(Series::line(
                        format!("{label}: upper (R = {rv})"),
                        up,
                        color,
                    ));
                    series.push(Series {
                        label: format!("{label}: lower"),
                        points: lo,
                        color,
                        line: true,
                        dashed: true,
                        marker: Some(Marker::Hollow),
                    });
                }
            }
            draw(
                out,
                "Volume bounds of the bounded components vs eps",
                eps_desc,
                "volume in (x, y, theta)",
                &series,
                true,
            )
        }
        "volume-refine" | "volume-time" => {
            let mut series = Vec::new();
            for (group, levels) in volume_levels(&r) {
                let mut by_label: BTreeMap<String, Points> = BTreeMap::new();
                let (mut vol, mut build) = (Vec::new(), Vec::new());
                for l in &levels {
                    if let Some(v) = l.case.median_volume_ms() {
                        vol.push((l.refine, v));
                    }
                    if let Some(b) = l.case.median_build_ms() {
                        build.push((l.refine, b));
                    }
                    for c in components_of(&r, &l.case).into_iter().filter(|c| c.bounded) {
                        if let (Some(lo), Some(up)) = (c.volume_lower, c.volume_upper) {
                            if lo > 0.0 {
                                by_label
                                    .entry(component_label(c))
                                    .or_default()
                                    .push((l.refine, up / lo));
                            }
                        }
                    }
                }
                if name == "volume-refine" {
                    for (label, pts) in by_label {
                        let color = PALETTE[series.len() % PALETTE.len()];
                        series.push(Series::line(format!("{label} ({group})"), pts, color));
                    }
                } else {
                    let color = PALETTE[(series.len() / 2) % PALETTE.len()];
                    series.push(Series::line(format!("volume stage ({group})"), vol, color));
                    series.push(Series {
                        label: format!("build ({group})"),
                        points: build,
                        color,
                        line: true,
                        dashed: true,
                        marker: Some(Marker::Hollow),
                    });
                }
            }
            if name == "volume-refine" {
                draw(
                    out,
                    "Volume bounds: upper / lower vs volume_refine",
                    "volume_refine",
                    "upper / lower",
                    &series,
                    false,
                )
            } else {
                draw(
                    out,
                    "Volume stage and build time vs volume_refine",
                    "volume_refine",
                    "median time, one thread (ms)",
                    &series,
                    true,
                )
            }
        }
        "delta" => {
            let mut proved = Vec::new();
            let mut not = Vec::new();
            let mut unsound = Vec::new();
            let mut line = Vec::new();
            for s in sweep(&r, "kappa", "eps_frac") {
                for e in &s.method_values {
                    let Some(x) = f(e) else { continue };
                    let mut es = Vec::new();
                    for k in &s.scene_values {
                        let (Some(case), Some(y)) = (s.cells.get(&(k.clone(), e.clone())), f(k))
                        else {
                            continue;
                        };
                        es.extend(shrink_of(case.first));
                        match delta_cell(&pairs_of(&r, case)) {
                            DeltaCell::Proved => proved.push((x, y)),
                            DeltaCell::NotProved => not.push((x, y)),
                            DeltaCell::Unsound => unsound.push((x, y)),
                            DeltaCell::NoPair => {}
                        }
                    }
                    if let Some(m) = median(&es) {
                        line.push((x, theory_kappa(m)));
                    }
                }
            }
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
            let series = vec![
                Series {
                    label: "disconnection proved".into(),
                    points: proved,
                    color: PALETTE[2],
                    line: false,
                    dashed: false,
                    marker: Some(Marker::Filled),
                },
                Series {
                    label: "not proved".into(),
                    points: not,
                    color: PALETTE[1],
                    line: false,
                    dashed: false,
                    marker: Some(Marker::Hollow),
                },
                Series {
                    label: "UNSOUND (proved, but connected)".into(),
                    points: unsound,
                    color: BLACK,
                    line: false,
                    dashed: false,
                    marker: Some(Marker::Cross),
                },
                Series {
                    label: "theory: kappa = -2 e(eps)".into(),
                    points: line,
                    color: BLACK,
                    line: true,
                    dashed: true,
                    marker: None,
                },
            ];
            draw(
                out,
                "Delta-completeness: passage margin vs eps",
                eps_desc,
                "passage margin kappa (length)",
                &series,
                false,
            )
        }
        "time-completeness" => {
            let mut by_method: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
            for case in super::table::by_case(&r) {
                if let (Some(t), Some(c)) = (case.median_total_ms(), case.completeness()) {
                    by_method
                        .entry(case.first.method.clone())
                        .or_default()
                        .push((t, c));
                }
            }
            if by_method.is_empty() {
                return Err(Error::Other(
                    "plot `time-completeness`: no completeness in this folder (run a suite with truth = true)".into(),
                ));
            }
            let series: Vec<Series> = by_method
                .into_iter()
                .enumerate()
                .map(|(i, (m, pts))| Series {
                    label: m,
                    points: pts,
                    color: PALETTE[i % PALETTE.len()],
                    line: false,
                    dashed: false,
                    marker: Some(Marker::Filled),
                })
                .collect();
            draw(
                out,
                "Completeness vs time per method",
                "median total time (ms)",
                "completeness (share of known disconnections proved)",
                &series,
                true,
            )
        }
        "passages" => {
            let rows = super::passages::load_passages(dir)?;
            let series = passage_series(&r, &rows);
            draw(
                out,
                "Narrow passages: width bounds vs eps",
                eps_desc,
                "passage width (clearance, scene units)",
                &series,
                true,
            )
        }
        other => Err(Error::Other(format!(
            "unknown plot `{other}` (known: {})",
            NAMES.join(", ")
        ))),
    }
}

/// The series of the `passages` plot (see the module doc).
fn passage_series(r: &Results, rows: &[super::passages::PassageRow]) -> Vec<Series> {
    // (scene, method without eps_frac) -> pair -> eps -> (lowers, uppers, designed).
    type Cell = (Vec<f64>, Vec<f64>, Option<f64>);
    type PerEps = BTreeMap<String, Cell>;
    let mut groups: BTreeMap<(usize, String, String), (String, PerEps)> = BTreeMap::new();
    let runs: BTreeMap<(&str, usize), &super::rows::RunRow> = r
        .runs
        .iter()
        .filter(|x| x.ok())
        .map(|x| ((x.case_id.as_str(), x.repeat), x))
        .collect();
    let with_designed = rows.iter().any(|p| p.designed_width.is_some());
    for p in rows {
        if with_designed && p.designed_width.is_none() {
            continue;
        }
        let Some(run) = runs.get(&(p.case_id.as_str(), p.repeat)) else {
            continue;
        };
        let Some(eps) = run.method_param("eps_frac") else {
            continue;
        };
        let mut label = run.method.clone();
        for (k, v) in super::rows::decode_params(&run.method_given) {
            if k != "seed" && k != "eps_frac" {
                label.push_str(&format!(" {k}={v}"));
            }
        }
        let order = r
            .runs
            .iter()
            .position(|x| x.scene_spec == run.scene_spec)
            .unwrap_or(0);
        let entry = groups
            .entry((order, run.scene_spec.clone(), label))
            .or_insert_with(|| (format!("{} - {}", p.a, p.b), BTreeMap::new()));
        // One pair per group: the first met.
        if entry.0 != format!("{} - {}", p.a, p.b) {
            continue;
        }
        let cell = entry.1.entry(eps).or_insert((Vec::new(), Vec::new(), None));
        if let Some(l) = p.width_lower {
            cell.0.push(l);
        }
        if let Some(u) = p.width_upper {
            cell.1.push(u);
        }
        cell.2 = p.designed_width.or(cell.2);
    }
    let mut series = Vec::new();
    let mut designed_drawn: Vec<(String, u64)> = Vec::new();
    for (k, ((_, scene, method), (pair, per_eps))) in groups.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let pts = |pick: &dyn Fn(&Cell) -> Option<f64>| -> Points {
            let mut v: Points = per_eps
                .iter()
                .filter_map(|(e, c)| Some((f(e)?, pick(c)?)))
                .collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        let upper = pts(&|c| c.1.iter().copied().reduce(f64::max));
        let lower = pts(&|c| c.0.iter().copied().reduce(f64::min));
        let name = format!("{scene} {method} {pair}");
        series.push(Series::line(format!("{name}: upper"), upper, color));
        series.push(Series {
            label: format!("{name}: lower"),
            points: lower,
            color,
            line: true,
            dashed: true,
            marker: Some(Marker::Hollow),
        });
        let designed = per_eps.values().find_map(|c| c.2);
        let xs: Vec<f64> = per_eps.keys().filter_map(|e| f(e)).collect();
        if let (Some(d), Some(x0), Some(x1)) = (
            designed,
            xs.iter().copied().reduce(f64::min),
            xs.iter().copied().reduce(f64::max),
        ) {
            // The designed width once per scene.
            let key = (scene.clone(), d.to_bits());
            if !designed_drawn.contains(&key) {
                designed_drawn.push(key);
                series.push(Series {
                    label: format!("{scene}: designed"),
                    points: vec![(x0, d), (x1.max(x0 + 1e-9), d)],
                    color: RGBColor(120, 120, 120),
                    line: true,
                    dashed: true,
                    marker: None,
                });
            }
        }
    }
    series
}
