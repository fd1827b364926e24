//! Completeness of the slice method's cross-slice joins (issue 14): regions of adjacent slices
//! that only touch, along a blocked edge or at a point, or along a blocked hull edge, are not
//! joined (METHOD.md 2.5, 5b). For an object of one disc every slice is the same, so what the
//! method proves must not depend on the slice count.

use cagebench::families::load_scene;
use cagebench::method::{CageVerdict, PairVerdict};
use cagebench::scene::Scene;
use cagebench::slice::{build_slice_solution, check};
use cagebench::solve::{method, solve, SolveOptions};
use std::collections::BTreeMap;

fn verdicts(scene: &Scene, slices: usize) -> (Vec<CageVerdict>, Vec<PairVerdict>) {
    let m = method("slice").unwrap();
    let given: BTreeMap<String, String> = [("slices".to_string(), slices.to_string())].into();
    let r = solve(
        scene,
        m.as_ref(),
        &given,
        &SolveOptions {
            volumes: false,
            ..SolveOptions::default()
        },
    )
    .unwrap()
    .report;
    (
        r.probes.iter().map(|p| p.verdict).collect(),
        r.pairs.iter().map(|p| p.verdict).collect(),
    )
}

#[test]
fn a_disc_object_proves_the_same_at_every_slice_count() {
    for spec in [
        "scenarios/discs-only.toml",
        "slot:kappa=-1e-3,discs=1",
        "slot:kappa=-0.05,discs=1,jitter=0.3,seed=3",
    ] {
        let scene = load_scene(spec).unwrap();
        let one = verdicts(&scene, 1);
        assert!(
            one.0.contains(&CageVerdict::Caged),
            "{spec}: one slice proves a cage"
        );
        for s in [2, 3, 7, 64, 1000] {
            assert_eq!(verdicts(&scene, s), one, "{spec}: {s} slices");
        }
        // Every skipped join re-checked by the independent checker.
        for s in [2, 3, 7] {
            let given: BTreeMap<String, String> = [("slices".to_string(), s.to_string())].into();
            let sol = build_slice_solution(&scene, &given, 1).unwrap();
            let problems = check::check_graph(&sol);
            assert!(
                problems.is_empty(),
                "{spec} {s}: {:#?}",
                &problems[..problems.len().min(3)]
            );
        }
    }
}
