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
    // probes are poses of G: OMPL start (1.5, 2.5, pi/2) of the vertex centroid, which is G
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
    // the planar robot is symmetric about its vertex centroid, which is G: the file's poses
    // are poses of G (the off-centre fixture tests the offset)
    let raw = std::fs::read_to_string(fixture_dir().join("planar.path")).unwrap();
    let first: Vec<f64> = raw
        .lines()
        .next()
        .unwrap()
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    let g = pr.solution.as_ref().unwrap()[0];
    assert!((first[0] - g.x).abs() < 1e-9 && (first[1] - g.y).abs() < 1e-9);
    assert!((pr.reference[0] - 0.5).abs() < 1e-9 && pr.reference[1].abs() < 1e-9);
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
    edit(dir.path(), "planar.cfg", "goal.y = 8.5\n", "");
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

// ---- OMPL.app conventions (issue 17) ----

fn solve_slice(scene: &cagebench::scene::Scene) -> cagebench::solve::Report {
    let m = method("slice").unwrap();
    solve(
        scene,
        m.as_ref(),
        &Default::default(),
        &SolveOptions {
            threads: 1,
            volumes: false,
        },
    )
    .unwrap()
    .report
}

fn pair_of<'a>(
    r: &'a cagebench::solve::Report,
    a: &str,
    b: &str,
) -> &'a cagebench::solve::PairReport {
    r.pairs
        .iter()
        .find(|p| (p.a == a && p.b == b) || (p.a == b && p.b == a))
        .expect("pair reported")
}

/// Regression (issue 17): a robot mesh off its origin is placed by its vertex centroid, as
/// OMPL.app does; placing the mesh origin put the start inside the trap and gave a false
/// `disconnected` with the shipped path reported invalid.
#[test]
fn regression_offcentre_robot_is_placed_by_its_vertex_centroid() {
    let pr = load_ompl_problem(&fixture_dir().join("offcentre.cfg"), None).unwrap();
    let s = &pr.scene;
    assert!((pr.reference[0] - 30.0).abs() < 1e-9 && pr.reference[1].abs() < 1e-9);
    // G sits at the car's centre: start G = (0, 0), goal G = (0, 40)
    let (start, goal) = (
        s.probe("start").unwrap().pose,
        s.probe("goal").unwrap().pose,
    );
    assert!(start.x.abs() < 1e-6 && start.y.abs() < 1e-6, "{start:?}");
    assert!(
        goal.x.abs() < 1e-6 && (goal.y - 40.0).abs() < 1e-6,
        "{goal:?}"
    );
    // the walls of thin triangles are merged and covered: no empty cover
    assert!(
        s.warnings.iter().all(|w| !w.contains("cover is empty")),
        "{:?}",
        s.warnings
    );
    assert!(s.obstacles.discs.len() > 100, "{}", s.obstacles.discs.len());
    let report = check_solution(&pr).unwrap();
    assert!(report.is_witness(), "{report:?}");
    let r = solve_slice(s);
    let v = pair_of(&r, "start", "goal").verdict;
    eprintln!("offcentre: slice says {v:?}");
    assert_eq!(v, PairVerdict::Unknown);
    // the shipped path feeds the truth table, tagged with both geometries
    let table = cagebench::truth::truth_table(s, &cagebench::truth::TruthOptions::default());
    let t = table.pair("start", "goal").unwrap();
    assert_eq!(t.status, cagebench::truth::TruthStatus::Connected);
    assert_eq!(t.source, cagebench::truth::TruthSource::Shipped);
    assert_eq!(t.holds_for, vec![Geometry::Ball, Geometry::Polygons]);
    assert_eq!(table.known_paths.len(), 1);
    assert_eq!(
        table.known_paths[0].holds_for,
        vec![Geometry::Polygons, Geometry::Ball]
    );
    assert_eq!(cagebench::truth::score(&r, &table).soundness_violations, 0);
    // and a `disconnected` against it is a soundness violation in the score
    let mut wrong = r.clone();
    for p in &mut wrong.pairs {
        p.verdict = PairVerdict::Disconnected;
    }
    let sc = cagebench::truth::score(&wrong, &table);
    assert_eq!(sc.soundness_violations, 1, "{:?}", sc.violations);
    assert!(
        sc.violations[0].contains("shipped path"),
        "{:?}",
        sc.violations
    );
}

