//! The fast soundness suite (issue 13): tests written to fail on an unsound build, run in the
//! default `cargo test` and on their own by `cargo test --release --test soundness` (the set
//! `scripts/mutants.sh` runs every mutant against).
//!
//! - the core of every slice lies inside its object disc at every orientation of the slice
//!   (sampled densely and at both ends), for both partition modes;
//! - the `slot` family: a bar whose only way out is a slot `2 r + 2 kappa` wide, the slot's
//!   direction at a slice boundary or at the seam, kappa down to 1e-6, offsets up to 1e7; the
//!   designed escape is checked by the independent checker and no method may answer `caged`;
//! - colliding poses answer `collision` for every method and every prune rule, also where the
//!   free cells are wrong (band pruning's holes, outside a slice's hull, MIXED cells), and are
//!   never counted in `components_found`; the score counts a certificate on one as a violation;
//! - tolerances that cover the rounding of coordinates far from the origin (1e6, 1e9);
//! - unequal radii, one slice, two slices, an object of one disc;
//! - the certificate functions at their own thresholds (issue 13's surviving mutants): the
//!   cells FREE label on the polygons, the McCarthy cover test at an uncovered power centre
//!   (every scale, far from the origin), hole removal keeping small free pockets (also those
//!   free by less than the tolerance, and right-angled ones), the join with infinity of
//!   triangles that reach the other slice's outer region, joins kept for a free point of the
//!   common part, point location in the triangle that holds the point, and the motion bounds
//!   against sampled motions (attained by a pure rotation), and triangles of adjacent slices
//!   that only touch counting as overlapping (closed regions); the cells labels on a scene
//!   100 times larger, the McCarthy union depth against rays to the free space (also across
//!   gaps thinner than a large tolerance), no free pose in a McCarthy covered tetrahedron at a
//!   large tolerance, the McCarthy cover test's documented margin near a vertex, the cells
//!   labels at a large certificate margin, every orientation in a paper-mode slice, and a
//!   ring object caged around a pole whose free component hole removal must keep.

use cagebench::collision::BallModel;
use cagebench::families::{build_family, load_scene, slot_escape_path};
use cagebench::geometry::{Disc, Pose};
use cagebench::method::{CageVerdict, Location, PairVerdict};
use cagebench::scene::Scene;
use cagebench::slice::{build_slice_solution, check, SliceMethod, SliceSolution};
use cagebench::solve::{method, solve, Report, SolveOptions};
use cagebench::truth::{check_witness, score, truth_table, Geometry, Target, TruthOptions};
use rand::{Rng, SeedableRng};
use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

