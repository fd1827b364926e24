//! Resource limits, checked from the parameters alone before any work, so that a hostile or
//! mistyped input is refused with a message instead of aborting on allocation or running for
//! hours.
//!
//! | key        | default       | what is estimated                                          |
//! |------------|---------------|------------------------------------------------------------|
//! | `discs`    | 5,000,000     | cover candidates of one polygon, and a scene's discs       |
//! | `vertices` | 2,000,000     | polygon vertices a family builds                           |
//! | `centres`  | 40,000,000    | slice method: slices x collision centres (before pruning)  |
//! | `cells`    | 50,000,000    | cells baseline: `max_cells`                                |
//! | `samples`  | 20,000,000    | McCarthy baseline: `samples`                               |
//! | `cases`    | 1,000,000     | cases of a suite's grid                                    |
//! | `memory`   | 8 GiB         | bytes, from the largest of the estimates above            |
//! | `coordinate` | 1e12        | largest coordinate magnitude of a scene                    |
//! | `work`     | 2e10          | cover: candidates x polygon edges (about a minute's tests) |
//!
//! Raise one with `--limit KEY=VALUE` (repeatable) or `--max-memory 16G` on any command; the
//! values in force are written into a result folder's `meta.json` (`limits`).
//! The memory estimate uses generous per-item sizes ([`BYTES_PER_CENTRE`] and friends), so it
//! refuses early rather than late.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::sync::RwLock;

/// Bytes per collision centre of a slice build (spade vertex, its edges, cell labels).
pub const BYTES_PER_CENTRE: f64 = 400.0;
/// Bytes per cover candidate or disc.
pub const BYTES_PER_DISC: f64 = 64.0;
/// Bytes per cell of the cells baseline.
pub const BYTES_PER_CELL: f64 = 120.0;
/// Bytes per McCarthy sample (lifted point, its tetrahedra).
pub const BYTES_PER_SAMPLE: f64 = 600.0;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    pub discs: f64,
    pub vertices: f64,
    pub centres: f64,
    pub cells: f64,
    pub samples: f64,
    pub cases: f64,
    pub memory: f64,
    pub coordinate: f64,
    pub work: f64,
}

/// The defaults (the table above).
pub const DEFAULT: Limits = Limits {
    discs: 5e6,
    vertices: 2e6,
    centres: 4e7,
    cells: 5e7,
    samples: 2e7,
    cases: 1e6,
    memory: 8.0 * (1u64 << 30) as f64,
    coordinate: 1e12,
    work: 2e10,
};

impl Default for Limits {
    fn default() -> Self {
        DEFAULT
    }
}

const KEYS: [&str; 9] = [
    "discs",
    "vertices",
    "centres",
    "cells",
    "samples",
    "cases",
    "memory",
    "coordinate",
    "work",
];

static LIMITS: RwLock<Limits> = RwLock::new(DEFAULT);

/// The limits in force.
pub fn current() -> Limits {
    *LIMITS.read().unwrap_or_else(|e| e.into_inner())
}

/// Replaces the limits in force (the command line does this once, before any work).
pub fn set(l: Limits) {
    *LIMITS.write().unwrap_or_else(|e| e.into_inner()) = l;
}

/// `16G`, `512M`, `1.5e9` (bytes; K, M, G, T are powers of 1024).
pub fn parse_size(s: &str) -> Option<f64> {
    let t = s.trim();
    let (num, mult) = match t.chars().last()? {
        'K' | 'k' => (&t[..t.len() - 1], 1024f64),
        'M' | 'm' => (&t[..t.len() - 1], 1024f64.powi(2)),
        'G' | 'g' => (&t[..t.len() - 1], 1024f64.powi(3)),
        'T' | 't' => (&t[..t.len() - 1], 1024f64.powi(4)),
        _ => (t, 1.0),
    };
    let v = num.trim().parse::<f64>().ok()? * mult;
    (v.is_finite() && v > 0.0).then_some(v)
}

impl Limits {
    /// Applies one `KEY=VALUE` (`memory` also takes a size such as `16G`).
    pub fn apply(&mut self, kv: &str) -> std::result::Result<(), String> {
        let (k, v) = kv.split_once('=').ok_or_else(|| {
            format!(
                "--limit `{kv}`: expected KEY=VALUE (keys: {})",
                KEYS.join(", ")
            )
        })?;
        let (k, v) = (k.trim(), v.trim());
        let value = if k == "memory" {
            parse_size(v)
        } else {
            v.parse::<f64>().ok().filter(|x| x.is_finite() && *x > 0.0)
        }
        .ok_or_else(|| format!("--limit {k}=`{v}`: expected a positive number"))?;
        let slot = match k {
            "discs" => &mut self.discs,
            "vertices" => &mut self.vertices,
            "centres" => &mut self.centres,
            "cells" => &mut self.cells,
            "samples" => &mut self.samples,
            "cases" => &mut self.cases,
            "memory" => &mut self.memory,
            "coordinate" => &mut self.coordinate,
            "work" => &mut self.work,
            _ => {
                return Err(format!(
                    "--limit `{k}`: unknown key (keys: {})",
                    KEYS.join(", ")
                ))
            }
        };
        *slot = value;
        Ok(())
    }

