//! The free complex of a lifted sample set: Delaunay tetrahedra not covered by their vertex
//! balls, joined through faces not covered by theirs, with theta made periodic by matching the
//! seam planes, and "infinity" for everything that reaches the outside of the sampled box.
//!
//! **Lifted box.** Samples live in `(x, y, z = rho theta)`, `z` in the main slab
//! `[0, period)`, `period = 2 pi rho`. Samples within `margin` of a seam plane are copied to
//! `z +- period` and the eight corners of `[lo, hi]` (with `lo.z = -margin`,
//! `hi.z = period + margin`) are added, so the triangulation reaches past both seam planes.
//!
//! **Why a caged answer is sound.** Take any free path from a query to the outside of the box
//! (where the object is clear of every obstacle). Reduce its `z` modulo `period`: it becomes
//! pieces inside the slab `[0, period]` joined by jumps from a point `q` on one seam plane to
//! `q +- period` on the other. Inside the slab the path crosses tetrahedra; it never enters a
//! covered one and never crosses a blocked face (both lie in the union of open collision
//! balls), and where it passes through an edge or vertex every tetrahedron and face around
//! that free point is uncovered, so consecutive tetrahedra are joined. Leaving the finite
//! tetrahedra inside the slab means crossing a face next to an infinite tetrahedron whose
//! z-range meets the slab: such tetrahedra are joined to infinity. At a jump, the tetrahedra
//! holding `q` and `q + period` have overlapping cross-sections of the two seam planes, and
//! every such pair is joined (an R-tree over the cross-sections of one plane, a separating
//! axis test with a tolerance towards "overlap"; an infinite tetrahedron counts as infinity).
//! So the query's component reaches infinity whenever the path exists. Faces that do not meet
//! the slab (in the copy layers only) are never crossed by the reduced path, so they join
//! nothing, neither their two tetrahedra nor infinity: that is what lets an object spinning in
//! place be found caged (the copy layers, and the flat tetrahedra under the box's top and bottom
//! corners, would otherwise connect everything).
//!
//! [`Seam::Open`] instead treats the seam planes as exits (sound, loses such cages): an
//! ablation that shows the periodic matching matters.

use super::coverage::simplex_covered;
use super::delaunay::{signed_volume, Delaunay3};
use rayon::prelude::*;
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};
use serde::Serialize;

/// The sampled region in lifted coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LiftedBox {
    /// `[xmin, ymin, -margin]`.
    pub lo: [f64; 3],
    /// `[xmax, ymax, period + margin]`.
    pub hi: [f64; 3],
    /// `2 pi rho`: the lifted length of one turn.
    pub period: f64,
}

impl LiftedBox {
    pub fn margin(&self) -> f64 {
        -self.lo[2]
    }

    /// The eight corners.
    pub fn corners(&self) -> [[f64; 3]; 8] {
        std::array::from_fn(|i| {
            [
                if i & 1 == 0 { self.lo[0] } else { self.hi[0] },
                if i & 2 == 0 { self.lo[1] } else { self.hi[1] },
                if i & 4 == 0 { self.lo[2] } else { self.hi[2] },
            ]
        })
    }

    /// Whether `(x, y)` lies strictly inside the box's footprint.
    pub fn contains_xy(&self, p: &[f64; 3]) -> bool {
        p[0] > self.lo[0] && p[0] < self.hi[0] && p[1] > self.lo[1] && p[1] < self.hi[1]
    }
}

/// Lifted points with their certified collision radii (0 = free) and, for seam copies, the
/// index of the original.
#[derive(Clone, Debug, Default)]
pub struct LiftedPoints {
    pub points: Vec<[f64; 3]>,
    pub radii: Vec<f64>,
    /// `original[i] == i` for samples and corners; the sample copied otherwise.
    pub original: Vec<u32>,
    /// How many seam copies were added.
    pub copies: usize,
}