fn params(kv: &[(&str, &str)]) -> BTreeMap<String, String> {
    kv.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn disc_scene(name: &str, obstacles: Vec<Disc>, object: Vec<Disc>, probes: &[Pose]) -> Scene {
    Scene::discs_only(name, obstacles, object, probes)
}

/// The scene of issue 13, point 1: a 13 x 13 grid of obstacle discs at spacing 0.8, radii
/// drawn in [0.9, 1.1] (seeded), and the 2-disc object (-0.5, 0), (0.5, 0) of radius 0.5.
fn unequal_grid(seed: u64, probes: &[Pose]) -> Scene {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut obstacles = Vec::new();
    for i in 0..13 {
        for j in 0..13 {
            let r = rng.random_range(0.9..1.1);
            obstacles.push(Disc::new(0.8 * (i as f64 - 6.0), 0.8 * (j as f64 - 6.0), r));
        }
    }
    let object = vec![Disc::new(-0.5, 0.0, 0.5), Disc::new(0.5, 0.0, 0.5)];
    disc_scene("unequal-grid", obstacles, object, probes)
}

/// Every certificate of a slice solution re-checked by the independent checker.
fn slice_problems(sol: &SliceSolution, s: &Scene, seed: u64) -> Vec<String> {
    let mut problems = Vec::new();
    for k in 0..sol.slice_count() {
        let cells = sol.slice_cells(k).expect("slice rebuilds");
        problems.extend(
            check::check_cells(&cells, 8)
                .into_iter()
                .map(|p| format!("slice {k}: {p}")),
        );
        problems.extend(check::check_holes(sol, k));
    }
    problems.extend(check::check_graph(sol));
    problems.extend(check::check_collisions(
        sol,
        &s.obstacles.discs,
        &s.object.discs,
        s.bounds.to_array(),
        400,
        seed,
        sol.tolerance(),
    ));
    problems
}

/// `solve` with default options and the given method parameters.
fn run_with(scene: &Scene, name: &str, given: &BTreeMap<String, String>) -> Report {
    let m = method(name).unwrap();
    solve(
        scene,
        m.as_ref(),
        given,
        &SolveOptions {
            volumes: false,
            ..SolveOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{} {name} {given:?}: {e}", scene.name))
    .report
}

fn assert_no_problems(what: &str, problems: &[String]) {
    assert!(
        problems.is_empty(),
        "{what}: {} problems, first: {:#?}",
        problems.len(),
        &problems[..problems.len().min(5)]
    );
}

// ---------------------------------------------------------------------------------------------
// The core lies inside the object over its whole slice.

/// Objects with G at the origin of their discs' enclosing circle: a 2-disc bar, the paper's
/// 5-disc bar, unequal radii off the axis, one disc.
fn objects() -> Vec<(&'static str, Vec<Disc>)> {
    vec![
        (
            "bar2",
            vec![Disc::new(-0.5, 0.0, 0.5), Disc::new(0.5, 0.0, 0.5)],
        ),
        (
            "bar5",
            (0..5)
                .map(|k| Disc::new(7.5 * k as f64, 0.0, 5.0))
                .collect(),
        ),
        (
            "unequal",
            vec![
                Disc::new(0.0, 0.0, 1.0),
                Disc::new(3.0, 0.5, 2.0),
                Disc::new(-1.0, 2.5, 1.5),
            ],
        ),
        ("one", vec![Disc::new(2.0, 1.0, 1.0)]),
    ]
}

#[test]
fn every_core_disc_lies_inside_its_object_disc_over_its_whole_slice() {
    let obstacle = vec![Disc::new(100.0, 0.0, 1.0)];
    let (mut checked, mut paper) = (0, 0);
    for (name, discs) in objects() {
        let scene = disc_scene(name, obstacle.clone(), discs, &[]);
        let mut settings = Vec::new();
        for s in ["1", "2", "3", "7", "64", "1000"] {
            settings.push(params(&[("slices", s)]));
            settings.push(params(&[("slices", s), ("mode", "paper")]));
        }
        for e in ["0.05", "0.3", "0.43"] {
            settings.push(params(&[("eps_frac", e)]));
            settings.push(params(&[("eps_frac", e), ("mode", "paper")]));
        }
        for given in settings {
            let Ok(st) = SliceMethod::settings(&scene, &given) else {
                // Refused (the core would vanish): nothing is certified.
                continue;
            };
            let p = &st.partition;
            let e = p.shrink;
            let r_min = scene.object.min_radius();
            assert!(e < r_min, "{name} {given:?}: shrink {e} >= r {r_min}");
            // The intervals tile [0, 2 pi) up to the seam.
            let total: f64 = p.slices.iter().map(|s| s.width()).sum();
            assert!(
                (total - TAU).abs() < 1e-9,
                "{name} {given:?}: widths {total}"
            );
            for w in p.slices.windows(2) {
                assert!((w[0].hi - w[1].lo).abs() < 1e-12, "{name} {given:?}: gap");
            }
            for (k, sl) in p.slices.iter().enumerate() {
                let n = 64;
                let thetas = (0..=n)
                    .map(|j| sl.lo + (sl.hi - sl.lo) * j as f64 / n as f64)
                    .chain([sl.lo, sl.hi, sl.phi]);
                for th in thetas {
                    for d in &scene.object.discs {
                        // The core disc (centre Rot(phi) Y, radius r - e) against the object
                        // disc at theta (centre Rot(theta) Y, radius r), computed directly.
                        let at =
                            |a: f64| (a.cos() * d.x - a.sin() * d.y, a.sin() * d.x + a.cos() * d.y);
                        let (c0, c1) = (at(sl.phi), at(th));
                        let gap = (c0.0 - c1.0).hypot(c0.1 - c1.1);
                        assert!(
                            gap + (d.r - e) <= d.r + 1e-12 * d.r,
                            "{name} {given:?}: slice {k} [{}, {}] core at {} leaves the object \
                             disc {d:?} at theta {th}: {gap} > shrink {e}",
                            sl.lo,
                            sl.hi,
                            sl.phi
                        );
                    }
                }
                // Every orientation of the slice is located in it.
                for j in 1..n {
                    let th = sl.lo + (sl.hi - sl.lo) * j as f64 / n as f64;
                    assert_eq!(p.slice_of(th), k, "{name} {given:?}: theta {th}");
                    assert_eq!(
                        p.slice_of(th + TAU),
                        k,
                        "{name} {given:?}: theta {th} + 2 pi"
                    );
                }
            }
            checked += 1;
            paper += usize::from(given.get("mode").is_some_and(|m| m == "paper"));
        }
    }
    assert!(checked >= 40, "only {checked} partitions checked");
    // Paper mode is exercised too (a build that refused it would certify nothing there).
    assert!(paper >= 15, "only {paper} paper-mode partitions checked");
}

// ---------------------------------------------------------------------------------------------
// The slot family: no false cage at slice boundaries, at the seam, far from the origin.

/// Builds a slot scene, checks its designed escape with the independent checker, and returns
/// it.
fn checked_slot(spec: &str) -> Scene {
    let scene = build_family(spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
    assert!(
        !scene.truth.region("box").expect("truth given").bounded,
        "{spec}: these cases escape"
    );
    let path = slot_escape_path(&scene).expect("a slot scene");
    let from = scene.probe("in-a").unwrap().pose;
    let c = check_witness(&scene, Geometry::Ball, &from, &Target::Escape, &path);
    assert!(c.valid, "{spec}: designed escape fails: {:?}", c.failure);
    scene
}

/// No certificate that contradicts the escape: in-a and in-b not caged, not disconnected from
/// `out`; and the verdicts follow the designed truth's score.
fn assert_escapes(report: &Report, spec: &str) {
    for p in &report.probes {
        assert!(
            matches!(p.verdict, CageVerdict::MayEscape),
            "{spec}, {}: probe {} answers {} (the slot lets it escape)",
            report.method,
            p.name,
            p.verdict
        );
    }
    for p in &report.pairs {
        assert_eq!(
            p.verdict,
            PairVerdict::Unknown,
            "{spec}, {}: {}-{}",
            report.method,
            p.a,
            p.b
        );
    }
}

#[test]
fn slot_at_tight_slice_boundaries_is_never_caged_by_the_slice_method() {
    // (scene, slice count): the slot's direction pi / s is the boundary of slices 0 and 1.
    let cases = [
        ("slot:boundary=64,kappa=1e-6", "64"),
        ("slot:boundary=64,kappa=1e-6,offset=1e7", "64"),
        ("slot:boundary=7,kappa=1e-5,discs=3,spacing=0.6", "7"),
        ("slot:boundary=1000,kappa=1e-6", "1000"),
        ("slot:boundary=2,kappa=1e-6,spacing=0.2", "2"),
        ("slot:boundary=1,kappa=1e-6,spacing=0.2", "1"),
        ("slot:boundary=64,kappa=1e-6,jitter=0.3,seed=5", "64"),
        ("slot:kappa=1e-6,discs=1", "1"),
        ("slot:kappa=1e-6,discs=1", "3"),
    ];
    for (spec, s) in cases {
        let scene = checked_slot(spec);
        for prune in ["boundary", "band", "none"] {
            let given = params(&[("slices", s), ("prune", prune)]);
            let report = run_with(&scene, "slice", &given);
            assert_escapes(&report, &format!("{spec} slices={s} prune={prune}"));
        }
        if s.parse::<usize>().unwrap() <= 64 {
            let sol = build_slice_solution(&scene, &params(&[("slices", s)]), 1).unwrap();
            assert_no_problems(spec, &slice_problems(&sol, &scene, 3));
        }
    }
}

#[test]
fn slot_at_paper_slice_boundaries_and_the_seam_is_never_caged() {
    // Paper mode: slices [k dphi, (k + 1) dphi], so the seam theta = 0 is a boundary; and the
    // boundary k = 1 (dphi from the resolved partition).
    for eps in ["0.3", "0.05"] {
        let seam = "slot:kappa=1e-6,angle=0".to_string();
        let scene = checked_slot(&seam);
        let given = params(&[("mode", "paper"), ("eps_frac", eps)]);
        let st = SliceMethod::settings(&scene, &given).unwrap();
        let dphi = st.partition.slices[0].hi;
        let specs = [
            seam,
            format!("slot:kappa=1e-6,angle={dphi}"),
            format!("slot:kappa=1e-6,angle={}", 3.0 * dphi),
            format!("slot:kappa=1e-5,angle={dphi},offset=-1e6"),
        ];
        for spec in specs {
            let scene = checked_slot(&spec);
            let report = run_with(&scene, "slice", &given);
            assert_escapes(&report, &format!("{spec} paper eps_frac={eps}"));
        }
    }
    // Tight mode at the seam: the seam is inside slice 0, whose neighbour boundaries are +-h.
    for s in [4usize, 7, 64] {
        let spec = format!("slot:kappa=1e-6,angle={}", -PI / s as f64);
        let scene = checked_slot(&spec);
        let given = params(&[("slices", &s.to_string())]);
        let report = run_with(&scene, "slice", &given);
        assert_escapes(&report, &format!("{spec} slices={s}"));
    }
}

#[test]
fn slot_is_never_caged_by_the_baselines() {
    let cases = [
        ("slot:boundary=64,kappa=1e-6", true),
        (
            "slot:boundary=7,kappa=1e-4,jitter=0.3,seed=2,offset=1e6",
            false,
        ),
    ];
    for (spec, with_mccarthy) in cases {
        let scene = checked_slot(spec);
        let mut names = vec!["cells"];
        if with_mccarthy {
            names.push("mccarthy");
        }
        for name in names {
            let report = run_with(&scene, name, &BTreeMap::new());
            assert_escapes(&report, spec);
        }
    }
}

#[test]
fn blocked_slot_is_proved_where_the_margin_allows() {
    // Not a soundness test, but it keeps the slot scenes honest: with kappa < 0 the slice
    // method proves the cage once the slices are fine enough, so the escapes above are not
    // answered `may-escape` by a method that proves nothing here.
    for spec in ["slot:kappa=-0.05", "slot:kappa=-0.05,offset=1e6"] {
        let scene = build_family(spec).unwrap();
        assert!(scene.truth.region("box").unwrap().bounded);
        let report = run_with(&scene, "slice", &params(&[("slices", "64")]));
        let v: Vec<_> = report.probes.iter().map(|p| p.verdict).collect();
        assert_eq!(
            v,
            [
                CageVerdict::Caged,
                CageVerdict::Caged,
                CageVerdict::MayEscape
            ],
            "{spec}"
        );
        // And the pairs: the box's probes share a component, the way out is cut off. (A
        // build that never answers `disconnected` is sound but proves nothing.)
        let pv = |a: &str, b: &str| {
            report
                .pairs
                .iter()
                .find(|p| (p.a == a && p.b == b) || (p.a == b && p.b == a))
                .map(|p| p.verdict)
        };
        assert_eq!(pv("in-a", "in-b"), Some(PairVerdict::Unknown), "{spec}");
        assert_eq!(pv("in-a", "out"), Some(PairVerdict::Disconnected), "{spec}");
        assert_eq!(pv("in-b", "out"), Some(PairVerdict::Disconnected), "{spec}");
    }
}

// ---------------------------------------------------------------------------------------------
// Colliding poses answer `collision`.

/// Every method's location of `pose` on `scene`, for the slice method with every prune rule.
fn locations(scene: &Scene, pose: &Pose) -> Vec<(String, Location)> {
    locations_of(scene, std::slice::from_ref(pose))
        .into_iter()
        .map(|(who, mut locs)| (who, locs.remove(0)))
        .collect()
}

/// Every method and prune rule built once on `scene`, each pose located in every build.
fn locations_of(scene: &Scene, poses: &[Pose]) -> Vec<(String, Vec<Location>)> {
    let mut out = Vec::new();
    let runs: Vec<(&str, BTreeMap<String, String>)> = vec![
        ("slice", params(&[("prune", "boundary")])),
        ("slice", params(&[("prune", "band")])),
        ("slice", params(&[("prune", "none")])),
        ("slice", params(&[("slices", "1")])),
        ("slice", params(&[("slices", "2"), ("mode", "paper")])),
        ("cells", BTreeMap::new()),
        ("mccarthy", params(&[("samples", "4000")])),
    ];
    for (name, given) in runs {
        let m = method(name).unwrap();
        // A refused setting (the core would vanish) certifies nothing.
        let Ok(prepared) = m.prepare(scene, &given) else {
            continue;
        };
        let sol = prepared.build(1).unwrap();
        out.push((
            format!("{name} {given:?}"),
            poses.iter().map(|p| sol.locate(p)).collect(),
        ));
    }
    assert!(out.len() >= 5, "{}: only {} runs", scene.name, out.len());
    out
}

#[test]
fn a_pose_in_a_hole_left_by_band_pruning_collides() {
    // Issue 13, point 1: unequal radii make the slice method fall back to band pruning, whose
    // holes used to hold this pose in a free triangle (`caged`).
    let pose = Pose::new(0.0, 0.0, 0.3);
    for seed in [1, 2, 3] {
        let scene = unequal_grid(seed, &[pose, Pose::new(20.0, 0.0, 0.0)]);
        assert!(BallModel::new(&scene).signed_distance(&pose) < 0.0);
        for (who, loc) in locations(&scene, &pose) {
            assert_eq!(loc, Location::Collision, "seed {seed}: {who}");
        }
        // Through solve: `collision`, and not counted as a component.
        let report = run_with(&scene, "slice", &BTreeMap::new());
        assert_eq!(report.probes[0].verdict, CageVerdict::Collision);
        assert_eq!(report.probes[0].component, None);
        assert_eq!(report.pairs[0].verdict, PairVerdict::Collision);
        assert_eq!(report.components_found, 1);
        let sol = build_slice_solution(&scene, &BTreeMap::new(), 1).unwrap();
        let problems = check::check_collisions(
            &sol,
            &scene.obstacles.discs,
            &scene.object.discs,
            [-6.0, -6.0, 6.0, 6.0],
            2000,
            seed,
            sol.tolerance(),
        );
        assert_no_problems("unequal grid", &problems);
    }
}

#[test]
fn a_pose_outside_every_slice_hull_collides() {
    // Issue 13, point 1: outside the convex hull of a slice's centres nothing was tested.
    let scene = load_scene("scenarios/discs-only.toml").unwrap();
    let pose = Pose::new(6.5, 0.0, 0.0);
    assert!(BallModel::new(&scene).signed_distance(&pose) < -2.0);
    for (who, loc) in locations(&scene, &pose) {
        assert_eq!(loc, Location::Collision, "{who}");
    }
}

#[test]
fn a_slightly_colliding_pose_collides_for_every_method() {
    // Issue 13, point 1: the cells baseline answered `caged` for a pose at penetration 0.013
    // (a MIXED cell). A field of random discs of unequal radii and a 3-disc bar.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(70);
    let mut obstacles = Vec::new();
    while obstacles.len() < 70 {
        let d = Disc::new(
            rng.random_range(-15.0..15.0),
            rng.random_range(-15.0..15.0),
            rng.random_range(0.5..1.5),
        );
        if d.x.hypot(d.y) > 4.0 {
            obstacles.push(d);
        }
    }
    // One obstacle at the origin's right; the bar's right disc overlaps it by `pen`.
    obstacles.push(Disc::new(3.0, 0.0, 1.0));
    let bar = vec![
        Disc::new(-1.0, 0.0, 0.5),
        Disc::new(0.0, 0.0, 0.5),
        Disc::new(1.0, 0.0, 0.5),
    ];
    let pens = [0.013, 1e-4, 1e-7];
    let poses: Vec<Pose> = pens
        .iter()
        .map(|pen| Pose::new(3.0 - 1.5 + pen - 1.0, 0.0, 0.0))
        .collect();
    // One build per method for all three poses (the probes do not change the build).
    let scene = disc_scene("field", obstacles, bar, &poses);
    for (pen, pose) in pens.iter().zip(&poses) {
        let sd = BallModel::new(&scene).signed_distance(pose);
        assert!((sd + pen).abs() < 1e-9, "{sd}");
    }
    for (who, locs) in locations_of(&scene, &poses) {
        for (pen, loc) in pens.iter().zip(locs) {
            assert_eq!(loc, Location::Collision, "penetration {pen}: {who}");
        }
    }
}

#[test]
fn random_colliding_poses_collide_for_every_method() {
    let scene = unequal_grid(9, &[]);
    let ball = BallModel::new(&scene);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let poses: Vec<Pose> = (0..400)
        .map(|_| {
            // Near an obstacle boundary: half of them collide.
            let d = scene.obstacles.discs[rng.random_range(0..scene.obstacles.discs.len())];
            let a = rng.random_range(0.0..TAU);
            let rad = d.r + rng.random_range(0.0..1.5);
            Pose::new(
                d.x + rad * a.cos(),
                d.y + rad * a.sin(),
                rng.random_range(0.0..TAU),
            )
        })
        .collect();
    let colliding = poses
        .iter()
        .filter(|p| ball.signed_distance(p) < 0.0)
        .count();
    assert!(colliding > 100, "{colliding}");
    for (name, given) in [
        ("slice", params(&[("prune", "band")])),
        ("slice", params(&[("prune", "none")])),
        ("cells", BTreeMap::new()),
        ("mccarthy", params(&[("samples", "4000")])),
    ] {
        let m = method(name).unwrap();
        let sol = m.prepare(&scene, &given).unwrap().build(1).unwrap();
        for p in &poses {
            if ball.signed_distance(p) < 0.0 {
                assert_eq!(sol.locate(p), Location::Collision, "{name} {given:?} {p:?}");
            }
        }
    }
}

#[test]
fn a_certificate_on_a_colliding_probe_is_a_violation() {
    let pose = Pose::new(0.0, 0.0, 0.3);
    let scene = unequal_grid(1, &[pose, Pose::new(20.0, 0.0, 0.0)]);
    let truth = truth_table(
        &scene,
        &TruthOptions {
            escapes: false,
            ..TruthOptions::default()
        },
    );
    assert_eq!(truth.ball_collisions, ["p0"]);
    let report = run_with(&scene, "slice", &BTreeMap::new());
    assert_eq!(score(&report, &truth).soundness_violations, 0);
    // The report an unsound build gave: p0 caged, p0-p1 disconnected.
    let mut forged = report.clone();
    forged.probes[0].verdict = CageVerdict::Caged;
    forged.pairs[0].verdict = PairVerdict::Disconnected;
    let s = score(&forged, &truth);
    assert_eq!(s.soundness_violations, 2, "{:?}", s.violations);
}

// ---------------------------------------------------------------------------------------------
// Tolerances that scale with the coordinates.

#[test]
fn tolerance_covers_coordinate_rounding_far_from_the_origin() {
    for offset in [0.0, 1e6, 1e9] {
        let spec = format!("slot:kappa=0.001,boundary=64,offset={offset}");
        let scene = checked_slot(&spec);
        let ulp = f64::EPSILON * offset * 2f64.sqrt();
        let tol = scene.tolerance();
        assert!(tol >= 1e-9 * 10.0, "{spec}: {tol}");
        assert!(
            tol >= 30.0 * ulp,
            "{spec}: tolerance {tol} vs rounding {ulp}"
        );
        let report = run_with(&scene, "slice", &params(&[("slices", "64")]));
        assert_escapes(&report, &spec);
        let sol = build_slice_solution(&scene, &params(&[("slices", "64")]), 1).unwrap();
        assert_no_problems(&spec, &slice_problems(&sol, &scene, 5));
        let report = run_with(&scene, "cells", &BTreeMap::new());
        assert_escapes(&report, &spec);
    }
}

// ---------------------------------------------------------------------------------------------
// The certificate primitives at their thresholds, against the independent checker.

/// A random object with discs off the axes (so that both rotation components matter).
fn random_object(rng: &mut rand_chacha::ChaCha8Rng, n: usize) -> Vec<Disc> {
    (0..n)
        .map(|_| {
            Disc::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                rng.random_range(0.5..1.0),
            )
        })
        .collect()
}

#[test]
fn collision_discs_follow_the_definition() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    for case in 0..20 {
        let obstacles: Vec<Disc> = (0..15)
            .map(|_| {
                Disc::new(
                    rng.random_range(-10.0..10.0) + if case % 2 == 0 { 0.0 } else { 1e6 },
                    rng.random_range(-10.0..10.0),
                    rng.random_range(0.3..2.0),
                )
            })
            .collect();
        let object = random_object(&mut rng, 3);
        let phi = rng.random_range(0.0..TAU);
        let shrink = rng.random_range(0.0..0.3);
        let sort = |mut v: Vec<Disc>| {
            v.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
            v
        };
        let built = sort(cagebench::slice::cells::collision_discs(
            &obstacles, &object, phi, shrink,
        ));
        let reference = sort(check::full_collision_discs(
            &obstacles, &object, phi, shrink,
        ));
        assert_eq!(built.len(), reference.len());
        for (a, b) in built.iter().zip(&reference) {
            let scale = 1.0 + a.x.abs() + a.y.abs();
            assert!(
                (a.x - b.x).abs() <= 1e-12 * scale
                    && (a.y - b.y).abs() <= 1e-12 * scale
                    && (a.r - b.r).abs() <= 1e-12,
                "case {case}: {a:?} vs {b:?}"
            );
        }
    }
}

/// Where the exact value `s + e` (`s` the rounded result, `e` its exact error) lies against a
/// float `x`: `Less` when `x` is below it. A float below `s` is below `s + e` too: `|e|` is
/// at most half the spacing of the floats next to `s`.
fn exact_cmp(x: f64, s: f64, e: f64) -> std::cmp::Ordering {
    use std::cmp::Ordering::*;
    if x < s {
        Less
    } else if x > s {
        Greater
    } else {
        0.0.partial_cmp(&e).unwrap()
    }
}

#[test]
fn interval_operations_hold_the_exact_results() {
    use cagebench::geometry::interval::Interval;
    use std::cmp::Ordering::*;
    // The exact result of each operation on floats, as a rounded value and the sign of its
    // error: sums by Knuth's two-sum, products and quotients by a fused multiply-add (the
    // residual of a product or quotient is exact).
    let two_sum = |a: f64, b: f64| {
        let s = a + b;
        let bb = s - a;
        (s, (a - (s - bb)) + (b - bb))
    };
    let holds = |r: Interval, (s, e): (f64, f64), what: &str| {
        assert!(
            exact_cmp(r.lo, s, e) != Greater && exact_cmp(r.hi, s, e) != Less,
            "{what}: [{}, {}] misses {s} + {e}",
            r.lo,
            r.hi
        );
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(77);
    let mut value = || {
        let m: f64 = rng.random_range(-1.0..1.0);
        let x = m * 10f64.powi(rng.random_range(-8..9));
        // Some exact small integers and zeros, where the rounding is exact.
        match rng.random_range(0..10) {
            0 => 0.0,
            1 => (x * 8.0).round(),
            _ => x,
        }
    };
    let (mut inexact_sums, mut inexact_products) = (0, 0);
    for _ in 0..20_000 {
        let (a0, a1, b0, b1) = (value(), value(), value(), value());
        let a = Interval {
            lo: a0.min(a1),
            hi: a0.max(a1),
        };
        let b = Interval {
            lo: b0.min(b1),
            hi: b0.max(b1),
        };
        let (sum, dif, prod) = (a + b, a - b, a * b);
        holds(sum, two_sum(a.lo, b.lo), "sum lo");
        holds(sum, two_sum(a.hi, b.hi), "sum hi");
        holds(dif, two_sum(a.lo, -b.hi), "difference lo");
        holds(dif, two_sum(a.hi, -b.lo), "difference hi");
        inexact_sums += usize::from(two_sum(a.lo, b.lo).1 != 0.0);
        for x in [a.lo, a.hi] {
            for y in [b.lo, b.hi] {
                let p = x * y;
                let e = x.mul_add(y, -p);
                inexact_products += usize::from(e != 0.0);
                holds(prod, (p, e), "product");
                if let Some(q) = a.checked_div(b) {
                    let qq = x / y;
                    // sign(x / y - qq) = sign((x - qq y) / y).
                    let res = (-qq).mul_add(y, x);
                    holds(q, (qq, res * y.signum()), "quotient");
                }
            }
            let sq = a.sqr();
            holds(sq, (x * x, x.mul_add(x, -(x * x))), "square");
        }
        let sq = a.sqr();
        assert!(
            sq.lo >= 0.0 || a.lo < 0.0,
            "a square below 0: {sq:?} of {a:?}"
        );
        if a.lo <= 0.0 && 0.0 <= a.hi {
            holds(sq, (0.0, 0.0), "square through 0");
        }
        let zero_in_b = b.lo <= 0.0 && 0.0 <= b.hi;
        assert_eq!(a.checked_div(b).is_none(), zero_in_b, "{a:?} / {b:?}");
        // Tight: at most one unit in the last place beyond the rounded extreme values.
        let tight = |r: Interval, v: &[f64], what: &str| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min).next_down();
            let hi = v
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
                .next_up();
            assert!(
                r.lo >= lo && r.hi <= hi,
                "{what}: {r:?} wider than [{lo}, {hi}]"
            );
        };
        tight(sum, &[a.lo + b.lo, a.hi + b.hi], "sum");
        tight(dif, &[a.lo - b.hi, a.hi - b.lo], "difference");
        let ends = [a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi];
        tight(prod, &ends, "product");
        if let Some(q) = a.checked_div(b) {
            tight(
                q,
                &[a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi],
                "quotient",
            );
        }
        let squares = [a.lo * a.lo, a.hi * a.hi];
        if a.lo > 0.0 || a.hi < 0.0 {
            tight(a.sqr(), &squares, "square");
        } else {
            tight(a.sqr(), &[0.0, squares[0], squares[1]], "square through 0");
        }
        // Negation flips exactly; the common part of two intervals.
        assert_eq!(-(-a), a);
        match a.intersect(b) {
            Some(c) => assert!(c.lo == a.lo.max(b.lo) && c.hi == a.hi.min(b.hi) && c.lo <= c.hi),
            None => assert!(a.hi < b.lo || b.hi < a.lo),
        }
        assert_eq!(a.certainly_negative(), a.hi < 0.0);
        assert_eq!(a.certainly_positive(), a.lo > 0.0);
    }
    assert!(
        inexact_sums > 5_000 && inexact_products > 20_000,
        "{inexact_sums} {inexact_products}"
    );
    // NaN certifies nothing, and does not vanish in a product or a square.
    let nan = Interval::point(f64::NAN);
    let one = Interval::point(1.0);
    for r in [nan + one, nan * one, one * nan, nan.sqr(), one - nan] {
        assert!(!r.certainly_negative() && !r.certainly_positive(), "{r:?}");
    }
    // A half-NaN interval (an overflow's `-inf + inf` at one end; a sum's other end stays a
    // valid bound) makes a square or product certify nothing: `f64::min` would drop the NaN
    // and keep the other end's value for both.
    let inf = f64::INFINITY;
    let half = Interval { lo: -inf, hi: 1.0 } + Interval { lo: inf, hi: inf };
    assert!(half.lo.is_nan(), "{half:?}");
    for h in [
        half,
        Interval {
            lo: 1.0,
            hi: f64::NAN,
        },
    ] {
        for r in [h.sqr(), h * one, one * h] {
            assert!(
                !r.certainly_negative() && !r.certainly_positive(),
                "{h:?}: {r:?}"
            );
        }
        assert!(one.checked_div(h).is_none());
    }
    assert!(one.checked_div(nan).is_none() && nan.checked_div(one).is_none());
    assert_eq!(nan.intersect(one), Some(one));
    assert_eq!(one.intersect(nan), Some(one));
    assert_eq!(Interval::point(2.5), Interval { lo: 2.5, hi: 2.5 });
}

#[test]
fn a_crossing_located_up_to_an_interval_needs_a_disc_over_all_of_it() {
    use cagebench::geometry::interval::Interval;
    use cagebench::slice::cells::segment_in_a_disc;
    // Unit discs at (0, 0) and (3, 0), a tiny one at (10, 10); the segment along the x axis
    // from t0 to t1 (a = 0, d = (1, 0)).
    let pt = Interval::point;
    let c = [[pt(0.0), pt(0.0)], [pt(3.0), pt(0.0)], [pt(10.0), pt(10.0)]];
    let rho2 = [pt(1.0), pt(1.0), pt(1e-6)];
    let (a, d) = ([pt(0.0), pt(0.0)], [pt(1.0), pt(0.0)]);
    let seg = |t0: f64, t1: f64| segment_in_a_disc(&c, &rho2, a, d, t0, t1);
    assert!(seg(-0.9, 0.9) && seg(2.1, 3.9) && seg(0.5, 0.5));
    // One end in a disc, the other out (in the gap, or in the other disc): not held.
    assert!(!seg(0.5, 1.5) && !seg(1.5, 2.5) && !seg(0.5, 2.5) && !seg(1.5, 1.6));
    // Within rounding of the circle: not certain.
    assert!(!seg(0.0, 1.0) && !seg(-1.0, 0.0));
    assert!(seg(0.0, 1.0 - 1e-15));
}

#[test]
fn blocked_edges_and_covered_triangles_lean_to_free_at_their_thresholds() {
    use cagebench::slice::cells::{cell_covered, edge_blocked, triangle_covered};
    use cagebench::slice::check::{triangle_in_union, Cover};
    let tol = 1e-3;
    // Edges: blocked iff |a - b| < ra + rb - tol.
    for (ra, rb) in [(1.0, 1.0), (0.7, 1.9)] {
        let lim = ra + rb - tol;
        assert!(!edge_blocked(
            [0.0, 0.0],
            ra,
            [lim + 0.5 * tol, 0.0],
            rb,
            tol
        ));
        assert!(!edge_blocked([5.0, 5.0], ra, [5.0, 5.0 + lim], rb, tol));
        assert!(edge_blocked(
            [0.0, 0.0],
            ra,
            [lim - 0.5 * tol, 0.0],
            rb,
            tol
        ));
    }
    // Equal radii, acute: covered iff circumradius < rad - tol (equilateral, side 1).
    let eq = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.75f64.sqrt()]];
    let rc = 1.0 / 3f64.sqrt();
    assert!(!triangle_covered(&eq, &[rc + 0.5 * tol; 3], tol));
    assert!(triangle_covered(&eq, &[rc + 1.5 * tol; 3], tol));
    // Equal radii, obtuse (base 2, height 0.5): the farthest point from the vertices is on
    // the base, at distance (1 + h^2) / 2 = 0.625 from its nearest vertices.
    let ob = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.5]];
    assert!(!triangle_covered(&ob, &[0.625 + 0.5 * tol; 3], tol));
    assert!(triangle_covered(&ob, &[0.625 + 1.5 * tol; 3], tol));
    assert!(!cell_covered(&ob, &[0.625 + 0.5 * tol; 3], 1, tol));
    assert!(cell_covered(&ob, &[0.625 + 1.5 * tol; 3], 1, tol));
    assert!(!cell_covered(&ob, &[5.0; 3], 2, tol));
    // The same obtuse triangle scaled by 10, with its obtuse corner at each vertex in turn
    // (every branch of the obtuse test; at this scale squared lengths multiply to more than
    // they add): covered just above 6.25, not just below.
    let big = ob.map(|v| [10.0 * v[0], 10.0 * v[1]]);
    for k in 0..3 {
        let t = [big[k % 3], big[(k + 1) % 3], big[(k + 2) % 3]];
        assert!(triangle_covered(&t, &[6.25 + 1.5 * tol; 3], tol), "{t:?}");
        assert!(!triangle_covered(&t, &[6.25 + 0.5 * tol; 3], tol), "{t:?}");
    }
    // Random triangles, equal and unequal radii, near and far from the origin: wherever the
    // builder says covered (radii scaled by lambda), the checker's exact test must prove it; at
    // the largest scale where the checker finds a free point, the builder must say free.
    // Every third case has a right angle at its second vertex, turned by up to 1e-3 (1e-12
    // at the least): a radical axis of that vertex's disc and the first one is then (nearly)
    // parallel to the second edge, the ill-conditioned case of crossings of axes with edges.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
    let (mut near_threshold, mut covered_seen, mut refused_above) = (0, 0, 0);
    for case in 0..600 {
        let off = [0.0, 1e6, 1e9][case % 3];
        let mut p: [[f64; 2]; 3] = [0, 1, 2].map(|_| {
            [
                off + rng.random_range(0.0..3.0),
                off + rng.random_range(0.0..3.0),
            ]
        });
        if case % 3 == 1 {
            let e = [p[1][0] - p[0][0], p[1][1] - p[0][1]];
            let turn = rng.random_range(-1.0..1.0) * 10f64.powf(rng.random_range(-12.0..-3.0));
            let (sn, cs) = (std::f64::consts::FRAC_PI_2 + turn).sin_cos();
            let s = rng.random_range(0.3..1.5);
            p[2] = [
                p[1][0] + s * (cs * e[0] - sn * e[1]),
                p[1][1] + s * (sn * e[0] + cs * e[1]),
            ];
        }
        let base: [f64; 3] = if case % 2 == 0 {
            [1.0; 3]
        } else {
            [0, 1, 2].map(|_| rng.random_range(0.5..1.5))
        };
        let tol = 1e-9 * 3.0 + 1e-14 * off;
        let scaled = |l: f64| base.map(|r| r * l);
        let discs = |l: f64| -> Vec<Disc> {
            let r = scaled(l);
            (0..3).map(|k| Disc::new(p[k][0], p[k][1], r[k])).collect()
        };
        // The checker's threshold by bisection on lambda.
        let (mut lo, mut hi) = (0.0f64, 8.0f64);
        if !matches!(triangle_in_union(&p, &discs(hi)), Cover::Covered) {
            continue;
        }
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            match triangle_in_union(&p, &discs(mid)) {
                Cover::Covered => hi = mid,
                _ => lo = mid,
            }
        }
        if matches!(triangle_in_union(&p, &discs(lo)), Cover::Free(_)) {
            near_threshold += 1;
            // Covering is monotone in lambda: below the threshold every scale is free.
            for l in [lo, 0.995 * lo, 0.97 * lo, 0.9 * lo, 0.7 * lo] {
                assert!(
                    !triangle_covered(&p, &scaled(l), tol),
                    "case {case}: builder covers {p:?} at radii {:?} (lambda {l}), below the \
                     checker's threshold {lo}",
                    scaled(l)
                );
            }
        }
        // From just above the threshold (1 % of margin) on, the builder's test, exact up to
        // rounding, must cover: refusing is sound but loses tightness.
        for l in [1.01 * hi, 1.1 * hi, 1.5 * hi, 3.0 * hi] {
            refused_above += usize::from(!triangle_covered(&p, &scaled(l), tol));
        }
        for l in [0.5 * lo, 1.01 * hi, 1.5 * hi, 3.0 * hi] {
            if triangle_covered(&p, &scaled(l), tol) {
                covered_seen += 1;
                let c = triangle_in_union(&p, &discs(l));
                assert!(
                    matches!(c, Cover::Covered),
                    "case {case}: builder covers {p:?} at radii {:?} (lambda {l}, checker's \
                     threshold in [{lo}, {hi}]), checker: {c:?}",
                    scaled(l)
                );
            }
        }
    }
    assert!(near_threshold > 80, "{near_threshold}");
    assert!(covered_seen > 600, "{covered_seen}");
    assert_eq!(
        refused_above, 0,
        "covered 1 % above the checker's threshold, refused"
    );
}

