//! The `discfield` family (issue 14): a seeded field of obstacle discs of unequal radii with
//! rooms caged by rings of discs. Checked here apart from the family's own checks: every
//! probe is free for the ball model, the designed truth's premises hold on the generated
//! discs (the gap inequality, the probes inside their ring's polygon and outside the others,
//! a certified path between the two probes of a room), and the cells baseline and the slice
//! method certify nothing that the designed truth or a checked witness contradicts.
//!
//! Completeness is printed, not asserted for the slice method (its unequal-radius free
//! cells are being reworked): `cargo test --release --test discfield -- --nocapture`.

use cagebench::collision::BallModel;
use cagebench::families::{load_scene, Discfield};
use cagebench::geometry::{Disc, Pose, P2};
use cagebench::scene::Scene;
use cagebench::solve::{method, solve, SolveOptions};
use cagebench::truth::{score, truth_table, TruthOptions, TruthTable, WitnessOptions};
use std::collections::BTreeMap;

/// Two bars and two discs, three seeds.
const SPECS: [&str; 4] = [
    "discfield",
    "discfield:object=disc",
    "discfield:seed=2",
    "discfield:seed=3,object=disc",
];

fn scene(spec: &str) -> Scene {
    load_scene(spec).unwrap_or_else(|e| panic!("{spec}: {e}"))
}

fn is_disc_object(scene: &Scene) -> bool {
    scene.object.discs.len() == 1
}

/// Crossing-number test of `p` in the closed polygon through the discs' centres.
fn inside_polygon(ring: &[Disc], p: &P2) -> bool {
    let mut inside = false;
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i].center(), ring[(i + 1) % n].center());
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            inside = !inside;
        }
    }
    inside
}

/// Straight interpolation of poses (theta linearly).
fn lerp(a: Pose, b: Pose, steps: usize) -> Vec<Pose> {
    (0..=steps)
        .map(|k| {
            let u = k as f64 / steps as f64;
            Pose::new(
                a.x + u * (b.x - a.x),
                a.y + u * (b.y - a.y),
                a.theta + u * (b.theta - a.theta),
            )
        })
        .collect()
}

/// The certified segment rule (METHOD.md section 6) on the ball model, with a safety factor:
/// consecutive poses move every object point less than 0.9 of their clearances' sum.
fn ball_path_is_free(scene: &Scene, path: &[Pose]) -> bool {
    let ball = BallModel::new(scene);
    let rho = scene
        .object
        .discs
        .iter()
        .map(|d| d.x.hypot(d.y) + d.r)
        .fold(0.0, f64::max);
    let clr: Vec<f64> = path.iter().map(|p| ball.signed_distance(p)).collect();
    clr.iter().all(|&c| c > 0.0)
        && path.windows(2).zip(clr.windows(2)).all(|(p, c)| {
            let motion =
                (p[0].x - p[1].x).hypot(p[0].y - p[1].y) + rho * (p[0].theta - p[1].theta).abs();
            motion < 0.9 * (c[0] + c[1])
        })
}

#[test]
fn every_probe_is_free_for_the_ball_model() {
    for spec in SPECS {
        let s = scene(spec);
        let ball = BallModel::new(&s);
        assert_eq!(s.probes.len(), 8, "{spec}");
        for p in &s.probes {
            let sd = ball.signed_distance(&p.pose);
            assert!(sd > 0.0, "{spec}: probe {} has clearance {sd}", p.name);
            assert!(s.bounds.contains(p.pose.x, p.pose.y), "{spec}: {}", p.name);
        }
    }
}

#[test]
fn designed_truth_and_its_premises() {
    for spec in SPECS {
        let s = scene(spec);
        let r = 0.5;
        let rooms = Discfield::rings(&s).expect("a discfield scene");
        assert_eq!(rooms.len(), 3, "{spec}");
        // Regions: each room its own bounded class, the outside unbounded.
        assert_eq!(s.truth.component_count(), 4, "{spec}");
        assert_eq!(s.truth.region("outside").map(|x| x.bounded), Some(false));
        for k in 1..=3 {
            let room = format!("room-{k}");
            assert_eq!(s.truth.region(&room).map(|x| x.bounded), Some(true));
            assert_eq!(s.truth.regions_connected(&room, "outside"), Some(false));
            for j in (k + 1)..=3 {
                let other = format!("room-{j}");
                assert_eq!(s.truth.regions_connected(&room, &other), Some(false));
            }
        }
        // The rings are the scene's first obstacle discs, in order.
        let ring_discs: Vec<Disc> = rooms.iter().flat_map(|(_, d)| d.clone()).collect();
        assert_eq!(
            &s.obstacles.explicit_discs[..ring_discs.len()],
            &ring_discs[..],
            "{spec}"
        );
        assert_eq!(s.obstacles.explicit_discs.len(), ring_discs.len() + 70);
        // Radii unequal.
        let (lo, hi) = s
            .obstacles
            .explicit_discs
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), d| {
                (lo.min(d.r), hi.max(d.r))
            });
        assert!(hi - lo > 0.5, "{spec}: radii in [{lo}, {hi}]");
        for (k, (c, ring)) in rooms.iter().enumerate() {
            let room = format!("room-{}", k + 1);
            // The gap inequality: the middle disc cannot pass between consecutive discs.
            for i in 0..ring.len() {
                let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
                let d = (a.center() - b.center()).norm();
                assert!(d < a.r + b.r + 2.0 * r, "{spec} {room}: pair {i}");
            }
            // Room probes inside the ring's polygon, every other probe outside it.
            for p in &s.probes {
                let q = P2::new(p.pose.x, p.pose.y);
                let mine = p.region.as_deref() == Some(room.as_str());
                assert_eq!(inside_polygon(ring, &q), mine, "{spec} {room}: {}", p.name);
            }
            // The two probes of the room: turn at the centre, then slide.
            let a = s.probe(&format!("{room}-a")).unwrap().pose;
            let b = s.probe(&format!("{room}-b")).unwrap().pose;
            assert_eq!((a.x, a.y), (c.x, c.y));
            let turned = Pose::new(a.x, a.y, b.theta);
            let mut path = lerp(a, turned, 200);
            path.extend(lerp(turned, b, 50));
            assert!(ball_path_is_free(&s, &path), "{spec} {room}");
        }
    }
}