    fn get(&self, key: &str) -> f64 {
        match key {
            "discs" => self.discs,
            "vertices" => self.vertices,
            "centres" => self.centres,
            "cells" => self.cells,
            "samples" => self.samples,
            "cases" => self.cases,
            "memory" => self.memory,
            "work" => self.work,
            _ => self.coordinate,
        }
    }
}

/// The refusal message of an estimate past its limit.
pub fn refusal(what: &str, key: &str, estimate: f64) -> String {
    let limit = current().get(key);
    if key == "memory" {
        format!(
            "{what}: needs an estimated {:.1} GiB, above the limit of {:.1} GiB (raise it with \
             --max-memory SIZE, e.g. --max-memory 32G)",
            estimate / 1024f64.powi(3),
            limit / 1024f64.powi(3)
        )
    } else {
        format!(
            "{what}: an estimated {estimate:.3e} {key}, above the limit of {limit:.3e} (raise it \
             with --limit {key}=N)"
        )
    }
}

/// `Ok` when `estimate` (a count of `key`, each about `bytes` large) fits both its own limit
/// and the memory limit. NaN estimates are refused.
pub fn check_count(
    what: &str,
    key: &str,
    estimate: f64,
    bytes: f64,
) -> std::result::Result<(), String> {
    let l = current();
    if estimate.is_nan() || estimate > l.get(key) {
        return Err(refusal(what, key, estimate));
    }
    if estimate * bytes > l.memory {
        return Err(refusal(what, "memory", estimate * bytes));
    }
    Ok(())
}

/// [`check_count`] as the crate's error type.
pub fn check(what: &str, key: &str, estimate: f64, bytes: f64) -> Result<()> {
    check_count(what, key, estimate, bytes).map_err(Error::Limit)
}

/// Refuses coordinates past the `coordinate` limit (NaN included).
pub fn check_coordinate(what: &str, magnitude: f64) -> Result<()> {
    let l = current();
    if magnitude <= l.coordinate {
        return Ok(());
    }
    Err(Error::Limit(format!(
        "{what} coordinates reach {magnitude:e}, above the limit of {:e} (tolerances must \
         cover the coordinates' rounding; raise it with --limit coordinate=N)",
        l.coordinate
    )))
}

/// Checks a built scene against the `coordinate` and `discs` limits: every coordinate and
/// radius finite and at most `coordinate` in magnitude (past about 1e15 the tolerances of
/// [`crate::scene::Scene::scale`] stop covering the rounding, and an infinite scale proves
/// nothing), and the disc counts within `discs`.
pub fn check_scene(s: &crate::scene::Scene) -> Result<()> {
    let l = current();
    let b = &s.bounds;
    let mut worst = [b.xmin, b.ymin, b.xmax, b.ymax]
        .iter()
        .fold(0.0f64, |m, v| {
            if v.is_nan() {
                f64::INFINITY
            } else {
                m.max(v.abs())
            }
        });
    let mut field = "bounds";
    for (name, discs) in [
        ("obstacle", &s.obstacles.discs),
        ("object", &s.object.discs),
    ] {
        for d in discs.iter() {
            let m = [d.x, d.y, d.r].iter().fold(0.0f64, |m, v| {
                if v.is_nan() {
                    f64::INFINITY
                } else {
                    m.max(v.abs())
                }
            });
            if m > worst {
                worst = m;
                field = name;
            }
        }
    }
    for p in &s.probes {
        let m = [p.pose.x, p.pose.y].iter().fold(0.0f64, |m, v| {
            if v.is_nan() {
                f64::INFINITY
            } else {
                m.max(v.abs())
            }
        });
        if m > worst {
            worst = m;
            field = "probe";
        }
    }
    if worst <= l.coordinate && !s.scale().is_finite() {
        worst = f64::INFINITY;
    }
    check_coordinate(&format!("scene `{}`: {field}", s.name), worst)?;
    let discs = (s.obstacles.discs.len() + s.object.discs.len()) as f64;
    check(
        &format!("scene `{}`", s.name),
        "discs",
        discs,
        BYTES_PER_DISC,
    )
}