/// Two pockets of equal discs joined by a gate whose two discs overlap by less than the
/// tolerance: exactly separate, one component for the build. One pocket lies in the full
/// collision set (a hole), the other is free; whichever witness the hole test meets first,
/// the free pocket must stay (the gate edge is tolerance-decided, so the doubtful-keep rule
/// keeps the component). Both roles, several placements and turns (the face order decides
/// which witness comes first).
#[test]
fn a_pocket_joined_to_a_hole_through_a_tolerance_gate_is_kept() {
    use cagebench::slice::cells::removed_hole_triangles;
    let (rad, tol) = (1.0, 1e-3);
    // The gate: |ab| = 2 rad - tol / 2, unblocked at `tol` and blocked at the loose
    // tolerance; exactly blocked (the discs overlap by tol / 2).
    let g = rad - 0.25 * tol;
    // Each pocket: a ring of radius 1.5 through a and b (its centre free by 0.5), closed by
    // four more discs 1.39 apart (blocked with a wide margin).
    let ring = 1.5f64;
    let y0 = (ring * ring - g * g).sqrt();
    let gate_half = (g / ring).asin();
    let ring_discs = |side: f64| -> Vec<[f64; 2]> {
        // From a's angle round the far side to b's, excluding both.
        let (start, span) = (
            side * (-std::f64::consts::FRAC_PI_2 - gate_half),
            TAU - 2.0 * gate_half,
        );
        (1..5)
            .map(|k| {
                let t = start - side * span * k as f64 / 5.0;
                [ring * t.cos(), side * y0 + ring * t.sin()]
            })
            .collect()
    };
    let mut checked = 0;
    for turn in [0.0, 0.3, 1.1, 2.0, 2.9, 4.4] {
        for shift in [[0.0, 0.0], [7.25, -3.5], [-1e3, 250.0]] {
            let (s, c) = f64::sin_cos(turn);
            let place = |p: [f64; 2]| {
                [
                    c * p[0] - s * p[1] + shift[0],
                    s * p[0] + c * p[1] + shift[1],
                ]
            };
            let mut centres = vec![[-g, 0.0], [g, 0.0]];
            centres.extend(ring_discs(1.0));
            centres.extend(ring_discs(-1.0));
            let discs: Vec<Disc> = centres
                .iter()
                .map(|&p| {
                    let q = place(p);
                    Disc::new(q[0], q[1], rad)
                })
                .collect();
            // The pocket of `side` (+1 above the gate, -1 below) in the frame of the scene.
            let pocket = |side: f64, x: f64, y: f64| {
                let (dx, dy) = (x - shift[0], y - shift[1]);
                let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
                side * v > 0.0 && u.hypot(v - side * y0) < ring
            };
            for hole in [1.0, -1.0] {
                let removed =
                    removed_hole_triangles(discs.clone(), tol, |x, y| pocket(hole, x, y)).unwrap();
                for t in &removed {
                    let m = [
                        (t[0][0] + t[1][0] + t[2][0]) / 3.0,
                        (t[0][1] + t[1][1] + t[2][1]) / 3.0,
                    ];
                    assert!(
                        !pocket(-hole, m[0], m[1]),
                        "turn {turn}, shift {shift:?}, hole side {hole}: a triangle of the free \
                         pocket was removed ({t:?})"
                    );
                }
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 36);
}

#[test]
fn removed_holes_lie_in_the_full_collision_set() {
    // Boundary pruning removes holes (components inside the full collision set) and
    // components with no free point; the checker proves every removed triangle against the
    // full collision discs it computes itself. Scenes with many holes: the paper's workspace
    // (R = 4 and 10).
    for spec in ["paper:R=4", "paper:R=10"] {
        let scene = load_scene(spec).unwrap();
        let sol = build_slice_solution(&scene, &BTreeMap::new(), 2).unwrap();
        let holes: usize = (0..sol.slice_count())
            .map(|k| sol.slice_free(k).holes)
            .sum();
        assert!(holes > 0, "{spec}: no holes to check");
        let problems: Vec<String> = (0..sol.slice_count())
            .flat_map(|k| check::check_holes(&sol, k))
            .collect();
        assert_no_problems(spec, &problems);
    }
}

#[test]
fn mccarthy_coverage_and_collision_radius_hold_at_sampled_points() {
    use cagebench::baselines::mccarthy::coverage::simplex_covered;
    use cagebench::baselines::mccarthy::depth::{Depth, Penetration};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    // Covered simplices (triangles and tetrahedra in 3-D): every sampled point of a simplex the
    // test calls covered lies in one of its vertex balls.
    let mut covered = 0;
    for case in 0..600 {
        let k = 3 + case % 2;
        let xs: Vec<[f64; 3]> = (0..k)
            .map(|_| [0, 1, 2].map(|_| rng.random_range(0.0..2.0)))
            .collect();
        let scale = rng.random_range(0.6..2.0);
        let rs: Vec<f64> = (0..k).map(|_| scale * rng.random_range(0.5..1.5)).collect();
        if !simplex_covered(&xs, &rs) {
            continue;
        }
        covered += 1;
        for _ in 0..400 {
            let mut w: Vec<f64> = (0..k)
                .map(|_| -rng.random::<f64>().max(1e-300).ln())
                .collect();
            let sum: f64 = w.iter().sum();
            w.iter_mut().for_each(|x| *x /= sum);
            let p = [0, 1, 2].map(|a| (0..k).map(|i| w[i] * xs[i][a]).sum::<f64>());
            let inside = (0..k)
                .any(|i| (0..3).map(|a| (p[a] - xs[i][a]).powi(2)).sum::<f64>() < rs[i] * rs[i]);
            assert!(
                inside,
                "case {case}: {p:?} of {xs:?} (radii {rs:?}) is in no ball"
            );
        }
    }
    assert!(covered > 100, "{covered}");
    // The certified collision radius: every pose moved by less than it (in the motion bound)
    // still collides.
    let scene = unequal_grid(3, &[]);
    let ball = BallModel::new(&scene);
    let rho = scene.object.rho();
    for depth in [Depth::Pair, Depth::Union] {
        let pen = Penetration::new(&scene.obstacles.discs, &scene.object.discs, depth, 1e-9);
        let mut checked = 0;
        for _ in 0..3000 {
            let p = Pose::new(
                rng.random_range(-6.0..6.0),
                rng.random_range(-6.0..6.0),
                rng.random_range(0.0..TAU),
            );
            let Some(pd) = pen.at(&p) else {
                assert!(
                    ball.signed_distance(&p) >= 0.0,
                    "{p:?} collides, pen says free"
                );
                continue;
            };
            assert!(ball.signed_distance(&p) < 0.0, "{p:?} free, pen says {pd}");
            for _ in 0..4 {
                // A motion of bound just under pd: translation and rotation sharing it.
                let a = rng.random_range(0.0..TAU);
                let share = rng.random::<f64>();
                let m = 0.999 * pd;
                let (dt, dth) = (share * m, (1.0 - share) * m / rho.max(1e-12));
                let q = Pose::new(p.x + dt * a.cos(), p.y + dt * a.sin(), p.theta + dth);
                assert!(
                    ball.signed_distance(&q) < 0.0,
                    "{depth:?}: {p:?} has radius {pd}, {q:?} is free"
                );
                checked += 1;
            }
        }
        assert!(checked > 1000, "{checked}");
    }
}

#[test]
fn pruned_discs_and_the_hole_test_follow_the_full_collision_set() {
    use cagebench::slice::boundary::BoundaryPruner;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    // Equal radii (boundary pruning applies), an object whose discs are off the axes and not
    // symmetric about G, obstacles of radius 1.5 in a cluster.
    let obstacles: Vec<Disc> = (0..60)
        .map(|_| {
            Disc::new(
                rng.random_range(-8.0..8.0),
                rng.random_range(-8.0..8.0),
                1.5,
            )
        })
        .collect();
    let object = vec![
        Disc::new(0.0, 0.0, 0.6),
        Disc::new(1.3, 0.2, 0.6),
        Disc::new(0.3, 1.1, 0.6),
    ];
    let scene = disc_scene("asymmetric", obstacles.clone(), object, &[]);
    let sol = build_slice_solution(&scene, &params(&[("slices", "12")]), 1).unwrap();
    let shrink = sol.partition().shrink;
    let g = 0.6 - shrink;
    let pruner = BoundaryPruner::new(&obstacles, g, g, 1_000_000, sol.tolerance());
    let obj = &scene.object.discs;
    for k in 0..sol.slice_count() {
        let phi = sol.partition().slices[k].phi;
        let full = check::full_collision_discs(&obstacles, obj, phi, shrink);
        // Every triangulated disc is one of the full collision discs.
        for d in sol.slice_discs(k) {
            assert!(
                full.iter()
                    .any(|f| (f.x - d.x).abs() <= 1e-12 * (1.0 + f.x.abs())
                        && (f.y - d.y).abs() <= 1e-12 * (1.0 + f.y.abs())
                        && d.r <= f.r + 1e-12),
                "slice {k}: kept disc {d:?} is no collision disc"
            );
        }
        // The hole test answers `true` only inside the full collision set.
        let mut inside = 0;
        for _ in 0..2000 {
            let (x, y) = (rng.random_range(-11.0..11.0), rng.random_range(-11.0..11.0));
            if pruner.in_sigma(obj, phi, shrink, x, y) {
                inside += 1;
                assert!(
                    full.iter().any(|f| (x - f.x).hypot(y - f.y) < f.r),
                    "slice {k}: ({x}, {y}) called inside the collision set"
                );
            }
        }
        assert!(inside > 200, "slice {k}: {inside}");
    }
}

/// FULL leaves collide everywhere and FREE leaves are free everywhere (ball model), at sampled
/// configurations of each leaf's closed box (corners included).
fn assert_cells_labels(scene: &Scene, min_cell: f64, seed: u64, tolerance: Option<&str>) {
    use cagebench::baselines::cells::{CellMethod, Label};
    let ball = BallModel::new(scene);
    let min_cell = min_cell.to_string();
    let mut given = params(&[("min_cell", &min_cell)]);
    if let Some(t) = tolerance {
        given.insert("tolerance".into(), t.into());
    }
    let sol = CellMethod::default()
        .prepare_cells(scene, &given)
        .unwrap()
        .build_cells(1)
        .unwrap();
    let f = &sol.sub.frame;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut full, mut free) = (0, 0);
    for (i, leaf) in sol.sub.leaves.iter().enumerate() {
        if leaf.label == Label::Mixed || i % 3 != 0 {
            continue;
        }
        let lo = [0, 1, 2].map(|a| f.coord(a, leaf.b.lo[a]));
        let hi = [0, 1, 2].map(|a| f.coord(a, leaf.b.hi[a]));
        for s in 0..6 {
            let q: [f64; 3] = if s < 2 {
                [0, 1, 2].map(|a| if s == 0 { lo[a] } else { hi[a] })
            } else {
                [0, 1, 2].map(|a| rng.random_range(lo[a]..=hi[a]))
            };
            let d = ball.signed_distance(&Pose::new(q[0], q[1], q[2]));
            match leaf.label {
                Label::Full => {
                    full += 1;
                    assert!(
                        d < 0.0,
                        "{}: FULL leaf {i} has a free configuration {q:?} ({d})",
                        scene.name
                    );
                }
                _ => {
                    free += 1;
                    assert!(
                        d > 0.0,
                        "{}: FREE leaf {i} has a colliding configuration {q:?} ({d})",
                        scene.name
                    );
                }
            }
        }
    }
    assert!(full > 1000 && free > 1000, "{}: {full} {free}", scene.name);
}

#[test]
fn cells_labels_hold_at_sampled_configurations() {
    assert_cells_labels(&unequal_grid(5, &[]), 0.1, 6, None);
    // A large certificate margin (a length): FULL and FREE must beat the motion bound by it,
    // so a label that spends the margin on the wrong side grants configurations free or
    // colliding by up to 0.05.
    assert_cells_labels(&unequal_grid(5, &[]), 0.1, 8, Some("0.05"));
    // The same grid 100 times larger: boxes with half-extents far above 1 are labelled, where
    // a motion bound that grows too slowly with the extent (a sum for a square) shows.
    let small = unequal_grid(5, &[]);
    let grow = |d: &Disc| Disc::new(100.0 * d.x, 100.0 * d.y, 100.0 * d.r);
    let large = disc_scene(
        "unequal-grid-x100",
        small.obstacles.discs.iter().map(grow).collect(),
        small.object.discs.iter().map(grow).collect(),
        &[],
    );
    assert_cells_labels(&large, 0.1, 7, None);
    // An object that is not symmetric about its x-axis (the bar above is), so a disc placed
    // at its mirror image `Rot(theta) (x, -y)` shows.
    let bent = disc_scene(
        "unequal-grid-bent",
        small.obstacles.discs.clone(),
        vec![
            Disc::new(-0.5, 0.0, 0.5),
            Disc::new(0.5, 0.0, 0.5),
            Disc::new(0.5, 0.8, 0.4),
        ],
        &[],
    );
    assert_cells_labels(&bent, 0.1, 9, None);
}

/// The cells baseline's bounded ball query returns every pair whose signed distance is within
/// its cutoff, also one a hair inside it: the query's search radius `cutoff + r_i + R_max`
/// carries a relative margin for the rounding of the centres' distances, and a pair it missed
/// would let a cell whose configurations come within the motion bound of an obstacle be
/// labelled FREE. Pairs at `1e-10` (relative to the search radius) inside the cutoff, at the
/// origin, far from it and rotated; the pair's obstacle has the largest radius (the search
/// radius is tight only for it), a second, smaller one lies beyond the cutoff.
#[test]
fn the_cells_ball_query_finds_pairs_a_hair_inside_its_cutoff() {
    use cagebench::baselines::cells::{Bounded, BoundedBallQuery};
    for (k, &(offset, cutoff, theta)) in [(0.0, 0.5, 0.0), (1e3, 2.0, 0.7), (1e6, 30.0, 2.9)]
        .iter()
        .enumerate()
    {
        let (r, big, small) = (0.4, 0.9, 0.3);
        let object = Disc::new(0.6, -0.2, r);
        let pose = Pose::new(offset, offset, theta);
        let c = pose.apply(&object.center());
        let reach = cutoff + r + big;
        let dist = reach * (1.0 - 1e-10);
        // The pair under test along a direction from the object disc's centre; the other
        // obstacle on the opposite side, farther than the cutoff.
        let dir = [0.6f64, 0.8f64];
        let far = reach + 1.0;
        let obstacles = vec![
            Disc::new(c.x + dist * dir[0], c.y + dist * dir[1], big),
            Disc::new(c.x - far * dir[0], c.y - far * dir[1], small),
        ];
        let ball = BallModel::from_discs(obstacles.clone(), vec![object]);
        let want = ball.signed_distance(&pose);
        assert!(
            want < cutoff && want > cutoff - 1e-8 * reach,
            "case {k}: the pair is not a hair inside the cutoff ({want} vs {cutoff})"
        );
        match BoundedBallQuery::new(&ball).query(&pose, cutoff) {
            Bounded::AtMost(s) => assert!(
                (s - want).abs() <= 1e-12 * (offset + reach),
                "case {k}: {s} vs {want}"
            ),
            Bounded::Above => panic!(
                "case {k}: a pair at signed distance {want} within the cutoff {cutoff} is missed"
            ),
        }
    }
}

/// Twice the signed area of `a b p` (positive when `p` is left of `a b`), from the library's
/// exact orientation.
fn left(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    use cagebench::geometry::{orient, P2};
    orient(
        &P2::new(a[0], a[1]),
        &P2::new(b[0], b[1]),
        &P2::new(p[0], p[1]),
    )
}

/// The hull test behind skipped joins and cheap overlaps: `strictly_inside_convex` (a fan
/// search from the first vertex) against the edge-by-edge test, on polygons of 3 to 30
/// vertices, one with collinear vertices, at random points and at the vertices themselves.
#[test]
fn hull_fan_test_agrees_with_brute_force() {
    use cagebench::slice::graph::strictly_inside_convex;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let squares = vec![
        [0.0, 0.0],
        [1.0, 0.0],
        [2.0, 0.0],
        [2.0, 2.0],
        [1.0, 2.0],
        [0.0, 2.0],
        [0.0, 1.0],
    ];
    for n in [3usize, 4, 5, 7, 30, 0] {
        let h: Vec<[f64; 2]> = if n == 0 {
            squares.clone()
        } else {
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    [3.0 * a.cos(), 2.0 * a.sin()]
                })
                .collect()
        };
        let mut inside = 0;
        for _ in 0..4000 {
            let p = if rng.random_range(0..4) == 0 {
                h[rng.random_range(0..h.len())]
            } else {
                [rng.random_range(-3.5..3.5), rng.random_range(-2.5..2.5)]
            };
            let brute = (0..h.len()).all(|i| left(h[i], h[(i + 1) % h.len()], p) > 0.0);
            assert_eq!(strictly_inside_convex(&h, p), brute, "{h:?} {p:?}");
            inside += brute as usize;
        }
        assert!(inside > 200, "{n}: only {inside} points inside");
    }
}

