//! The `show` summary of a scene: disc counts, bounds, probes, designed truth.

use crate::scene::{DesignedTruth, Scene, SceneSource};
use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Clone, Debug, Serialize)]
pub struct ProbeSummary {
    pub name: String,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub region: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct SceneSummary {
    pub scene: String,
    pub source: SceneSource,
    pub obstacle_discs: usize,
    pub obstacle_polygons: usize,
    pub explicit_obstacle_discs: usize,
    /// Cover discs of each obstacle polygon, in order.
    pub cover_discs_per_polygon: Vec<usize>,
    pub object_discs: usize,
    pub object_has_polygon: bool,
    /// Obstacle disc radius `R` and object disc radius `r` of the cover.
    pub cover: crate::scene::CoverSettings,
    /// `rho`: largest distance of an object disc centre from G.
    pub rho: f64,
    /// The paper's `diam`: largest distance of an object point from G.
    pub diam: f64,
    /// Smallest object disc radius.
    pub r_min: f64,
    pub reference_point: crate::scene::ReferencePoint,
    pub bounds: [f64; 4],
    pub probes: Vec<ProbeSummary>,
    pub truth: DesignedTruth,
    /// Designed components (classes of regions; unbounded regions count once).
    pub truth_components: usize,
    pub warnings: Vec<String>,
    pub params: BTreeMap<String, String>,
}

impl SceneSummary {
    pub fn of(scene: &Scene) -> Self {
        let params = match &scene.source {
            SceneSource::Family { params, .. } => params.clone(),
            SceneSource::File { .. } => BTreeMap::new(),
        };
        SceneSummary {
            scene: scene.name.clone(),
            source: scene.source.clone(),
            obstacle_discs: scene.obstacles.discs.len(),
            obstacle_polygons: scene.obstacles.polygons.len(),
            explicit_obstacle_discs: scene.obstacles.explicit_discs.len(),
            cover_discs_per_polygon: scene.obstacles.cover_counts.clone(),
            object_discs: scene.object.discs.len(),
            object_has_polygon: scene.object.polygon.is_some(),
            cover: scene.cover,
            rho: scene.object.rho(),
            diam: scene.object.diam(),
            r_min: scene.object.min_radius(),
            reference_point: scene.object.reference,
            bounds: scene.bounds.to_array(),
            probes: scene
                .probes
                .iter()
                .map(|p| ProbeSummary {
                    name: p.name.clone(),
                    x: p.pose.x,
                    y: p.pose.y,
                    theta: p.pose.theta,
                    region: p.region.clone(),
                })
                .collect(),
            truth: scene.truth.clone(),
            truth_components: scene.truth.component_count(),
            warnings: scene.warnings.clone(),
            params,
        }
    }

    /// A human-readable multi-line summary.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!("scene {}\n", self.scene));
        if !self.params.is_empty() {
            let p: Vec<String> = self
                .params
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect();
            s.push_str(&format!("  parameters: {}\n", p.join(", ")));
        }
        let [a, b, c, d] = self.bounds;
        s.push_str(&format!("  bounds: x in [{a}, {c}], y in [{b}, {d}]\n"));
        s.push_str(&format!(
            "  obstacles: {} polygons, {} explicit discs; ball model {} discs (R = {})\n",
            self.obstacle_polygons,
            self.explicit_obstacle_discs,
            self.obstacle_discs,
            self.cover.obstacle_radius
        ));
        s.push_str(&format!(
            "  object: {} discs (r_min = {}), polygon: {}; rho = {:.4}, diam = {:.4}, G = {:?}\n",
            self.object_discs,
            self.r_min,
            if self.object_has_polygon { "yes" } else { "no" },
            self.rho,
            self.diam,
            self.reference_point
        ));
        s.push_str(&format!("  probes ({}):\n", self.probes.len()));
        for p in &self.probes {
            s.push_str(&format!(
                "    {:<12} ({:.3}, {:.3}, {:.4})  region {}\n",
                p.name,
                p.x,
                p.y,
                p.theta,
                p.region.as_deref().unwrap_or("-")
            ));
        }
        s.push_str(&format!(
            "  designed truth: {} regions, {} components\n",
            self.truth.regions.len(),
            self.truth_components
        ));
        for r in &self.truth.regions {
            s.push_str(&format!(
                "    region {:<10} {}\n",
                r.name,
                if r.bounded { "bounded" } else { "unbounded" }
            ));
        }
        for [x, y] in &self.truth.connected {
            s.push_str(&format!("    connected {x} - {y}\n"));
        }
        for w in &self.warnings {
            s.push_str(&format!("  warning: {w}\n"));
        }
        s
    }
}
