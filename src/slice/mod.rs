//! The slice method (METHOD.md section 2): Varava, Carvalho, Pokorny, Kragic, "Free space of
//! rigid objects: caging, path non-existence, and narrow passage detection".
//!
//! Pipeline: [`partition`] cuts SO(2) into slices and fixes the core shrink; [`cells`] builds
//! each slice's collision discs, Delaunay triangulation, blocked edges, covered triangles and
//! free-cell components (slices in parallel); [`graph`] joins components of adjacent slices
//! whose regions overlap; [`solution`] answers queries; [`volume`] gives certified volume
//! bounds; [`check`] is an independent checker of the certificates, used by the tests.

pub mod boundary;
pub mod buried;
pub mod cells;
pub mod check;
pub mod exposed;
pub mod filtration;
pub mod graph;
pub mod partition;
pub mod prune;
pub mod solution;
pub mod sweep;
pub mod volume;

pub use cells::{FreeTriangle, SliceCells, SliceEdge, SliceFree};
pub use partition::{Mode, Partition, SliceInterval};
pub use solution::{SliceSolution, SliceView, ViewTriangle};

use crate::error::{Error, Result};
use crate::geometry::Disc;
use crate::method::{Method, ParamReader, ParamSpec, ParamValue, Params, Prepared, Solution};
use crate::scene::Scene;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::OnceLock;
use std::time::Instant;

const NAME: &str = "slice";

/// Default of `eps_frac`: eps = 0.30 r, the paper's first column.
pub const DEFAULT_EPS_FRAC: f64 = 0.30;
/// Default relative tolerance (times the scene scale).
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Default cap on the slice count.
pub const DEFAULT_MAX_SLICES: usize = 100_000;
/// Default refinement level of the volume bounds (see `volume.rs`).
pub const DEFAULT_VOLUME_REFINE: u32 = 0;
/// Default of `prune_margin`: drop a collision disc when a ball of twice its radius is buried.
pub const DEFAULT_PRUNE_MARGIN: f64 = 1.0;
/// Cell budget of the pruning depth grid.
const PRUNE_GRID_CELLS: usize = 4_000_000;

/// The slice method.
#[derive(Clone, Copy, Debug, Default)]
pub struct SliceMethod;

/// Every resolved setting of a slice build.
#[derive(Clone, Debug)]
pub struct SliceSettings {
    pub mode: Mode,
    /// eps: the requested bound on the shrink (tight) or the shrink itself (paper).
    pub eps: f64,
    pub eps_frac: f64,
    pub partition: Partition,
    pub tolerance: f64,
    /// Absolute tolerance, `tolerance * scene.scale()`.
    pub tol: f64,
    pub rho: f64,
    pub diam: f64,
    pub max_slices: usize,
    pub volume_refine: u32,
    pub prune: PruneRule,
    pub prune_margin: f64,
    /// Every object disc grown by this much (`r_i + grow`): the build certifies for the object
    /// offset by `grow` (METHOD.md section 3, "Narrow passages"). The partition, `rho` and
    /// `diam` are those of the object as given, so every `grow` slices SO(2) the same way.
    pub grow: f64,
}

/// Which collision discs a slice triangulates (dropping discs is always sound).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PruneRule {
    /// Every collision disc.
    None,
    /// Drop discs buried deeper than `(1 + prune_margin) rad` (see `prune.rs`).
    Band,
    /// Keep only discs that may reach the boundary of the collision set, and remove the holes
    /// this leaves (see `boundary.rs`). The default. Holes can be recognised only when all
    /// obstacle discs have one radius and all object discs another (every slice disc then has
    /// the same radius); otherwise this rule falls back to `band`.
    Boundary,
}

impl PruneRule {
    pub fn name(self) -> &'static str {
        match self {
            PruneRule::None => "none",
            PruneRule::Band => "band",
            PruneRule::Boundary => "boundary",
        }
    }
}

fn one_radius(discs: &[Disc]) -> bool {
    discs.windows(2).all(|w| w[0].r == w[1].r)
}

/// The per-build pruning data of a [`PruneRule`].
#[derive(Clone, Debug)]
pub(crate) enum Pruner {
    None,
    Band(prune::DepthGrid, f64),
    Boundary(boundary::BoundaryPruner),
}