impl LiftedPoints {
    /// Samples (`z` in `[0, period)`), their seam copies, then the box corners with
    /// `corner_radii`.
    pub fn with_seam_copies(
        points: Vec<[f64; 3]>,
        radii: Vec<f64>,
        bx: &LiftedBox,
        corner_radii: [f64; 8],
    ) -> LiftedPoints {
        let n = points.len();
        let m = bx.margin();
        let mut out = LiftedPoints {
            original: (0..n as u32).collect(),
            points,
            radii,
            copies: 0,
        };
        for i in 0..n {
            let p = out.points[i];
            let shift = if p[2] < m {
                bx.period
            } else if p[2] >= bx.period - m {
                -bx.period
            } else {
                continue;
            };
            out.points.push([p[0], p[1], p[2] + shift]);
            out.radii.push(out.radii[i]);
            out.original.push(i as u32);
            out.copies += 1;
        }
        for (c, r) in bx.corners().into_iter().zip(corner_radii) {
            out.original.push(out.points.len() as u32);
            out.points.push(c);
            out.radii.push(r);
        }
        out
    }
}

/// How theta's period is handled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Seam {
    /// The seam planes are identified (the method's only mode).
    Periodic,
    /// The seam planes count as exits to infinity (ablation; sound, weaker).
    Open,
}

/// Options of the complex.
#[derive(Clone, Copy, Debug)]
pub struct ComplexOptions {
    pub seam: Seam,
    /// Absolute tolerance (lifted length units), biased towards joining.
    pub tol: f64,
}

/// One component of the free complex.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ComponentSummary {
    pub bounded: bool,
    /// Free tetrahedra in the component.
    pub tets: usize,
    /// Lifted volume of its tetrahedra clipped to the main slab `0 <= z <= period`.
    pub lifted_volume: f64,
}

/// Counts of the complex.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ComplexStats {
    pub finite_tets: usize,
    /// Uncovered finite tetrahedra that meet the main slab.
    pub free_tets: usize,
    pub covered_tets: usize,
    pub blocked_faces: usize,
    pub seam_pairs: usize,
    pub components: usize,
    pub bounded_components: usize,
}

/// Where a lifted point falls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LiftedLocation {
    /// Inside a covered tetrahedron: certainly in collision.
    Covered,
    Component(usize),
}

const COVERED: u32 = u32::MAX;

/// The free complex (see the module documentation).
pub struct Complex {
    dt: Delaunay3,
    /// Per tetrahedron slot: component id, or `COVERED` (also for dead slots).
    comp: Vec<u32>,
    components: Vec<ComponentSummary>,
    infinity: usize,
    bx: LiftedBox,
    hint: u32,
    pub stats: ComplexStats,
}

struct UnionFind(Vec<u32>);

impl UnionFind {
    fn find(&mut self, mut x: u32) -> u32 {
        while self.0[x as usize] != x {
            let p = self.0[x as usize];
            self.0[x as usize] = self.0[p as usize];
            x = p;
        }
        x
    }
    fn union(&mut self, a: u32, b: u32) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b) as usize] = a.min(b);
        }
    }
}

/// Volume of the part of a tetrahedron with `z <= c`.
pub fn volume_below(t: &[[f64; 3]; 4], c: f64) -> f64 {
    let full = signed_volume(&t[0], &t[1], &t[2], &t[3]).abs();
    let below: Vec<usize> = (0..4).filter(|&i| t[i][2] < c).collect();
    let above: Vec<usize> = (0..4).filter(|&i| t[i][2] >= c).collect();
    let cut = |a: usize, b: usize| -> [f64; 3] {
        let s = (c - t[a][2]) / (t[b][2] - t[a][2]);
        std::array::from_fn(|k| t[a][k] + s * (t[b][k] - t[a][k]))
    };
    match below.len() {
        0 => 0.0,
        4 => full,
        1 => {
            let a = below[0];
            let f: f64 = above
                .iter()
                .map(|&x| (c - t[a][2]) / (t[x][2] - t[a][2]))
                .product();
            full * f
        }
        3 => {
            let d = above[0];
            let f: f64 = below
                .iter()
                .map(|&x| (t[d][2] - c) / (t[d][2] - t[x][2]))
                .product();
            full * (1.0 - f)
        }
        _ => {
            let (a, b) = (below[0], below[1]);
            let (c1, d) = (above[0], above[1]);
            let (pac, pad, pbc, pbd) = (cut(a, c1), cut(a, d), cut(b, c1), cut(b, d));
            let pa = t[a];
            let pb = t[b];
            signed_volume(&pa, &pb, &pbc, &pbd).abs()
                + signed_volume(&pa, &pac, &pbc, &pbd).abs()
                + signed_volume(&pa, &pac, &pbd, &pad).abs()
        }
    }
}