/// The merged ring of thin-triangle walls really blocks: a pose inside the trap is caged.
#[test]
fn thin_triangle_trap_walls_cage_the_inside() {
    let mut pr = load_ompl_problem(&fixture_dir().join("offcentre.cfg"), None).unwrap();
    assert!(pr.scene.obstacles.polygons.len() >= 2, "the ring is split");
    assert!(pr
        .scene
        .warnings
        .iter()
        .any(|w| w.contains("1 holes") && w.contains("overlapping")));
    pr.scene.probes.push(cagebench::scene::Probe {
        name: "inside".into(),
        pose: Pose::new(40.0, 0.0, 0.0),
        region: None,
    });
    let r = solve_slice(&pr.scene);
    let inside = r.probes.iter().find(|p| p.name == "inside").unwrap();
    assert_eq!(inside.verdict.to_string(), "caged");
    assert_eq!(
        pair_of(&r, "inside", "start").verdict,
        PairVerdict::Disconnected
    );
}

#[test]
fn nonconvex_robot_in_half_meters_loads() {
    let pr = load_ompl_problem(&fixture_dir().join("nonconvex.cfg"), None).unwrap();
    let robot = pr.scene.object.polygon.as_ref().unwrap();
    assert_eq!(robot.len(), 6, "{robot:?}");
    // the L of area 28 file units^2, in half meters: 7 m^2, 4 m x 4 m
    assert!((robot.area() - 7.0).abs() < 1e-9, "{}", robot.area());
    let b = robot.bounds();
    assert!((b.width() - 4.0).abs() < 1e-9 && (b.height() - 4.0).abs() < 1e-9);
    assert!(robot.is_valid());
    // the default radius follows the arms' width (1 m), not the 4 m bounding box
    let r = pr.scene.cover.object_radius;
    assert!(r > 0.2 && r < 0.4, "{r}");
    assert!(
        pr.scene.object.discs.len() > 10,
        "{}",
        pr.scene.object.discs.len()
    );
    assert_eq!(pr.scene.obstacles.polygons.len(), 2);
    assert!(pr.solution.is_none());
    let r = solve_slice(&pr.scene);
    assert_ne!(pair_of(&r, "start", "goal").verdict, PairVerdict::Collision);
}

#[test]
fn every_fixture_loads() {
    for cfg in ["planar.cfg", "offcentre.cfg", "nonconvex.cfg"] {
        let s = cagebench::families::load_scene(fixture_dir().join(cfg).to_str().unwrap())
            .unwrap_or_else(|e| panic!("{cfg}: {e}"));
        eprintln!(
            "{cfg}: {} obstacle polygons, {} obstacle discs, {} object discs",
            s.obstacles.polygons.len(),
            s.obstacles.discs.len(),
            s.object.discs.len()
        );
        assert!(!s.obstacles.discs.is_empty() && !s.object.discs.is_empty());
    }
}

#[test]
fn cover_radii_in_the_spec_recompute_the_cover() {
    let base = fixture_dir().join("planar.cfg");
    let base = base.to_str().unwrap();
    let a = cagebench::families::load_scene(base).unwrap();
    let b = cagebench::families::load_scene(&format!("{base}:R=0.05,r=0.05")).unwrap();
    assert_eq!(b.cover.obstacle_radius, 0.05);
    assert!(b.obstacles.discs.len() > a.obstacles.discs.len());
    assert!(b.object.discs.len() > a.object.discs.len());
    // only R: r keeps its default
    let c = cagebench::families::load_scene(&format!("{base}:R=0.3")).unwrap();
    assert_eq!(c.cover.object_radius, a.cover.object_radius);
    for bad in ["R=-1", "R=x", "q=1", "R=1,R=2"] {
        let e = cagebench::families::load_scene(&format!("{base}:{bad}"))
            .map(|_| ())
            .unwrap_err()
            .to_string();
        assert!(e.contains("planar.cfg"), "{bad}: {e}");
    }
}

#[test]
fn json_with_cover_radii_is_recovered() {
    let tmp = tempfile::tempdir().unwrap();
    let s = load().scene;
    let json = tmp.path().join("planar.json");
    std::fs::write(&json, cagebench::interop::export::export_json(&s).unwrap()).unwrap();
    let spec = json.to_str().unwrap();
    let same = cagebench::families::load_scene(spec).unwrap();
    assert_eq!(same.obstacles.discs, s.obstacles.discs);
    let fine = cagebench::families::load_scene(&format!("{spec}:R=0.05,r=0.04")).unwrap();
    assert!(fine.obstacles.discs.len() > s.obstacles.discs.len());
    assert!(fine.object.discs.iter().all(|d| d.r == 0.04));
    // G moved with the new object cover, and the probes with it: the object polygon is placed
    // at the same place in the workspace
    for name in ["start", "goal"] {
        let (p, q) = (s.probe(name).unwrap().pose, fine.probe(name).unwrap().pose);
        let a = s.object.polygon.as_ref().unwrap().transformed(&p);
        let b = fine.object.polygon.as_ref().unwrap().transformed(&q);
        for (u, v) in a.vertices().iter().zip(b.vertices()) {
            assert!((u - v).norm() < 1e-9, "{name}: {u:?} vs {v:?}");
        }
    }
    // the shipped path survives the export and is moved too
    assert_eq!(fine.known_paths.len(), 1);
    let table = cagebench::truth::truth_table(&fine, &cagebench::truth::TruthOptions::default());
    assert!(table.known_paths[0].holds_for.contains(&Geometry::Polygons));
}

