//! Soundness property: on random scenes of every registered family (random parameters near
//! the defaults, random extra probes), no certified claim of any registered method contradicts
//! a checked witness or designed truth, and no checked polygon witness contradicts designed
//! truth.
//!
//! The CI run uses a fixed proptest seed and few cases. The long run:
//! `CAGEBENCH_LONG_PROPTEST=1 cargo test --release --test soundness_props` (more cases, a
//! different fixed seed per value: `CAGEBENCH_LONG_PROPTEST=<seed>`). Every failure the long
//! run finds becomes a named regression test below.

use cagebench::families::{build_family, families};
use cagebench::geometry::Pose;
use cagebench::scene::{Probe, Scene};
use cagebench::solve::{methods, solve, SolveOptions};
use cagebench::truth::{score, truth_table, TruthOptions, WitnessOptions};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed, TestRunner};
use std::collections::BTreeMap;

/// The families these generic runs draw from: every registered family but `discfield`, whose
/// default bar scene costs the cells baseline about 10 s per build; `tests/discfield.rs` scores
/// every method on it, with its truth premises checked, instead.
fn light_families() -> Vec<Box<dyn cagebench::families::Family>> {
    families()
        .into_iter()
        .filter(|f| f.name() != "discfield")
        .collect()
}

/// A scene spec of family `f` with every float parameter scaled by a factor in [0.85, 1.15]
/// (picked by `u`) and a `seed` parameter, when the family has one, set to `seed`.
fn random_spec(f: usize, u: &[f64], seed: u64) -> String {
    let fams = light_families();
    let fam = &fams[f % fams.len()];
    let mut parts = Vec::new();
    for (k, p) in fam.parameters().iter().enumerate() {
        if p.key == "seed" {
            parts.push(format!("seed={seed}"));
        } else if p.default.contains('.') || p.default.contains('e') {
            if let Ok(x) = p.default.parse::<f64>() {
                let s = 0.85 + 0.3 * u[k % u.len()];
                parts.push(format!("{}={}", p.key, x * s));
            }
        }
    }
    if parts.is_empty() {
        fam.name().to_string()
    } else {
        format!("{}:{}", fam.name(), parts.join(","))
    }
}

/// Adds random probes (no designed region) inside the scene bounds.
fn with_random_probes(mut scene: Scene, probes: &[(f64, f64, f64)]) -> Scene {
    let b = scene.bounds;
    for (i, &(u, v, th)) in probes.iter().enumerate() {
        scene.probes.push(Probe {
            name: format!("random-{i}"),
            pose: Pose::new(b.xmin + u * b.width(), b.ymin + v * b.height(), th),
            region: None,
        });
    }
    scene
}

fn truth_options() -> TruthOptions {
    TruthOptions {
        witness: WitnessOptions {
            max_iterations: 20_000,
            max_time: 0.3,
            ..WitnessOptions::default()
        },
        witness_designed_disconnected: WitnessOptions {
            max_iterations: 3_000,
            max_time: 0.05,
            ..WitnessOptions::default()
        },
        search_designed_disconnected: true,
        ..TruthOptions::default()
    }
}

/// Runs every method on `scene` and returns every soundness violation, named.
fn violations(scene: &Scene) -> Vec<String> {
    let truth = truth_table(scene, &truth_options());
    let mut out: Vec<String> = truth
        .conflicts
        .iter()
        .map(|c| format!("{}: truth conflict: {c}", scene.name))
        .collect();
    for m in methods() {
        let run = match solve(
            scene,
            m.as_ref(),
            &BTreeMap::new(),
            &SolveOptions {
                volumes: false,
                ..SolveOptions::default()
            },
        ) {
            Ok(r) => r,
            // A method may refuse a scene (e.g. eps too large for its discs): no claim made.
            Err(_) => continue,
        };
        let s = score(&run.report, &truth);
        out.extend(
            s.violations
                .iter()
                .map(|v| format!("{} / {}: {v}", scene.name, m.name())),
        );
    }
    out
}

fn config(half: u64) -> Config {
    let long = std::env::var("CAGEBENCH_LONG_PROPTEST").ok();
    let seed = long
        .as_deref()
        .and_then(|s| s.parse::<u64>().ok())
        .unwrap_or(0x5eed_ca9e)
        .wrapping_add(half);
    Config {
        cases: if long.is_some() { 32 } else { 2 },
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        max_shrink_iters: 8,
        ..Config::default()
    }
}

/// The random property, in two halves with their own fixed seeds so that each stays short
/// (the default run: 2 + 2 cases).
fn random_scenes_property(half: u64) {
    let n = light_families().len();
    assert!(n > 0, "no family registered");
    let mut runner = TestRunner::new(config(half));
    let strategy = (
        0..n,
        proptest::collection::vec(0.0f64..1.0, 8),
        0u64..1000,
        proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..std::f64::consts::TAU), 3),
    );
    let result = runner.run(&strategy, |(f, u, seed, probes)| {
        let spec = random_spec(f, &u, seed);
        // Out-of-range parameter draws are rejected by the family: not a test case.
        let Ok(scene) = build_family(&spec) else {
            return Ok(());
        };
        let scene = with_random_probes(scene, &probes);
        let v = violations(&scene);
        prop_assert!(v.is_empty(), "{spec}: {v:#?}");
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn no_method_contradicts_a_checked_witness() {
    random_scenes_property(0);
}

#[test]
fn no_method_contradicts_a_checked_witness_second_seed() {
    random_scenes_property(1);
}

/// Every family at its defaults, every method: the fixed, named baseline of the property
/// (one test per family, so that they run side by side and each stays short).
fn family_defaults_have_no_violations(name: &str) {
    let f = light_families()
        .into_iter()
        .find(|f| f.name() == name)
        .unwrap_or_else(|| panic!("family {name} not registered"));
    let scene = build_family(f.name()).unwrap();
    let v = violations(&scene);
    assert!(v.is_empty(), "{}: {v:#?}", f.name());
}

#[test]
fn every_light_family_has_a_defaults_test() {
    let tested = ["paper", "ring", "corridor", "ladder", "maze", "slot"];
    for f in light_families() {
        assert!(
            tested.contains(&f.name()),
            "add a defaults test for {}",
            f.name()
        );
    }
}

#[test]
fn paper_defaults_have_no_violations() {
    family_defaults_have_no_violations("paper");
}

#[test]
fn ring_defaults_have_no_violations() {
    family_defaults_have_no_violations("ring");
}

#[test]
fn corridor_defaults_have_no_violations() {
    family_defaults_have_no_violations("corridor");
}

#[test]
fn ladder_defaults_have_no_violations() {
    family_defaults_have_no_violations("ladder");
}

#[test]
fn maze_defaults_have_no_violations() {
    family_defaults_have_no_violations("maze");
}

#[test]
fn slot_defaults_have_no_violations() {
    family_defaults_have_no_violations("slot");
}
