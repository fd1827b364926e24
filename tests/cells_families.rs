//! The cell decomposition on the registered scene families, through `solve`: no certified
//! answer contradicts the designed truth, `ring` is caged, `paper:R=4` separates components.

use cagebench::baselines::cells::CellMethod;
use cagebench::families::load_scene;
use cagebench::method::{CageVerdict, PairVerdict};
use cagebench::scene::Scene;
use cagebench::solve::{solve, Report, SolveOptions};
use std::collections::BTreeMap;

fn run(spec: &str, pairs: &[(&str, &str)]) -> (Scene, Report) {
    let scene = load_scene(spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
    let given: BTreeMap<String, String> = pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let options = SolveOptions {
        threads: 2,
        ..SolveOptions::default()
    };
    let run = solve(&scene, &CellMethod::default(), &given, &options)
        .unwrap_or_else(|e| panic!("{spec}: {e}"));
    (scene, run.report)
}

/// Every certified answer agrees with the designed truth; returns the number of certified
/// answers checked.
fn check_against_truth(scene: &Scene, report: &Report) -> usize {
    let truth = &scene.truth;
    let region = |name: &str| scene.probe(name).and_then(|p| p.region.clone());
    let mut certified = 0;
    for p in &report.probes {
        let Some(r) = &p.region else { continue };
        assert_ne!(
            p.verdict,
            CageVerdict::Collision,
            "{}: probe {} lies in designed free region {r} but was located in collision",
            scene.name,
            p.name
        );
        if p.verdict == CageVerdict::Caged {
            certified += 1;
            let bounded = truth.region(r).map(|x| x.bounded);
            assert_eq!(
                bounded,
                Some(true),
                "{}: probe {} caged, but region {r} is not designed bounded",
                scene.name,
                p.name
            );
        }
    }
    for pair in &report.pairs {
        if pair.verdict != PairVerdict::Disconnected {
            continue;
        }
        let (Some(a), Some(b)) = (region(&pair.a), region(&pair.b)) else {
            continue;
        };
        certified += 1;
        assert_eq!(
            truth.regions_connected(&a, &b),
            Some(false),
            "{}: {} and {} proved disconnected, but regions {a} and {b} are designed connected",
            scene.name,
            pair.a,
            pair.b
        );
    }
    certified
}

#[test]
fn ring_default_is_caged() {
    let (scene, report) = run("ring", &[]);
    check_against_truth(&scene, &report);
    let inside: Vec<_> = report
        .probes
        .iter()
        .filter(|p| p.region.as_deref() == Some("inside"))
        .collect();
    assert!(!inside.is_empty());
    for p in inside {
        assert_eq!(p.verdict, CageVerdict::Caged, "{}", p.name);
    }
    for c in report.components.iter().filter(|c| c.bounded) {
        let (lo, hi) = (c.volume_lower.unwrap(), c.volume_upper.unwrap());
        assert!(0.0 < lo && lo <= hi, "{lo} {hi}");
    }
}

#[test]
fn paper_r4_separates_components() {
    let (scene, report) = run("paper:R=4", &[]);
    let certified = check_against_truth(&scene, &report);
    assert!(report.components_found >= 2, "{}", report.components_found);
    assert!(certified > 0);
    assert!(report.stats["full"].as_u64().unwrap() > 0);
    assert!(report.timing_ms.contains_key("subdivide") && report.timing_ms.contains_key("connect"));
}

#[test]
fn no_family_is_contradicted_at_any_cell_size() {
    let specs = [
        "ring",
        "ring:gap=3",
        "ring:gaps=0",
        "corridor",
        "corridor:kappa=0.5",
        "ladder",
        "ladder:length=10",
        "paper:R=10",
        "maze:size=2",
    ];
    let mut certified = 0;
    for spec in specs {
        for m in ["0.4", "0.15"] {
            let (scene, report) = run(spec, &[("min_cell", m)]);
            certified += check_against_truth(&scene, &report);
        }
    }
    assert!(certified > 20, "{certified}");
}

#[test]
fn polygon_geometry_on_the_paper_scene() {
    let (scene, report) = run(
        "paper:R=10",
        &[("geometry", "polygons"), ("min_cell", "0.1")],
    );
    check_against_truth(&scene, &report);
    assert_eq!(report.params["free_geometry"].to_string(), "polygons");
}

#[test]
fn witnesses_never_contradict_the_cells() {
    use cagebench::truth::{score, table::truth_table, table::TruthOptions};
    for (spec, m) in [
        ("ring:gap=1.8", "0.05"),
        ("paper:R=4", "0.05"),
        ("corridor", "0.3"),
    ] {
        let (scene, report) = run(spec, &[("min_cell", m)]);
        let table = truth_table(&scene, &TruthOptions::default());
        let s = score(&report, &table);
        assert_eq!(s.soundness_violations, 0, "{spec}: {:?}", s.violations);
    }
}