// ---- bad input: clear errors, never a panic ----

fn write_robot(dir: &Path, body: &str) -> String {
    std::fs::write(dir.join("planar_robot.dae"), body).unwrap();
    err_of(dir)
}

#[test]
fn deeply_nested_nodes_are_refused() {
    let dir = copy_fixture();
    let n = 30_000;
    let mut text = String::from("<COLLADA><library_visual_scenes><visual_scene id=\"s\">");
    for i in 0..n {
        text.push_str(&format!("<node id=\"n{i}\">"));
    }
    for _ in 0..n {
        text.push_str("</node>");
    }
    text.push_str("</visual_scene></library_visual_scenes></COLLADA>");
    let e = write_robot(dir.path(), &text);
    // 300 levels parse, and the node walk stops at its own bound
    let mut text = String::from("<COLLADA><library_visual_scenes><visual_scene id=\"s\">");
    for i in 0..300 {
        text.push_str(&format!("<node id=\"n{i}\">"));
    }
    for _ in 0..300 {
        text.push_str("</node>");
    }
    text.push_str("</visual_scene></library_visual_scenes></COLLADA>");
    let e2 = write_robot(dir.path(), &text);
    assert!(
        e2.contains("n256") && e2.contains("nesting deeper than 256"),
        "{e2}"
    );
    assert!(
        e.contains("planar_robot.dae") && e.contains("nested deeper than 1024"),
        "{e}"
    );
}

#[test]
fn instance_node_cycles_and_missing_targets_are_refused() {
    let dir = copy_fixture();
    let cyc = "<COLLADA><library_nodes><node id=\"a\"><instance_node url=\"#a\"/></node></library_nodes>\
        <library_visual_scenes><visual_scene id=\"s\"><node id=\"r\"><instance_node url=\"#a\"/></node>\
        </visual_scene></library_visual_scenes></COLLADA>";
    let e = write_robot(dir.path(), cyc);
    assert!(e.contains("nesting deeper"), "{e}");
    let missing = cyc.replace(
        "url=\"#a\"/></node></library_nodes>",
        "url=\"#zz\"/></node></library_nodes>",
    );
    let e = write_robot(
        dir.path(),
        &missing.replace(
            "<node id=\"r\"><instance_node url=\"#a\"/>",
            "<node id=\"r\"><instance_node url=\"#nope\"/>",
        ),
    );
    assert!(e.contains("#nope") && e.contains("library_nodes"), "{e}");
}

#[test]
fn huge_index_and_bad_unit_are_named() {
    let dir = copy_fixture();
    edit(
        dir.path(),
        "planar_world.dae",
        "<p>0 0 ",
        "<p>18446744073709551615 0 ",
    );
    let e = err_of(dir.path());
    assert!(
        e.contains("planar_world.dae")
            && e.contains("<p>")
            && e.contains("18446744073709551615")
            && e.contains("out of range"),
        "{e}"
    );
    let dir = copy_fixture();
    edit(
        dir.path(),
        "planar_world.dae",
        "<asset>",
        "<asset><unit meter=\"-2\"/>",
    );
    let e = err_of(dir.path());
    assert!(
        e.contains("planar_world.dae") && e.contains("unit@meter") && e.contains("-2"),
        "{e}"
    );
}

#[test]
fn robot_in_two_pieces_is_refused() {
    let dir = copy_fixture();
    let two = "<COLLADA><library_geometries><geometry id=\"g\"><mesh>\
        <source id=\"p\"><float_array id=\"a\" count=\"18\">0 0 0 1 0 0 0 1 0 5 0 0 6 0 0 5 1 0</float_array>\
        <technique_common><accessor source=\"#a\" count=\"6\" stride=\"3\"/></technique_common></source>\
        <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\
        <triangles count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2 3 4 5</p></triangles>\
        </mesh></geometry></library_geometries></COLLADA>";
    let e = write_robot(dir.path(), two);
    assert!(
        e.contains("planar_robot.dae") && e.contains("one simple polygon"),
        "{e}"
    );
}
