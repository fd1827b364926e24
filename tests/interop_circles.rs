//! OMPL's circle-scene format (`id x y r` after two header lines, queries `id: start: x y` /
//! `id: goal: x y`) as a scene whose query pairs are the only pairs the truth table and the
//! score look at.

use cagebench::families::load_scene;
use cagebench::method::PairVerdict;
use cagebench::solve::{method, solve, SolveOptions};
use cagebench::truth::{score, truth_table, TruthOptions, TruthStatus};
use std::path::{Path, PathBuf};

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/circles/circle_obstacles.txt")
}

#[test]
fn circle_scene_loads_with_its_queries() {
    let s = load_scene(fixture().to_str().unwrap()).unwrap();
    assert_eq!(s.obstacles.explicit_discs.len(), 24);
    assert_eq!(s.obstacles.discs.len(), 24);
    assert!(s.obstacles.polygons.is_empty());
    assert_eq!(s.object.discs.len(), 1);
    assert!((s.object.discs[0].r - 0.02).abs() < 1e-15);
    let names: Vec<&str> = s.probes.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["q0_start", "q0_goal", "q1_start", "q1_goal"]);
    assert_eq!(s.queries.len(), 2);
    // r can be set
    let s2 = load_scene(&format!("{}:r=0.5", fixture().display())).unwrap();
    assert_eq!(s2.object.discs[0].r, 0.5);
    assert!(load_scene(&format!("{}:R=1", fixture().display())).is_err());
}

#[test]
fn only_the_query_pairs_are_scored() {
    let s = load_scene(fixture().to_str().unwrap()).unwrap();
    let m = method("slice").unwrap();
    let run = solve(
        &s,
        m.as_ref(),
        &Default::default(),
        &SolveOptions {
            threads: 1,
            volumes: false,
        },
    )
    .unwrap();
    let table = truth_table(&s, &TruthOptions::default());
    assert_eq!(table.pairs.len(), 2, "{:?}", table.pairs);
    let q1 = table.pair("q1_start", "q1_goal").unwrap();
    assert_eq!(q1.status, TruthStatus::Connected);
    let v = |a: &str, b: &str| {
        run.report
            .pairs
            .iter()
            .find(|p| p.a == a && p.b == b)
            .unwrap()
            .verdict
    };
    assert_eq!(v("q0_start", "q0_goal"), PairVerdict::Disconnected);
    assert_ne!(v("q1_start", "q1_goal"), PairVerdict::Disconnected);
    let sc = score(&run.report, &table);
    assert_eq!(sc.soundness_violations, 0, "{:?}", sc.violations);
}

#[test]
fn bad_circle_files_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.txt");
    std::fs::write(&p, "units: meter\n x y r\n1 0 0 -2\n").unwrap();
    let e = load_scene(p.to_str().unwrap())
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("c.txt") && e.contains("line 3") && e.contains("positive"),
        "{e}"
    );
    std::fs::write(&p, "units: meter\n x y r\n1 0 0 2\n0: start: 5 5\n").unwrap();
    let e = load_scene(p.to_str().unwrap())
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.contains("c.txt") && e.contains("no goal"), "{e}");
    std::fs::write(
        &p,
        "units: meter\n x y r\n1 0 0 2\n0: start: 5 5\n0: goal: 9 x\n",
    )
    .unwrap();
    let e = load_scene(p.to_str().unwrap())
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(e.contains("c.txt") && e.contains("line 5"), "{e}");
}