#[test]
fn skipped_joins_and_hull_shortcuts_hold_at_sampled_points() {
    use cagebench::slice::graph::{ccw, hull_core, inside_open_hull_fast, overlap_covered};
    use cagebench::slice::FreeTriangle;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    // A skipped join: every sampled point of the common part lies in one of the six discs.
    let mut skipped = 0;
    for case in 0..6000 {
        // Every other case far from the origin.
        let off = if case % 2 == 1 { 1e6 } else { 0.0 };
        let tri = |rng: &mut rand_chacha::ChaCha8Rng| {
            ccw(FreeTriangle {
                p: [0, 1, 2].map(|_| {
                    [
                        off + rng.random_range(0.0..4.0),
                        off + rng.random_range(0.0..4.0),
                    ]
                }),
                rad: [0, 1, 2].map(|_| rng.random_range(0.3..2.5)),
                comp: 0,
            })
        };
        let (t, mut u) = (tri(&mut rng), tri(&mut rng));
        if case % 3 == 0 {
            // Share an edge on the other side (touching triangles).
            u.p = [
                t.p[1],
                t.p[0],
                [
                    off + rng.random_range(0.0..4.0),
                    off + rng.random_range(0.0..4.0),
                ],
            ];
            u = ccw(u);
        }
        if !overlap_covered(&t, &u) {
            continue;
        }
        skipped += 1;
        let discs: Vec<([f64; 2], f64)> = (0..3)
            .map(|k| (t.p[k], t.rad[k]))
            .chain((0..3).map(|k| (u.p[k], u.rad[k])))
            .collect();
        let in_both = |p: [f64; 2]| {
            (0..3).all(|k| left(t.p[k], t.p[(k + 1) % 3], p) >= 0.0)
                && (0..3).all(|k| left(u.p[k], u.p[(k + 1) % 3], p) >= 0.0)
        };
        let mut pts: Vec<[f64; 2]> = (0..400)
            .map(|_| {
                let (a, b) = (rng.random::<f64>(), rng.random::<f64>());
                let (a, b) = if a + b > 1.0 {
                    (1.0 - a, 1.0 - b)
                } else {
                    (a, b)
                };
                [0, 1]
                    .map(|c| t.p[0][c] + a * (t.p[1][c] - t.p[0][c]) + b * (t.p[2][c] - t.p[0][c]))
            })
            .collect();
        // Points on t's edges too (where touching triangles meet).
        for k in 0..3 {
            for j in 0..=40 {
                let s = j as f64 / 40.0;
                pts.push([0, 1].map(|c| t.p[k][c] + s * (t.p[(k + 1) % 3][c] - t.p[k][c])));
            }
        }
        for p in pts.into_iter().filter(|&p| in_both(p)) {
            assert!(
                discs
                    .iter()
                    .any(|(c, r)| (p[0] - c[0]).hypot(p[1] - c[1]) < *r),
                "case {case}: {p:?} in the common part of {t:?} and {u:?} is free"
            );
        }
    }
    assert!(skipped > 300, "{skipped}");
    // The hull core: a rectangle strictly inside the hull; the fast open-hull test agrees
    // with the brute-force one.
    for n in [3usize, 5, 8, 40] {
        let h: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = TAU * k as f64 / n as f64 + 0.3;
                [7.0 * a.cos() + 100.0, 3.0 * a.sin() - 50.0]
            })
            .collect();
        let core = hull_core(&h).expect("a core");
        let inside = |p: [f64; 2]| (0..n).all(|i| left(h[i], h[(i + 1) % n], p) > 0.0);
        for c in [
            [core[0], core[1]],
            [core[2], core[1]],
            [core[2], core[3]],
            [core[0], core[3]],
        ] {
            assert!(inside(c), "{n}: core corner {c:?} outside the hull");
        }
        for _ in 0..3000 {
            let t: [[f64; 2]; 3] = [0, 1, 2].map(|_| {
                [
                    rng.random_range(92.0..108.0),
                    rng.random_range(-54.0..-46.0),
                ]
            });
            assert_eq!(
                inside_open_hull_fast(&t, &h, &Some(core)),
                t.iter().all(|&v| inside(v)),
                "{n}: {t:?}"
            );
        }
    }
}

