//! Cross-checks of the slice method's volume bounds (issue 16, METHOD.md section 3): nested
//! refinement, an independent seeded Monte-Carlo estimate, identical bounds across thread
//! counts, and agreement with the cells baseline on the same components.
//!
//! Fast by default (each test under 10 s in release). The full cross-check against the cells
//! baseline on every scene of `scenarios/suites/methods.toml` (slice at eps 0.30 r and 0.15 r,
//! `volume_refine` 1 and 3) took 12 minutes on a shared 2-core machine with the first bounds
//! of issue 16, and 159 s of tests (3.5 min with the build) with the swept-band bounds on
//! 2026-12-21 (machine shared with a niced mutants shard):
//!
//! ```text
//! CAGEBENCH_LONG_VOLUME=1 cargo test --release --test volume_bounds
//! ```

use cagebench::families::build_family;
use cagebench::geometry::Pose;
use cagebench::method::{Location, ParamValue, Solution};
use cagebench::scene::Scene;
use cagebench::slice::build_slice_solution;
use cagebench::solve::{method, solve, Report, SolveOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::TAU;

fn params(kv: &[(&str, &str)]) -> BTreeMap<String, String> {
    kv.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn run(scene: &Scene, name: &str, kv: &[(&str, &str)], threads: usize) -> Report {
    let m = method(name).expect("registered method");
    let opts = SolveOptions {
        threads,
        volumes: true,
    };
    solve(scene, m.as_ref(), &params(kv), &opts)
        .expect("solves")
        .report
}

/// Bounded components with volume bounds: probe names -> (lower, upper).
fn intervals(r: &Report) -> Vec<(BTreeSet<String>, f64, f64)> {
    r.components
        .iter()
        .filter(|c| c.bounded)
        .filter_map(|c| {
            Some((
                c.probes.iter().cloned().collect(),
                c.volume_lower?,
                c.volume_upper?,
            ))
        })
        .collect()
}

/// The slice and cells intervals of every component with the same probes intersect; a slice
/// component that holds several cells components has an upper bound at least their lowers'
/// sum. Returns how many pairs were compared.
fn cross_check(spec: &str, slice: &[(&str, &str)], cells: &[(&str, &str)]) -> usize {
    let scene = build_family(spec).expect("family scene");
    let s = intervals(&run(&scene, "slice", slice, 1));
    let c = intervals(&run(&scene, "cells", cells, 1));
    let mut compared = 0;
    for (probes, lo, hi) in &s {
        assert!(0.0 <= *lo && lo <= hi, "{spec}: {probes:?} [{lo}, {hi}]");
        let inside: Vec<_> = c.iter().filter(|(p, ..)| p.is_subset(probes)).collect();
        if let [(p, clo, chi)] = inside[..] {
            if p == probes {
                assert!(
                    lo <= chi && clo <= hi,
                    "{spec} {probes:?}: slice [{lo}, {hi}] and cells [{clo}, {chi}] are disjoint"
                );
                compared += 1;
                continue;
            }
        }
        if !inside.is_empty() {
            let sum: f64 = inside.iter().map(|(_, l, _)| l).sum();
            assert!(
                *hi >= sum,
                "{spec} {probes:?}: slice upper {hi} below the cells lowers' sum {sum}"
            );
            compared += 1;
        }
    }
    compared
}

#[test]
fn slice_and_cells_intervals_intersect_on_a_ring_cage() {
    // A coarse cells run (its interval is wide but certified) keeps this fast.
    let n = cross_check("ring", &[], &[("min_cell", "0.2")]);
    assert!(n >= 1);
}

#[test]
fn slice_and_cells_intervals_intersect_on_the_methods_suite() {
    if std::env::var("CAGEBENCH_LONG_VOLUME").is_err() {
        eprintln!("skipped: set CAGEBENCH_LONG_VOLUME=1");
        return;
    }
    let scenes = [
        "ring",
        "corridor:kappa=-0.5",
        "corridor:kappa=0.5",
        "ladder",
        "paper:R=4",
        "discfield",
    ];
    for spec in scenes {
        let mut n = 0;
        for eps in ["0.30", "0.15"] {
            for refine in ["1", "3"] {
                n += cross_check(spec, &[("eps_frac", eps), ("volume_refine", refine)], &[]);
            }
        }
        assert!(n >= 1, "{spec}: no component compared");
    }
}

fn bounds_at(scene: &Scene, refine: u32, threads: usize) -> Vec<(usize, f64, f64)> {
    let sol = build_slice_solution(
        scene,
        &params(&[("volume_refine", &refine.to_string())]),
        threads,
    )
    .expect("builds");
    let mut ids: Vec<usize> = scene
        .probes
        .iter()
        .filter_map(|p| match sol.locate(&p.pose) {
            Location::Component(c) if sol.component(c).bounded => Some(c),
            _ => None,
        })
        .collect();
    ids.sort();
    ids.dedup();
    ids.into_iter()
        .map(|c| {
            let v = sol.volume_bounds(c).expect("bounded component has bounds");
            (c, v.lower, v.upper)
        })
        .collect()
}

#[test]
fn refining_never_widens_the_interval() {
    let scene = build_family("discfield").expect("scene");
    let levels: Vec<_> = (0..=4).map(|l| bounds_at(&scene, l, 1)).collect();
    assert!(!levels[0].is_empty());
    for w in levels.windows(2) {
        for (a, b) in w[0].iter().zip(&w[1]) {
            assert_eq!(a.0, b.0);
            assert!(b.1 >= a.1 && b.2 <= a.2, "{a:?} -> {b:?}");
        }
    }
    // And it does tighten: the finest level's relative gap is well below the coarsest's.
    for (a, b) in levels[0].iter().zip(&levels[4]) {
        assert!(
            (b.2 - b.1) / b.1 < 0.5 * (a.2 - a.1) / a.1,
            "{a:?} -> {b:?}"
        );
    }
}

#[test]
fn bounds_are_identical_across_thread_counts() {
    let scene = build_family("paper:R=4").expect("scene");
    let one = run(&scene, "slice", &[], 1);
    let two = run(&scene, "slice", &[], 2);
    let key = |r: &Report| {
        let mut v: Vec<_> = r
            .components
            .iter()
            .map(|c| {
                (
                    c.probes.clone(),
                    c.volume_lower.map(f64::to_bits),
                    c.volume_upper.map(f64::to_bits),
                )
            })
            .collect();
        v.sort();
        v
    };
    assert_eq!(key(&one), key(&two));
    assert!(one.components.iter().any(|c| c.volume_lower.is_some()));
}

/// Ball-model signed distance by brute force over every disc pair (not the R-tree).
fn brute_clearance(scene: &Scene, pose: &Pose) -> f64 {
    let (s, c) = pose.theta.sin_cos();
    let mut best = f64::INFINITY;
    for o in &scene.object.discs {
        let x = pose.x + c * o.x - s * o.y;
        let y = pose.y + s * o.x + c * o.y;
        for d in &scene.obstacles.discs {
            best = best.min(((x - d.x).powi(2) + (y - d.y).powi(2)).sqrt() - o.r - d.r);
        }
    }
    best
}

/// A seeded Monte-Carlo estimate of each bounded component's ball-model free volume, with
/// samples in the component's bounding box attributed by `locate`: it must lie inside the
/// interval up to 4 standard deviations. At `volume_refine = 3` the interval is tight enough
/// (ratio about 1.1) that a bound off by a few percent fails.
#[test]
fn monte_carlo_volume_lies_inside_the_interval() {
    let scene = build_family("discfield").expect("scene");
    let sol = build_slice_solution(&scene, &params(&[("volume_refine", "3")]), 1).expect("builds");
    let mut ids = BTreeSet::new();
    for p in &scene.probes {
        if let Location::Component(c) = sol.locate(&p.pose) {
            if sol.component(c).bounded {
                ids.insert(c);
            }
        }
    }
    assert!(!ids.is_empty());
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    for id in ids {
        // The component's bounding box over every slice's free triangles.
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for k in 0..sol.slice_count() {
            let sl = sol.partition().slices[k];
            let view = sol.slice_view(0.5 * (sl.lo + sl.hi));
            for t in view.free_triangles.iter().filter(|t| t.component == id) {
                for v in t.p {
                    x0 = x0.min(v[0]);
                    y0 = y0.min(v[1]);
                    x1 = x1.max(v[0]);
                    y1 = y1.max(v[1]);
                }
            }
        }
        let boxv = (x1 - x0) * (y1 - y0) * TAU;
        let n = 200_000;
        let mut hits = 0u32;
        for _ in 0..n {
            let pose = Pose::new(
                rng.random_range(x0..x1),
                rng.random_range(y0..y1),
                rng.random_range(0.0..TAU),
            );
            if brute_clearance(&scene, &pose) >= 0.0 && sol.locate(&pose) == Location::Component(id)
            {
                hits += 1;
            }
        }
        let p = hits as f64 / n as f64;
        let est = p * boxv;
        let sd = (p * (1.0 - p) / n as f64).sqrt() * boxv;
        let v = sol.volume_bounds(id).expect("bounds");
        eprintln!(
            "component {id}: Monte-Carlo {est:.3} +- {sd:.3}, bounds [{:.3}, {:.3}]",
            v.lower, v.upper
        );
        assert!(v.upper / v.lower < 1.2, "{v:?}");
        assert!(
            v.lower - 4.0 * sd <= est && est <= v.upper + 4.0 * sd,
            "component {id}: Monte-Carlo {est} +- {sd} outside [{}, {}]",
            v.lower,
            v.upper
        );
    }
}

#[test]
fn refine_level_is_checked_and_echoed() {
    let scene = build_family("ring").expect("scene");
    let m = method("slice").unwrap();
    let err = m
        .prepare(&scene, &params(&[("volume_refine", "11")]))
        .err()
        .expect("refused");
    assert!(err.to_string().contains("volume_refine"), "{err}");
    let r = run(&scene, "slice", &[("volume_refine", "2")], 1);
    assert_eq!(r.params.get("volume_refine"), Some(&ParamValue::Int(2)));
}