/// Volume of the part of a tetrahedron with `z0 <= z <= z1`.
pub fn slab_volume(t: &[[f64; 3]; 4], z0: f64, z1: f64) -> f64 {
    (volume_below(t, z1) - volume_below(t, z0)).max(0.0)
}

/// Cross-section of a tetrahedron with the plane `z = z0` (a superset within `tol`): the
/// vertices within `tol` of the plane and the crossings of edges that straddle it.
fn cross_section(t: &[[f64; 3]; 4], z0: f64, tol: f64) -> Option<Vec<[f64; 2]>> {
    let zmin = t.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
    let zmax = t.iter().map(|p| p[2]).fold(f64::NEG_INFINITY, f64::max);
    if zmin > z0 + tol || zmax < z0 - tol {
        return None;
    }
    let mut out = Vec::with_capacity(6);
    for p in t {
        if (p[2] - z0).abs() <= tol {
            out.push([p[0], p[1]]);
        }
    }
    for i in 0..4 {
        for j in (i + 1)..4 {
            let (a, b) = (&t[i], &t[j]);
            if (a[2] - z0) * (b[2] - z0) < 0.0 {
                let s = (z0 - a[2]) / (b[2] - a[2]);
                out.push([a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]);
            }
        }
    }
    if out.is_empty() {
        // Within tol of the plane but no vertex within tol: cannot happen, stay safe.
        out.extend(t.iter().map(|p| [p[0], p[1]]));
    }
    Some(out)
}

/// Whether the convex hulls of two small planar point sets may overlap: `false` only when a
/// separating axis (an edge direction or normal of either set, or a coordinate axis) shows a
/// gap larger than `tol`.
fn hulls_may_overlap(a: &[[f64; 2]], b: &[[f64; 2]], tol: f64) -> bool {
    let separated = |axis: [f64; 2]| -> bool {
        let proj = |s: &[[f64; 2]]| {
            s.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    let x = p[0] * axis[0] + p[1] * axis[1];
                    (lo.min(x), hi.max(x))
                })
        };
        let (alo, ahi) = proj(a);
        let (blo, bhi) = proj(b);
        ahi + tol < blo || bhi + tol < alo
    };
    if separated([1.0, 0.0]) || separated([0.0, 1.0]) {
        return false;
    }
    for s in [a, b] {
        for i in 0..s.len() {
            for j in (i + 1)..s.len() {
                let d = [s[j][0] - s[i][0], s[j][1] - s[i][1]];
                let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
                if l > 0.0 {
                    let u = [d[0] / l, d[1] / l];
                    if separated(u) || separated([-u[1], u[0]]) {
                        return false;
                    }
                }
            }
        }
    }
    true
}

