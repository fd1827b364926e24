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
