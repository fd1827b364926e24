//! The slice method's delta-filtration (issue 15) against rebuilds of the slice method with
//! the object grown by delta: one filtration build must give, for every probe pair and every
//! probe's way out, the delta at which rebuilds stop connecting them. Rebuilds here grow the
//! object's discs themselves (independent of the methods' `grow` parameter) and use
//! `prune=none` with a fixed slice count, so both sides triangulate the same centres and
//! differ only in how the decisions are derived (thresholds vs. the build's own tests).

use cagebench::families::load_scene;
use cagebench::geometry::Pose;
use cagebench::method::{cage_verdict, pair_verdict, CageVerdict, Location, PairVerdict, Solution};
use cagebench::scene::Scene;
use cagebench::slice::SlicePrepared;
use std::collections::BTreeMap;

fn given(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn grown(scene: &Scene, delta: f64) -> Scene {
    let mut s = scene.clone();
    for d in s.object.discs.iter_mut() {
        d.r += delta;
    }
    s
}

/// Whether a rebuild at `delta` still connects `a` and `b` (`None`: the way out).
fn rebuild_connects(
    scene: &Scene,
    g: &BTreeMap<String, String>,
    delta: f64,
    a: &Pose,
    b: Option<&Pose>,
) -> bool {
    let s = grown(scene, delta);
    let sol = SlicePrepared::new(&s, g)
        .unwrap()
        .build_solution(1)
        .unwrap();
    let la = sol.locate(a);
    match b {
        Some(b) => pair_verdict(la, sol.locate(b)) == PairVerdict::Unknown,
        None => la != Location::Collision && cage_verdict(&sol, la) == CageVerdict::MayEscape,
    }
}

fn check_scene(spec: &str, slices: usize) -> usize {
    let scene = load_scene(spec).unwrap();
    let s = slices.to_string();
    let g = given(&[("prune", "none"), ("slices", &s)]);
    let (sol, f) = SlicePrepared::new(&scene, &g)
        .unwrap()
        .build_with_filtration(1)
        .unwrap();
    let poses: Vec<Pose> = scene.probes.iter().map(|p| p.pose).collect();
    let w = f.widths(&sol, &poses);
    let n = poses.len();
    let mut checked = 0;
    for a in 0..n {
        for b in a + 1..=n {
            let pb = (b < n).then(|| &poses[b]);
            let name = |i: usize| {
                if i == n {
                    "infinity".to_string()
                } else {
                    scene.probes[i].name.clone()
                }
            };
            match w.bound[a][b] {
                None => {
                    if !w.collision[a] && (b == n || !w.collision[b]) {
                        assert!(
                            !rebuild_connects(&scene, &g, 0.0, &poses[a], pb),
                            "{spec}: {} - {}: the filtration says never connected, the build at delta 0 connects",
                            name(a),
                            name(b)
                        );
                    }
                }
                Some((t, d)) => {
                    // Soundness side: just above the threshold the rebuild must not connect
                    // (otherwise the filtration under-connected somewhere).
                    let eta = 1e-3 * t.max(1e-3);
                    assert!(
                        !rebuild_connects(&scene, &g, t + eta, &poses[a], pb),
                        "{spec}: {} - {}: filtration bound {t} ({:?}), yet a rebuild at {} connects",
                        name(a),
                        name(b),
                        d.kind,
                        t + eta
                    );
                    // Tightness side: below it the rebuild connects.
                    if t > eta {
                        assert!(
                            rebuild_connects(&scene, &g, t - eta, &poses[a], pb),
                            "{spec}: {} - {}: filtration bound {t} ({:?} at slice {} ({}, {})), yet a rebuild at {} does not connect",
                            name(a),
                            name(b),
                            d.kind,
                            d.slice,
                            d.x,
                            d.y,
                            t - eta
                        );
                    }
                    checked += 1;
                }
            }
        }
    }
    checked
}

#[test]
fn filtration_matches_rebuilds_on_the_corridor() {
    for kappa in ["0.25", "1"] {
        let n = check_scene(&format!("corridor:kappa={kappa}"), 24);
        assert!(n >= 4, "{n}");
    }
}

#[test]
fn filtration_matches_rebuilds_on_rings_and_the_paper() {
    assert!(check_scene("ring:gap=2.6,gaps=2", 20) >= 1);
    assert!(check_scene("paper:R=15", 24) >= 1);
}

#[test]
fn filtration_matches_rebuilds_on_a_maze() {
    assert!(check_scene("maze:size=3,seed=2", 24) >= 1);
}

/// The shipped suite's scenes and slice settings (kept in step with the file below).
const SUITE: &str = include_str!("../scenarios/suites/passages.toml");
const SUITE_KAPPAS: [&str; 5] = ["0.25", "0.5", "1", "1.5", "2"];

/// On every scene of `scenarios/suites/passages.toml`, at the suite's default pruning and
/// both of its eps values: the one-build filtration's bound for each probe pair and way out
/// lies in the final bracket of the bisection by rebuilds with `grow`
/// (`[not_proved_below, width_upper]`, to its tolerance), and "never connected" is exactly
/// "proved at grow = 0".
#[test]
fn filtration_agrees_with_bisection_by_rebuilds_on_the_suite() {
    assert!(
        SUITE.contains(r#"grid = { kappa = ["0.25", "0.5", "1", "1.5", "2"] }"#)
            && SUITE.contains(r#"params = { R = "4" }"#)
            && SUITE.contains(r#"grid = { eps_frac = ["0.05", "0.30"] }"#),
        "the suite changed: update this test's scenes"
    );
    let mut specs: Vec<String> = SUITE_KAPPAS
        .iter()
        .map(|k| format!("corridor:kappa={k}"))
        .collect();
    specs.push("paper:R=4".into());
    let rel_tol = 2e-3;
    let mut compared = 0;
    for spec in &specs {
        let scene = load_scene(spec).unwrap();
        let poses: Vec<Pose> = scene.probes.iter().map(|p| p.pose).collect();
        let n = poses.len();
        // The corridor's crossing and the paper's doors and ways out.
        let pairs: Vec<(usize, Option<usize>)> = if spec.starts_with("corridor") {
            vec![(0, Some(2))]
        } else {
            vec![
                (0, Some(2)),
                (2, Some(4)),
                (4, Some(6)),
                (6, None),
                (7, None),
                (0, None),
            ]
        };
        for eps in ["0.05", "0.30"] {
            let g = given(&[("eps_frac", eps)]);
            let (sol, f) = SlicePrepared::new(&scene, &g)
                .unwrap()
                .build_with_filtration(1)
                .unwrap();
            let w = f.widths(&sol, &poses);
            for &(a, b) in &pairs {
                let cap = match b {
                    Some(b) => w.clearance[a].min(w.clearance[b]),
                    None => w.clearance[a],
                };
                let u = cagebench::passages::bisect::upper_by_bisection(
                    &scene,
                    "slice",
                    &g,
                    &poses[a],
                    b.map(|b| &poses[b]),
                    cap,
                    rel_tol,
                    40,
                    1,
                )
                .unwrap();
                let what = format!("{spec} eps {eps}: {a} - {b:?}");
                match w.bound[a][b.unwrap_or(n)] {
                    None => assert!(u.proved_at_zero, "{what}: filtration never connects, {u:?}"),
                    Some((t, _)) => {
                        assert!(!u.proved_at_zero, "{what}: filtration {t}, {u:?}");
                        let slack = rel_tol * cap + 1e-6;
                        assert!(
                            t >= u.not_proved_below - slack && t <= u.width_upper + slack,
                            "{what}: filtration {t}, bisection bracket [{}, {}]",
                            u.not_proved_below,
                            u.width_upper
                        );
                        compared += 1;
                    }
                }
            }
        }
    }
    assert!(compared >= 12, "{compared}");
}