impl Pruner {
    pub(crate) fn new(st: &SliceSettings, obstacles: &[Disc], object: &[Disc]) -> Pruner {
        match st.prune {
            PruneRule::None => Pruner::None,
            PruneRule::Band => Self::band(st, obstacles),
            PruneRule::Boundary if !(one_radius(obstacles) && one_radius(object)) => {
                Self::band(st, obstacles)
            }
            PruneRule::Boundary => {
                let g = |d: &Disc| (d.r - st.partition.shrink).max(0.0);
                let g_min = object.iter().map(g).fold(f64::INFINITY, f64::min);
                let g_max = object.iter().map(g).fold(0.0, f64::max);
                Pruner::Boundary(boundary::BoundaryPruner::new(
                    obstacles,
                    g_min,
                    g_max,
                    PRUNE_GRID_CELLS,
                    st.tol,
                ))
            }
        }
    }

    fn band(st: &SliceSettings, obstacles: &[Disc]) -> Pruner {
        match prune::DepthGrid::new(obstacles, PRUNE_GRID_CELLS) {
            Some(g) => Pruner::Band(g, st.prune_margin),
            None => Pruner::None,
        }
    }

    /// The rule applied, after fallbacks.
    pub(crate) fn rule(&self) -> PruneRule {
        match self {
            Pruner::None => PruneRule::None,
            Pruner::Band(..) => PruneRule::Band,
            Pruner::Boundary(_) => PruneRule::Boundary,
        }
    }

    /// The collision discs of the core at `phi` that this rule keeps.
    pub(crate) fn discs(
        &self,
        obstacles: &[Disc],
        object: &[Disc],
        phi: f64,
        shrink: f64,
    ) -> Vec<Disc> {
        match self {
            Pruner::None => cells::collision_discs(obstacles, object, phi, shrink),
            Pruner::Band(g, margin) => {
                prune::pruned_collision_discs(obstacles, object, phi, shrink, g, *margin)
            }
            Pruner::Boundary(b) => b.slice_discs(object, phi, shrink),
        }
    }

    /// One slice's cells: triangulation, blocked edges, covered triangles, components, and
    /// (boundary rule) the holes removed.
    pub(crate) fn build_cells(
        &self,
        obstacles: &[Disc],
        object: &[Disc],
        phi: f64,
        shrink: f64,
        tol: f64,
    ) -> Result<cells::Built> {
        let mut b = cells::build_cells(self.discs(obstacles, object, phi, shrink), tol)?;
        if let Pruner::Boundary(p) = self {
            b.void_holes(tol, |x, y| p.in_sigma(object, phi, shrink, x, y));
        }
        Ok(b)
    }
}

/// The slice method prepared on one scene.
pub struct SlicePrepared {
    pub settings: SliceSettings,
    obstacles: Vec<Disc>,
    object: Vec<Disc>,
}

