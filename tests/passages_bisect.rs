//! The `grow` parameter of every method, and the bisections of `passages::bisect` (issue 15):
//! upper bounds by repeated builds at a growth, lower bounds by witnesses at a clearance.
//!
//! Scenes: a ring of discs with one gap, open for the object as given and closed for the
//! object grown by 1.5; `corridor` with kappa = 0.5 (connected) and kappa = -0.5 (blocked).
//!
//! **The corridor's ball-model width.** The passage is `w = t + kappa` wide between two wall
//! polygons (`t = 2.04 r`, the bar's thickness; `src/families/corridor.rs`). Each wall's
//! inner cover (`src/cover.rs`) puts disc centres on the inward offset of its edge at
//! `R (1 + 1e-6)` (times `1 + 1e-9`), at the same abscissae on both walls (the two edges have
//! the same x range and sample count), and no disc nearer the edge. The bar's discs (radius
//! `r`) on the mid-line keep ball clearance `w / 2 + 1e-6 R - r`; a disc centre crossing the
//! abscissa of a pair of wall centres cannot keep more (the two centres are `w + 2 R (1 +
//! 1e-6)` apart). So the ball width is `(t + kappa) / 2 - r` up to `1e-6 R`; the test
//! computes it from the scene's discs and checks it against that formula.

use cagebench::baselines::cells::{CellMethod, Label};
use cagebench::collision::{BallModel, PolygonModel};
use cagebench::families::load_scene;
use cagebench::geometry::{Disc, Pose};
use cagebench::method::{cage_verdict, pair_verdict, CageVerdict, Location, Method, PairVerdict};
use cagebench::passages::bisect::{lower_by_witness, upper_by_bisection};
use cagebench::scene::Scene;
use cagebench::solve::method;
use cagebench::truth::{find_escape, Geometry, WitnessOptions};
use std::collections::BTreeMap;
use std::f64::consts::TAU;

