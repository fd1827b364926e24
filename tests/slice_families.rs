//! The slice method against the designed truth of every registered family (default
//! parameters), in both modes, plus the independent checker on the paper scene.

use cagebench::families::{families, load_scene};
use cagebench::method::{CageVerdict, PairVerdict};
use cagebench::slice::{build_slice_solution, check, SliceMethod};
use cagebench::solve::{solve, SolveOptions};
use std::collections::BTreeMap;

#[test]
fn never_contradicts_designed_truth() {
    let fams = families();
    assert!(!fams.is_empty(), "no family registered");
    for fam in fams {
        let scene = load_scene(fam.name()).unwrap_or_else(|e| panic!("{}: {e}", fam.name()));
        for mode in ["tight", "paper"] {
            let mut given = BTreeMap::new();
            given.insert("mode".to_string(), mode.to_string());
            let run = match solve(
                &scene,
                &SliceMethod,
                &given,
                &SolveOptions {
                    threads: 2,
                    volumes: false,
                },
            ) {
                Ok(r) => r,
                Err(e) => {
                    // Refusals (e.g. a core that vanishes) are allowed, never wrong answers.
                    eprintln!("{} {mode}: refused: {e}", fam.name());
                    continue;
                }
            };
            let rep = &run.report;
            let region_of = |name: &str| scene.probe(name).and_then(|p| p.region.clone());
            for p in &rep.probes {
                if let Some(reg) = &p.region {
                    if let Some(r) = scene.truth.region(reg) {
                        assert!(
                            p.verdict != CageVerdict::Caged || r.bounded,
                            "{} {mode}: probe {} of unbounded region {reg} called caged",
                            fam.name(),
                            p.name
                        );
                    }
                }
            }
            for pr in &rep.pairs {
                if pr.verdict != PairVerdict::Disconnected {
                    continue;
                }
                if let (Some(a), Some(b)) = (region_of(&pr.a), region_of(&pr.b)) {
                    assert_ne!(
                        scene.truth.regions_connected(&a, &b),
                        Some(true),
                        "{} {mode}: designed-connected probes {} / {} certified disconnected",
                        fam.name(),
                        pr.a,
                        pr.b
                    );
                }
            }
            eprintln!(
                "{} {mode}: slices {} components_found {}",
                fam.name(),
                rep.params["slices"],
                rep.components_found
            );
        }
    }
}

#[test]
fn paper_scene_passes_the_checker() {
    let Ok(scene) = load_scene("paper:R=10") else {
        eprintln!("paper family not registered");
        return;
    };
    let sol = build_slice_solution(&scene, &BTreeMap::new(), 2).unwrap();
    let mut problems = check::check_graph(&sol);
    for k in (0..sol.slice_count()).step_by(7) {
        problems.extend(check::check_cells(&sol.slice_cells(k).unwrap(), 12));
        problems.extend(check::check_holes(&sol, k));
    }
    let tol = SliceMethod::settings(&scene, &BTreeMap::new()).unwrap().tol;
    problems.extend(check::check_collisions(
        &sol,
        &scene.obstacles.discs,
        &scene.object.discs,
        scene.bounds.to_array(),
        2000,
        3,
        tol,
    ));
    assert!(
        problems.is_empty(),
        "{:#?}",
        &problems[..problems.len().min(5)]
    );
}
