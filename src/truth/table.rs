//! Truth tables: for every probe pair and every probe's escape, what is known, how, and for
//! which geometry (METHOD.md section 6).
//!
//! Which facts hold for which geometry: the ball model lies inside the polygons, so it has at
//! least their free space. Hence a polygon witness is also a ball-model witness and a designed
//! "connected" holds for both; a designed "disconnected" (or "caged") speaks of the polygons
//! only, since a coarse cover can open a wall. A ball-model witness holds for the ball model
//! only.

use super::planner::{WitnessOptions, WitnessPlanner};
use super::{check_witness, Geometry, Target};
use crate::scene::Scene;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Instant;

/// What is known about a pair (or about a probe and infinity, for escapes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TruthStatus {
    /// Path-connected (for escapes: the probe escapes to infinity).
    Connected,
    /// Not path-connected (for escapes: caged).
    Disconnected,
    Unknown,
    /// A probe is in collision (or without clearance) for this geometry.
    Collision,
}

/// How a fact is known.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TruthSource {
    /// A path (or chain of paths) that passed the checker.
    Witness,
    /// A path that came with the scene ([`crate::scene::KnownPath`], e.g. an OMPL.app
    /// problem's `.path`) and passed the checker for this geometry.
    Shipped,
    /// The scene's designed truth.
    Designed,
    /// A clearance evaluation of the probe itself.
    Clearance,
    None,
}

/// One fact for one geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Fact {
    pub status: TruthStatus,
    pub source: TruthSource,
}

impl Fact {
    const UNKNOWN: Fact = Fact {
        status: TruthStatus::Unknown,
        source: TruthSource::None,
    };
    fn new(status: TruthStatus, source: TruthSource) -> Fact {
        Fact { status, source }
    }
    pub fn is_connected(&self) -> bool {
        self.status == TruthStatus::Connected
    }
}

/// Truth for one probe pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairTruth {
    pub a: String,
    pub b: String,
    /// The headline status: the polygons' fact where it is known, else the ball model's.
    pub status: TruthStatus,
    pub source: TruthSource,
    /// The geometries the headline status holds for.
    pub holds_for: Vec<Geometry>,
    pub polygons: Fact,
    pub ball: Fact,
}

/// Truth for one probe's escape (`connected` = escapes, `disconnected` = caged).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EscapeTruth {
    pub probe: String,
    pub status: TruthStatus,
    pub source: TruthSource,
    pub holds_for: Vec<Geometry>,
    pub polygons: Fact,
    pub ball: Fact,
}

/// Options of a truth-table run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TruthOptions {
    /// Options of every witness search (each search gets its own seed derived from `seed`).
    pub witness: WitnessOptions,
    /// Options of the searches that designed truth expects to fail (ball-model searches across
    /// designed walls, the generator-bug search): a smaller budget (default 20000 iterations,
    /// 0.25 s).
    pub witness_designed_disconnected: WitnessOptions,
    /// Also search polygon witnesses where designed truth says disconnected (or caged): the
    /// search for generator bugs. Ball-model witnesses are always searched there, since
    /// designed disconnection does not hold for the ball model (default false).
    pub search_designed_disconnected: bool,
    /// Search escapes (default true).
    pub escapes: bool,
}

impl Default for TruthOptions {
    fn default() -> Self {
        TruthOptions {
            witness: WitnessOptions {
                max_iterations: 30_000,
                max_time: 0.5,
                ..WitnessOptions::default()
            },
            witness_designed_disconnected: WitnessOptions {
                max_iterations: 20_000,
                max_time: 0.25,
                ..WitnessOptions::default()
            },
            search_designed_disconnected: false,
            escapes: true,
        }
    }
}

/// Search statistics of one geometry.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SearchStats {
    pub searches: usize,
    pub found: usize,
    /// Wall time of the successful searches, in milliseconds.
    pub found_ms: Vec<f64>,
    /// Wall time of all searches, in milliseconds.
    pub total_ms: f64,
}

