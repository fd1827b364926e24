//! The McCarthy-style baseline end to end: ring cages built in code (solid and narrow gaps:
//! caged; wide gaps: never caged), the theta seam (a spinning cage, probes at theta near 0 and
//! near 2 pi, a synthetic complex where two pieces meet only across the seam), the families'
//! designed truth, volume bounds, parameters and determinism.

use cagebench::baselines::mccarthy::complex::{
    Complex, ComplexOptions, LiftedBox, LiftedLocation, LiftedPoints, Seam,
};
use cagebench::baselines::mccarthy::delaunay::Delaunay3;
use cagebench::baselines::mccarthy::{McCarthyMethod, McCarthyPrepared, McCarthySolution};
use cagebench::geometry::{Bounds, Disc, Pose};
use cagebench::method::{cage_verdict, CageVerdict, Location, Method, Solution};
use cagebench::scene::{
    CoverSettings, DesignedTruth, Object, Obstacles, Probe, ReferencePoint, Region, Scene,
    SceneSource,
};
use cagebench::solve::{solve, SolveOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

fn given(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// A ring of 60 obstacle discs of radius 1 on the circle of radius 6 (neighbours overlap, a
/// solid wall), with `removed` consecutive discs left out at two opposite places, around a bar
/// of three discs of radius 1 (thickness 2, radius 3 about G: it spins freely inside).
/// Removing 3 leaves gaps of 0.50, 5 leaves 1.71 (both narrower than the bar), 7 leaves 2.88.
fn ring_scene(removed: usize) -> Scene {
    let n = 60;
    let skip = |k: usize| (1..=removed).any(|d| k == d || k == 30 + d);
    let discs: Vec<Disc> = (0..n)
        .filter(|&k| !skip(k))
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            Disc::new(6.0 * a.cos(), 6.0 * a.sin(), 1.0)
        })
        .collect();
    let object = Object::from_input(
        vec![
            Disc::new(-2.0, 0.0, 1.0),
            Disc::new(0.0, 0.0, 1.0),
            Disc::new(2.0, 0.0, 1.0),
        ],
        None,
        None,
        ReferencePoint::Enclosing,
    );
    let caged = removed == 0 || 12.0 * (TAU * (removed + 1) as f64 / 120.0).sin() - 2.0 < 2.0;
    let probe = |name: &str, x: f64, y: f64, theta: f64, region: &str| Probe {
        name: name.into(),
        pose: Pose::new(x, y, theta),
        region: Some(region.into()),
    };
    Scene {
        name: format!("ring-removed-{removed}"),
        source: SceneSource::File {
            path: "built in code".into(),
        },
        bounds: Bounds::new(-9.0, -9.0, 9.0, 9.0),
        obstacles: Obstacles::new(vec![], discs, 1.0),
        object,
        cover: CoverSettings {
            obstacle_radius: 1.0,
            object_radius: 1.0,
        },
        probes: vec![
            probe("in-0", 0.0, 0.0, 0.3, "inside"),
            probe("in-low", 0.5, 0.0, 0.01, "inside"),
            probe("in-high", 0.5, 0.0, TAU - 0.01, "inside"),
            probe("out", 0.0, 9.5, 0.0, "outside"),
        ],
        truth: DesignedTruth {
            regions: vec![
                Region {
                    name: "inside".into(),
                    bounded: caged,
                },
                Region {
                    name: "outside".into(),
                    bounded: false,
                },
            ],
            connected: vec![],
        },
        warnings: vec![],
        known_paths: vec![],
        queries: vec![],
        designed_widths: vec![],
    }
}

fn build(scene: &Scene, pairs: &[(&str, &str)]) -> McCarthySolution {
    McCarthyPrepared::new(scene, &given(pairs))
        .expect("prepares")
        .build_solution(2)
        .expect("builds")
}

fn verdict(sol: &McCarthySolution, pose: Pose) -> CageVerdict {
    cage_verdict(sol, sol.locate(&pose))
}

