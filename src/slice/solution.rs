//! The built slice approximation: locating configurations, components, volume bounds, and the
//! per-slice views for rendering and checking.

use super::cells::{merge_duplicates, FreeTriangle, SliceCells, SliceFree};
use super::graph::{orient, triangle_tree, TriEntry};
use super::partition::{Partition, SliceInterval};
use super::volume::VolumeGeometry;
use crate::collision::BallModel;
use crate::error::Result;
use crate::geometry::{wrap_angle, Disc, Pose};
use crate::method::{ComponentInfo, Location, Solution, VolumeBounds};
use rstar::{RTree, AABB};
use serde::Serialize;
use std::sync::OnceLock;

/// The slice method's solution: every slice's free triangles and the connectivity graph.
pub struct SliceSolution {
    pub(crate) partition: Partition,
    pub(crate) slices: Vec<SliceFree>,
    /// Per slice, the R-tree of its free triangles, built on first use.
    pub(crate) trees: Vec<OnceLock<RTree<TriEntry>>>,
    /// Global component of slice k's local component c: `global[offsets[k] + c]`.
    pub(crate) offsets: Vec<usize>,
    pub(crate) global: Vec<usize>,
    pub(crate) n_components: usize,
    /// The component of infinity (every slice's outer face).
    pub(crate) infinity: usize,
    pub(crate) obstacles: Vec<Disc>,
    pub(crate) object: Vec<Disc>,
    pub(crate) tol: f64,
    pub(crate) volume_refine: u32,
    pub(crate) timings: Vec<(String, f64)>,
    pub(crate) ball: OnceLock<BallModel>,
    /// The ball model without the obstacles certainly buried for the volume bounds
    /// ([`super::buried`]), built on first use.
    pub(crate) volume_ball: OnceLock<BallModel>,
    /// The arcs of each object disc's union of collision discs
    /// ([`super::exposed::UnionArcs`]), built on first use.
    pub(crate) volume_union: OnceLock<super::exposed::UnionArcs>,
    pub(crate) pruner: super::Pruner,
}

/// One free triangle of a slice view, with its graph component.
#[derive(Clone, Debug, Serialize)]
pub struct ViewTriangle {
    pub p: [[f64; 2]; 3],
    pub component: usize,
}

/// What a slice looks like: for rendering.
#[derive(Clone, Debug, Serialize)]
pub struct SliceView {
    pub slice: usize,
    /// Core orientation and the slice's orientation interval.
    pub phi: f64,
    pub lo: f64,
    pub hi: f64,
    pub shrink: f64,
    /// The slice's collision discs (duplicate centres merged).
    pub discs: Vec<Disc>,
    pub free_triangles: Vec<ViewTriangle>,
    /// Convex hull of the disc centres (counter-clockwise; empty when degenerate): outside it
    /// is the outer face, which belongs to `infinity`.
    pub hull: Vec<[f64; 2]>,
    pub infinity: usize,
}

impl SliceSolution {
    /// Calls `f` with the volume geometry (at refinement `refine`) for every slice where
    /// component `id` has free triangles, with the slice and those triangles.
    fn each_slice_of(
        &self,
        id: usize,
        refine: u32,
        mut f: impl FnMut(&VolumeGeometry, &SliceInterval, &mut dyn Iterator<Item = &FreeTriangle>),
    ) {
        let ball = self.volume_ball();
        let union = self
            .volume_union
            .get_or_init(|| super::exposed::UnionArcs::new(ball, &self.object, self.tol));
        let geo = VolumeGeometry {
            ball,
            union,
            object: &self.object,
            tol: self.tol,
            refine,
        };
        for (k, free) in self.slices.iter().enumerate() {
            let off = self.offsets[k];
            let mine: Vec<bool> = (0..free.n_comps as usize)
                .map(|c| self.global[off + c] == id)
                .collect();
            if mine.iter().any(|&b| b) {
                let mut tris = free.triangles.iter().filter(|t| mine[t.comp as usize]);
                f(&geo, &self.partition.slices[k], &mut tris);
            }
        }
    }

    pub fn partition(&self) -> &Partition {
        &self.partition
    }