/// The truth table of a scene's probes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TruthTable {
    pub scene: String,
    pub pairs: Vec<PairTruth>,
    pub escapes: Vec<EscapeTruth>,
    /// Classes among the probes free for the polygons, when every pair of them is known for
    /// the polygons (witness or designed truth); `None` otherwise.
    pub components_true: Option<usize>,
    /// Witnesses contradicting designed truth for the same geometry, designed regions whose
    /// probes collide, and ball-model collisions where the polygons are free: generator or
    /// cover bugs. Must be empty.
    pub conflicts: Vec<String>,
    /// Probes in collision for the ball model (signed distance below 0): no method may
    /// certify anything about them (METHOD.md section 5b).
    #[serde(default)]
    pub ball_collisions: Vec<String>,
    pub stats: BTreeMap<String, SearchStats>,
    pub time_ms: f64,
    /// The scene's known paths, each checked for both geometries.
    #[serde(default)]
    pub known_paths: Vec<KnownPathCheck>,
}

/// A known path of the scene as the checker found it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnownPathCheck {
    pub from: String,
    pub to: String,
    pub source: String,
    /// The geometries it is a witness for (checked `from -> poses -> to`).
    pub holds_for: Vec<Geometry>,
    /// Why it failed, per geometry it does not hold for.
    pub failures: Vec<String>,
}

impl TruthTable {
    /// The pair's truth, in either order.
    pub fn pair(&self, a: &str, b: &str) -> Option<&PairTruth> {
        self.pairs
            .iter()
            .find(|p| (p.a == a && p.b == b) || (p.a == b && p.b == a))
    }
    pub fn escape(&self, probe: &str) -> Option<&EscapeTruth> {
        self.escapes.iter().find(|e| e.probe == probe)
    }
}

struct UnionFind(Vec<usize>);

impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n).collect())
    }
    fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }
    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.find(a), self.find(b));
        self.0[a] = b;
    }
    fn same(&mut self, a: usize, b: usize) -> bool {
        self.find(a) == self.find(b)
    }
}

/// Designed facts among the probes (for the polygons).
struct Designed {
    /// Designed class of each probe, `None` when its region is not designed.
    class: Vec<Option<usize>>,
    /// Classes that reach infinity (hold an unbounded region).
    unbounded: Vec<usize>,
}

impl Designed {
    fn new(scene: &Scene) -> Self {
        let classes = scene.truth.classes();
        let unbounded: Vec<usize> = scene
            .truth
            .regions
            .iter()
            .filter(|r| !r.bounded)
            .filter_map(|r| classes.get(&r.name).copied())
            .collect();
        let class = scene
            .probes
            .iter()
            .map(|p| p.region.as_ref().and_then(|r| classes.get(r).copied()))
            .collect();
        Designed { class, unbounded }
    }
    /// `Some(true)` designed connected, `Some(false)` designed disconnected.
    fn pair(&self, i: usize, j: usize) -> Option<bool> {
        Some(self.class[i]? == self.class[j]?)
    }
    /// `Some(true)` designed to escape, `Some(false)` designed caged.
    fn escapes(&self, i: usize) -> Option<bool> {
        Some(self.unbounded.contains(&self.class[i]?))
    }
}