/// The truth table, with a small budget for the ball-model searches across designed walls
/// (they cannot succeed; only their count makes the table slow).
fn table(s: &Scene) -> TruthTable {
    let t = truth_table(
        s,
        &TruthOptions {
            witness_designed_disconnected: WitnessOptions::default()
                .with_max_iterations(2000)
                .with_max_time(0.05),
            ..TruthOptions::default()
        },
    );
    assert!(t.conflicts.is_empty(), "{}: {:#?}", s.name, t.conflicts);
    assert!(t.ball_collisions.is_empty(), "{}", s.name);
    t
}

/// Runs `name` with `given`, prints its score (violations, completeness, build time), asserts
/// no soundness violation and returns the completeness.
fn run(s: &Scene, t: &TruthTable, name: &str, given: &[(&str, &str)]) -> f64 {
    let given: BTreeMap<String, String> = given
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let m = method(name).unwrap();
    let options = SolveOptions {
        threads: 2,
        volumes: false,
    };
    let run = solve(s, m.as_ref(), &given, &options)
        .unwrap_or_else(|e| panic!("{} {name} {given:?}: {e}", s.name));
    let sc = score(&run.report, t);
    eprintln!(
        "{} {name} {given:?}: violations {}, completeness {:?} (pairs {}/{}, cages {}/{}), \
         components {}/{:?}, build {:.0} ms",
        s.name,
        sc.soundness_violations,
        sc.completeness,
        sc.pairs_proved,
        sc.pairs_known_disconnected,
        sc.probes_proved_caged,
        sc.probes_known_caged,
        sc.components_found,
        sc.components_true,
        run.report
            .timing_ms
            .get("build")
            .copied()
            .unwrap_or(f64::NAN)
    );
    assert!(sc.violations.is_empty(), "{:#?}", sc.violations);
    sc.completeness.expect("designed-disconnected pairs")
}

// The stated resolution every method must prove the designed-disconnected pairs and cages at
// (completeness >= 0.95): the cells baseline at its defaults (min_cell 0.05 r; measured 1.0 on
// all four scenes, the bar scenes about 10 s each to build); the slice method at its defaults
// for the bar (eps 0.30 r) and at 1, 2 and 64 slices for the disc (measured 1.0 everywhere,
// builds of 3 to 30 ms; before issue 14's joins the bar scenes reached 0.8 and 0.47).
#[test]
fn cells_baseline_is_sound_and_complete() {
    for spec in SPECS {
        let s = scene(spec);
        let t = table(&s);
        let c = run(&s, &t, "cells", &[]);
        assert!(c >= 0.95, "{spec}: cells completeness {c}");
    }
}

#[test]
fn slice_method_is_sound_and_complete() {
    for spec in SPECS {
        let s = scene(spec);
        let t = table(&s);
        let settings: &[&[(&str, &str)]] = if is_disc_object(&s) {
            &[&[("slices", "1")], &[("slices", "2")], &[("slices", "64")]]
        } else {
            &[&[]]
        };
        for given in settings {
            let c = run(&s, &t, "slice", given);
            assert!(c >= 0.95, "{spec} {given:?}: slice completeness {c}");
        }
    }
}

// McCarthy at a stated resolution: the disc scenes only (its sampling needs 1e5 samples and
// more for the bar's rooms); sound everywhere, its completeness printed.
#[test]
fn mccarthy_is_sound_on_the_disc_scenes() {
    for spec in SPECS {
        let s = scene(spec);
        if !is_disc_object(&s) {
            continue;
        }
        let t = table(&s);
        run(&s, &t, "mccarthy", &[("samples", "20000")]);
    }
}
