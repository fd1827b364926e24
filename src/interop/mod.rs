//! Interchange with other tools: ball-model export, OMPL benchmark logs, OMPL.app problems,
//! OMPL's circle scenes.
//!
//! Scene files of these formats take scene-level parameters in the `SCENE` argument, after the
//! file name, as families do: `problem.cfg:R=0.3,r=0.1`, `scene.json:R=2`,
//! `circles.txt:r=1.5`. `R` and `r` are the cover radii of the obstacles and the object
//! ([`CoverRadii`]); a `.json` instance given either is re-covered from its polygons
//! ([`export::recover`]).

pub mod circles;
pub mod export;
pub mod ompl_log;
pub mod ompl_problem;
pub mod outline;

use crate::error::{Error, Result};
use crate::scene::Scene;
use std::path::Path;

/// Cover radii asked for; `None` keeps the source's own (or its default).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CoverRadii {
    /// Obstacle disc radius `R`.
    pub obstacle: Option<f64>,
    /// Object disc radius `r`.
    pub object: Option<f64>,
}

impl CoverRadii {
    pub fn is_empty(&self) -> bool {
        self.obstacle.is_none() && self.object.is_none()
    }

    /// Parses `R=..,r=..` (either may be left out); `spec` names the argument in errors.
    pub fn parse(text: &str, spec: &str) -> Result<CoverRadii> {
        let mut out = CoverRadii::default();
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let bad = |reason: &str| Error::BadParameter {
                spec: spec.to_string(),
                key: part.split('=').next().unwrap_or(part).trim().to_string(),
                value: part
                    .split_once('=')
                    .map_or("", |kv| kv.1)
                    .trim()
                    .to_string(),
                reason: reason.to_string(),
            };
            let (k, v) = part
                .split_once('=')
                .ok_or_else(|| bad("expected key=value"))?;
            let v = match v.trim().parse::<f64>() {
                Ok(x) if x.is_finite() && x > 0.0 => x,
                _ => return Err(bad("expected a positive finite number")),
            };
            let slot = match k.trim() {
                "R" => &mut out.obstacle,
                "r" => &mut out.object,
                _ => return Err(bad("unknown key (known: R, r)")),
            };
            if slot.replace(v).is_some() {
                return Err(bad("given twice"));
            }
        }
        Ok(out)
    }
}

impl From<Option<(f64, f64)>> for CoverRadii {
    fn from(v: Option<(f64, f64)>) -> Self {
        CoverRadii {
            obstacle: v.map(|p| p.0),
            object: v.map(|p| p.1),
        }
    }
}

/// The file formats of this module, by extension.
const EXTENSIONS: [&str; 3] = [".cfg", ".json", ".txt"];

/// Splits `file.ext:params` into the file and its parameters, for the extensions of this
/// module; a spec without parameters gives an empty parameter string.
pub fn split_file_spec(spec: &str) -> Option<(&str, &str)> {
    if EXTENSIONS.iter().any(|e| spec.ends_with(e)) {
        return Some((spec, ""));
    }
    let (file, params) = spec.rsplit_once(':')?;
    EXTENSIONS
        .iter()
        .any(|e| file.ends_with(e))
        .then_some((file, params))
}

/// Loads a scene of one of this module's formats from a `SCENE` argument (`None` when the
/// spec names none of them): `.cfg` OMPL.app problems, `.json` instances, `.txt` circle
/// scenes, each with optional cover radii (module doc).
pub fn load_file_scene(spec: &str) -> Option<Result<Scene>> {
    let (file, params) = split_file_spec(spec)?;
    if file.ends_with(".txt") && !circles::looks_like_circles(Path::new(file)) {
        return None;
    }
    Some(CoverRadii::parse(params, spec).and_then(|cover| {
        let path = Path::new(file);
        if file.ends_with(".cfg") {
            ompl_problem::load_ompl_scene(path, cover)
        } else if file.ends_with(".json") {
            let s = export::load_scene_json_file(path)?;
            if cover.is_empty() {
                Ok(s)
            } else {
                export::recover(&s, cover, file)
            }
        } else {
            circles::load_circles(path, cover)
        }
    }))
}

/// Parses `--pairs a-b,c-d` against the scene's probe names (a probe name may itself contain
/// `-`: the split is the one whose both sides name probes).
pub fn parse_pairs(text: &str, scene: &Scene) -> Result<Vec<[String; 2]>> {
    let names: Vec<&str> = scene.probes.iter().map(|p| p.name.as_str()).collect();
    let mut out = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let split = item
            .match_indices('-')
            .map(|(i, _)| (&item[..i], &item[i + 1..]))
            .find(|(a, b)| a != b && names.contains(a) && names.contains(b));
        let Some((a, b)) = split else {
            return Err(Error::BadParameter {
                spec: format!("--pairs {text}"),
                key: item.to_string(),
                value: String::new(),
                reason: format!(
                    "expected A-B with two different probes of scene `{}` (probes: {})",
                    scene.name,
                    names.join(", ")
                ),
            });
        };
        out.push([a.to_string(), b.to_string()]);
    }
    Ok(out)
}