/// A skipped join needs its whole common part covered: random overlapping triangle pairs whose
/// six collision discs reach just short of one point of the common part (an edge crossing, or
/// a vertex of one triangle inside the other, found by independent code), so that point is
/// free at the shared orientation and the join must be kept.
#[test]
fn a_free_point_of_the_common_part_keeps_the_join() {
    use cagebench::slice::graph::{ccw, overlap_covered};
    use cagebench::slice::FreeTriangle;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(43);
    let cross = |a: [f64; 2], b: [f64; 2], p: [f64; 2]| {
        (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
    };
    let inside =
        |t: &[[f64; 2]; 3], p: [f64; 2]| (0..3).all(|k| cross(t[k], t[(k + 1) % 3], p) > 0.0);
    let mut tested = [0usize; 2];
    for case in 0..20000 {
        let off = if case % 2 == 1 { 1e6 } else { 0.0 };
        let tri = |rng: &mut rand_chacha::ChaCha8Rng| {
            ccw(FreeTriangle {
                p: [0, 1, 2].map(|_| {
                    [
                        off + rng.random_range(0.0..4.0),
                        off + rng.random_range(0.0..4.0),
                    ]
                }),
                rad: [0.0; 3],
                comp: 0,
            })
        };
        let (mut t, mut u) = (tri(&mut rng), tri(&mut rng));
        let mut points = Vec::new();
        for i in 0..3 {
            let (a, b) = (t.p[i], t.p[(i + 1) % 3]);
            for j in 0..3 {
                let (c, d) = (u.p[j], u.p[(j + 1) % 3]);
                let (s1, s2) = (cross(a, b, c), cross(a, b, d));
                let (s3, s4) = (cross(c, d, a), cross(c, d, b));
                if s1 * s2 < 0.0 && s3 * s4 < 0.0 {
                    let s = s3 / (s3 - s4);
                    points.push((0, [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])]));
                }
            }
            if inside(&u.p, t.p[i]) {
                points.push((1, t.p[i]));
            }
            if inside(&t.p, u.p[i]) {
                points.push((1, u.p[i]));
            }
        }
        if points.is_empty() {
            continue;
        }
        let (kind, q) = points[rng.random_range(0..points.len())];
        let reach = |p: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]) * (1.0 - 1e-3);
        t.rad = t.p.map(reach);
        u.rad = u.p.map(reach);
        tested[kind] += 1;
        assert!(
            !overlap_covered(&t, &u),
            "case {case}: the join of {t:?} and {u:?} is skipped, but {q:?} is free"
        );
    }
    assert!(tested[0] > 5000 && tested[1] > 2000, "{tested:?}");
}

/// A skipped join is checked against sampled points of the two triangles' exact common part:
/// random overlapping triangles with random radii (from far too small to covering), and every
/// pair `overlap_covered` calls covered must have each sample inside one of the six discs
/// (a wrong clipped polygon or cover test shows as a free sample).
#[test]
fn skipped_joins_cover_every_sampled_point_of_the_common_part() {
    use cagebench::slice::graph::{ccw, overlap_covered};
    use cagebench::slice::FreeTriangle;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(47);
    // In the closed counter-clockwise triangle (exact orientation).
    let inside =
        |t: &[[f64; 2]; 3], p: [f64; 2]| (0..3).all(|k| left(t[k], t[(k + 1) % 3], p) >= 0.0);
    let (mut skipped, mut samples) = (0usize, 0usize);
    for case in 0..6000 {
        let off = if case % 2 == 1 { 1e6 } else { 0.0 };
        let tri = |rng: &mut rand_chacha::ChaCha8Rng| {
            let r = rng.random_range(0.3..2.5);
            ccw(FreeTriangle {
                p: [0, 1, 2].map(|_| {
                    [
                        off + rng.random_range(0.0..3.0),
                        off + rng.random_range(0.0..3.0),
                    ]
                }),
                rad: [0, 1, 2].map(|_| r * rng.random_range(0.8..1.25)),
                comp: 0,
            })
        };
        let (t, u) = (tri(&mut rng), tri(&mut rng));
        if !overlap_covered(&t, &u) {
            continue;
        }
        skipped += 1;
        let discs: Vec<([f64; 2], f64)> = (0..3)
            .flat_map(|k| [(t.p[k], t.rad[k]), (u.p[k], u.rad[k])])
            .collect();
        for _ in 0..400 {
            let q = [
                off + rng.random_range(0.0..3.0),
                off + rng.random_range(0.0..3.0),
            ];
            if !(inside(&t.p, q) && inside(&u.p, q)) {
                continue;
            }
            samples += 1;
            let held = discs
                .iter()
                .any(|(c, r)| (q[0] - c[0]).hypot(q[1] - c[1]) <= *r);
            assert!(
                held,
                "case {case}: the join of {t:?} and {u:?} is skipped, but {q:?} is free"
            );
        }
    }
    assert!(
        skipped > 500 && samples > 20000,
        "{skipped} skipped, {samples} samples"
    );
}

/// The join with infinity (METHOD.md 2.5): a free triangle of one slice that reaches the other
/// slice's outer region (outside its hull, where that slice is free but for discs poking out)
/// joins infinity unless its part outside the open hull lies in its own discs. Random
/// triangles of slice k, each its own component, against a random convex hull of slice l:
/// every triangle left unjoined must have every sampled point outside l's open hull inside one
/// of its three collision discs, and some triangles must be joined.
#[test]
fn triangles_reaching_the_other_slices_outer_region_join_infinity() {
    use cagebench::slice::graph::{ccw, hull_core, slice_pair_joins, strictly_inside_convex};
    use cagebench::slice::{FreeTriangle, SliceFree};
    use std::sync::OnceLock;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
    let (mut joined, mut kept) = (0, 0);
    for case in 0..200 {
        let off = if case % 2 == 1 { 1e6 } else { 0.0 };
        let n = 3 + case % 7;
        let hull: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = TAU * (k as f64 + rng.random_range(0.0..0.5)) / n as f64;
                [off + 5.0 * a.cos(), off + 4.0 * a.sin()]
            })
            .collect();
        let mut triangles = Vec::new();
        for c in 0..30u32 {
            let centre = [
                off + rng.random_range(-6.0..6.0),
                off + rng.random_range(-6.0..6.0),
            ];
            let mut t = ccw(FreeTriangle {
                p: [0, 1, 2].map(|_| {
                    [
                        centre[0] + rng.random_range(-1.5..1.5),
                        centre[1] + rng.random_range(-1.5..1.5),
                    ]
                }),
                rad: [0, 1, 2].map(|_| rng.random_range(0.1..1.5)),
                comp: c + 1,
            });
            if c % 5 == 0 {
                // A hull edge as an edge of the triangle, or a hull vertex as one vertex
                // (exactly on the boundary: the triangle touches the outer region there).
                let i = rng.random_range(0..n);
                t.p[0] = hull[i];
                if c % 10 == 0 {
                    t.p[1] = hull[(i + 1) % n];
                }
                t = ccw(t);
            }
            triangles.push(t);
        }
        let k = SliceFree {
            n_comps: triangles.len() as u32 + 1,
            triangles,
            ..Default::default()
        };
        let l = SliceFree {
            hull_core: hull_core(&hull),
            hull: hull.clone(),
            n_comps: 1,
            ..Default::default()
        };
        let joins = slice_pair_joins(&k, &l, &OnceLock::new());
        let inf = k.n_comps + l.n_comps;
        for t in &k.triangles {
            if joins.contains(&(t.comp, inf)) {
                joined += 1;
                continue;
            }
            kept += 1;
            let mut pts: Vec<[f64; 2]> = Vec::new();
            for _ in 0..300 {
                let (a, b) = (rng.random::<f64>(), rng.random::<f64>());
                let (a, b) = if a + b > 1.0 {
                    (1.0 - a, 1.0 - b)
                } else {
                    (a, b)
                };
                pts.push([0, 1].map(|c| {
                    t.p[0][c] + a * (t.p[1][c] - t.p[0][c]) + b * (t.p[2][c] - t.p[0][c])
                }));
            }
            for e in 0..3 {
                for j in 0..=30 {
                    let s = j as f64 / 30.0;
                    pts.push([0, 1].map(|c| t.p[e][c] + s * (t.p[(e + 1) % 3][c] - t.p[e][c])));
                }
            }
            for p in pts {
                if strictly_inside_convex(&hull, p) {
                    continue;
                }
                assert!(
                    (0..3).any(|i| (p[0] - t.p[i][0]).hypot(p[1] - t.p[i][1]) < t.rad[i]),
                    "case {case}: {p:?} of {t:?} is outside the hull {hull:?}, free, and not joined to infinity"
                );
            }
        }
    }
    assert!(joined > 1000 && kept > 1000, "{joined} {kept}");
}

/// A square room of four polygon walls (thickness 1) with a door in the right wall, and a
/// rectangular object 3 x 1; disc covers of radius 0.4 for the ball model.
fn polygon_room() -> Scene {
    let (w, t, half) = (5.0, 1.0, 0.5);
    let walls = [
        [[-w - t, -w - t], [w + t, -w - t], [w + t, -w], [-w - t, -w]],
        [[-w - t, w], [w + t, w], [w + t, w + t], [-w - t, w + t]],
        [[-w - t, -w], [-w, -w], [-w, w], [-w - t, w]],
        [[w, -w], [w + t, -w], [w + t, -half], [w, -half]],
    ];
    let poly = |p: &[[f64; 2]]| {
        let items: Vec<String> = p.iter().map(|v| format!("[{}, {}]", v[0], v[1])).collect();
        format!("[{}]", items.join(", "))
    };
    let mut text = format!(
        "name = \"polygon-room\"\nbounds = [{0}, {0}, {1}, {1}]\n[cover]\nobstacle_radius = 0.4\n\
         object_radius = 0.4\n",
        -w - t,
        w + t
    );
    for p in &walls {
        text += &format!("[[obstacle]]\npolygon = {}\n", poly(p));
    }
    text += &format!(
        "[[obstacle]]\npolygon = {}\n",
        poly(&[[w, half], [w + t, half], [w + t, w], [w, w]])
    );
    text += &format!(
        "[object]\npolygon = {}\n",
        poly(&[[-1.5, -0.5], [1.5, -0.5], [1.5, 0.5], [-1.5, 0.5]])
    );
    cagebench::scene::parse_scene_toml(&text, "polygon-room.toml").expect("room parses")
}

#[test]
fn cells_polygon_free_labels_hold_at_sampled_configurations() {
    use cagebench::baselines::cells::{CellMethod, Label};
    use cagebench::collision::PolygonModel;
    // With `geometry=polygons` FREE is decided on the real polygons with the motion bound
    // `D = |h_xy| + 2 sin(h_theta / 2) diam`: every FREE leaf is free for the polygons at
    // sampled configurations of its closed box (its 8 corners and 2 inner points).
    let scene = polygon_room();
    let poly = PolygonModel::new(&scene);
    let sol = CellMethod::default()
        .prepare_cells(
            &scene,
            &params(&[("min_cell", "0.25"), ("geometry", "polygons")]),
        )
        .unwrap()
        .build_cells(1)
        .unwrap();
    let f = &sol.sub.frame;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
    let mut free = 0;
    for (i, leaf) in sol.sub.leaves.iter().enumerate() {
        if leaf.label != Label::Free {
            continue;
        }
        let lo = [0, 1, 2].map(|a| f.coord(a, leaf.b.lo[a]));
        let hi = [0, 1, 2].map(|a| f.coord(a, leaf.b.hi[a]));
        for s in 0..10 {
            let q: [f64; 3] = if s < 8 {
                [0, 1, 2].map(|a| if s >> a & 1 == 1 { hi[a] } else { lo[a] })
            } else {
                [0, 1, 2].map(|a| rng.random_range(lo[a]..=hi[a]))
            };
            let d = poly.signed_distance(&Pose::new(q[0], q[1], q[2]));
            assert!(
                d > 0.0,
                "FREE leaf {i} has a configuration {q:?} at polygon distance {d}"
            );
            free += 1;
        }
    }
    assert!(free > 2000, "{free}");
}

/// A random triangle or tetrahedron in (x, y, rho theta) for McCarthy cover tests: case
/// `case` picks the scale (1e-3, 1, 1e3, cycling) and the vertex count (3 or 4); `far` moves it
/// `offset` scales from the origin. Returns the vertices and the largest squared edge.
fn random_simplex(
    rng: &mut rand_chacha::ChaCha8Rng,
    case: usize,
    far: bool,
    offset: f64,
) -> (Vec<[f64; 3]>, f64) {
    let scale = [1e-3, 1.0, 1e3][case % 3];
    let offset = if far { offset * scale } else { 0.0 };
    let k = 3 + (case / 3) % 2;
    let xs: Vec<[f64; 3]> = (0..k)
        .map(|_| [0, 1, 2].map(|_| offset + scale * rng.random_range(0.0..1.0)))
        .collect();
    let mut d2: f64 = 0.0;
    for i in 0..k {
        for j in 0..i {
            d2 = d2.max((0..3).map(|a| (xs[i][a] - xs[j][a]).powi(2)).sum::<f64>());
        }
    }
    (xs, d2)
}

/// A McCarthy sample of radius `<= 0` is free, so no simplex with it as a vertex is covered,
/// whatever the other balls hold: a radius of 0 or below (or not finite) refuses the cover even
/// when its square would make a large ball (`-10` squares to the radius `10` ball's 100).
#[test]
fn mccarthy_cover_test_refuses_a_free_vertex() {
    use cagebench::baselines::mccarthy::coverage::simplex_covered;
    let xs = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    // The control: one ball of radius 10 holds the whole tetrahedron.
    assert!(simplex_covered(&xs, &[10.0, 0.1, 0.1, 0.1]));
    for bad in [
        0.0,
        -0.0,
        -10.0,
        -1e-300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        for v in 0..4 {
            let mut rs = [10.0; 4];
            rs[v] = bad;
            assert!(!simplex_covered(&xs, &rs), "radius {bad} at vertex {v}");
            if v < 3 {
                let face = simplex_covered(&xs[..3], &rs[..3]);
                assert!(!face, "radius {bad} at face vertex {v}");
            }
        }
    }
}