/// Soundness against designed truth: no caged claim for a probe whose region can escape, no
/// two probes of connected regions in different components.
fn assert_sound(scene: &Scene, sol: &dyn Solution) {
    let classes = scene.truth.classes();
    let unbounded: Vec<usize> = scene
        .truth
        .regions
        .iter()
        .filter(|r| !r.bounded)
        .map(|r| classes[&r.name])
        .collect();
    let locs: Vec<Location> = scene.probes.iter().map(|p| sol.locate(&p.pose)).collect();
    for (p, &l) in scene.probes.iter().zip(&locs) {
        let Some(region) = &p.region else { continue };
        let escapes = unbounded.contains(&classes[region]);
        if escapes {
            assert_ne!(
                cage_verdict(sol, l),
                CageVerdict::Caged,
                "{}: probe {} of escaping region {region} claimed caged",
                scene.name,
                p.name
            );
        }
    }
    for (i, a) in scene.probes.iter().enumerate() {
        for (j, b) in scene.probes.iter().enumerate().skip(i + 1) {
            if let (Some(ra), Some(rb)) = (&a.region, &b.region) {
                if let (Location::Component(x), Location::Component(y)) = (locs[i], locs[j]) {
                    if classes[ra] == classes[rb] {
                        assert_eq!(
                            x, y,
                            "{}: {} and {} of connected regions separated",
                            scene.name, a.name, b.name
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn solid_ring_cages_a_spinning_bar_across_the_seam() {
    let scene = ring_scene(0);
    let sol = build(&scene, &[("samples", "30000")]);
    assert_sound(&scene, &sol);
    let low = sol.locate(&scene.probes[1].pose);
    let high = sol.locate(&scene.probes[2].pose);
    assert_eq!(low, high, "theta near 0 and near 2 pi are one component");
    for p in &scene.probes[..3] {
        assert_eq!(verdict(&sol, p.pose), CageVerdict::Caged, "{}", p.name);
    }
    // The same configuration given as theta + 2 pi.
    assert_eq!(sol.locate(&Pose::new(0.5, 0.0, 0.01 + TAU)), low);
    assert_eq!(verdict(&sol, scene.probes[3].pose), CageVerdict::MayEscape);
    // Volume: the bar spins freely while G is within 2 of the centre (volume 2 pi * pi 2^2);
    // the approximated component must contain that.
    let Location::Component(c) = low else {
        panic!("in collision")
    };
    let vb = sol.volume_bounds(c).expect("bounded component has bounds");
    let spin = TAU * std::f64::consts::PI * 4.0;
    assert!(
        vb.lower == 0.0 && vb.upper >= spin && vb.upper < TAU * 22.0 * 22.0,
        "{vb:?}"
    );
}

#[test]
fn open_seam_loses_the_spinning_cage() {
    // The cage is bounded only because theta wraps: treating the seam as an exit loses it.
    let scene = ring_scene(0);
    let sol = build(&scene, &[("samples", "30000"), ("seam", "open")]);
    assert_eq!(verdict(&sol, scene.probes[0].pose), CageVerdict::MayEscape);
}

#[test]
fn narrow_gaps_are_caged_with_enough_samples() {
    for removed in [3, 5] {
        let scene = ring_scene(removed);
        assert!(scene.truth.regions[0].bounded);
        let sol = build(&scene, &[("samples", "60000")]);
        assert_sound(&scene, &sol);
        assert_eq!(
            verdict(&sol, scene.probes[0].pose),
            CageVerdict::Caged,
            "removed {removed}"
        );
    }
}

#[test]
fn wide_gaps_are_never_caged() {
    let scene = ring_scene(7);
    assert!(!scene.truth.regions[0].bounded);
    for (n, seed) in [("5000", "0"), ("30000", "1"), ("60000", "2")] {
        let sol = build(&scene, &[("samples", n), ("seed", seed)]);
        assert_sound(&scene, &sol);
        for p in &scene.probes {
            assert_ne!(
                verdict(&sol, p.pose),
                CageVerdict::Caged,
                "{} with {n} samples",
                p.name
            );
        }
    }
}

/// Synthetic lifted complex on `[0, 1]^2 x [0, 1)` (period 1): free tubes around
/// `(0.5, 0.5)` for `z < 0.2` (piece A) and `z >= 0.8` (piece B), everything else blocked by
/// balls of 0.99 times the distance to the free set. A and B meet only across the seam. With
/// `channel`, A also has a free channel to the side `x = 1`.
fn seam_complex(channel: bool, seam: Seam) -> (Complex, LiftedBox) {
    let period = 1.0;
    let bx = LiftedBox {
        lo: [0.0, 0.0, -0.15],
        hi: [1.0, 1.0, period + 0.15],
        period,
    };
    let dist_to_free = |p: [f64; 3]| -> f64 {
        let mut best = f64::INFINITY;
        for shift in [-period, 0.0, period] {
            let z = p[2] + shift;
            let r = ((p[0] - 0.5).powi(2) + (p[1] - 0.5).powi(2)).sqrt();
            let dr = (r - 0.12).max(0.0);
            for (z0, z1) in [(0.0, 0.2), (0.8, 1.0)] {
                let dz = (z0 - z).max(z - z1).max(0.0);
                best = best.min((dr * dr + dz * dz).sqrt());
            }
            if channel {
                let dx = (0.5 - p[0]).max(0.0);
                let dy = ((p[1] - 0.5).abs() - 0.08).max(0.0);
                let dz = (0.05 - z).max(z - 0.15).max(0.0);
                best = best.min((dx * dx + dy * dy + dz * dz).sqrt());
            }
        }
        best
    };
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let pts: Vec<[f64; 3]> = (0..30000)
        .map(|_| {
            [
                rng.random::<f64>(),
                rng.random::<f64>(),
                rng.random::<f64>() * period,
            ]
        })
        .collect();
    let radii: Vec<f64> = pts.iter().map(|&p| 0.99 * dist_to_free(p)).collect();
    let corner_radii = bx.corners().map(|c| 0.99 * dist_to_free(c));
    let lp = LiftedPoints::with_seam_copies(pts, radii, &bx, corner_radii);
    let dt = Delaunay3::new(&lp.points, 3).expect("triangulates");
    let cx = Complex::build(dt, &lp, &bx, &ComplexOptions { seam, tol: 1e-12 });
    (cx, bx)
}

#[test]
fn seam_joins_pieces_that_meet_only_across_it() {
    let a = [0.5, 0.5, 0.1];
    let b = [0.5, 0.5, 0.9];
    // Closed tubes: A and B are one bounded component (a loop through the seam).
    let (cx, _) = seam_complex(false, Seam::Periodic);
    let (LiftedLocation::Component(ca), LiftedLocation::Component(cb)) =
        (cx.locate(&a), cx.locate(&b))
    else {
        panic!("tube centres are free");
    };
    assert_eq!(ca, cb, "A and B meet across the seam");
    assert!(
        cx.component(ca).unwrap().bounded,
        "the closed tube loop is bounded"
    );
    assert_eq!(cx.locate(&[0.5, 0.5, 0.5]), LiftedLocation::Covered);
    // With a channel from A to the side, B escapes too, but only through the seam.
    let (cx, _) = seam_complex(true, Seam::Periodic);
    let LiftedLocation::Component(cb) = cx.locate(&b) else {
        panic!()
    };
    assert_eq!(cb, cx.infinity(), "B escapes through A across the seam");
    // The open seam is weaker, never stronger.
    let (cx, _) = seam_complex(false, Seam::Open);
    let LiftedLocation::Component(ca) = cx.locate(&a) else {
        panic!()
    };
    assert_eq!(ca, cx.infinity());
}

#[test]
fn paper_r4_separates_the_rooms() {
    let scene = cagebench::families::load_scene("paper:R=4").expect("paper family");
    let run = solve(
        &scene,
        &McCarthyMethod::default(),
        &given(&[("samples", "50000")]),
        &SolveOptions::default(),
    )
    .expect("solves");
    assert_sound(&scene, run.solution.as_ref());
    let comp = |name: &str| {
        run.report
            .probes
            .iter()
            .find(|p| p.name == name)
            .and_then(|p| p.component)
            .expect("probe free")
    };
    assert_ne!(comp("r2a"), comp("r4a"), "regions 2 and 4 separated");
    assert!(run.solution.component(comp("r2a")).bounded);
    assert!(run.report.components_found >= 2);
    assert_eq!(run.report.stats["walk_fallbacks"], 0);
}

#[test]
fn default_ring_family_cages_the_inside() {
    let scene = cagebench::families::load_scene("ring").expect("ring family");
    let run = solve(
        &scene,
        &McCarthyMethod::default(),
        &BTreeMap::new(),
        &SolveOptions::default(),
    )
    .expect("solves");
    assert_sound(&scene, run.solution.as_ref());
    for p in &run.report.probes {
        if p.region.as_deref() == Some("inside") {
            assert_eq!(p.verdict, CageVerdict::Caged, "{}", p.name);
        }
    }
}

#[test]
fn no_soundness_violation_on_any_family() {
    // The default run: 8000 samples on every family (discfield's disc scenes have their own
    // McCarthy soundness test in tests/discfield.rs). CAGEBENCH_LONG_MCCARTHY=1 adds 30000
    // samples and discfield (about 3 minutes on 2 cores).
    let long = std::env::var_os("CAGEBENCH_LONG_MCCARTHY").is_some();
    let settings: &[(&str, &str)] = if long {
        &[("8000", "1"), ("30000", "2")]
    } else {
        &[("8000", "1")]
    };
    for fam in cagebench::families::families() {
        if fam.name() == "discfield" && !long {
            continue;
        }
        let scene = cagebench::families::load_scene(fam.name()).expect("default scene builds");
        for &(n, seed) in settings {
            let run = solve(
                &scene,
                &McCarthyMethod::default(),
                &given(&[("samples", n), ("seed", seed)]),
                &SolveOptions {
                    volumes: false,
                    ..SolveOptions::default()
                },
            )
            .expect("solves");
            assert_sound(&scene, run.solution.as_ref());
        }
    }
}

#[test]
fn parameters_are_checked_and_recorded() {
    let scene = ring_scene(0);
    let e = McCarthyPrepared::new(&scene, &given(&[("sample", "10")]))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("sample") && e.contains("samples"), "{e}");
    let e = McCarthyPrepared::new(&scene, &given(&[("sampler", "sobol")]))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("sampler") && e.contains("sobol"), "{e}");
    let e = McCarthyPrepared::new(&scene, &given(&[("samples", "0")]))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("samples"), "{e}");
    let p = McCarthyMethod::default()
        .prepare(&scene, &given(&[("sampler", "halton")]))
        .unwrap();
    let params = p.resolved_params();
    for k in [
        "samples",
        "seed",
        "sampler",
        "seam",
        "depth",
        "tolerance",
        "rho_lift",
        "seam_margin",
        "grow",
    ] {
        assert!(params.contains_key(k), "{k} missing from {params:?}");
    }
    let keys: Vec<&str> = McCarthyMethod::default()
        .parameters()
        .iter()
        .map(|s| s.key)
        .collect();
    assert_eq!(
        keys,
        [
            "samples",
            "seed",
            "sampler",
            "seam",
            "depth",
            "tolerance",
            "grow"
        ]
    );
}

#[test]
fn halton_and_pair_depth_are_sound_and_runs_are_deterministic() {
    let scene = ring_scene(7);
    for pairs in [
        [("sampler", "halton"), ("samples", "20000")],
        [("depth", "pair"), ("samples", "20000")],
    ] {
        let a = build(&scene, &pairs);
        assert_sound(&scene, &a);
        let b = build(&scene, &pairs);
        assert_eq!(a.stats(), b.stats());
    }
    let scene = ring_scene(0);
    let sol = build(&scene, &[("sampler", "halton"), ("samples", "30000")]);
    assert_eq!(verdict(&sol, scene.probes[0].pose), CageVerdict::Caged);
    // The pair bound certifies smaller balls than the union depth.
    let a = build(&scene, &[("samples", "20000")]);
    let b = build(&scene, &[("samples", "20000"), ("depth", "pair")]);
    assert!(a.stats()["covered_tetrahedra"].as_u64() >= b.stats()["covered_tetrahedra"].as_u64());
}