impl SliceMethod {
    fn specs() -> Vec<ParamSpec> {
        vec![
            ParamSpec {
                key: "mode",
                default: Some(ParamValue::Str("tight".into())),
                doc: "tight: centred slices, shrink 2 sin(h/2) rho; paper: slices [phi_k, phi_k + dphi], core at the left end, shrink eps",
            },
            ParamSpec {
                key: "eps_frac",
                default: Some(ParamValue::Float(DEFAULT_EPS_FRAC)),
                doc: "eps as a fraction of the smallest object disc radius r",
            },
            ParamSpec {
                key: "slices",
                default: None,
                doc: "slice count s (overrides eps_frac; then eps is the shrink that s implies)",
            },
            ParamSpec {
                key: "tolerance",
                default: Some(ParamValue::Float(DEFAULT_TOLERANCE)),
                doc: "relative tolerance; the absolute one is tolerance x scene scale (bounds diagonal + 1e-5 x largest coordinate magnitude)",
            },
            ParamSpec {
                key: "max_slices",
                default: Some(ParamValue::Int(DEFAULT_MAX_SLICES as i64)),
                doc: "refuse when more slices would be needed",
            },
            ParamSpec {
                key: "prune",
                default: Some(ParamValue::Str("boundary".into())),
                doc: "which collision discs to triangulate (dropping is always sound): boundary = only discs that may reach the collision set's boundary, holes left inside it removed; band = drop discs buried deeper than (1 + prune_margin) rad; none (or false) = all",
            },
            ParamSpec {
                key: "prune_margin",
                default: Some(ParamValue::Float(DEFAULT_PRUNE_MARGIN)),
                doc: "prune=band: a disc of radius rad is dropped when a ball of radius (1 + prune_margin) rad about its centre is buried",
            },
            ParamSpec {
                key: "volume_refine",
                default: Some(ParamValue::Int(DEFAULT_VOLUME_REFINE as i64)),
                doc: "refinement of the certified volume bounds, 0 to 10: each slice's interval is halved this many times for the integral (per sub-interval, the area at its centre orientation minus or plus the band swept by the exposed boundary over the sub-interval) and the area of the region minus the discs is computed from the union's exposed arcs (Green's theorem, with error bounds) where the region's boundary is certified inside the union, else per triangle (one disc in closed form, up to 32 by power-cell clipping, Bonferroni bounds in cells touched by more discs after 4 + this many subdivisions); each level costs about twice the last and never widens the interval",
            },
            ParamSpec {
                key: "grow",
                default: Some(ParamValue::Float(0.0)),
                doc: "grow every object disc by DELTA >= 0 (r_i + DELTA): every certificate then holds for the object offset by DELTA (narrow passages: disconnected at grow = DELTA bounds the passage width by DELTA); the slices, eps, rho and diam stay those of the object as given, the collision discs, pruning, query collision test and volumes use the grown discs",
            },
        ]
    }