/// Runs witness searches for one geometry, starting from the connectivity in `uf`
/// (probes `0..n`, infinity `n`). Pairs (escapes) for which `skip_pair` (`skip_escape`) holds
/// are not searched.
#[allow(clippy::too_many_arguments)]
fn search_geometry(
    scene: &Scene,
    planner: &WitnessPlanner<'_>,
    free: &[bool],
    uf: &mut UnionFind,
    options: &TruthOptions,
    seed_base: u64,
    skip_pair: &dyn Fn(usize, usize) -> bool,
    skip_escape: &dyn Fn(usize) -> bool,
    designed: &Designed,
    stats: &mut SearchStats,
) {
    let n = scene.probes.len();
    let mut searches = 0u64;
    let run = |stats: &mut SearchStats,
               f: &dyn Fn(&WitnessOptions) -> bool,
               searches: &mut u64,
               expect_fail: bool| {
        let base = if expect_fail {
            &options.witness_designed_disconnected
        } else {
            &options.witness
        };
        let opts = WitnessOptions {
            seed: seed_base
                .wrapping_add(*searches)
                .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                ^ options.witness.seed,
            ..base.clone()
        };
        *searches += 1;
        let t = Instant::now();
        let ok = f(&opts);
        let ms = t.elapsed().as_secs_f64() * 1e3;
        stats.searches += 1;
        stats.total_ms += ms;
        if ok {
            stats.found += 1;
            stats.found_ms.push(ms);
        }
        ok
    };
    // Pairs: connect each probe to one representative of every class met so far.
    for i in 0..n {
        if !free[i] {
            continue;
        }
        for j in 0..i {
            if !free[j] || uf.same(i, j) || skip_pair(i, j) {
                continue;
            }
            // One search per class: skip j unless it is the first probe of its class.
            if (0..j).any(|k| free[k] && uf.same(k, j)) {
                continue;
            }
            let (a, b) = (scene.probes[i].pose, scene.probes[j].pose);
            let expect_fail = designed.pair(i, j) == Some(false);
            let ok = run(
                stats,
                &|o| planner.path(&a, &b, o).is_witness(),
                &mut searches,
                expect_fail,
            );
            if ok {
                uf.union(i, j);
            }
        }
    }
    if !options.escapes {
        return;
    }
    for i in 0..n {
        if !free[i] || uf.same(i, n) || skip_escape(i) {
            continue;
        }
        if (0..i).any(|k| free[k] && uf.same(k, i)) {
            continue; // its class already tried
        }
        let a = scene.probes[i].pose;
        let expect_fail = designed.escapes(i) == Some(false);
        if run(
            stats,
            &|o| planner.escape(&a, o).is_witness(),
            &mut searches,
            expect_fail,
        ) {
            uf.union(i, n);
        }
    }
}

fn headline(polygons: Fact, ball: Fact) -> (TruthStatus, TruthSource, Vec<Geometry>) {
    if polygons.status != TruthStatus::Unknown {
        let mut holds = vec![Geometry::Polygons];
        if ball.status == polygons.status {
            holds.insert(0, Geometry::Ball);
        }
        (polygons.status, polygons.source, holds)
    } else if ball.status != TruthStatus::Unknown {
        (ball.status, ball.source, vec![Geometry::Ball])
    } else {
        (TruthStatus::Unknown, TruthSource::None, vec![])
    }
}

