//! OMPL.app planar problems as scenes: loading the fixture, checking its shipped path as a
//! witness, solving it, and every bad-input case named.

use cagebench::geometry::{Polygon, Pose, P2};
use cagebench::interop::ompl_problem::{check_solution, load_ompl_problem, OmplProblem};
use cagebench::method::PairVerdict;
use cagebench::solve::{method, solve, SolveOptions};
use cagebench::truth::{check_path, Geometry};
use std::path::{Path, PathBuf};

fn fixture_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/ompl")
}

fn load() -> OmplProblem {
    load_ompl_problem(&fixture_dir().join("planar.cfg"), None).expect("fixture loads")
}

/// A copy of the fixture folder, for bad-input variants.
fn copy_fixture() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for f in [
        "planar.cfg",
        "planar.path",
        "planar_robot.dae",
        "planar_world.dae",
    ] {
        std::fs::copy(fixture_dir().join(f), dir.path().join(f)).unwrap();
    }
    dir
}

fn err_of(dir: &Path) -> String {
    load_ompl_problem(&dir.join("planar.cfg"), None)
        .map(|_| ())
        .expect_err("bad input must fail")
        .to_string()
}

fn edit(dir: &Path, file: &str, from: &str, to: &str) {
    let p = dir.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains(from), "fixture {file} lacks `{from}`");
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
}

fn has_rect(p: &Polygon, xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> bool {
    let b = p.bounds();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    p.len() == 4
        && close(b.xmin, xmin)
        && close(b.ymin, ymin)
        && close(b.xmax, xmax)
        && close(b.ymax, ymax)
        && close(p.area(), (xmax - xmin) * (ymax - ymin))
}

#[test]
fn fixture_gives_sane_polygons() {
    let pr = load();
    let s = &pr.scene;
    assert_eq!(s.obstacles.polygons.len(), 3, "{:?}", s.obstacles.polygons);
    // the node matrices scale the unit box to 2 x 4 and place it; Y_UP keeps x-y as the plane
    assert!(s
        .obstacles
        .polygons
        .iter()
        .any(|p| has_rect(p, 4.0, 0.0, 6.0, 4.0)));
    assert!(s
        .obstacles
        .polygons
        .iter()
        .any(|p| has_rect(p, 4.0, 6.0, 6.0, 10.0)));
    // the <rotate> 45 deg diamond (from a <polylist>) of side 1 centred at (8.5, 2)
    let diamond = s
        .obstacles
        .polygons
        .iter()
        .find(|p| p.contains(&P2::new(8.5, 2.0)))
        .expect("diamond");
    assert_eq!(diamond.len(), 4);
    assert!((diamond.area() - 1.0).abs() < 1e-9);
    assert!((diamond.bounds().width() - 2f64.sqrt()).abs() < 1e-9);
    for p in &s.obstacles.polygons {
        assert!(p.is_valid());
    }
    // Z_UP robot: (x, y, z) -> (x, z, -y), plane (x, z) of the file: 1 x 0.4, G at its centre
    let robot = s.object.polygon.as_ref().unwrap();
    assert!(has_rect(robot, -0.5, -0.2, 0.5, 0.2), "{robot:?}");
    assert!((s.object.origin_in_input[0] - 0.5).abs() < 1e-9);
    assert!(s.object.origin_in_input[1].abs() < 1e-9);
    // default radii: a quarter of the robot's width
    assert!((s.cover.object_radius - 0.1).abs() < 1e-12);
    assert!((s.cover.obstacle_radius - 0.1).abs() < 1e-12);
    assert!(!s.object.discs.is_empty() && s.obstacles.discs.len() > 3);
    // probes are poses of G: OMPL start (1.5, 2, pi/2) of the mesh origin -> G = (1.5, 2.5)
    let start = s.probe("start").unwrap();
    assert!((start.pose.x - 1.5).abs() < 1e-9 && (start.pose.y - 2.5).abs() < 1e-9);
    assert!(start.region.is_none());
    let goal = s.probe("goal").unwrap();
    assert!((goal.pose.x - 7.5).abs() < 1e-9 && (goal.pose.y - 8.5).abs() < 1e-9);
    assert!(s.bounds.contains(0.0, 0.0) && s.bounds.contains(10.0, 10.0));
}

#[test]
fn explicit_cover_radii_are_used() {
    let pr = load_ompl_problem(&fixture_dir().join("planar.cfg"), Some((0.3, 0.05))).unwrap();
    assert_eq!(pr.scene.cover.obstacle_radius, 0.3);
    assert_eq!(pr.scene.cover.object_radius, 0.05);
    assert!(pr.scene.object.discs.iter().all(|d| d.r == 0.05));
}

#[test]
fn shipped_path_is_a_witness_for_both_geometries() {
    let pr = load();
    let sol = pr.solution.as_ref().expect("planar.path is read");
    assert_eq!(sol.len(), 31);
    let report = check_solution(&pr).unwrap();
    eprintln!("{}", serde_json::to_string(&report).unwrap());
    assert!(report.file.ends_with("planar.path"));
    assert!(report.polygons.valid, "{:?}", report.polygons.failure);
    assert!(report.ball.valid, "{:?}", report.ball.failure);
    assert!(report.is_witness());
    assert!(report.start_clearance.iter().all(|&c| c > 0.0));
    assert!(report.goal_clearance.iter().all(|&c| c > 0.0));
    for g in [Geometry::Polygons, Geometry::Ball] {
        assert!(check_path(&pr.scene, sol, g).valid);
    }
}

#[test]
fn path_through_a_wall_is_rejected() {
    // the checker can fail: a straight run from start to goal crosses the lower wall
    let pr = load();
    let s = &pr.scene;
    let straight = [
        s.probe("start").unwrap().pose,
        s.probe("goal").unwrap().pose,
    ];
    assert!(!check_path(s, &straight, Geometry::Polygons).valid);
    // and the mesh-origin vs G conversion matters: the raw OMPL poses would put the robot's
    // centre half a length back, so the G poses must differ from the file's lines
    let raw = std::fs::read_to_string(fixture_dir().join("planar.path")).unwrap();
    let first: Vec<f64> = raw
        .lines()
        .next()
        .unwrap()
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    let g = pr.solution.as_ref().unwrap()[0];
    assert!((Pose::new(first[0], first[1], first[2]).y - g.y).abs() > 0.4);
}

#[test]
fn slice_solve_does_not_separate_start_and_goal() {
    let pr = load();
    let m = method("slice").unwrap();
    let run = solve(
        &pr.scene,
        m.as_ref(),
        &Default::default(),
        &SolveOptions {
            threads: 1,
            volumes: false,
        },
    )
    .unwrap();
    let pair = run
        .report
        .pairs
        .iter()
        .find(|p| (p.a == "start" && p.b == "goal") || (p.a == "goal" && p.b == "start"))
        .expect("start-goal pair reported");
    eprintln!(
        "slice: {:?}, components_found {}",
        pair.verdict, run.report.components_found
    );
    assert_ne!(pair.verdict, PairVerdict::Disconnected);
    assert_ne!(pair.verdict, PairVerdict::Collision);
}

#[test]
fn without_a_path_file_there_is_no_solution() {
    let dir = copy_fixture();
    std::fs::remove_file(dir.path().join("planar.path")).unwrap();
    let pr = load_ompl_problem(&dir.path().join("planar.cfg"), None).unwrap();
    assert!(pr.solution.is_none() && check_solution(&pr).is_none());
}

#[test]
fn missing_mesh_is_named() {
    let dir = copy_fixture();
    edit(
        dir.path(),
        "planar.cfg",
        "world = planar_world.dae",
        "world = nosuch.dae",
    );
    let e = err_of(dir.path());
    assert!(
        e.contains("planar.cfg") && e.contains("problem.world"),
        "{e}"
    );
    assert!(e.contains("nosuch.dae") && e.contains("not found"), "{e}");
}

#[test]
fn missing_key_is_named() {
    let dir = copy_fixture();
    edit(dir.path(), "planar.cfg", "goal.y = 8\n", "");
    let e = err_of(dir.path());
    assert!(
        e.contains("planar.cfg") && e.contains("problem.goal.y") && e.contains("missing"),
        "{e}"
    );
}

#[test]
fn non_numeric_value_is_named() {
    let dir = copy_fixture();
    edit(dir.path(), "planar.cfg", "start.x = 1.5", "start.x = one");
    let e = err_of(dir.path());
    assert!(
        e.contains("planar.cfg") && e.contains("problem.start.x") && e.contains("`one`"),
        "{e}"
    );
}

#[test]
fn dae_without_triangles_is_named() {
    let dir = copy_fixture();
    let p = dir.path().join("planar_world.dae");
    let text = std::fs::read_to_string(&p).unwrap();
    // drop every primitive block, keeping valid XML
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("<triangles") || t.starts_with("<polylist") {
            skip = true;
        }
        if !skip {
            out.push_str(line);
            out.push('\n');
        }
        if t.starts_with("</triangles") || t.starts_with("</polylist") {
            skip = false;
        }
    }
    std::fs::write(&p, out).unwrap();
    let e = err_of(dir.path());
    assert!(
        e.contains("planar_world.dae") && e.contains("no triangles"),
        "{e}"
    );
}