    /// Resolves the parameters against a scene.
    pub fn settings(scene: &Scene, given: &BTreeMap<String, String>) -> Result<SliceSettings> {
        let rd = ParamReader {
            method: NAME,
            given,
        };
        rd.check_known(&Self::specs())?;
        let refuse = |reason: String| Error::Refused {
            method: NAME.to_string(),
            scene: scene.name.clone(),
            reason,
        };
        let mode = match rd.choice("mode", &["tight", "paper"])?.as_deref() {
            Some("paper") => Mode::Paper,
            _ => Mode::Tight,
        };
        let tolerance = rd.positive_f64("tolerance")?.unwrap_or(DEFAULT_TOLERANCE);
        let max_slices = rd.usize("max_slices")?.unwrap_or(DEFAULT_MAX_SLICES);
        let volume_refine = match rd.usize("volume_refine")? {
            Some(d) if d > volume::MAX_VOLUME_REFINE as usize => {
                return Err(rd.reject(
                    "volume_refine",
                    d,
                    format!("at most {}", volume::MAX_VOLUME_REFINE),
                ))
            }
            Some(d) => d as u32,
            None => DEFAULT_VOLUME_REFINE,
        };
        let prune = match rd
            .choice("prune", &["boundary", "band", "none", "true", "false"])?
            .as_deref()
        {
            Some("band") => PruneRule::Band,
            Some("none") | Some("false") => PruneRule::None,
            _ => PruneRule::Boundary,
        };
        let prune_margin = match rd.f64("prune_margin")? {
            Some(m) if m < 0.0 => return Err(rd.reject("prune_margin", m, "must be >= 0")),
            Some(m) => m,
            None => DEFAULT_PRUNE_MARGIN,
        };
        let grow = match rd.f64("grow")? {
            Some(g) if g < 0.0 => return Err(rd.reject("grow", g, "must be >= 0")),
            Some(g) => g,
            None => 0.0,
        };
        let object = &scene.object;
        if object.discs.is_empty() {
            return Err(refuse("the object has no discs".into()));
        }
        if let Some((i, d)) =
            object.discs.iter().enumerate().find(|(_, d)| {
                !(d.r > 0.0 && d.x.is_finite() && d.y.is_finite() && d.r.is_finite())
            })
        {
            return Err(refuse(format!(
                "object disc {i} = {d:?} is not a finite disc of positive radius"
            )));
        }
        if let Some((j, d)) =
            scene.obstacles.discs.iter().enumerate().find(|(_, d)| {
                !(d.r > 0.0 && d.x.is_finite() && d.y.is_finite() && d.r.is_finite())
            })
        {
            return Err(refuse(format!(
                "obstacle disc {j} = {d:?} is not a finite disc of positive radius"
            )));
        }
        let r = object.min_radius();
        let rho = object.rho();
        let diam = object.diam();
        let eps_frac_given = rd.positive_f64("eps_frac")?;
        let slices_given = rd.usize("slices")?;
        if slices_given == Some(0) {
            return Err(rd.reject("slices", 0, "must be at least 1"));
        }
        let key_of_s = if slices_given.is_some() {
            "slices"
        } else {
            "eps_frac"
        };
        let too_many = |s: usize| {
            rd.reject(
                key_of_s,
                given
                    .get(key_of_s)
                    .cloned()
                    .unwrap_or_else(|| DEFAULT_EPS_FRAC.to_string()),
                format!(
                    "needs {} slices, more than max_slices = {max_slices}",
                    if s == usize::MAX {
                        "too many".to_string()
                    } else {
                        s.to_string()
                    }
                ),
            )
        };
        let (eps, partition) = match mode {
            Mode::Tight => {
                let (eps, s) = match slices_given {
                    Some(s) => (None, s),
                    None => {
                        let eps = eps_frac_given.unwrap_or(DEFAULT_EPS_FRAC) * r;
                        (Some(eps), Partition::tight_count_for_eps(eps, rho))
                    }
                };
                if s > max_slices {
                    return Err(too_many(s));
                }
                let p = Partition::tight(s, rho);
                if p.shrink >= r {
                    return Err(refuse(format!(
                        "tight mode: the core vanishes: shrink e = 2 sin(h/2) rho = {} >= r = {r} with {s} slices",
                        p.shrink
                    )));
                }
                (eps.unwrap_or(p.shrink), p)
            }
            Mode::Paper => {
                let (eps, dphi) = match slices_given {
                    Some(s) => {
                        // The largest displacement over [phi, phi + dphi]: the chord of dphi,
                        // or of pi when dphi is wider (one slice: 2 diam, not 0).
                        let dphi = std::f64::consts::TAU / s as f64;
                        let widest = dphi.min(std::f64::consts::PI);
                        (2.0 * (widest / 2.0).sin() * diam, dphi)
                    }
                    None => {
                        let eps = eps_frac_given.unwrap_or(DEFAULT_EPS_FRAC) * r;
                        (eps, Partition::paper_dphi(eps, diam))
                    }
                };
                if eps >= r {
                    return Err(refuse(format!(
                        "paper mode: the core vanishes: eps = {eps} >= r = {r}"
                    )));
                }
                let s = Partition::paper_count(dphi);
                if s > max_slices {
                    return Err(too_many(s));
                }
                (eps, Partition::paper(dphi, eps))
            }
        };
        Ok(SliceSettings {
            mode,
            eps,
            eps_frac: eps / r,
            partition,
            tolerance,
            tol: tolerance * scene.scale(),
            rho,
            diam,
            max_slices,
            volume_refine,
            prune,
            prune_margin,
            grow,
        })
    }
}

impl Method for SliceMethod {
    fn name(&self) -> &'static str {
        NAME
    }

    fn description(&self) -> &'static str {
        "slices of SO(2), Delaunay free cells per slice, connectivity graph across slices (Varava et al.)"
    }

    fn parameters(&self) -> Vec<ParamSpec> {
        Self::specs()
    }

    fn prepare(
        &self,
        scene: &Scene,
        given: &BTreeMap<String, String>,
    ) -> Result<Box<dyn Prepared>> {
        Ok(Box::new(SlicePrepared::new(scene, given)?))
    }
}

impl SlicePrepared {
    pub fn new(scene: &Scene, given: &BTreeMap<String, String>) -> Result<SlicePrepared> {
        let settings = SliceMethod::settings(scene, given)?;
        // Every slice triangulates up to obstacles x object discs collision centres.
        let centres = settings.partition.len() as f64
            * scene.obstacles.discs.len() as f64
            * scene.object.discs.len() as f64;
        crate::limits::check_count(
            &format!(
                "{} slices x {} collision centres",
                settings.partition.len(),
                scene.obstacles.discs.len() * scene.object.discs.len()
            ),
            "centres",
            centres,
            crate::limits::BYTES_PER_CENTRE,
        )
        .map_err(|reason| Error::Refused {
            method: "slice".into(),
            scene: scene.name.clone(),
            reason: format!("{reason}; or use fewer slices (a larger eps_frac)"),
        })?;
        // The core of a grown disc (radius r_i + grow - shrink) lies inside the grown disc at
        // every orientation of its slice for the same reason as without growth: the shrink
        // bounds the motion of the disc centre over the slice (rho, from the centres only).
        let object = scene.object.grown_discs(settings.grow);
        Ok(SlicePrepared {
            settings,
            obstacles: scene.obstacles.discs.clone(),
            object,
        })
    }