    pub fn slice_count(&self) -> usize {
        self.slices.len()
    }

    pub fn component_count(&self) -> usize {
        self.n_components
    }

    pub fn infinity(&self) -> usize {
        self.infinity
    }

    /// Global component of local component `c` of slice `k`.
    pub fn global_component(&self, k: usize, c: u32) -> usize {
        self.global[self.offsets[k] + c as usize]
    }

    /// The compact record of slice `k` (free triangles with local components, hull).
    pub fn slice_free(&self, k: usize) -> &SliceFree {
        &self.slices[k]
    }

    fn raw_discs(&self, k: usize) -> Vec<Disc> {
        self.pruner.discs(
            &self.obstacles,
            &self.object,
            self.partition.slices[k].phi,
            self.partition.shrink,
        )
    }

    /// The collision discs of slice `k` as triangulated (pruned, duplicates merged).
    pub fn slice_discs(&self, k: usize) -> Vec<Disc> {
        merge_duplicates(self.raw_discs(k))
    }

    /// Rebuilds slice `k` in full (every triangle and edge), for checking and rendering.
    pub fn slice_cells(&self, k: usize) -> Result<SliceCells> {
        Ok(self
            .pruner
            .build_cells(
                &self.obstacles,
                &self.object,
                self.partition.slices[k].phi,
                self.partition.shrink,
                self.tol,
            )?
            .cells())
    }

    /// The view of the slice containing `theta`.
    pub fn slice_view(&self, theta: f64) -> SliceView {
        let k = self.partition.slice_of(theta);
        let sl = self.partition.slices[k];
        let free = &self.slices[k];
        SliceView {
            slice: k,
            phi: sl.phi,
            lo: sl.lo,
            hi: sl.hi,
            shrink: self.partition.shrink,
            discs: self.slice_discs(k),
            free_triangles: free
                .triangles
                .iter()
                .map(|t| ViewTriangle {
                    p: t.p,
                    component: self.global_component(k, t.comp),
                })
                .collect(),
            hull: free.hull.clone(),
            infinity: self.infinity,
        }
    }

    /// Locates `(x, y)` in slice `k`: `Some(local component)` or `None` for certain collision.
    pub fn locate_in_slice(&self, k: usize, x: f64, y: f64) -> Option<u32> {
        let p = [x, y];
        let free = &self.slices[k];
        let env = AABB::from_point(p);
        let mut found = None;
        let tree = self.trees[k].get_or_init(|| triangle_tree(free));
        for e in tree.locate_in_envelope_intersecting(&env) {
            let t = &free.triangles[e.data as usize];
            // Inside one of the triangle's collision discs (with margin): certain collision.
            let margin = 0.25 * self.tol;
            if (0..3).any(|i| {
                let lim = t.rad[i] - margin;
                lim > 0.0 && (p[0] - t.p[i][0]).powi(2) + (p[1] - t.p[i][1]).powi(2) < lim * lim
            }) {
                return None;
            }
            if found.is_none() && (0..3).all(|i| orient(t.p[i], t.p[(i + 1) % 3], p) >= 0.0) {
                found = Some(t.comp);
            }
        }
        if found.is_some() {
            return found;
        }
        let margin = 0.25 * self.tol;
        if free.degenerate_discs.iter().any(|d| {
            let lim = d.r - margin;
            lim > 0.0 && (p[0] - d.x).powi(2) + (p[1] - d.y).powi(2) < lim * lim
        }) {
            return None;
        }
        let h = &free.hull;
        let inside_hull =
            h.len() >= 3 && (0..h.len()).all(|i| orient(h[i], h[(i + 1) % h.len()], p) > 0.0);
        if inside_hull {
            // In the open hull but in no closed free triangle: inside a covered triangle.
            None
        } else {
            Some(0)
        }
    }

    /// The absolute tolerance of the build (`tolerance x` the scene's tolerance scale).
    pub fn tolerance(&self) -> f64 {
        self.tol
    }

    /// The ball model (obstacle and object discs) the solution answers for.
    pub fn ball(&self) -> &BallModel {
        self.ball
            .get_or_init(|| BallModel::from_discs(self.obstacles.clone(), self.object.clone()))
    }

