//! Scene files: every validation error is reported with file, field and value; round trips.

use cagebench::scene::parse_scene_toml;
use cagebench::Error;

const GOOD: &str = r#"
name = "good"
bounds = [0.0, 0.0, 100.0, 60.0]
[cover]
obstacle_radius = 2.0
object_radius = 1.0
[[obstacle]]
polygon = [[10, 10], [30, 10], [30, 20], [10, 20]]
[[obstacle]]
discs = [[60, 30, 3.0]]
[object]
discs = [[-2, 0, 1], [0, 0, 1], [2, 0, 1]]
polygon = [[-3.5, -1.5], [3.5, -1.5], [3.5, 1.5], [-3.5, 1.5]]
[[probe]]
name = "a"
x = 50.0
y = 45.0
region = "open"
[[probe]]
name = "b"
x = 80.0
y = 45.0
theta = 1.0
region = "open"
[truth]
regions = [{ name = "open", bounded = false }]
"#;

fn problems(text: &str) -> Vec<String> {
    match parse_scene_toml(text, "x.toml") {
        Err(Error::Invalid { file, problems }) => {
            assert_eq!(file, "x.toml");
            problems.iter().map(|p| p.to_string()).collect()
        }
        Err(e) => vec![e.to_string()],
        Ok(_) => vec![],
    }
}

fn with(replace: &str, by: &str) -> String {
    assert!(GOOD.contains(replace), "test bug: {replace}");
    GOOD.replacen(replace, by, 1)
}

#[test]
fn good_scene_loads() {
    let s = parse_scene_toml(GOOD, "x.toml").unwrap();
    assert_eq!(s.name, "good");
    assert_eq!(s.probes.len(), 2);
    assert_eq!(s.object.discs.len(), 3);
    assert_eq!(s.obstacles.explicit_discs.len(), 1);
    assert!(s.obstacles.discs.len() > 1);
    assert!(s.object.polygon.is_some());
    // G is the centre of the enclosing circle of the disc centres: here the middle disc.
    assert!(s.object.rho() > 1.999 && s.object.rho() < 2.001);
}

#[test]
fn empty_object_is_rejected() {
    let p = problems(&with(
        "discs = [[-2, 0, 1], [0, 0, 1], [2, 0, 1]]\npolygon = [[-3.5, -1.5], [3.5, -1.5], [3.5, 1.5], [-3.5, 1.5]]",
        "",
    ));
    assert!(
        p.iter()
            .any(|m| m.contains("`object`") && m.contains("empty")),
        "{p:?}"
    );
}

#[test]
fn non_simple_polygon_is_named() {
    let p = problems(&with(
        "[[10, 10], [30, 10], [30, 20], [10, 20]]",
        "[[10, 10], [30, 20], [30, 10], [10, 20]]",
    ));
    assert!(
        p.iter()
            .any(|m| m.contains("obstacle[0].polygon") && m.contains("not simple")),
        "{p:?}"
    );
}

#[test]
fn degenerate_polygon_is_named() {
    let p = problems(&with(
        "[[10, 10], [30, 10], [30, 20], [10, 20]]",
        "[[10, 10], [20, 10], [30, 10]]",
    ));
    assert!(
        p.iter()
            .any(|m| m.contains("obstacle[0].polygon") && m.contains("zero area")),
        "{p:?}"
    );
}

#[test]
fn nonpositive_and_nan_numbers_are_named_with_value() {
    let p = problems(&with("obstacle_radius = 2.0", "obstacle_radius = -2.0"));
    assert!(
        p.iter().any(|m| m.contains("cover.obstacle_radius")
            && m.contains("-2")
            && m.contains("positive")),
        "{p:?}"
    );
    let p = problems(&with("[60, 30, 3.0]", "[60, 30, nan]"));
    assert!(
        p.iter()
            .any(|m| m.contains("obstacle[1].discs[0][2]") && m.contains("NaN")),
        "{p:?}"
    );
    let p = problems(&with("x = 50.0", "x = inf"));
    assert!(
        p.iter()
            .any(|m| m.contains("probe[0].x") && m.contains("inf")),
        "{p:?}"
    );
}

#[test]
fn probe_outside_bounds_is_named() {
    let p = problems(&with("x = 50.0", "x = 500.0"));
    assert!(
        p.iter()
            .any(|m| m.contains("probe[0]") && m.contains("500") && m.contains("outside")),
        "{p:?}"
    );
}

#[test]
fn unknown_keys_are_named() {
    let p = problems(&with("[cover]", "colour = 3\n[cover]"));
    assert!(
        p.iter().any(|m| m.contains("unknown field `colour`")),
        "{p:?}"
    );
    let p = problems(&with(
        "object_radius = 1.0",
        "object_radius = 1.0\nradius = 2",
    ));
    assert!(
        p.iter().any(|m| m.contains("unknown field `radius`")),
        "{p:?}"
    );
}

#[test]
fn cover_radius_too_large_is_named() {
    // Remove the explicit disc obstacle so only the polygon (10 wide) remains.
    let text = with("[[obstacle]]\ndiscs = [[60, 30, 3.0]]\n", "")
        .replace("obstacle_radius = 2.0", "obstacle_radius = 6.0");
    let p = problems(&text);
    assert!(
        p.iter().any(|m| m.contains("cover.obstacle_radius")
            && m.contains("6")
            && m.contains("too large")),
        "{p:?}"
    );
}

#[test]
fn every_problem_is_reported_at_once() {
    let text =
        with("obstacle_radius = 2.0", "obstacle_radius = 0.0").replace("x = 50.0", "x = -5.0");
    let p = problems(&text);
    assert!(p.len() >= 2, "{p:?}");
}

#[test]
fn region_names_are_checked() {
    let p = problems(&with("region = \"open\"", "region = \"nowhere\""));
    assert!(
        p.iter()
            .any(|m| m.contains("probe[0].region") && m.contains("nowhere")),
        "{p:?}"
    );
}

#[test]
fn object_disc_outside_its_polygon_is_rejected() {
    let p = problems(&with("[2, 0, 1]]", "[3, 0, 1]]"));
    assert!(p.iter().any(|m| m.contains("object.discs[2]")), "{p:?}");
}

#[test]
fn collision_probe_is_not_an_error() {
    // A probe inside the obstacle polygon: valid scene (methods answer `collision`).
    let s = parse_scene_toml(&with("x = 50.0\ny = 45.0", "x = 20.0\ny = 15.0"), "x.toml").unwrap();
    assert_eq!(s.probes[0].pose.x, 20.0);
}

#[test]
fn toml_round_trip() {
    let s = parse_scene_toml(GOOD, "x.toml").unwrap();
    let text = toml::to_string(&s.to_scene_file()).unwrap();
    let t = parse_scene_toml(&text, "round.toml").unwrap();
    assert_eq!(s.obstacles.discs, t.obstacles.discs);
    assert_eq!(s.probes, t.probes);
    assert_eq!(s.truth, t.truth);
    assert_eq!(s.object.discs.len(), t.object.discs.len());
    for (a, b) in s.object.discs.iter().zip(&t.object.discs) {
        assert!((a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12 && a.r == b.r);
    }
}