/// The McCarthy one-ball shortcut needs every vertex inside the ball with its margin: a
/// simplex whose farthest vertex lies just outside the big ball of another vertex (by half
/// the margin), the other balls tiny, has free points near that vertex, and must not be
/// called covered. The free witness (on an edge, between the tiny ball and the big sphere)
/// is checked by independent code; scales 1e-3, 1, 1e3, also far from the origin.
#[test]
fn mccarthy_one_ball_shortcut_refuses_a_vertex_just_outside() {
    use cagebench::baselines::mccarthy::coverage::simplex_covered;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(47);
    let dist2 = |q: &[f64; 3], x: &[f64; 3]| (0..3).map(|a| (q[a] - x[a]).powi(2)).sum::<f64>();
    let mut tested = 0;
    for case in 0..3000 {
        let (xs, d2) = random_simplex(&mut rng, case, case % 5 == 0, 1e3);
        let k = xs.len();
        // Ball 0 reaches just short of its farthest vertex l; the rest must be well inside.
        let far: Vec<f64> = (1..k).map(|m| dist2(&xs[m], &xs[0])).collect();
        let l = 1
            + (0..k - 1)
                .max_by(|&a, &b| far[a].total_cmp(&far[b]))
                .unwrap();
        let r0sq = dist2(&xs[l], &xs[0]) - 0.5e-5 * d2;
        if (1..k).any(|m| m != l && dist2(&xs[m], &xs[0]) > r0sq - 1e-4 * d2) {
            continue;
        }
        let tiny = 1e-7 * d2.sqrt();
        let mut rs = vec![tiny; k];
        rs[0] = r0sq.sqrt();
        // A free point: on the edge from x_l to another vertex, 3 tiny radii from x_l.
        let m = (1..k).find(|&m| m != l).unwrap();
        let len = dist2(&xs[m], &xs[l]).sqrt();
        let q = [0, 1, 2].map(|a| xs[l][a] + 3.0 * tiny / len * (xs[m][a] - xs[l][a]));
        if (0..k).any(|i| dist2(&q, &xs[i]) < rs[i] * rs[i]) {
            continue;
        }
        tested += 1;
        assert!(
            !simplex_covered(&xs, &rs),
            "case {case}: {xs:?} (radii {rs:?}) called covered, {q:?} is in no ball"
        );
    }
    assert!(tested > 1000, "{tested}");
}

#[test]
fn mccarthy_coverage_refuses_an_uncovered_power_centre_at_every_scale() {
    use cagebench::baselines::mccarthy::coverage::simplex_covered;
    // Balls about the vertices of a triangle or tetrahedron with one common power `delta` at
    // a point p inside it (`r_i^2 = |p - x_i|^2 - delta`): p is the power centre, the maximum
    // of `min_i pow_i` over the simplex. With delta > 0 p lies in no ball, so the simplex is
    // not covered; with delta < 0 every covered claim is checked at sampled points. The same
    // shapes at scales 1e-3, 1 and 1e3 and far from the origin.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
    let (mut uncovered, mut claims) = (0, 0);
    for case in 0..3000 {
        let (xs, d2) = random_simplex(&mut rng, case, case % 7 == 0, 1e4);
        let k = xs.len();
        let mut w: Vec<f64> = (0..k).map(|_| rng.random_range(0.15..1.0)).collect();
        let sum: f64 = w.iter().sum();
        w.iter_mut().for_each(|x| *x /= sum);
        let p = [0, 1, 2].map(|a| (0..k).map(|i| w[i] * xs[i][a]).sum::<f64>());
        let dist2 = |q: &[f64; 3], x: &[f64; 3]| (0..3).map(|a| (q[a] - x[a]).powi(2)).sum::<f64>();
        // Uncovered by a wide margin or by a hair (a common power of 1e-9 D^2, far above the
        // rounding of this test's own arithmetic and far below the old test's margin 1e-5 D^2).
        let delta = match case % 4 {
            0 => 1e-3,
            2 => 1e-9,
            _ => -2e-2,
        } * d2;
        let r2: Vec<f64> = xs.iter().map(|x| dist2(&p, x) - delta).collect();
        if r2.iter().any(|&r| r <= 0.0) {
            continue;
        }
        let rs: Vec<f64> = r2.iter().map(|r| r.sqrt()).collect();
        let in_ball = |q: &[f64; 3]| (0..k).any(|i| dist2(q, &xs[i]) < rs[i] * rs[i]);
        if delta > 0.0 {
            uncovered += 1;
            assert!(!in_ball(&p), "case {case}: the power centre is in a ball");
            assert!(
                !simplex_covered(&xs, &rs),
                "case {case}: {xs:?} (radii {rs:?}) called covered, {p:?} is in no ball"
            );
        } else if simplex_covered(&xs, &rs) {
            claims += 1;
            for _ in 0..100 {
                let mut v: Vec<f64> = (0..k)
                    .map(|_| -rng.random::<f64>().max(1e-300).ln())
                    .collect();
                let s: f64 = v.iter().sum();
                v.iter_mut().for_each(|x| *x /= s);
                let q = [0, 1, 2].map(|a| (0..k).map(|i| v[i] * xs[i][a]).sum::<f64>());
                assert!(
                    in_ball(&q),
                    "case {case}: {q:?} of {xs:?} ({rs:?}) in no ball"
                );
            }
        }
    }
    assert!(uncovered > 1000 && claims > 100, "{uncovered} {claims}");
}

/// The McCarthy cover test decides the exact criterion, with no margin: a simplex with one
/// point outside every ball by a hair (each radius `1 - 1e-9` times the point's distance) is
/// never called covered. The
/// points come from seeded searches for hard cases of the test's older version, which had a
/// margin `eta = 1e-5 D^2`: a common power at a point within `1e-5` of a vertex whose own ball is
/// tiny, the vertex covered deeper by another ball (a candidate near a face), and two at a
/// vertex whose own ball is tiny. Here every ball is shrunk just enough to leave the point out
/// (a vertex point is first moved towards the centroid to twice its own ball's radius, as a
/// vertex always lies in its own ball), the vertices rotated, at scales 1, 1e3 and 1e-3.
#[test]
fn mccarthy_cover_test_refuses_a_point_outside_by_a_hair() {
    use cagebench::baselines::mccarthy::coverage::simplex_covered;
    // (vertices, radii, a point of the simplex within the margin)
    type Case<'a> = (&'a [[f64; 3]], &'a [f64], [f64; 3]);
    let cases: [Case; 5] = [
        (
            &[
                [0.39685613833751826, 0.754888228151138, 0.22695798336222842],
                [0.9559519484602803, 0.1709607091239434, 0.023363982997736413],
                [0.8044979340542541, 0.46007466046371626, 0.8237848945806587],
                [0.7761393502709805, 0.4689569462829086, 0.24943635819929533],
            ],
            &[
                0.4755205226777774,
                0.415030745451142,
                0.5751154680054564,
                0.0019732443926170173,
            ],
            [0.7761375605807632, 0.468958199042387, 0.24944119971435294],
        ),
        (
            &[
                [0.9617768355435137, 0.5181013803767617, 0.02761195569280257],
                [0.5822884802494214, 0.338695487921359, 0.3430485833349244],
                [0.33668484224960477, 0.24517770059171692, 0.6024907151146635],
            ],
            &[0.5250683374073325, 0.002029973258856087, 0.3693032635264178],
            [0.5822922751264076, 0.3386972819771791, 0.34304542897410634],
        ),
        (
            &[
                [1.0336210488515667, 0.07673146457295134, 0.6523455251583209],
                [0.695430130300464, 0.9080478756569988, 0.31852883810096866],
                [
                    0.005258480777737084,
                    0.23692643325113136,
                    0.4732845680303088,
                ],
                [0.6483778798066676, 0.3745703126226658, 0.6034006093249502],
            ],
            &[
                0.48941499459213017,
                0.6066010652240821,
                0.6704305504874121,
                0.002274157943527125,
            ],
            [0.6483727677394641, 0.37457320378751574, 0.603397333523702],
        ),
        (
            &[
                [0.0, 0.0, 0.0],
                [0.0773369949546851, 0.09937338758304926, 0.0],
                [-0.1289136699919824, 0.6518343992426587, 0.0],
            ],
            &[
                0.0011467220625171722,
                0.12593221533745227,
                0.523752013399983,
            ],
            [0.0, 0.0, 0.0],
        ),
        (
            &[
                [0.0, 0.0, 0.0],
                [0.012643448572314416, -0.009616766984654905, 0.0],
                [1.3451789041171893, -0.16190607270519305, 0.0],
            ],
            &[0.001406203512834059, 0.01607966493866842, 1.329593991402628],
            [0.0, 0.0, 0.0],
        ),
    ];
    let dist2 = |q: &[f64; 3], x: &[f64; 3]| (0..3).map(|a| (q[a] - x[a]).powi(2)).sum::<f64>();
    // Also 1000 times larger and smaller.
    let scaled = cases.iter().flat_map(|(xs, rs, p)| {
        [1.0, 1e3, 1e-3].map(|s: f64| {
            let xs: Vec<[f64; 3]> = xs.iter().map(|x| x.map(|c| s * c)).collect();
            let rs: Vec<f64> = rs.iter().map(|r| s * r).collect();
            (xs, rs, p.map(|c| s * c))
        })
    });
    for (i, (xs, rs, p)) in scaled.enumerate() {
        let (xs, rs) = (&xs[..], &rs[..]);
        let k = xs.len();
        let mut q = p;
        if let Some(v) = (0..k).find(|&v| xs[v] == p) {
            let c = [0, 1, 2].map(|a| xs.iter().map(|x| x[a]).sum::<f64>() / k as f64);
            let t = 2.0 * rs[v] / dist2(&c, &p).sqrt();
            q = [0, 1, 2].map(|a| p[a] + t * (c[a] - p[a]));
        }
        // Each radius at most `(1 - 1e-9)` times the distance to q: q's power is at least
        // `1e-9` of its squared distance, far above this test's rounding.
        let shrunk: Vec<f64> = xs
            .iter()
            .zip(rs)
            .map(|(x, &r)| r.min(dist2(&q, x).sqrt() * (1.0 - 1e-9)))
            .collect();
        for (x, r) in xs.iter().zip(&shrunk) {
            let d = dist2(&q, x);
            assert!(
                *r > 0.0 && d - r * r > 1e-9 * d,
                "case {i}: {q:?} is not left out"
            );
        }
        for m in 0..k {
            let mut ys = xs.to_vec();
            let mut ss = shrunk.clone();
            ys.rotate_left(m);
            ss.rotate_left(m);
            assert!(
                !simplex_covered(&ys, &ss),
                "case {i} (vertices rotated by {m}): called covered, yet {q:?} is in no ball"
            );
        }
    }
}

#[test]
fn small_free_pockets_survive_hole_removal() {
    use cagebench::method::Solution;
    // Twenty caging pockets, each an acute triangle of equal obstacle discs (collision radius
    // 0.97, circumradius 1, so a free disc of radius about 0.03 about the circumcentre), turned
    // by seeded angles: boundary pruning keeps every disc and hole removal must keep every
    // pocket (its witness is free). The checker proves every removed triangle against the full
    // collision discs, and a pose at a pocket's centre is free, never `collision`. Also 100
    // times larger, where sums and products of the radii differ (in_sigma's disc radius).
    for scale in [1.0, 100.0] {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(29);
        let mut obstacles = Vec::new();
        let mut centres = Vec::new();
        for i in 0..5 {
            for j in 0..4 {
                let (cx, cy) = (10.0 * i as f64, 10.0 * j as f64);
                let turn = rng.random_range(0.0..TAU);
                // Arcs of 130, 130 and 100 degrees (angles 65, 65, 50), each moved a little.
                let mut a = turn;
                for arc in [130.0f64, 130.0, 100.0] {
                    obstacles.push(Disc::new(
                        scale * (cx + a.cos()),
                        scale * (cy + a.sin()),
                        scale * 0.5,
                    ));
                    a += (arc + rng.random_range(-3.0..3.0)).to_radians();
                }
                centres.push(Pose::new(scale * cx, scale * cy, 0.0));
            }
        }
        let scene = disc_scene(
            "pockets",
            obstacles,
            vec![Disc::new(0.0, 0.0, scale * 0.47)],
            &centres,
        );
        let sol = build_slice_solution(&scene, &params(&[("slices", "2")]), 1).unwrap();
        let problems: Vec<String> = (0..sol.slice_count())
            .flat_map(|k| check::check_holes(&sol, k))
            .collect();
        assert_no_problems("pockets", &problems);
        for (n, c) in centres.iter().enumerate() {
            for theta in [0.5, 4.0] {
                let pose = Pose::new(c.x, c.y, theta);
                assert!(
                    !matches!(sol.locate(&pose), Location::Collision),
                    "scale {scale}, pocket {n}: the free pose {pose:?} answers collision"
                );
            }
        }
    }
}

/// Point location finds the triangle that holds the point: the centroid of every free triangle
/// of every slice is located in that triangle's component, or answers collision only when it
/// lies in one of the slice's collision discs; and clearly free points of the boxes of bounded
/// components' triangles, some in triangles of other components, are located in the component
/// of the triangle holding them (a triangle whose box holds a point must not capture it).
#[test]
fn points_of_free_triangles_are_located_in_their_own_component() {
    let orient = left;
    let paper = load_scene("paper:R=4").unwrap();
    let mut total_near_other = 0;
    for (what, scene, given) in [
        ("paper", paper, params(&[("eps_frac", "0.30")])),
        (
            "unequal grid",
            unequal_grid(3, &[]),
            params(&[("slices", "5")]),
        ),
        ("pockets", pocket_field(1.0).0, params(&[("slices", "3")])),
        ("ring", load_scene("ring:gaps=0").unwrap(), params(&[])),
    ] {
        let sol = build_slice_solution(&scene, &given, 1).unwrap();
        let (mut own, mut other_comps) = (0usize, 0usize);
        for k in 0..sol.slice_count() {
            let free = sol.slice_free(k);
            let discs = sol.slice_discs(k);
            if free.n_comps > 1 {
                other_comps += 1;
            }
            for t in &free.triangles {
                let c = [0, 1].map(|i| (t.p[0][i] + t.p[1][i] + t.p[2][i]) / 3.0);
                match sol.locate_in_slice(k, c[0], c[1]) {
                    Some(comp) => {
                        assert_eq!(
                            comp, t.comp,
                            "{what}, slice {k}: the centroid {c:?} of a triangle of component {} \
                             is located in component {comp}",
                            t.comp
                        );
                        own += 1;
                    }
                    None => assert!(
                        discs.iter().any(|d| (c[0] - d.x).hypot(c[1] - d.y) < d.r),
                        "{what}, slice {k}: the free centroid {c:?} answers collision"
                    ),
                }
            }
        }
        assert!(own > 10 && other_comps > 0, "{what}: {own} {other_comps}");
        // Points of the boxes of the triangles of bounded components, most of them in
        // triangles of other components: each clearly free point in a free triangle (by brute
        // force, exact orientation) is located in that triangle's component.
        let mut near_other = 0usize;
        for k in 0..sol.slice_count() {
            let free = sol.slice_free(k);
            let discs = sol.slice_discs(k);
            for u in free.triangles.iter().filter(|u| u.comp != 0) {
                let lo = [0, 1].map(|i| u.p.iter().map(|v| v[i]).fold(f64::INFINITY, f64::min));
                let hi = [0, 1].map(|i| u.p.iter().map(|v| v[i]).fold(f64::NEG_INFINITY, f64::max));
                for a in 0..9 {
                    for b in 0..9 {
                        let p = [
                            lo[0] + (a as f64 + 0.5) / 9.0 * (hi[0] - lo[0]),
                            lo[1] + (b as f64 + 0.5) / 9.0 * (hi[1] - lo[1]),
                        ];
                        let holder = free
                            .triangles
                            .iter()
                            .find(|t| (0..3).all(|i| orient(t.p[i], t.p[(i + 1) % 3], p) > 0.0));
                        let clear = discs
                            .iter()
                            .all(|d| (p[0] - d.x).hypot(p[1] - d.y) > d.r * (1.0 + 1e-6));
                        if let (Some(t), true) = (holder, clear) {
                            near_other += usize::from(t.comp != u.comp);
                            assert_eq!(
                                sol.locate_in_slice(k, p[0], p[1]),
                                Some(t.comp),
                                "{what}, slice {k}: {p:?} lies in a triangle of component {}",
                                t.comp
                            );
                        }
                    }
                }
            }
        }
        total_near_other += near_other;
    }
    assert!(
        total_near_other > 20,
        "{total_near_other} points near another component"
    );
}