#[test]
fn empty_footprint_is_named() {
    // flatten the robot along its plane-y axis (file z for Z_UP): every triangle projects to
    // zero area in the plane of motion
    let dir = copy_fixture();
    edit(
        dir.path(),
        "planar_robot.dae",
        "1 0 0 0.5 0 0.3 0 0.15 0 0 0.4 0",
        "1 0 0 0.5 0 0.3 0 0.15 0 0 0 0",
    );
    let e = err_of(dir.path());
    assert!(
        e.contains("planar_robot.dae") && e.contains("footprint") && e.contains("empty"),
        "{e}"
    );
}

#[test]
fn malformed_path_line_is_named() {
    let dir = copy_fixture();
    let p = dir.path().join("planar.path");
    let mut text = std::fs::read_to_string(&p).unwrap();
    text.push_str("\n7.5 8\n");
    std::fs::write(&p, text).unwrap();
    let e = err_of(dir.path());
    assert!(
        e.contains("planar.path") && e.contains("line 33") && e.contains("`7.5 8`"),
        "{e}"
    );
}

#[test]
fn bad_xml_and_bad_index_are_named() {
    let dir = copy_fixture();
    std::fs::write(dir.path().join("planar_robot.dae"), "<COLLADA><asset>").unwrap();
    let e = err_of(dir.path());
    assert!(
        e.contains("planar_robot.dae") && e.contains("not XML"),
        "{e}"
    );
    let dir = copy_fixture();
    edit(dir.path(), "planar_world.dae", "<p>0 0 ", "<p>99 0 ");
    let e = err_of(dir.path());
    assert!(
        e.contains("planar_world.dae") && e.contains("out of range"),
        "{e}"
    );
}

#[test]
fn missing_cfg_is_an_io_error() {
    let e = load_ompl_problem(Path::new("/nonexistent/x.cfg"), None)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("/nonexistent/x.cfg") && e.contains("cannot read"),
        "{e}"
    );
}