fn given(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// Cheap settings of each method for the small scenes here.
fn settings(m: &str) -> BTreeMap<String, String> {
    match m {
        "slice" => given(&[]),
        "cells" => given(&[("min_cell", "0.1")]),
        _ => given(&[("samples", "30000")]),
    }
}

const METHODS: [&str; 3] = ["slice", "cells", "mccarthy"];

/// 40 obstacle discs of radius 1 on a circle of radius 8, three of them left out: one gap of
/// `16 sin(2 pi / 20) - 2 = 2.944` between disc surfaces (the others overlap). The object is
/// a bar of two radius-0.5 discs 1 apart (1 thick, 2 long), at the centre. Grown by 1.5 it is
/// 4 thick: caged. As given it escapes through the gap (checked by a witness below).
fn ring_with_gap() -> Scene {
    let obstacles: Vec<Disc> = (3..40)
        .map(|k| {
            let a = TAU * (k as f64 - 1.0) / 40.0;
            Disc::new(8.0 * a.cos(), 8.0 * a.sin(), 1.0)
        })
        .collect();
    let object = vec![Disc::new(-0.5, 0.0, 0.5), Disc::new(0.5, 0.0, 0.5)];
    Scene::discs_only(
        "ring-gap",
        obstacles,
        object,
        &[Pose::new(0.0, 0.0, 0.0), Pose::new(-2.0, 1.0, 1.0)],
    )
}

fn locate_all(m: &dyn Method, scene: &Scene, g: &BTreeMap<String, String>) -> Vec<CageVerdict> {
    let sol = m.prepare(scene, g).unwrap().build(1).unwrap();
    scene
        .probes
        .iter()
        .map(|p| cage_verdict(sol.as_ref(), sol.locate(&p.pose)))
        .collect()
}

#[test]
fn grow_zero_builds_what_no_grow_builds() {
    let scene = ring_with_gap();
    for name in METHODS {
        let m = method(name).unwrap();
        let plain = settings(name);
        let mut zero = plain.clone();
        zero.insert("grow".into(), "0".into());
        let (a, b) = (
            m.prepare(&scene, &plain).unwrap(),
            m.prepare(&scene, &zero).unwrap(),
        );
        let (pa, pb) = (a.resolved_params(), b.resolved_params());
        assert_eq!(pa, pb, "{name}");
        assert_eq!(pa["grow"].to_string(), "0", "{name}: grow is echoed");
        let (sa, sb) = (a.build(1).unwrap(), b.build(1).unwrap());
        assert_eq!(sa.stats(), sb.stats(), "{name}");
        // Probes and poses on a grid: the same locations.
        let mut poses: Vec<Pose> = scene.probes.iter().map(|p| p.pose).collect();
        for i in -10..=10 {
            for j in -10..=10 {
                poses.push(Pose::new(i as f64, j as f64, 0.37 * (i + j) as f64));
            }
        }
        let la: Vec<Location> = poses.iter().map(|p| sa.locate(p)).collect();
        let lb: Vec<Location> = poses.iter().map(|p| sb.locate(p)).collect();
        assert_eq!(la, lb, "{name}");
        assert!(
            la.iter().any(|l| matches!(l, Location::Component(_))),
            "{name}"
        );
    }
}

#[test]
fn grow_closes_an_open_gap_for_every_method() {
    let scene = ring_with_gap();
    // The gap is open for the object as given: an escape witness (ball model = real geometry
    // of this discs-only scene) from the centre, so no method may prove the cage.
    let w = find_escape(
        &scene,
        &scene.probes[0].pose,
        Geometry::Ball,
        &WitnessOptions::default().with_max_time(10.0),
    );
    assert!(w.is_witness(), "{w:?}");
    // Grown by 1.5 the bar is 4 thick, above the gap's 2.944: no escape at that clearance.
    let w = find_escape(
        &scene,
        &scene.probes[0].pose,
        Geometry::Ball,
        &WitnessOptions::default()
            .with_max_iterations(2000)
            .with_clearance(1.5),
    );
    assert!(!w.is_witness(), "{w:?}");
    for name in METHODS {
        let m = method(name).unwrap();
        let open = locate_all(m.as_ref(), &scene, &settings(name));
        assert!(
            open.iter().all(|v| *v == CageVerdict::MayEscape),
            "{name}: {open:?}"
        );
        let mut g = settings(name);
        g.insert("grow".into(), "1.5".into());
        let closed = locate_all(m.as_ref(), &scene, &g);
        assert!(
            closed.iter().all(|v| *v == CageVerdict::Caged),
            "{name} at grow 1.5: {closed:?}"
        );
        // Grown past the probes' clearance (the ring is 7 away from the centre, the bar
        // reaches 1 + grow): the probe itself collides.
        g.insert("grow".into(), "6.5".into());
        let v = locate_all(m.as_ref(), &scene, &g);
        assert_eq!(v[0], CageVerdict::Collision, "{name} at grow 6.5");
    }
}

#[test]
fn bad_grow_values_are_refused_by_every_method() {
    let scene = ring_with_gap();
    for name in METHODS {
        let m = method(name).unwrap();
        assert!(m.parameters().iter().any(|p| p.key == "grow"), "{name}");
        for bad in ["-0.1", "nan", "inf", "x"] {
            let e = m
                .prepare(&scene, &given(&[("grow", bad)]))
                .err()
                .unwrap_or_else(|| panic!("{name} accepted grow={bad}"))
                .to_string();
            assert!(e.contains("grow"), "{name}: {e}");
        }
    }
}

/// With `geometry=polygons` the cells baseline decides FREE on the polygon separation minus
/// the growth: every corner of every FREE leaf is free for the grown object (an independent
/// check of the label on the real geometry), and growing leaves fewer FREE leaves.
#[test]
fn cells_free_leaves_are_free_for_the_grown_polygon() {
    let scene = load_scene("corridor:kappa=0.5,length=3").unwrap();
    let poly = PolygonModel::new(&scene);
    let mut free_counts = vec![];
    for grow in [0.0, 0.2] {
        let g = given(&[
            ("min_cell", "0.2"),
            ("geometry", "polygons"),
            ("grow", &grow.to_string()),
        ]);
        let sol = CellMethod::default()
            .prepare_cells(&scene, &g)
            .unwrap()
            .build_cells(1)
            .unwrap();
        let f = &sol.sub.frame;
        let mut free = 0;
        for leaf in sol.sub.leaves.iter().filter(|l| l.label == Label::Free) {
            free += 1;
            for c in 0..8 {
                let pick = |a: usize| {
                    let u = if c >> a & 1 == 0 {
                        leaf.b.lo[a]
                    } else {
                        leaf.b.hi[a]
                    };
                    f.coord(a, u)
                };
                let p = Pose::new(pick(0), pick(1), pick(2));
                let d = poly.signed_distance(&p);
                assert!(
                    d > grow,
                    "grow {grow}: FREE leaf corner {p:?} has clearance {d}"
                );
            }
        }
        free_counts.push(free);
    }
    assert!(
        free_counts[1] > 0 && free_counts[1] < free_counts[0],
        "{free_counts:?}"
    );
}

/// The ball-model width of the corridor's passage from its obstacle discs (see the header).
fn corridor_ball_width(scene: &Scene, length: f64) -> f64 {
    let (r, room, ym) = (1.0, 12.0, 6.0);
    scene
        .obstacles
        .discs
        .iter()
        .filter(|d| d.x >= room && d.x <= room + length)
        .map(|d| (d.y - ym).abs() - d.r - r)
        .fold(f64::INFINITY, f64::min)
}

fn cap(scene: &Scene, a: &Pose, b: &Pose) -> f64 {
    let ball = BallModel::new(scene);
    ball.signed_distance(a).min(ball.signed_distance(b))
}

#[test]
fn corridor_interval_contains_the_designed_ball_width() {
    let (kappa, length) = (0.5, 3.0);
    let scene = load_scene(&format!("corridor:kappa={kappa},length={length}")).unwrap();
    let designed = corridor_ball_width(&scene, length);
    let formula = (2.04 + kappa) / 2.0 - 1.0;
    assert!((designed - formula).abs() < 1e-5, "{designed} vs {formula}");
    let a = scene.probe("left-a").unwrap().pose;
    let b = scene.probe("right-a").unwrap().pose;
    let cap = cap(&scene, &a, &b);
    assert!(cap > 4.0 * designed, "{cap}");

    let mut uppers = vec![];
    for (name, g) in [
        ("slice", given(&[("eps_frac", "0.1")])),
        ("cells", given(&[("min_cell", "0.1")])),
    ] {
        let up = upper_by_bisection(&scene, name, &g, &a, Some(&b), cap, 0.01, 10, 2).unwrap();
        assert!(!up.proved_at_zero, "{name}: {up:?}");
        assert!(up.builds <= 10 && up.builds >= 2, "{name}: {up:?}");
        assert!(up.not_proved_below < up.width_upper, "{name}: {up:?}");
        assert!(
            designed <= up.width_upper,
            "{name}: {up:?} below {designed}"
        );
        // Not the trivial bound: the growth that blocks the passage was found.
        assert!(up.width_upper < 0.5 * cap, "{name}: {up:?}");
        eprintln!("corridor kappa={kappa}, {name}: {up:?}");
        uppers.push(up.width_upper);
    }
    let ceiling = uppers.iter().copied().fold(f64::INFINITY, f64::min);
    let opts = WitnessOptions::default()
        .with_max_iterations(2000)
        .with_max_time(60.0)
        .with_seed(7);
    let t = std::time::Instant::now();
    let low = lower_by_witness(
        &scene,
        Geometry::Ball,
        &a,
        Some(&b),
        ceiling,
        0.02,
        7,
        &opts,
    );
    eprintln!(
        "corridor kappa={kappa}: designed ball width {designed}, upper slice/cells {uppers:?}, \
         lower {:?} after {} witness searches ({:.1} s)",
        low.width_lower,
        low.witnesses,
        t.elapsed().as_secs_f64()
    );
    let lower = low.width_lower.expect("a witness at delta = 0");
    assert!(lower <= designed, "{low:?} above {designed}");
    assert!(lower >= 0.5 * designed, "{low:?}");
    assert!(low.witnesses >= 2 && low.witnesses <= 7, "{low:?}");
    // The path returned is a witness at the reported clearance.
    let path = low.path.unwrap();
    let c = cagebench::truth::check_witness_at(
        &scene,
        Geometry::Ball,
        &a,
        &cagebench::truth::Target::Pose(b),
        &path,
        lower,
    );
    assert!(c.valid, "{c:?}");
    // Deterministic from the seed (the iteration budget, not the wall time, ends a search).
    let again = lower_by_witness(
        &scene,
        Geometry::Ball,
        &a,
        Some(&b),
        ceiling,
        0.02,
        7,
        &opts,
    );
    assert_eq!(again.width_lower, low.width_lower);
}

#[test]
fn blocked_corridor_and_closed_rooms_are_proved_at_zero() {
    let scene = load_scene("corridor:kappa=-0.5,length=3").unwrap();
    let a = scene.probe("left-a").unwrap().pose;
    let b = scene.probe("right-a").unwrap().pose;
    let cap = cap(&scene, &a, &b);
    // The ball model's passage is blocked by 0.23 per side (kappa / 2); the slice method's
    // default shrink (0.3 r) would open it again, 0.1 r does not.
    for (name, g) in [
        ("slice", given(&[("eps_frac", "0.1")])),
        ("cells", settings("cells")),
    ] {
        let up = upper_by_bisection(&scene, name, &g, &a, Some(&b), cap, 0.01, 10, 1).unwrap();
        assert!(up.proved_at_zero, "{name}: {up:?}");
        assert_eq!((up.builds, up.width_upper), (1, 0.0), "{name}");
    }
    // The corridor's rooms are closed: the way out is proved shut at zero.
    let up = upper_by_bisection(&scene, "slice", &given(&[]), &a, None, cap, 0.01, 10, 1).unwrap();
    assert!(up.proved_at_zero, "{up:?}");
    // And no witness gets through the blocked passage.
    let opts = WitnessOptions::default().with_max_iterations(3000);
    let low = lower_by_witness(&scene, Geometry::Ball, &a, Some(&b), cap, 0.01, 3, &opts);
    assert_eq!((low.width_lower, low.witnesses), (None, 1));
}

#[test]
fn bisection_budgets_and_bad_input() {
    let scene = ring_with_gap();
    let a = scene.probes[0].pose;
    // The caller may not set grow.
    let e = upper_by_bisection(
        &scene,
        "slice",
        &given(&[("grow", "1")]),
        &a,
        None,
        1.0,
        0.1,
        5,
        1,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("grow"), "{e}");
    assert!(upper_by_bisection(&scene, "nope", &given(&[]), &a, None, 1.0, 0.1, 5, 1).is_err());
    assert!(
        upper_by_bisection(&scene, "slice", &given(&[]), &a, None, f64::NAN, 0.1, 5, 1).is_err()
    );
    // No builds: the trivial bound.
    let up = upper_by_bisection(&scene, "slice", &given(&[]), &a, None, 3.0, 0.1, 0, 1).unwrap();
    assert_eq!(
        (up.builds, up.width_upper, up.proved_at_zero),
        (0, 3.0, false)
    );
    // The way out of the ring: the gap is 2.944 wide for a bar 1 thick, so the width is
    // (2.944 - 1) / 2 = 0.97; the cage is proved for every growth above it plus the slice
    // method's approximation, and the budget is respected.
    let cap = BallModel::new(&scene).signed_distance(&a);
    let up = upper_by_bisection(&scene, "slice", &given(&[]), &a, None, cap, 0.001, 6, 1).unwrap();
    assert_eq!(up.builds, 6, "{up:?}");
    let width = (16.0 * (TAU / 20.0).sin() - 2.0 - 1.0) / 2.0;
    assert!(up.width_upper >= width && up.width_upper < 1.5, "{up:?}");
    assert!(up.not_proved_below < up.width_upper);
}

/// Soundness at a growth: where a witness keeps clearance delta, no method built with
/// `grow = delta` (or less) may prove the pair disconnected.
#[test]
fn no_method_blocks_a_passage_a_witness_crosses_at_that_growth() {
    let scene = load_scene("corridor:kappa=0.5,length=3").unwrap();
    let a = scene.probe("left-a").unwrap().pose;
    let b = scene.probe("right-a").unwrap().pose;
    let designed = corridor_ball_width(&scene, 3.0);
    let delta = designed - 0.002;
    let opts = WitnessOptions::default()
        .with_max_iterations(2000)
        .with_max_time(60.0)
        .with_clearance(delta);
    let w = cagebench::truth::find_path(&scene, &a, &b, Geometry::Ball, &opts);
    assert!(w.is_witness(), "{w:?}");
    for name in METHODS {
        let m = method(name).unwrap();
        let mut g = settings(name);
        g.insert("grow".into(), delta.to_string());
        let sol = m.prepare(&scene, &g).unwrap().build(2).unwrap();
        let v = pair_verdict(sol.locate(&a), sol.locate(&b));
        assert_ne!(v, PairVerdict::Disconnected, "{name} at {delta}");
        assert_ne!(v, PairVerdict::Collision, "{name} at {delta}");
    }
}