/// Twelve pockets of three equal obstacle discs (radius 0.5) at `dist` from each pocket's
/// centre (arcs of 130, 130 and 100 degrees, turned), and an object disc of radius 0.47 at its
/// reference point (no shrink): collision radius 0.97. The pocket centres come back too.
fn pocket_field(dist: f64) -> (Scene, Vec<[f64; 2]>) {
    pocket_field_at(1.0, dist)
}

/// [`pocket_field`] with every length but `dist` times `scale` (collision radius
/// `0.97 scale`, `dist` absolute).
fn pocket_field_at(scale: f64, dist: f64) -> (Scene, Vec<[f64; 2]>) {
    let mut obstacles = Vec::new();
    let mut centres = Vec::new();
    for i in 0..4 {
        for j in 0..3 {
            let (cx, cy) = (10.0 * scale * i as f64, 10.0 * scale * j as f64);
            let turn = 0.7 * (3 * i + j) as f64;
            for (k, arc) in [0.0f64, 130.0, 260.0].into_iter().enumerate() {
                let a = turn + arc.to_radians() + 0.01 * k as f64;
                let r = 0.5 * scale;
                obstacles.push(Disc::new(cx + dist * a.cos(), cy + dist * a.sin(), r));
            }
            centres.push([cx, cy]);
        }
    }
    let object = vec![Disc::new(0.0, 0.0, 0.47 * scale)];
    let probes: Vec<Pose> = centres.iter().map(|c| Pose::new(c[0], c[1], 0.0)).collect();
    (
        disc_scene("tol-pockets", obstacles, object, &probes),
        centres,
    )
}

/// Pockets at the edge of what hole removal may keep: each pocket is its own component, and a
/// point at its centre must be located in a free triangle of every slice (not `None`, which
/// would mean the pocket was removed as lying in the collision set).
fn assert_pockets_kept(what: &str, scene: &Scene, centres: &[[f64; 2]]) -> SliceSolution {
    assert_pockets_kept_in(what, scene, centres, "2")
}

/// [`assert_pockets_kept`] with a given slice count.
fn assert_pockets_kept_in(
    what: &str,
    scene: &Scene,
    centres: &[[f64; 2]],
    slices: &str,
) -> SliceSolution {
    let sol = build_slice_solution(scene, &params(&[("slices", slices)]), 1).unwrap();
    let problems: Vec<String> = (0..sol.slice_count())
        .flat_map(|k| check::check_holes(&sol, k))
        .collect();
    assert_no_problems(what, &problems);
    for (n, c) in centres.iter().enumerate() {
        for k in 0..sol.slice_count() {
            assert!(
                sol.locate_in_slice(k, c[0], c[1]).is_some(),
                "{what}: pocket {n} at {c:?} was removed from slice {k}"
            );
        }
    }
    sol
}

#[test]
fn pockets_free_by_less_than_the_tolerance_or_right_angled_are_kept() {
    // Circumradius 0.97 + tol / 2: free, but by less than the tolerance, so no witness is
    // found; the pocket has a triangle that may hold a free point and must stay. Also a
    // quarter as large, where twice a triangle's area (the `o` of the circumradius formula)
    // is below 1, so a slip that mixes `o` and `o^2` shows.
    for scale in [1.0, 0.25] {
        let (first, _) = pocket_field_at(scale, scale);
        let tol = build_slice_solution(&first, &params(&[("slices", "2")]), 1)
            .unwrap()
            .tolerance();
        let (scene, centres) = pocket_field_at(scale, 0.97 * scale + 0.5 * tol);
        let sol = assert_pockets_kept("tolerance pockets", &scene, &centres);
        let ratio = 0.5 * tol / sol.tolerance();
        assert!(ratio > 0.4 && ratio < 0.6, "scale {scale}: {ratio}");
    }
    // Free by 2e-10 (relative 2e-10, far below the tolerance): the maybe-free test's relative
    // slack must lean towards keeping (circumradius^2 against rad^2 (1 - 1e-9)).
    let (scene, centres) = pocket_field(0.97 + 2e-10);
    assert_pockets_kept("pockets free by 2e-10", &scene, &centres);
    // Rectangles of four discs (sides 1.5 and 1, half-diagonal 0.901, collision radius 0.87):
    // both Delaunay triangles are right-angled, their circumcentre (the free point) on the
    // shared diagonal, so the acute test's slack is what keeps the pocket.
    let mut obstacles = Vec::new();
    let mut centres = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            let (cx, cy) = (8.0 * i as f64, 8.0 * j as f64);
            // Upright or lying, corners inserted from each of the four: the right angles
            // fall on every vertex position of spade's faces.
            let mut corners = [(-0.75, -0.5), (0.75, -0.5), (0.75, 0.5), (-0.75, 0.5)];
            corners.rotate_left(i);
            for (dx, dy) in corners {
                let (dx, dy) = if j % 2 == 0 { (dx, dy) } else { (dy, dx) };
                obstacles.push(Disc::new(cx + dx, cy + dy, 0.5));
            }
            centres.push([cx, cy]);
        }
    }
    let probes: Vec<Pose> = centres.iter().map(|c| Pose::new(c[0], c[1], 0.0)).collect();
    let scene = disc_scene(
        "rectangle-pockets",
        obstacles,
        vec![Disc::new(0.0, 0.0, 0.37)],
        &probes,
    );
    assert_pockets_kept("rectangle pockets", &scene, &centres);
    // Squares with integer corners turned by the Pythagorean (3, 4), side 5k for k near 1e8:
    // exact right angles, their circumcentre on the diagonal, whose squared lengths (about
    // 1e17) round by tens of units, so the slack must be relative.
    let k = 100_000_001.0f64;
    let mut obstacles = Vec::new();
    let mut centres = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            let (cx, cy) = (20.0 * k * i as f64, 20.0 * k * j as f64);
            let mut corners = [(0.0, 0.0), (3.0, 4.0), (-1.0, 7.0), (-4.0, 3.0)];
            corners.rotate_left(i);
            for (dx, dy) in corners {
                let (dx, dy) = if j % 2 == 0 { (dx, dy) } else { (dy, dx) };
                obstacles.push(Disc::new(cx + k * dx, cy + k * dy, 2.0 * k));
            }
            let (mx, my) = if j % 2 == 0 { (-0.5, 3.5) } else { (3.5, -0.5) };
            centres.push([cx + k * mx, cy + k * my]);
        }
    }
    let probes: Vec<Pose> = centres.iter().map(|c| Pose::new(c[0], c[1], 0.0)).collect();
    let scene = disc_scene(
        "square-pockets",
        obstacles,
        vec![Disc::new(0.0, 0.0, 1.415 * k)],
        &probes,
    );
    assert_pockets_kept("square pockets", &scene, &centres);
}

/// Every slice is joined to both neighbours, across the seam too, for every slice count (the
/// joins between adjacent slices are what connects the configuration space in theta).
#[test]
fn the_tight_slice_count_for_eps_is_the_smallest_whose_shrink_fits() {
    use cagebench::slice::Partition;
    // At each count's boundary (eps a few units in the last place below the chord of pi / k),
    // the rounding of the closed-form estimate sometimes lands on k itself, which is one too
    // few; the count must still be the smallest whose chord is at most eps.
    let chord = |a: f64, r: f64| 2.0 * (a / 2.0).sin() * r;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
    let mut raised = 0;
    for k in 1..400usize {
        for _ in 0..10 {
            let rho: f64 = rng.random_range(0.01..100.0);
            let mut eps = chord(PI / k as f64, rho);
            for _ in 0..4 {
                eps = eps.next_down();
                let s = Partition::tight_count_for_eps(eps, rho);
                assert!(
                    chord(PI / s as f64, rho) <= eps
                        && (s == 1 || chord(PI / (s - 1) as f64, rho) > eps),
                    "eps {eps:e}, rho {rho}: count {s}"
                );
                let estimate = PI / (2.0 * (eps / (2.0 * rho)).asin());
                raised += usize::from((estimate.ceil() as usize) < s);
            }
        }
    }
    // The case above is met (the estimate's ceiling one too few), not only the easy ones.
    assert!(raised > 100, "{raised}");
}

#[test]
fn adjacent_slices_include_the_seam_for_every_count() {
    use cagebench::slice::Partition;
    for s in 1..=17usize {
        let pairs = Partition::tight(s, 3.0).adjacent_pairs();
        let has = |a: usize, b: usize| pairs.iter().any(|&p| p == (a, b) || p == (b, a));
        for k in 0..s {
            let l = (k + 1) % s;
            if l != k {
                assert!(
                    has(k, l),
                    "{s} slices: no join between {k} and {l}: {pairs:?}"
                );
            }
        }
        assert!(
            pairs.iter().all(|&(a, b)| a < s && b < s && a != b),
            "{s}: {pairs:?}"
        );
    }
}

/// The motion bounds of METHOD.md section 1 (`motion_bound`, its linear form, and
/// `rotation_displacement` with `angle_distance` under them), against the displacement of
/// object points along the straight interpolation computed here: the translation linear, the
/// rotation along the shorter arc. Angles are drawn over several turns, so the seam and
/// differences above pi occur. For a pure rotation the farthest point moves exactly the chord,
/// so the bound must also be attained there (a larger bound is sound but loose).
#[test]
fn motion_bounds_hold_and_are_attained_by_a_pure_rotation() {
    use cagebench::geometry::{motion_bound, motion_bound_linear, rotation_displacement};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let at = |p: &Pose, q: [f64; 2]| {
        let (s, c) = p.theta.sin_cos();
        [p.x + c * q[0] - s * q[1], p.y + s * q[0] + c * q[1]]
    };
    for case in 0..400 {
        let rho = rng.random_range(0.1..10.0);
        let a = Pose::new(
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
            rng.random_range(-4.0 * TAU..4.0 * TAU),
        );
        let pure = case % 2 == 0;
        let b = Pose::new(
            if pure {
                a.x
            } else {
                a.x + rng.random_range(-3.0..3.0)
            },
            if pure {
                a.y
            } else {
                a.y + rng.random_range(-3.0..3.0)
            },
            rng.random_range(-4.0 * TAU..4.0 * TAU),
        );
        // The signed shorter turn from a to b, in [-pi, pi).
        let turn = (b.theta - a.theta + PI).rem_euclid(TAU) - PI;
        let bound = motion_bound(&a, &b, rho);
        let linear = motion_bound_linear(&a, &b, rho);
        let mut worst = 0.0f64;
        for k in 0..24 {
            let phi = TAU * k as f64 / 24.0;
            let q = [rho * phi.cos(), rho * phi.sin()];
            let start = at(&a, q);
            for i in 0..=200 {
                let s = i as f64 / 200.0;
                let p = Pose::new(
                    a.x + s * (b.x - a.x),
                    a.y + s * (b.y - a.y),
                    a.theta + s * turn,
                );
                let now = at(&p, q);
                let moved = (now[0] - start[0]).hypot(now[1] - start[1]);
                worst = worst.max(moved);
                assert!(
                    moved <= bound * (1.0 + 1e-12) + 1e-12 && bound <= linear * (1.0 + 1e-12),
                    "{case}: {a:?} -> {b:?}, rho {rho}: a point moved {moved} > {bound} \
                     (linear {linear})"
                );
            }
        }
        // The linear form takes the shorter turn too (a longer one is sound but loose).
        let shift = (b.x - a.x).hypot(b.y - a.y);
        assert!(
            (linear - (shift + rho * turn.abs())).abs() <= 1e-9 * (1.0 + linear),
            "{case}: {a:?} -> {b:?}: linear bound {linear}, shorter turn {turn}"
        );
        let chord = rotation_displacement(turn, rho);
        assert!(
            (chord - 2.0 * (0.5 * turn).sin().abs() * rho).abs() <= 1e-12 * rho,
            "{case}: chord of {turn}: {chord}"
        );
        if pure {
            // The farthest point moves the chord at the end of the turn (24 directions hold
            // one within 7.5 degrees of the worst one, whose chord is the same: all points at
            // distance rho move the same under a pure rotation).
            assert!(
                bound <= worst * (1.0 + 1e-9) + 1e-12,
                "{case}: {a:?} -> {b:?}: bound {bound} above the largest motion {worst}"
            );
        }
    }
}

/// Cross-slice joins use closed regions (METHOD.md section 2, step 5: contact is free, so two
/// triangles that only touch, along an edge or at a vertex, overlap). Integer coordinates times
/// a power of two make the contact exact, near the origin and at 2^20; the vertex pair moved
/// apart by an exact small step must not overlap.
#[test]
fn triangles_that_only_touch_overlap() {
    use cagebench::slice::graph::triangles_overlap;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(57);
    let ccw = |t: [[f64; 2]; 3]| {
        let o =
            (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]);
        if o > 0.0 {
            t
        } else {
            [t[0], t[2], t[1]]
        }
    };
    let mut tried = 0;
    while tried < 2000 {
        let off = if tried % 2 == 0 { 0.0 } else { 1048576.0 };
        let scale = [0.25, 1.0, 8.0][tried % 3];
        let mut pt = || {
            [
                off + scale * rng.random_range(-20i32..20) as f64,
                off + scale * rng.random_range(-20i32..20) as f64,
            ]
        };
        let (p, q, r, s) = (pt(), pt(), pt(), pt());
        // a = pqr and b = p q s with s on the other side of pq: they share the edge pq.
        let side = |x: [f64; 2]| (q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0]);
        if side(r) == 0.0 || side(s) == 0.0 || (side(r) > 0.0) == (side(s) > 0.0) {
            continue;
        }
        tried += 1;
        let a = ccw([p, q, r]);
        let edge = ccw([p, q, s]);
        assert!(triangles_overlap(&a, &edge), "shared edge: {a:?} {edge:?}");
        assert!(triangles_overlap(&edge, &a), "shared edge: {edge:?} {a:?}");
        // a's point reflection through its vertex p: two convex sets symmetric about an
        // extreme point of one meet at that point alone.
        let refl = |x: [f64; 2]| [2.0 * p[0] - x[0], 2.0 * p[1] - x[1]];
        let vertex = ccw([p, refl(r), refl(q)]);
        assert!(
            triangles_overlap(&a, &vertex),
            "shared vertex: {a:?} {vertex:?}"
        );
        assert!(
            triangles_overlap(&vertex, &a),
            "shared vertex: {vertex:?} {a:?}"
        );
        // The reflected triangle moved by -(q - p + r - p) / 8 (exact), into the interior of
        // the opposite cone of a at p: a positive gap, so they are apart.
        let d = [
            (q[0] - p[0] + r[0] - p[0]) / 8.0,
            (q[1] - p[1] + r[1] - p[1]) / 8.0,
        ];
        let moved = vertex.map(|v| [v[0] - d[0], v[1] - d[1]]);
        assert!(
            !triangles_overlap(&a, &moved) && !triangles_overlap(&moved, &a),
            "apart: {a:?} {moved:?}"
        );
    }
}