    /// The timed build, returning the concrete solution.
    pub fn build_solution(self, threads: usize) -> Result<SliceSolution> {
        Ok(self.build_inner(threads, false)?.0)
    }

    /// The build with its delta-filtration (narrow passages, see `filtration.rs`): the same
    /// solution, and the thresholds that answer every pair's width bound.
    pub fn build_with_filtration(
        self,
        threads: usize,
    ) -> Result<(SliceSolution, filtration::Filtration)> {
        let (sol, f) = self.build_inner(threads, true)?;
        Ok((sol, f.unwrap_or_default()))
    }

    fn build_inner(
        self,
        threads: usize,
        with_filtration: bool,
    ) -> Result<(SliceSolution, Option<filtration::Filtration>)> {
        let pool = crate::method::thread_pool(threads, "slice")?;
        let st = &self.settings;
        let tol = st.tol;
        let (obstacles, object) = (&self.obstacles, &self.object);
        let shrink = st.partition.shrink;
        let tg = Instant::now();
        let pruner = Pruner::new(st, obstacles, object);
        let grid_ms = tg.elapsed().as_secs_f64() * 1e3;
        let t0 = Instant::now();
        let filt_ns = std::sync::atomic::AtomicU64::new(0);
        type Slice = (SliceFree, Option<filtration::SliceFiltration>);
        let built: Vec<Result<Slice>> = pool.install(|| {
            st.partition
                .slices
                .par_iter()
                .map(|sl| {
                    let b = pruner.build_cells(obstacles, object, sl.phi, shrink, tol)?;
                    let f = with_filtration.then(|| {
                        let t = Instant::now();
                        let f = filtration::slice_filtration(&b, tol);
                        filt_ns.fetch_add(
                            t.elapsed().as_nanos() as u64,
                            std::sync::atomic::Ordering::Relaxed,
                        );
                        f
                    });
                    let mut free = b.free();
                    free.hull_core = graph::hull_core(&free.hull);
                    for t in free.triangles.iter_mut() {
                        *t = graph::ccw(*t);
                    }
                    Ok((free, f))
                })
                .collect()
        });
        let (slices, slice_filt): (Vec<SliceFree>, Vec<Option<filtration::SliceFiltration>>) =
            built
                .into_iter()
                .collect::<Result<Vec<Slice>>>()?
                .into_iter()
                .unzip();
        // Each slice's R-tree of free triangles is built when first queried.
        let trees: Vec<OnceLock<_>> = slices.iter().map(|_| OnceLock::new()).collect();
        let slices_ms = t0.elapsed().as_secs_f64() * 1e3;

        let t1 = Instant::now();
        let mut offsets = Vec::with_capacity(slices.len());
        let mut total = 0usize;
        for s in &slices {
            offsets.push(total);
            total += s.n_comps as usize;
        }
        let inf = total;
        let pairs = st.partition.adjacent_pairs();
        let joins: Vec<Vec<(usize, usize)>> = pool.install(|| {
            pairs
                .par_iter()
                .map(|&(k, l)| {
                    let nk = slices[k].n_comps;
                    let nl = slices[l].n_comps;
                    let to_global =
                        |v: u32| graph::pair_to_global(v, nk, nl, offsets[k], offsets[l], inf);
                    graph::slice_pair_joins(&slices[k], &slices[l], &trees[l])
                        .into_iter()
                        .map(|(a, b)| (to_global(a), to_global(b)))
                        .collect()
                })
                .collect()
        });
        let mut parent: Vec<usize> = (0..=total).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        let mut union = |a: usize, b: usize| {
            let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
            if ra != rb {
                parent[ra] = rb;
            }
        };
        for &o in &offsets {
            union(o, inf);
        }
        for (a, b) in joins.into_iter().flatten() {
            union(a, b);
        }
        let mut compact = vec![usize::MAX; total + 1];
        let mut n_components = 0;
        let mut global = vec![0; total + 1];
        for (v, g) in global.iter_mut().enumerate() {
            let r = find(&mut parent, v);
            if compact[r] == usize::MAX {
                compact[r] = n_components;
                n_components += 1;
            }
            *g = compact[r];
        }
        let infinity = global[inf];
        let graph_ms = t1.elapsed().as_secs_f64() * 1e3;
        let filt = if with_filtration {
            let t2 = Instant::now();
            let sf: Vec<filtration::SliceFiltration> = slice_filt
                .into_iter()
                .map(|f| f.unwrap_or_default())
                .collect();
            let joins: Vec<Vec<filtration::PairJoin>> = pool.install(|| {
                pairs
                    .par_iter()
                    .map(|&(k, l)| {
                        filtration::pair_joins(&slices[k], &sf[k], &slices[l], &sf[l], &trees[l])
                    })
                    .collect()
            });
            let mut f = filtration::Filtration::assemble(sf, &slices, &pairs, joins);
            let slice_part = filt_ns.load(std::sync::atomic::Ordering::Relaxed) as f64 * 1e-6
                / threads.max(1) as f64;
            f.extra_ms = t2.elapsed().as_secs_f64() * 1e3 + slice_part;
            Some(f)
        } else {
            None
        };

        Ok((
            SliceSolution {
                partition: st.partition.clone(),
                slices,
                trees,
                offsets,
                global,
                n_components,
                infinity,
                obstacles: self.obstacles,
                object: self.object,
                tol,
                volume_refine: st.volume_refine,
                timings: vec![
                    ("prune_grid".into(), grid_ms),
                    ("slices".into(), slices_ms),
                    ("graph".into(), graph_ms),
                ],
                ball: OnceLock::new(),
                volume_ball: OnceLock::new(),
                volume_union: OnceLock::new(),
                pruner,
            },
            filt,
        ))
    }
}