    /// The ball model the volume bounds use: the obstacles minus those certainly buried once
    /// all grow by the smallest growth of a collision disc whose union the volume bounds
    /// measure, `r_i - tol` (the upper side's area at `psi` and the boundary arcs; the lower
    /// side's is larger), when that growth is not negative. Neither bound changes the union it
    /// measures; the swept band's exposure test shrinks other discs further, where leaving
    /// buried ones out only counts more boundary.
    pub fn volume_ball(&self) -> &BallModel {
        self.volume_ball.get_or_init(|| {
            let g0 = self
                .object
                .iter()
                .map(|d| d.r - self.tol)
                .fold(f64::INFINITY, f64::min);
            // A negative growth (an object disc thinner than tol) would make
            // some collision discs smaller than their obstacles: no reduction then.
            let kept = super::buried::volume_obstacles(&self.obstacles, g0);
            BallModel::from_discs(kept, self.object.clone())
        })
    }
}

impl Solution for SliceSolution {
    fn locate(&self, pose: &Pose) -> Location {
        if !(pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite()) {
            return Location::Component(self.infinity);
        }
        // The free cells over-approximate the free space (pruned discs leave holes, the core
        // is shrunk, the outer face has no discs): a pose is tested against the ball model
        // itself before it is located (METHOD.md section 5b).
        if self.ball().query_collides(pose, self.tol) {
            return Location::Collision;
        }
        let k = self.partition.slice_of(wrap_angle(pose.theta));
        match self.locate_in_slice(k, pose.x, pose.y) {
            Some(c) => Location::Component(self.global_component(k, c)),
            None => Location::Collision,
        }
    }

    fn component(&self, id: usize) -> ComponentInfo {
        ComponentInfo {
            bounded: id != self.infinity && id < self.n_components,
        }
    }

    fn volume_bounds(&self, id: usize) -> Option<VolumeBounds> {
        if id == self.infinity || id >= self.n_components {
            return None;
        }
        let mut lower = 0.0;
        let mut upper = 0.0;
        let mut slices = 0usize;
        self.each_slice_of(id, self.volume_refine, |geo, sl, tris| {
            let v = geo.slice_volume(sl, tris);
            lower += v.lower;
            upper += v.upper;
            slices += 1;
        });
        // A sum of `slices` non-negative terms: relative error at most `slices` eps.
        let rel = 2.0 * (slices as f64 + 1.0) * f64::EPSILON;
        Some(VolumeBounds {
            lower: lower * (1.0 - rel),
            upper: upper * (1.0 + rel),
        })
    }

    fn stage_timings(&self) -> Vec<(String, f64)> {
        self.timings.clone()
    }

    fn stats(&self) -> serde_json::Value {
        let centres: usize = self.slices.iter().map(|s| s.centres).sum();
        let triangles: usize = self.slices.iter().map(|s| s.all_triangles).sum();
        let covered: usize = self.slices.iter().map(|s| s.covered).sum();
        let free: usize = self.slices.iter().map(|s| s.triangles.len()).sum();
        let cells: usize = self.slices.iter().map(|s| s.n_comps as usize).sum();
        serde_json::json!({
            "slices": self.slices.len(),
            "centres": centres,
            "triangles": triangles,
            "covered_triangles": covered,
            "free_triangles": free,
            "prune_applied": self.pruner.rule().name(),
            "holes_removed": self.slices.iter().map(|s| s.holes).sum::<usize>(),
            "slice_components": cells,
            "components": self.n_components,
            "shrink": self.partition.shrink,
        })
    }
}

#[cfg(test)]
impl SliceSolution {
    /// For tests: per slice of component `id`, [`VolumeGeometry::areas_at_middle`].
    pub(crate) fn areas_at_middles(
        &self,
        id: usize,
    ) -> Vec<(Option<super::volume::AreaBounds>, super::volume::AreaBounds)> {
        let mut out = Vec::new();
        self.each_slice_of(id, 0, |geo, sl, tris| {
            out.push(geo.areas_at_middle(sl, tris))
        });
        out
    }
}