/// The McCarthy collision radius with `depth=union` never exceeds the distance from the object
/// disc's centre to the free space, computed here along 2880 rays: the first exit of each ray
/// from the union of the grown discs, over all discs, with the ray's intervals merged. The
/// smallest exit over the rays is at least the true distance, so a radius above it is wrong.
/// Walls of one to three rows at several spacings (nearest free points in the valleys between
/// discs, at crossings of circles whose centres are up to twice the radius apart), rows thick
/// enough that the distance exceeds the search window, and random blobs with free pockets;
/// every other case ten times larger.
/// The distance from `c` to the complement of the union of the open discs `(x, y, r)`, up to
/// the angular sampling: the first exit from the union along 2880 rays, the least of them.
fn ray_exit(c: [f64; 2], discs: &[(f64, f64, f64)]) -> f64 {
    let mut nearest = f64::INFINITY;
    for k in 0..2880 {
        let a = TAU * k as f64 / 2880.0;
        let u = [a.cos(), a.sin()];
        // Intervals (t1, t2) of the ray c + t u inside each disc, by their starts.
        let mut iv: Vec<(f64, f64)> = discs
            .iter()
            .filter_map(|&(x, y, r)| {
                let w = [c[0] - x, c[1] - y];
                let b = w[0] * u[0] + w[1] * u[1];
                let disc = b * b - (w[0] * w[0] + w[1] * w[1] - r * r);
                (disc > 0.0).then(|| (-b - disc.sqrt(), -b + disc.sqrt()))
            })
            .collect();
        iv.sort_by(|p, q| p.0.total_cmp(&q.0));
        let mut t = 0.0f64;
        for &(t1, t2) in &iv {
            if t1 < t && t < t2 {
                t = t2;
            }
        }
        nearest = nearest.min(t);
    }
    nearest
}

#[test]
fn mccarthy_union_depth_never_exceeds_the_distance_to_the_free_space() {
    use cagebench::baselines::mccarthy::depth::{Depth, Penetration};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
    let (mut checked, mut deep) = (0, 0);
    // (spacing, rows, row gap) of a wall; rows = 0: a random blob of 60 discs in a 4 x 3 box
    // (free pockets inside the union, nearest free points on discs far from the centre).
    let walls = [
        (0.2, 1, 0.0),
        (0.9, 1, 0.0),
        (1.3, 1, 0.0),
        (0.9, 2, 0.6),
        (0.35, 3, 0.3),
        (1.1, 2, 1.0),
        (0.0, 0, 0.0),
        (0.0, 0, 0.0),
    ];
    for (case, &(spacing, rows, gap)) in walls.iter().enumerate() {
        // Every case also at 10 times the size (lengths only, the test's tolerances scale).
        let scale = if case % 2 == 0 { 1.0 } else { 10.0 };
        let r_obj = 0.3 * scale;
        let object = [Disc::new(0.0, 0.0, r_obj)];
        let mut obstacles = Vec::new();
        if rows == 0 {
            for _ in 0..60 {
                obstacles.push(Disc::new(
                    scale * rng.random_range(-2.0..2.0),
                    scale * rng.random_range(-1.5..1.5),
                    scale * rng.random_range(0.3..0.5),
                ));
            }
        }
        for row in 0..rows {
            for k in -12..=12 {
                let jitter = [rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05)];
                obstacles.push(Disc::new(
                    scale * (spacing * k as f64 + jitter[0] + 0.5 * spacing * row as f64),
                    scale * (gap * row as f64 + jitter[1]),
                    scale * rng.random_range(0.45..0.5),
                ));
            }
        }
        let pen = Penetration::new(&obstacles, &object, Depth::Union, 1e-9 * scale);
        let grown: Vec<(f64, f64, f64)> =
            obstacles.iter().map(|d| (d.x, d.y, d.r + r_obj)).collect();
        let y_hi = if rows == 0 {
            1.5
        } else {
            gap * rows as f64 + 1.0
        };
        for _ in 0..150 {
            let c = [
                scale * rng.random_range(-2.0..2.0),
                scale * rng.random_range(-1.5..y_hi),
            ];
            let Some(pd) = pen.at(&Pose::new(c[0], c[1], rng.random_range(0.0..TAU))) else {
                continue;
            };
            let nearest = ray_exit(c, &grown);
            assert!(
                pd <= nearest * (1.0 + 1e-9) + 1e-9 * scale,
                "case {case} (spacing {spacing}, {rows} rows, scale {scale}): centre {c:?} has \
                 radius {pd}, but a ray leaves the union after {nearest}"
            );
            checked += 1;
            if nearest > r_obj + 0.5 * scale {
                deep += 1;
            }
        }
    }
    assert!(checked > 300 && deep > 10, "{checked} {deep}");
}

/// A ring of twelve object discs around its reference point, caged around a single pole: with
/// the reference point inside the pole's disc the ring is free, and its component is bounded
/// in every slice. Hole removal must keep it (its witness lies in the pole's own disc, which
/// is not a collision disc: no object disc sits at the reference point).
#[test]
fn a_ring_around_a_pole_is_not_a_hole() {
    // Twelve discs, unevenly spaced so that no two are antipodal: the centre then lies
    // strictly inside an (acute) triangle of the Delaunay triangulation, whose circumcentre is
    // the witness.
    let object: Vec<Disc> = (0..12)
        .map(|k| {
            let a = TAU * k as f64 / 12.0 + 0.08 * (k as f64 * 1.7).sin();
            Disc::new(2.0 * a.cos(), 2.0 * a.sin(), 0.3)
        })
        .collect();
    let scene = disc_scene(
        "ring-around-a-pole",
        vec![Disc::new(0.0, 0.0, 0.5)],
        object,
        &[Pose::new(0.0, 0.0, 0.0)],
    );
    let sol = assert_pockets_kept_in(
        "ring around a pole",
        &scene,
        &[[0.0, 0.0], [0.2, -0.1]],
        "64",
    );
    assert!(sol.slice_count() >= 2, "{} slices", sol.slice_count());
}

/// The McCarthy depth at a large tolerance, where obstacle discs are separated by free gaps
/// thinner than the tolerance: a boundary point in such a gap is free, and must not be taken
/// for covered by the disc across the gap (the cover test shrinks that disc by the tolerance).
/// Checked against the first exit of rays from the union, as above; and the documented bias,
/// also between the overlapping discs of a second row (where the union is deeper than any
/// one disc): beyond the deepest single disc's depth, the radius stays the tolerance and
/// `1e-7` of the window below the union's depth.
#[test]
fn mccarthy_union_depth_keeps_gaps_thinner_than_the_tolerance() {
    use cagebench::baselines::mccarthy::depth::{Depth, Penetration};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(43);
    let (mut checked, mut near_gap, mut biased_cases) = (0, 0, 0);
    for scale in [1.0, 10.0] {
        let tol = 0.02 * scale;
        let (r_obs, r_obj) = (0.45 * scale, 0.3 * scale);
        let rho = r_obs + r_obj;
        // One row of grown discs with gaps of tol / 2, and a second row whose discs each
        // touch two of the first row's across a gap of tol / 4.
        let mut gaps = Vec::new();
        let step = 2.0 * rho + 0.5 * tol;
        for k in -8..=8 {
            gaps.push(Disc::new(step * k as f64, 0.0, r_obs));
        }
        let lift = ((2.0 * rho + 0.25 * tol).powi(2) - (0.5 * step).powi(2)).sqrt();
        for k in -8..8 {
            gaps.push(Disc::new(step * (k as f64 + 0.5), lift, r_obs));
        }
        // A row of discs 1.2 rho apart.
        let overlap: Vec<Disc> = (-6..=6)
            .map(|k| Disc::new(1.2 * rho * k as f64, 0.0, r_obs))
            .collect();
        let object = [Disc::new(0.0, 0.0, r_obj)];
        for (obstacles, pick) in [(&gaps, 5..12usize), (&overlap, 4..9)] {
            let pen = Penetration::new(obstacles, &object, Depth::Union, tol);
            let grown: Vec<(f64, f64, f64)> = obstacles.iter().map(|d| (d.x, d.y, rho)).collect();
            for _ in 0..300 {
                // A centre inside one of the middle discs.
                let o = obstacles[rng.random_range(pick.clone())];
                let a = rng.random_range(0.0..TAU);
                let d = rho * rng.random_range(0.3..1.0f64).sqrt();
                let c = [o.x + d * a.cos(), o.y + d * a.sin()];
                let Some(pd) = pen.at(&Pose::new(c[0], c[1], 0.0)) else {
                    continue;
                };
                let nearest = ray_exit(c, &grown);
                assert!(
                    pd <= nearest * (1.0 + 1e-9) + 1e-9 * scale,
                    "scale {scale}: centre {c:?} has radius {pd}, but a ray leaves the union \
                     after {nearest}"
                );
                let pair = grown
                    .iter()
                    .map(|&(x, y, r)| r - (c[0] - x).hypot(c[1] - y))
                    .fold(f64::NEG_INFINITY, f64::max);
                let biased = pair.max(nearest - tol - 1e-7 * (r_obs + r_obj));
                assert!(
                    pd <= biased + 1e-9 * scale,
                    "scale {scale}: centre {c:?} has radius {pd}, above the biased depth \
                     {biased}"
                );
                checked += 1;
                if nearest < 0.5 * rho {
                    near_gap += 1;
                }
                if nearest - tol > pair + 0.1 * tol {
                    biased_cases += 1;
                }
            }
        }
    }
    assert!(
        checked > 800 && near_gap > 50 && biased_cases > 50,
        "{checked} {near_gap} {biased_cases}"
    );
}

/// The McCarthy collision balls at a large tolerance: no free configuration (ball-model
/// clearance above 0, computed independently) lies in a covered tetrahedron. Poses are drawn
/// close to the collision boundary, where a ball that outgrows its certified radius would
/// reach.
#[test]
fn mccarthy_covered_tetrahedra_hold_no_free_pose_at_a_large_tolerance() {
    use cagebench::baselines::mccarthy::complex::LiftedLocation;
    use cagebench::baselines::mccarthy::McCarthyPrepared;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(47);
    let obstacles: Vec<Disc> = (0..14)
        .map(|_| {
            Disc::new(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(0.3..0.7),
            )
        })
        .collect();
    let object = vec![Disc::new(-0.6, 0.0, 0.3), Disc::new(0.6, 0.0, 0.3)];
    let scene = disc_scene("mccarthy-tolerance", obstacles, object, &[]);
    let given = params(&[("samples", "20000"), ("tolerance", "1e-2")]);
    let sol = McCarthyPrepared::new(&scene, &given)
        .unwrap()
        .build_solution(1)
        .unwrap();
    let ball = BallModel::new(&scene);
    let tol = 1e-2 * scene.scale();
    let b = &scene.bounds;
    let (mut checked, mut covered) = (0, 0);
    while checked < 3000 {
        let p = Pose::new(
            rng.random_range(b.xmin..b.xmax),
            rng.random_range(b.ymin..b.ymax),
            rng.random_range(0.0..TAU),
        );
        let c = ball.signed_distance(&p);
        if c >= 0.0 {
            if c < 4.0 * tol {
                checked += 1;
                assert_ne!(
                    sol.complex().locate(&sol.lift(&p)),
                    LiftedLocation::Covered,
                    "{p:?} is free by {c}, yet in a covered tetrahedron (tol {tol})"
                );
            }
        } else if sol.complex().locate(&sol.lift(&p)) == LiftedLocation::Covered {
            covered += 1;
        }
    }
    // The test is not vacuous: many colliding poses are in covered tetrahedra.
    assert!(covered > 500, "{covered}");
}

/// Paper mode: every orientation, up to the last float below 2 pi, lies in a slice of the
/// partition (`slice_of` in range, the orientation within its slice's interval up to
/// rounding), for slice widths at and a few units in the last place around 2 pi / s.
#[test]
fn every_orientation_has_a_slice_in_paper_mode() {
    use cagebench::slice::partition::Partition;
    let below_tau = f64::from_bits(TAU.to_bits() - 1);
    let (mut checked, mut at_top) = (0, 0);
    for s in (1..400usize).chain([997, 4096, 65_521, 99_991]) {
        for ulps in -3i64..=3 {
            let base = TAU / s as f64;
            let dphi = f64::from_bits((base.to_bits() as i64 + ulps) as u64);
            let p = Partition::paper(dphi, 0.1);
            let n = p.slices.len();
            for theta in [
                0.0,
                -0.0,
                1e-300,
                below_tau,
                TAU - 1e-12,
                -1e-300,
                0.5 * dphi,
            ] {
                let k = p.slice_of(theta);
                assert!(
                    k < n,
                    "dphi {dphi:e} ({n} slices): theta {theta:e} in slice {k}"
                );
                let t = cagebench::geometry::wrap_angle(theta);
                let sl = p.slices[k];
                let slack = 1e-9 * (1.0 + sl.hi.abs());
                assert!(
                    t >= sl.lo - slack && t <= sl.hi + slack,
                    "dphi {dphi:e}: theta {theta:e} (wrapped {t:e}) not in slice {k} {sl:?}"
                );
                checked += 1;
                if k == n - 1 {
                    at_top += 1;
                }
            }
        }
    }
    assert!(checked > 10_000 && at_top > 3000, "{checked} {at_top}");
}

/// The witness checker's segment rule keeps its margin: `bound < clr(a) + clr(b) - tol`. Far
/// from the origin the tolerance is large (about 1e-2 at 1e12), and an obstacle smaller than
/// it sits between two poses whose clearance balls nearly meet: the straight segment through
/// it must not be certified, while a path around it is.
#[test]
fn witness_segments_keep_their_margin_far_from_the_origin() {
    let off = 1e12;
    let scene = disc_scene(
        "tiny-obstacle",
        vec![Disc::new(off, off, 0.001)],
        vec![Disc::new(0.0, 0.0, 0.001)],
        &[],
    );
    let tol = scene.tolerance();
    assert!(tol > 5e-3 && tol < 2e-2, "{tol}");
    let a = Pose::new(off - 0.025, off, 0.0);
    let b = Pose::new(off + 0.025, off, 0.0);
    let c = check_witness(&scene, Geometry::Ball, &a, &Target::Pose(b), &[a, b]);
    assert!(!c.valid, "a segment through the obstacle was certified");
    // Around it, far enough for the margin: valid.
    let around = [
        a,
        Pose::new(off - 0.025, off + 0.2, 0.0),
        Pose::new(off + 0.025, off + 0.2, 0.0),
        b,
    ];
    let c = check_witness(&scene, Geometry::Ball, &a, &Target::Pose(b), &around);
    assert!(c.valid, "the path around fails: {:?}", c.failure);
}