/// Builds the truth table of the scene's probes: checked witnesses for the polygons, then for
/// the ball model, and the designed truth.
pub fn truth_table(scene: &Scene, options: &TruthOptions) -> TruthTable {
    let t0 = Instant::now();
    let n = scene.probes.len();
    let tol = scene.tolerance();
    let designed = Designed::new(scene);
    let mut conflicts = Vec::new();
    let mut stats = BTreeMap::new();

    let poly_planner = WitnessPlanner::new(scene, Geometry::Polygons);
    let ball_planner = WitnessPlanner::new(scene, Geometry::Ball);
    let poly_clr: Vec<f64> = scene
        .probes
        .iter()
        .map(|p| poly_planner.clearance(&p.pose))
        .collect();
    let ball_clr: Vec<f64> = scene
        .probes
        .iter()
        .map(|p| ball_planner.clearance(&p.pose))
        .collect();
    let poly_free: Vec<bool> = poly_clr.iter().map(|&c| c > tol).collect();
    let ball_free: Vec<bool> = ball_clr.iter().map(|&c| c > tol).collect();
    for (i, p) in scene.probes.iter().enumerate() {
        if poly_clr[i] > tol && ball_clr[i] < 0.0 {
            conflicts.push(format!(
                "probe `{}`: the ball model collides (signed distance {}) where the polygons are free (clearance {}): cover discs leave the polygons",
                p.name, ball_clr[i], poly_clr[i]
            ));
        }
        if !poly_free[i] && designed.class[i].is_some() {
            conflicts.push(format!(
                "probe `{}` of designed region `{}` has no clearance for the polygons ({})",
                p.name,
                p.region.as_deref().unwrap_or(""),
                poly_clr[i]
            ));
        }
    }

    // Known paths of the scene, checked for each geometry; the ones that pass connect their
    // probes before any search.
    let index_of = |name: &str| scene.probes.iter().position(|p| p.name == name);
    let mut poly_uf = UnionFind::new(n + 1);
    let mut ball_known = UnionFind::new(n + 1);
    let mut shipped: Vec<(usize, usize, Geometry)> = Vec::new();
    let mut known_paths = Vec::new();
    for k in &scene.known_paths {
        let mut check = KnownPathCheck {
            from: k.from.clone(),
            to: k.to.clone(),
            source: k.source.clone(),
            holds_for: vec![],
            failures: vec![],
        };
        match (index_of(&k.from), index_of(&k.to)) {
            (Some(i), Some(j)) => {
                let (a, b) = (scene.probes[i].pose, scene.probes[j].pose);
                for g in [Geometry::Polygons, Geometry::Ball] {
                    let c = check_witness(scene, g, &a, &Target::Pose(b), &k.poses);
                    if c.valid {
                        check.holds_for.push(g);
                        shipped.push((i, j, g));
                        match g {
                            Geometry::Polygons => poly_uf.union(i, j),
                            Geometry::Ball => ball_known.union(i, j),
                        }
                    } else {
                        check.failures.push(format!(
                            "{g}: {}",
                            c.failure.unwrap_or_else(|| "not valid".into())
                        ));
                    }
                }
            }
            _ => check
                .failures
                .push("a probe it names is not in the scene".to_string()),
        }
        known_paths.push(check);
    }
    let is_shipped = |i: usize, j: usize, g: Geometry| {
        shipped
            .iter()
            .any(|&(a, b, h)| h == g && ((a, b) == (i, j) || (a, b) == (j, i)))
    };
    let asked = |i: usize, j: usize| scene.is_queried(&scene.probes[i].name, &scene.probes[j].name);

    // Polygons first: their witnesses hold for the ball model too.
    let mut st = SearchStats::default();
    let skip_designed = !options.search_designed_disconnected;
    search_geometry(
        scene,
        &poly_planner,
        &poly_free,
        &mut poly_uf,
        options,
        1,
        &|i, j| !asked(i, j) || (skip_designed && designed.pair(i, j) == Some(false)),
        &|i| skip_designed && designed.escapes(i) == Some(false),
        &designed,
        &mut st,
    );
    stats.insert("polygons".to_string(), st);

    // The ball model starts from the polygon witnesses (among probes free in both).
    let mut ball_uf = UnionFind::new(n + 1);
    for i in 0..=n {
        for j in 0..i {
            let free_both = |k: usize| k == n || ball_free[k];
            if free_both(i) && free_both(j) && (poly_uf.same(i, j) || ball_known.same(i, j)) {
                ball_uf.union(i, j);
            }
        }
    }
    let mut st = SearchStats::default();
    // Without polygons the real geometry is the ball model: nothing more to search.
    let same_geometry = !scene.has_polygons();
    search_geometry(
        scene,
        &ball_planner,
        &ball_free,
        &mut ball_uf,
        options,
        1 << 32,
        &|i, j| same_geometry || !asked(i, j),
        &|_| same_geometry,
        &designed,
        &mut st,
    );
    stats.insert("ball".to_string(), st);

    let fact = |free: &[bool],
                uf: &mut UnionFind,
                i: usize,
                j: usize,
                designed_pair: Option<bool>,
                polygons: bool| {
        let g = if polygons {
            Geometry::Polygons
        } else {
            Geometry::Ball
        };
        if !free[i] || (j < n && !free[j]) {
            Fact::new(TruthStatus::Collision, TruthSource::Clearance)
        } else if j < n
            && (is_shipped(i, j, g) || (!polygons && is_shipped(i, j, Geometry::Polygons)))
        {
            Fact::new(TruthStatus::Connected, TruthSource::Shipped)
        } else if uf.same(i, j) {
            Fact::new(TruthStatus::Connected, TruthSource::Witness)
        } else if designed_pair == Some(true) {
            Fact::new(TruthStatus::Connected, TruthSource::Designed)
        } else if polygons && designed_pair == Some(false) {
            Fact::new(TruthStatus::Disconnected, TruthSource::Designed)
        } else {
            Fact::UNKNOWN
        }
    };

    let names: Vec<&str> = scene.probes.iter().map(|p| p.name.as_str()).collect();
    let mut pairs = Vec::new();
    for i in 0..n {
        for j in (i + 1)..n {
            if !asked(i, j) {
                continue;
            }
            let d = designed.pair(i, j);
            let polygons = fact(&poly_free, &mut poly_uf, i, j, d, true);
            let ball = fact(&ball_free, &mut ball_uf, i, j, d, false);
            if d == Some(false) && polygons.status == TruthStatus::Connected {
                conflicts.push(format!(
                    "pair `{}`-`{}`: a checked polygon witness connects designed-disconnected regions",
                    names[i], names[j]
                ));
            }
            let (status, source, holds_for) = headline(polygons, ball);
            pairs.push(PairTruth {
                a: names[i].to_string(),
                b: names[j].to_string(),
                status,
                source,
                holds_for,
                polygons,
                ball,
            });
        }
    }
    let mut escapes = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let d = designed.escapes(i);
        let polygons = fact(&poly_free, &mut poly_uf, i, n, d, true);
        let ball = fact(&ball_free, &mut ball_uf, i, n, d, false);
        if d == Some(false) && polygons.status == TruthStatus::Connected {
            conflicts.push(format!(
                "probe `{name}`: a checked polygon escape leaves a designed cage"
            ));
        }
        let (status, source, holds_for) = headline(polygons, ball);
        escapes.push(EscapeTruth {
            probe: name.to_string(),
            status,
            source,
            holds_for,
            polygons,
            ball,
        });
    }

    // Components among the probes free for the polygons, when every such pair is known.
    let free_idx: Vec<usize> = (0..n).filter(|&i| poly_free[i]).collect();
    let mut comp = UnionFind::new(n);
    let mut complete = true;
    let mut k = 0;
    for i in 0..n {
        for j in (i + 1)..n {
            if !scene.queries.is_empty() {
                complete = false;
                break;
            }
            let p = &pairs[k];
            k += 1;
            if !(poly_free[i] && poly_free[j]) {
                continue;
            }
            match p.polygons.status {
                TruthStatus::Connected => comp.union(i, j),
                TruthStatus::Disconnected => {}
                _ => complete = false,
            }
        }
    }
    // (Only over all pairs: with a query list the pairs above are a subset.)
    let complete = complete && scene.queries.is_empty();
    let components_true = if complete && !free_idx.is_empty() {
        let mut roots: Vec<usize> = free_idx.iter().map(|&i| comp.find(i)).collect();
        roots.sort_unstable();
        roots.dedup();
        Some(roots.len())
    } else {
        None
    };

    TruthTable {
        scene: scene.name.clone(),
        pairs,
        escapes,
        components_true,
        conflicts,
        ball_collisions: scene
            .probes
            .iter()
            .zip(&ball_clr)
            .filter(|(_, &c)| c < 0.0)
            .map(|(p, _)| p.name.clone())
            .collect(),
        stats,
        time_ms: t0.elapsed().as_secs_f64() * 1e3,
        known_paths,
    }
}