fn bbox(s: &[[f64; 2]], grow: f64) -> AABB<[f64; 2]> {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in s {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    AABB::from_corners([lo[0] - grow, lo[1] - grow], [hi[0] + grow, hi[1] + grow])
}

impl Complex {
    /// Builds the complex on a triangulation of `lp.points`.
    pub fn build(
        dt: Delaunay3,
        lp: &LiftedPoints,
        bx: &LiftedBox,
        opts: &ComplexOptions,
    ) -> Complex {
        let slots = dt.slot_count();
        let tol = opts.tol;
        let radius = |v: u32| lp.radii[v as usize];
        let is_finite: Vec<bool> = (0..slots as u32)
            .map(|t| dt.is_alive(t) && dt.is_finite(t))
            .collect();
        // Covered tetrahedra.
        let covered: Vec<bool> = (0..slots as u32)
            .into_par_iter()
            .map(|t| {
                if !is_finite[t as usize] {
                    return false;
                }
                let v = dt.vertices(t);
                let rs = v.map(radius);
                rs.iter().all(|&r| r > 0.0) && simplex_covered(&dt.corners(t), &rs)
            })
            .collect();
        let in_slab = |zs: &[f64]| {
            let lo = zs.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = zs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            lo <= bx.period + tol && hi >= -tol
        };
        // Tetrahedra that meet the main slab; the others (copy layers only) are left out.
        let meets_slab: Vec<bool> = (0..slots as u32)
            .map(|t| dt.is_alive(t) && in_slab(&dt.corners(t).map(|p| p[2])))
            .collect();
        let free = |t: u32| is_finite[t as usize] && !covered[t as usize] && meets_slab[t as usize];
        // Per free tetrahedron and face: 1 = join the neighbour, 2 = join infinity.
        let face_links: Vec<[u8; 4]> = (0..slots as u32)
            .into_par_iter()
            .map(|t| {
                let mut out = [0u8; 4];
                if !free(t) {
                    return out;
                }
                let v = dt.vertices(t);
                let nb = dt.neighbors(t);
                for i in 0..4 {
                    let face: Vec<u32> = (0..4).filter(|&k| k != i).map(|k| v[k]).collect();
                    let n = nb[i];
                    let n_finite = n != super::delaunay::NONE && is_finite[n as usize];
                    if !n_finite {
                        let zs: Vec<f64> = face.iter().map(|&u| dt.point(u)[2]).collect();
                        if opts.seam == Seam::Open || in_slab(&zs) {
                            out[i] = 2;
                        }
                        continue;
                    }
                    if !free(n) || n < t {
                        continue;
                    }
                    // Reduced paths stay in the main slab: faces beyond it are never crossed.
                    let zs: Vec<f64> = face.iter().map(|&u| dt.point(u)[2]).collect();
                    if opts.seam == Seam::Periodic && !in_slab(&zs) {
                        continue;
                    }
                    let rs: Vec<f64> = face.iter().map(|&u| radius(u)).collect();
                    let pts: Vec<[f64; 3]> = face.iter().map(|&u| *dt.point(u)).collect();
                    let blocked = rs.iter().all(|&r| r > 0.0) && simplex_covered(&pts, &rs);
                    out[i] = if blocked { 3 } else { 1 };
                }
                out
            })
            .collect();
        let inf = slots as u32;
        let mut uf = UnionFind((0..=inf).collect());
        let mut stats = ComplexStats::default();
        for t in 0..slots as u32 {
            if is_finite[t as usize] {
                stats.finite_tets += 1;
                if covered[t as usize] {
                    stats.covered_tets += 1;
                } else if free(t) {
                    stats.free_tets += 1;
                }
            }
            let nb = dt.neighbors(t);
            for i in 0..4 {
                match face_links[t as usize][i] {
                    1 => uf.union(t, nb[i]),
                    2 => uf.union(t, inf),
                    3 => stats.blocked_faces += 1,
                    _ => {}
                }
            }
        }
        // The seam.
        let node = |t: u32| -> Option<u32> {
            if !meets_slab[t as usize] {
                None
            } else if !is_finite[t as usize] {
                Some(inf)
            } else if covered[t as usize] {
                None
            } else {
                Some(t)
            }
        };
        match opts.seam {
            Seam::Open => {
                for t in 0..slots as u32 {
                    if free(t) {
                        let c = dt.corners(t);
                        if cross_section(&c, 0.0, tol).is_some()
                            || cross_section(&c, bx.period, tol).is_some()
                        {
                            uf.union(t, inf);
                        }
                    }
                }
            }
            Seam::Periodic => {
                let sections = |z0: f64| -> Vec<(u32, Vec<[f64; 2]>)> {
                    (0..slots as u32)
                        .into_par_iter()
                        .filter_map(|t| {
                            let n = node(t)?;
                            cross_section(&dt.corners(t), z0, tol).map(|s| (n, s))
                        })
                        .collect()
                };
                let bottom = sections(0.0);
                let top = sections(bx.period);
                let tree: RTree<GeomWithData<Rectangle<[f64; 2]>, usize>> = RTree::bulk_load(
                    top.iter()
                        .enumerate()
                        .map(|(k, (_, s))| {
                            let b = bbox(s, tol);
                            GeomWithData::new(Rectangle::from_aabb(b), k)
                        })
                        .collect(),
                );
                let pairs: Vec<(u32, u32)> = bottom
                    .par_iter()
                    .flat_map_iter(|(nb, sb)| {
                        tree.locate_in_envelope_intersecting(&bbox(sb, tol))
                            .filter(|e| hulls_may_overlap(sb, &top[e.data].1, tol))
                            .map(|e| (*nb, top[e.data].0))
                            .collect::<Vec<_>>()
                    })
                    .collect();
                stats.seam_pairs = pairs.len();
                for (a, b) in pairs {
                    uf.union(a, b);
                }
                // A free copy and its original are the same configuration (tetrahedra around
                // them that meet the slab; sound, not needed for soundness).
                let mut vertex_tet = vec![u32::MAX; lp.points.len()];
                for t in 0..slots as u32 {
                    if free(t) {
                        for v in dt.vertices(t) {
                            vertex_tet[v as usize] = t;
                        }
                    }
                }
                for (i, &o) in lp.original.iter().enumerate() {
                    let (a, b) = (
                        vertex_tet[dt.representative(i) as usize],
                        vertex_tet[dt.representative(o as usize) as usize],
                    );
                    if o as usize != i && lp.radii[i] <= 0.0 && a != u32::MAX && b != u32::MAX {
                        uf.union(a, b);
                    }
                }
            }
        }
        // Components.
        let mut id_of_root = vec![u32::MAX; slots + 1];
        let mut components: Vec<ComponentSummary> = Vec::new();
        let mut comp = vec![COVERED; slots];
        let inf_root = uf.find(inf);
        id_of_root[inf_root as usize] = 0;
        components.push(ComponentSummary {
            bounded: false,
            tets: 0,
            lifted_volume: 0.0,
        });
        let mut hint = dt.any_tet();
        for t in 0..slots as u32 {
            let Some(n) = node(t) else { continue };
            let r = uf.find(n);
            if id_of_root[r as usize] == u32::MAX {
                id_of_root[r as usize] = components.len() as u32;
                components.push(ComponentSummary {
                    bounded: true,
                    tets: 0,
                    lifted_volume: 0.0,
                });
            }
            let id = id_of_root[r as usize];
            comp[t as usize] = id;
            if n != inf {
                hint = t;
                let c = &mut components[id as usize];
                c.tets += 1;
                c.lifted_volume += slab_volume(&dt.corners(t), 0.0, bx.period);
            }
        }
        stats.components = components.len();
        stats.bounded_components = components.iter().filter(|c| c.bounded).count();
        Complex {
            dt,
            comp,
            components,
            infinity: 0,
            bx: *bx,
            hint,
            stats,
        }
    }

    /// Component of infinity.
    pub fn infinity(&self) -> usize {
        self.infinity
    }

    pub fn component(&self, id: usize) -> Option<&ComponentSummary> {
        self.components.get(id)
    }

    pub fn component_count(&self) -> usize {
        self.components.len()
    }

    pub fn triangulation(&self) -> &Delaunay3 {
        &self.dt
    }

    /// Locates a lifted point (`z` in the main slab).
    pub fn locate(&self, p: &[f64; 3]) -> LiftedLocation {
        if !self.bx.contains_xy(p) {
            return LiftedLocation::Component(self.infinity);
        }
        match self.dt.locate(p, self.hint) {
            None => LiftedLocation::Component(self.infinity),
            Some(t) => match self.comp[t as usize] {
                COVERED => LiftedLocation::Covered,
                id => LiftedLocation::Component(id as usize),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn clipped_volumes_add_up() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..500 {
            let t: [[f64; 3]; 4] =
                std::array::from_fn(|_| std::array::from_fn(|_| rng.random::<f64>()));
            let full = signed_volume(&t[0], &t[1], &t[2], &t[3]).abs();
            let c = rng.random::<f64>();
            let below = volume_below(&t, c);
            let mirrored: [[f64; 3]; 4] = t.map(|p| [p[0], p[1], -p[2]]);
            let above = volume_below(&mirrored, -c);
            assert!(
                (below + above - full).abs() < 1e-12 * (1.0 + full),
                "{below} + {above} != {full}"
            );
            assert!(below >= -1e-15 && below <= full + 1e-15);
        }
        // Monotone in c and exact for a unit corner tetrahedron: volume below c is c^3 / 6
        // for the tetrahedron with apex at the origin pointing up... (x + y <= z, 0 <= z <= 1).
        let t = [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        for c in [0.25, 0.5, 0.9] {
            assert!((volume_below(&t, c) - c * c * c / 6.0).abs() < 1e-12);
        }
    }

    #[test]
    fn triangulated_cube_slab_volume() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut pts: Vec<[f64; 3]> = (0..3000)
            .map(|_| std::array::from_fn(|_| rng.random::<f64>()))
            .collect();
        for i in 0..8 {
            pts.push(std::array::from_fn(|k| ((i >> k) & 1) as f64));
        }
        let dt = Delaunay3::new(&pts, 1).unwrap();
        let v: f64 = dt
            .finite_tets()
            .map(|t| slab_volume(&dt.corners(t), 0.3, 0.7))
            .sum();
        assert!(v <= 0.4 + 1e-9 && v > 0.4 * (1.0 - 1e-3), "{v}");
    }

    #[test]
    fn cross_sections_and_overlap() {
        let t = [
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 1.0],
            [0.0, 0.0, 1.0],
        ];
        let s = cross_section(&t, 0.0, 1e-12).unwrap();
        assert_eq!(s.len(), 3);
        assert!(cross_section(&t, 1.5, 1e-12).is_none());
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let moved = |dx: f64, dy: f64| sq.map(|p| [p[0] + dx, p[1] + dy]);
        assert!(hulls_may_overlap(&sq, &moved(0.5, 0.5), 1e-9));
        assert!(
            hulls_may_overlap(&sq, &moved(1.0, 0.0), 1e-9),
            "touching counts"
        );
        assert!(!hulls_may_overlap(&sq, &moved(1.1, 0.0), 1e-9));
        // Diagonal separation that no coordinate axis shows.
        let tri_a = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let tri_b = [[1.0, 1.0], [0.6, 1.0], [1.0, 0.6]];
        assert!(!hulls_may_overlap(&tri_a, &tri_b, 1e-9));
        // Points and segments.
        assert!(hulls_may_overlap(
            &[[0.5, 0.5]],
            &[[0.0, 0.0], [1.0, 1.0]],
            1e-9
        ));
        assert!(!hulls_may_overlap(
            &[[0.5, 0.6]],
            &[[0.0, 0.0], [1.0, 1.0]],
            1e-9
        ));
        assert!(!hulls_may_overlap(
            &[[2.0, 2.0]],
            &[[0.0, 0.0], [1.0, 1.0]],
            1e-9
        ));
    }
}