impl Prepared for SlicePrepared {
    fn resolved_params(&self) -> Params {
        let s = &self.settings;
        let mut p = Params::new();
        p.insert("mode".into(), ParamValue::Str(s.mode.name().into()));
        p.insert("eps".into(), ParamValue::Float(s.eps));
        p.insert("eps_frac".into(), ParamValue::Float(s.eps_frac));
        p.insert("slices".into(), ParamValue::Int(s.partition.len() as i64));
        p.insert("shrink".into(), ParamValue::Float(s.partition.shrink));
        p.insert("dphi".into(), ParamValue::Float(s.partition.dphi));
        p.insert("tolerance".into(), ParamValue::Float(s.tolerance));
        p.insert("tol".into(), ParamValue::Float(s.tol));
        p.insert("rho".into(), ParamValue::Float(s.rho));
        p.insert("diam".into(), ParamValue::Float(s.diam));
        p.insert("max_slices".into(), ParamValue::Int(s.max_slices as i64));
        p.insert(
            "volume_refine".into(),
            ParamValue::Int(s.volume_refine as i64),
        );
        p.insert("prune".into(), ParamValue::Str(s.prune.name().into()));
        p.insert("prune_margin".into(), ParamValue::Float(s.prune_margin));
        p.insert("grow".into(), ParamValue::Float(s.grow));
        p
    }

    fn build(self: Box<Self>, threads: usize) -> Result<Box<dyn Solution>> {
        Ok(Box::new(self.build_solution(threads)?))
    }
}

impl SlicePrepared {
    /// Every slice's collision discs as the build would triangulate them (for benchmarks).
    pub fn all_slice_discs(&self) -> Vec<Vec<Disc>> {
        let st = &self.settings;
        let pruner = Pruner::new(st, &self.obstacles, &self.object);
        st.partition
            .slices
            .iter()
            .map(|sl| pruner.discs(&self.obstacles, &self.object, sl.phi, st.partition.shrink))
            .collect()
    }
}

/// Prepares and builds the slice method on a scene in one call (for the CLI's `render` and
/// `query`, and for tests).
pub fn build_slice_solution(
    scene: &Scene,
    given: &BTreeMap<String, String>,
    threads: usize,
) -> Result<SliceSolution> {
    SlicePrepared::new(scene, given)?.build_solution(threads)
}
